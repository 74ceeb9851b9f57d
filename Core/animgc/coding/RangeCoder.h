// Adaptive binary range coder and the multi-symbol models built on it.
//
// Symbols of up to 24 bits are coded as a path in a binary tree whose nodes
// each hold an adaptive probability, so the model adapts to the full symbol
// distribution (an adaptive arithmetic coder over the alphabet) without
// frequency tables.
#pragma once

#include "animgc/Bytes.h"

#include <cstdint>
#include <vector>

namespace animgc
{

constexpr int ProbabilityBits = 15;
constexpr std::uint16_t ProbabilityOne = 1u << ProbabilityBits;
constexpr int AdaptationShift = 5;
/// The coder renormalizes (a byte in or out) while its range is below this.
constexpr std::uint32_t RangeTopValue = 1u << 24;

class RangeEncoder
{
public:
  void EncodeBit(std::uint16_t& probability, int bit);
  /// Writes the pending bytes; call once at the end.
  Bytes Finish();

private:
  void ShiftLow();

  Bytes Out;
  std::uint64_t Low = 0;
  std::uint32_t Range = 0xFFFFFFFFu;
  std::uint8_t Cache = 0;
  std::uint64_t CacheSize = 1;
};

class RangeDecoder
{
public:
  /// Throws FormatError (naming context) when the stream ends early.
  RangeDecoder(const std::uint8_t* data, std::size_t size, std::string context);
  /// Inline: the decoders of the levels spend most of their time here.
  int DecodeBit(std::uint16_t& probability)
  {
    const std::uint32_t bound = (Range >> ProbabilityBits) * probability;
    int bit;
    if (Code < bound)
    {
      Range = bound;
      probability += (ProbabilityOne - probability) >> AdaptationShift;
      bit = 0;
    }
    else
    {
      Code -= bound;
      Range -= bound;
      probability -= probability >> AdaptationShift;
      bit = 1;
    }
    while (Range < RangeTopValue)
    {
      Range <<= 8;
      Code = (Code << 8) | NextByte();
    }
    return bit;
  }

private:
  std::uint8_t NextByte()
  {
    if (Pos >= Size)
    {
      StreamEndsEarly();
    }
    return Data[Pos++];
  }
  [[noreturn]] void StreamEndsEarly() const;

  const std::uint8_t* Data;
  std::size_t Size;
  std::size_t Pos = 0;
  std::uint32_t Range = 0xFFFFFFFFu;
  std::uint32_t Code = 0;
  std::string Context;
};

/// An adaptive model for symbols in [0, 2^bits).
class SymbolModel
{
public:
  explicit SymbolModel(int bits);
  void Encode(RangeEncoder& encoder, std::uint32_t symbol);
  std::uint32_t Decode(RangeDecoder& decoder);
  int Bits() const { return NumberOfBits; }

private:
  // The top TreeBits bits use a full binary tree; lower bits, rarely
  // predictable, use one probability per bit position.
  static constexpr int MaxTreeBits = 16;
  int NumberOfBits;
  int TreeBits;
  std::vector<std::uint16_t> Tree;
  std::vector<std::uint16_t> LowBits;
};

/// An adaptive model for unsigned integers of any size up to 2^32 - 1: the
/// bit length is coded with a SymbolModel, the bits below the leading one
/// with one adaptive probability per (length, position).
class IntegerModel
{
public:
  IntegerModel();
  void Encode(RangeEncoder& encoder, std::uint32_t value);
  std::uint32_t Decode(RangeDecoder& decoder);

private:
  SymbolModel Length;
  std::vector<std::uint16_t> Bits;
};

/// Zigzag mapping of signed to unsigned integers (0, -1, 1, -2, ...).
inline std::uint32_t ZigZag(std::int32_t v)
{
  return (static_cast<std::uint32_t>(v) << 1) ^ static_cast<std::uint32_t>(v >> 31);
}
inline std::int32_t UnZigZag(std::uint32_t u)
{
  return static_cast<std::int32_t>(u >> 1) ^ -static_cast<std::int32_t>(u & 1);
}

/// An adaptive probability never exceeds 1 - 31/2^15 (the adaptation stops
/// there), so every binary decision costs more than 1/1024 bit and a symbol
/// of b bits more than b/1024: a stream of n bytes holds fewer than
/// 8192 n / b symbols. Decoders check counts from headers against this
/// before allocating.
inline std::size_t MaxSymbolsPerByte(int bits)
{
  return static_cast<std::size_t>(8192 / (bits > 0 ? bits : 1));
}

/// Codes a whole vector of symbols of the given width into a standalone stream.
Bytes EncodeSymbols(const std::vector<std::uint32_t>& symbols, int bits);
/// Decodes count symbols; errors name context.
std::vector<std::uint32_t> DecodeSymbols(
  const std::uint8_t* data, std::size_t size, std::size_t count, int bits, const std::string& context);

} // namespace animgc
