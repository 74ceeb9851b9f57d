// What the coders of arrays under an error bound share: the residual step's
// margin, the finest bound they take, and the integer levels' cost estimate
// and adaptive coder (ArrayCodec.cpp's BARY, PredictiveArrayCodec.cpp's BPRD).
#pragma once

#include "animgc/Sequence.h"
#include "animgc/coding/RangeCoder.h"

#include <array>
#include <cmath>
#include <cstdint>

namespace animgc
{
namespace levels
{

// The residual step leaves the bound a margin for the rounding of the
// prediction (the decoder computes it with the same code, in the same order).
constexpr double StepShrink = 1.0 - 1.0 / (1 << 20);
// Bounds finer than this fraction of the range are stored losslessly: the
// levels must fit the integer coder, and float32 values hold no more.
constexpr double FinestRelativeBound = 1.0 / (1 << 26);
constexpr double LargestLevel = double(1 << 27);
// Frames whose residual levels share one range-coder stream: the adaptive
// models learn once per group instead of once per frame (2.6 % smaller on
// plate), and a frame decodes with at most FramesPerStream - 1 others.
constexpr std::int64_t FramesPerStream = 16;
constexpr std::uint32_t MaxFramesPerStream = 1u << 16;

/// value in the array's type, as the reader outputs it.
inline double Rounded(double value, ScalarType type)
{
  return type == ScalarType::Float ? static_cast<double>(static_cast<float>(value)) : value;
}

inline std::uint32_t Signed(std::int64_t v)
{
  return ZigZag(static_cast<std::int32_t>(v));
}

/// The bits an adaptive integer coder spends on a set of levels, estimated
/// from their bit lengths (IntegerModel codes the length, then the bits
/// below the leading one).
class LevelCost
{
public:
  void Add(std::int64_t level)
  {
    std::uint32_t z = Signed(level);
    int length = 0;
    while (z)
    {
      ++length;
      z >>= 1;
    }
    ++Lengths[static_cast<std::size_t>(length)];
  }
  double Bits() const
  {
    double n = 0.0, bits = 0.0;
    for (std::size_t l = 0; l < Lengths.size(); ++l)
    {
      n += static_cast<double>(Lengths[l]);
      bits += static_cast<double>(Lengths[l]) * static_cast<double>(l > 0 ? l - 1 : 0);
    }
    for (std::int64_t c : Lengths)
    {
      if (c > 0)
      {
        bits -= static_cast<double>(c) * std::log2(static_cast<double>(c) / n);
      }
    }
    return bits;
  }

private:
  std::array<std::int64_t, 34> Lengths{};
};

/// Levels coded with three adaptive models chosen by the previous symbol's size.
class LevelCoder
{
public:
  void Encode(RangeEncoder& encoder, std::int64_t level)
  {
    const std::uint32_t z = Signed(level);
    Models[Context].Encode(encoder, z);
    Context = z == 0 ? 0 : z < 5 ? 1 : 2;
  }
  std::int64_t Decode(RangeDecoder& decoder)
  {
    const std::uint32_t z = Models[Context].Decode(decoder);
    Context = z == 0 ? 0 : z < 5 ? 1 : 2;
    return UnZigZag(z);
  }

private:
  std::array<IntegerModel, 3> Models;
  int Context = 0;
};

} // namespace levels
} // namespace animgc
