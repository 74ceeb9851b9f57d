// What the coders of arrays under an error bound share: the residual step's
// margin, the finest bound they take, and the integer levels' cost estimate
// and adaptive coder (ArrayCodec.cpp's BARY, PredictiveArrayCodec.cpp's BPRD).
#pragma once

#include "animgc/Errors.h"
#include "animgc/Sequence.h"
#include "animgc/coding/RangeCoder.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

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

/// A value stored exactly: the bound cannot hold it (NaN, Inf, a rounding
/// that would exceed it).
struct Escape
{
  std::int64_t Position; // within the frame: component * tuples + tuple
  double Value;
};

/// The exact values of a group of frames: per frame, their count and the
/// gaps between their positions in the group's range-coder stream; their
/// bytes, in the element type, after the stream.
class EscapeWriter
{
public:
  explicit EscapeWriter(ScalarType type)
    : Type(type)
  {
  }
  void Frame(RangeEncoder& encoder, const std::vector<Escape>& escapes)
  {
    Count.Encode(encoder, static_cast<std::uint32_t>(escapes.size()));
    std::int64_t previous = -1;
    for (const Escape& e : escapes)
    {
      Gaps.Encode(encoder, static_cast<std::uint32_t>(e.Position - previous - 1));
      previous = e.Position;
      Exact.resize(Exact.size() + static_cast<std::size_t>(ScalarSize(Type)));
      SetFloatingValue(Type, Exact, Values++, e.Value);
    }
  }
  std::uint32_t Stored() const { return Values; }
  /// The group's stream followed by the exact values' bytes.
  Bytes Finish(Bytes stream) const
  {
    stream.insert(stream.end(), Exact.begin(), Exact.end());
    return stream;
  }

private:
  ScalarType Type;
  IntegerModel Count, Gaps;
  Bytes Exact;
  std::uint32_t Values = 0;
};

/// Reads what EscapeWriter wrote, frame by frame, from a group's stream
/// that holds escapes exact values (checked against the stream at parse).
class EscapeReader
{
public:
  EscapeReader(const Bytes& stream, std::uint32_t escapes, ScalarType type)
    : Stream(stream)
    , Escapes(escapes)
    , ElementSize(static_cast<std::size_t>(ScalarSize(type)))
  {
  }
  /// The bytes of the range-coder stream, before the exact values.
  std::size_t RangeBytes() const { return Stream.size() - Escapes * ElementSize; }
  /// One frame's exact values of an array of tuples x components; written
  /// into values (the frame's, interleaved) unless it is null.
  void Frame(RangeDecoder& decoder, std::int64_t tuples, int components, Bytes* values, const std::string& context)
  {
    const std::uint32_t escapes = Count.Decode(decoder);
    if (Before + escapes > Escapes)
    {
      throw FormatError(context + ": more exact values than the stream holds");
    }
    std::int64_t position = -1;
    for (std::uint32_t e = 0; e < escapes; ++e)
    {
      position += 1 + static_cast<std::int64_t>(Gaps.Decode(decoder));
      if (position >= tuples * components)
      {
        throw FormatError(context + ": an exact value is outside the array");
      }
      if (values)
      {
        const std::int64_t comp = position / tuples, tuple = position % tuples;
        const std::uint8_t* exact = Stream.data() + RangeBytes() + (Before + e) * ElementSize;
        std::memcpy(values->data() + static_cast<std::size_t>(tuple * components + comp) * ElementSize, exact, ElementSize);
      }
    }
    Before += escapes;
  }

private:
  const Bytes& Stream;
  std::uint32_t Escapes;
  std::size_t ElementSize;
  IntegerModel Count, Gaps;
  std::uint64_t Before = 0; // the group's exact values of the frames read so far
};

} // namespace levels
} // namespace animgc
