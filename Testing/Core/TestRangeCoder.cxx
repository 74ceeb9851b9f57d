#include "animgc/coding/RangeCoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace animgc;

TEST(RangeCoder, RoundTripsUniformRandomSymbols)
{
  for (int bits : { 1, 3, 8, 12, 16, 20, 24 })
  {
    std::mt19937 rng(bits);
    std::uniform_int_distribution<std::uint32_t> dist(0, (1u << bits) - 1);
    std::vector<std::uint32_t> symbols(5000);
    for (auto& s : symbols)
    {
      s = dist(rng);
    }
    const Bytes coded = EncodeSymbols(symbols, bits);
    EXPECT_EQ(DecodeSymbols(coded.data(), coded.size(), symbols.size(), bits, "test"), symbols) << bits;
    // Uniform symbols cannot be compressed: at least the entropy, close to it.
    EXPECT_GE(coded.size() * 8.0, 0.99 * bits * symbols.size());
    EXPECT_LE(coded.size() * 8.0, 1.10 * bits * symbols.size() + 64);
  }
}

TEST(RangeCoder, SkewedStreamApproachesItsEntropy)
{
  // Geometric distribution: P(k) = (1-p) p^k, entropy known in closed form.
  const double p = 0.3;
  std::mt19937 rng(7);
  std::geometric_distribution<int> dist(1.0 - p);
  std::vector<std::uint32_t> symbols(200000);
  for (auto& s : symbols)
  {
    s = std::min(dist(rng), 255);
  }
  const Bytes coded = EncodeSymbols(symbols, 8);
  EXPECT_EQ(DecodeSymbols(coded.data(), coded.size(), symbols.size(), 8, "test"), symbols);
  const double entropy = (-(1 - p) * std::log2(1 - p) - p * std::log2(p)) / (1 - p);
  const double rate = coded.size() * 8.0 / symbols.size();
  // An adaptive binary model pays a few percent for tracking its estimates.
  EXPECT_LT(rate, entropy * 1.05);
  EXPECT_GT(rate, entropy * 0.99);
}

TEST(RangeCoder, ConstantStreamIsTiny)
{
  std::vector<std::uint32_t> symbols(100000, 1234);
  const Bytes coded = EncodeSymbols(symbols, 12);
  EXPECT_EQ(DecodeSymbols(coded.data(), coded.size(), symbols.size(), 12, "test"), symbols);
  EXPECT_LT(coded.size(), symbols.size() / 50);
}

TEST(RangeCoder, EmptyStreamRoundTrips)
{
  const Bytes coded = EncodeSymbols({}, 12);
  EXPECT_TRUE(DecodeSymbols(coded.data(), coded.size(), 0, 12, "test").empty());
}

TEST(RangeCoder, TruncatedStreamIsAnErrorNotACrash)
{
  std::mt19937 rng(3);
  std::vector<std::uint32_t> symbols(1000);
  for (auto& s : symbols)
  {
    s = rng() & 0xFFF;
  }
  const Bytes coded = EncodeSymbols(symbols, 12);
  for (std::size_t cut = 0; cut < coded.size(); cut += 97)
  {
    EXPECT_THROW(DecodeSymbols(coded.data(), cut, symbols.size(), 12, "test"), FormatError) << cut;
  }
}
