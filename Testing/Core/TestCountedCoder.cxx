#include "animgc/coding/CountedCoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace animgc;

namespace
{
/// Zigzagged two-sided geometric residuals, P(|r| = k) ~ p^k, with rare
/// large ones: what a closed-loop prediction leaves.
std::vector<std::uint32_t> Residuals(std::size_t n, double p, unsigned seed)
{
  std::mt19937 rng(seed);
  std::geometric_distribution<int> magnitude(1.0 - p);
  std::bernoulli_distribution sign(0.5), outlier(0.001);
  std::uniform_int_distribution<std::uint32_t> large(0, 0xFFFFFFFFu);
  std::vector<std::uint32_t> values(n);
  for (auto& v : values)
  {
    const std::int64_t r = sign(rng) ? magnitude(rng) : -magnitude(rng) - 1;
    v = outlier(rng) ? large(rng) : static_cast<std::uint32_t>(r >= 0 ? 2 * r : -2 * r - 1);
  }
  return values;
}

std::vector<std::uint32_t> Decoded(const Bytes& coded, std::size_t count)
{
  return DecodeCounted(coded.data(), coded.size(), count, "test");
}
} // namespace

TEST(CountedCoder, RoundTripsEveryLengthOddAndEvenCounts)
{
  for (std::size_t n : { 1, 2, 3, 1000, 20001 })
  {
    std::vector<std::uint32_t> values = Residuals(n, 0.6, static_cast<unsigned>(n));
    values[0] = 0xFFFFFFFFu; // the longest length, 31 raw bits
    if (n > 2)
    {
      values[1] = CountedDirectSymbols - 1; // the last direct symbol and the first by length
      values[2] = CountedDirectSymbols;
    }
    EXPECT_EQ(Decoded(EncodeCounted(values), n), values) << n;
  }
  EXPECT_TRUE(Decoded(EncodeCounted({}), 0).empty());
}

TEST(CountedCoder, ApproachesTheEntropyOfTheCountedSymbols)
{
  // A one-sided geometric source below the direct symbols, independent
  // values: the rate is the empirical entropy of the values plus the head
  // and the 12-bit frequencies' rounding (a fraction of a percent here);
  // contexts cannot find what is not there.
  std::mt19937 rng(3);
  std::geometric_distribution<int> dist(0.55);
  std::vector<std::uint32_t> values(200000);
  std::vector<double> counts(CountedDirectSymbols, 0.0);
  for (auto& v : values)
  {
    v = std::min<std::uint32_t>(static_cast<std::uint32_t>(dist(rng)), CountedDirectSymbols - 1);
    ++counts[v];
  }
  double entropyBits = 0.0;
  for (double c : counts)
  {
    entropyBits += c > 0 ? -c * std::log2(c / values.size()) : 0.0;
  }
  const Bytes coded = EncodeCounted(values);
  EXPECT_EQ(Decoded(coded, values.size()), values);
  EXPECT_GT(coded.size() * 8.0, 0.999 * entropyBits);
  EXPECT_LT(coded.size() * 8.0, entropyBits * 1.005 + 8 * 64);
}

TEST(CountedCoder, OneValueRepeatedTakesOnlyItsHead)
{
  const std::vector<std::uint32_t> values(100000, 7);
  const Bytes coded = EncodeCounted(values);
  EXPECT_EQ(Decoded(coded, values.size()), values);
  // One context, its table (m = 8: seven zeros and 4096), the ANS size, the two states.
  EXPECT_EQ(coded.size(), 1u + (1u + 7u + 2u) + 1u + 8u);
}

TEST(CountedCoder, RefusesEveryCutAndAChangedCount)
{
  const std::vector<std::uint32_t> values = Residuals(3000, 0.7, 11);
  const Bytes coded = EncodeCounted(values);
  for (std::size_t cut = 0; cut < coded.size(); ++cut)
  {
    EXPECT_THROW(DecodeCounted(coded.data(), cut, values.size(), "test"), FormatError) << cut;
  }
  EXPECT_THROW(Decoded(coded, values.size() - 1), FormatError);
  EXPECT_THROW(Decoded(coded, values.size() + 1), FormatError);
}

TEST(CountedCoder, ContextsOfTheValuesBeforeFindALocalSpread)
{
  // Residuals whose spread changes along the stream (calm stretches and
  // busy ones, as a mesh's regions): the contexts of the two values
  // before separate them, so the stream is smaller than the order-0
  // entropy of its values allows, and decodes.
  std::mt19937 rng(5);
  std::vector<std::uint32_t> values;
  std::vector<double> counts(64, 0.0);
  for (int stretch = 0; stretch < 40; ++stretch)
  {
    const std::vector<std::uint32_t> part = Residuals(1000, stretch % 2 ? 0.9 : 0.05, static_cast<unsigned>(stretch));
    for (std::uint32_t v : part)
    {
      values.push_back(std::min<std::uint32_t>(v, 63));
      ++counts[values.back()];
    }
  }
  double entropyBits = 0.0;
  for (double c : counts)
  {
    entropyBits += c > 0 ? -c * std::log2(c / values.size()) : 0.0;
  }
  const Bytes coded = EncodeCounted(values);
  EXPECT_EQ(Decoded(coded, values.size()), values);
  EXPECT_GT(coded[0], 1) << "contexts";
  EXPECT_LT(coded.size() * 8.0, 0.9 * entropyBits);
}

TEST(CountedCoder, RefusesBadTablesAndMostFlippedBytes)
{
  const std::vector<std::uint32_t> values = Residuals(3000, 0.7, 12);
  const Bytes coded = EncodeCounted(values);
  Bytes tooManyContexts = coded;
  tooManyContexts[0] = 9;
  EXPECT_THROW(Decoded(tooManyContexts, values.size()), FormatError);
  Bytes badSum = coded;
  badSum[2] ^= 1; // the first context's first frequency changed
  EXPECT_THROW(Decoded(badSum, values.size()), FormatError);
  // A flipped byte anywhere is refused or decodes to other values; never
  // undefined behaviour (the sanitized build runs this). Most are refused:
  // the final states and the raw bits' end check the whole stream.
  int refused = 0;
  for (std::size_t i = 0; i < coded.size(); ++i)
  {
    Bytes flipped = coded;
    flipped[i] ^= 0x5A;
    try
    {
      EXPECT_NE(Decoded(flipped, values.size()), values) << i;
    }
    catch (const FormatError&)
    {
      ++refused;
    }
  }
  EXPECT_GT(refused, static_cast<int>(coded.size() * 9 / 10));
}
