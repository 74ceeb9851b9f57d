#include "animgc/coding/RangeCoder.h"

namespace animgc
{

void RangeEncoder::EncodeBit(std::uint16_t& probability, int bit)
{
  const std::uint32_t bound = (Range >> ProbabilityBits) * probability;
  if (bit == 0)
  {
    Range = bound;
    probability += (ProbabilityOne - probability) >> AdaptationShift;
  }
  else
  {
    Low += bound;
    Range -= bound;
    probability -= probability >> AdaptationShift;
  }
  while (Range < RangeTopValue)
  {
    Range <<= 8;
    ShiftLow();
  }
}

void RangeEncoder::ShiftLow()
{
  // Carry propagation: bytes equal to 0xFF wait in the cache until it is
  // known whether a carry reaches them.
  if (static_cast<std::uint32_t>(Low) < 0xFF000000u || (Low >> 32) != 0)
  {
    const auto carry = static_cast<std::uint8_t>(Low >> 32);
    std::uint8_t pending = Cache;
    do
    {
      Out.push_back(static_cast<std::uint8_t>(pending + carry));
      pending = 0xFF;
    } while (--CacheSize != 0);
    Cache = static_cast<std::uint8_t>(Low >> 24);
  }
  ++CacheSize;
  Low = (Low & 0x00FFFFFFu) << 8;
}

Bytes RangeEncoder::Finish()
{
  for (int i = 0; i < 5; ++i)
  {
    ShiftLow();
  }
  return std::move(Out);
}

RangeDecoder::RangeDecoder(const std::uint8_t* data, std::size_t size, std::string context)
  : Data(data)
  , Size(size)
  , Context(std::move(context))
{
  for (int i = 0; i < 5; ++i)
  {
    Code = (Code << 8) | NextByte();
  }
}

void RangeDecoder::StreamEndsEarly() const
{
  throw FormatError(Context + ": entropy-coded stream ends early");
}

SymbolModel::SymbolModel(int bits)
  : NumberOfBits(bits)
  , TreeBits(bits < MaxTreeBits ? bits : MaxTreeBits)
  , Tree(std::size_t(1) << TreeBits, ProbabilityOne / 2)
  , LowBits(bits - TreeBits, ProbabilityOne / 2)
{
  if (bits < 1 || bits > 24)
  {
    throw FormatError("symbol width " + std::to_string(bits) + " outside 1..24");
  }
}

void SymbolModel::Encode(RangeEncoder& encoder, std::uint32_t symbol)
{
  const int lowCount = NumberOfBits - TreeBits;
  const std::uint32_t high = symbol >> lowCount;
  std::uint32_t node = 1;
  for (int i = TreeBits - 1; i >= 0; --i)
  {
    const int bit = (high >> i) & 1;
    encoder.EncodeBit(Tree[node], bit);
    node = (node << 1) | bit;
  }
  for (int i = lowCount - 1; i >= 0; --i)
  {
    encoder.EncodeBit(LowBits[i], (symbol >> i) & 1);
  }
}

std::uint32_t SymbolModel::Decode(RangeDecoder& decoder)
{
  std::uint32_t node = 1;
  for (int i = 0; i < TreeBits; ++i)
  {
    node = (node << 1) | decoder.DecodeBit(Tree[node]);
  }
  std::uint32_t symbol = node - (1u << TreeBits);
  for (int i = NumberOfBits - TreeBits - 1; i >= 0; --i)
  {
    symbol = (symbol << 1) | decoder.DecodeBit(LowBits[i]);
  }
  return symbol;
}

IntegerModel::IntegerModel()
  : Length(6)
  , Bits(33 * 32, ProbabilityOne / 2)
{
}

void IntegerModel::Encode(RangeEncoder& encoder, std::uint32_t value)
{
  int length = 0;
  while (length < 32 && (value >> length) != 0)
  {
    ++length;
  }
  Length.Encode(encoder, static_cast<std::uint32_t>(length));
  for (int i = length - 2; i >= 0; --i)
  {
    encoder.EncodeBit(Bits[32 * length + i], (value >> i) & 1);
  }
}

std::uint32_t IntegerModel::Decode(RangeDecoder& decoder)
{
  const std::uint32_t length = Length.Decode(decoder);
  if (length == 0)
  {
    return 0;
  }
  if (length > 32)
  {
    throw FormatError("integer of more than 32 bits in an entropy-coded stream");
  }
  std::uint32_t value = 1;
  for (int i = static_cast<int>(length) - 2; i >= 0; --i)
  {
    value = (value << 1) | static_cast<std::uint32_t>(decoder.DecodeBit(Bits[32 * length + i]));
  }
  return value;
}

Bytes EncodeSymbols(const std::vector<std::uint32_t>& symbols, int bits)
{
  SymbolModel model(bits);
  RangeEncoder encoder;
  for (std::uint32_t s : symbols)
  {
    model.Encode(encoder, s);
  }
  return encoder.Finish();
}

std::vector<std::uint32_t> DecodeSymbols(
  const std::uint8_t* data, std::size_t size, std::size_t count, int bits, const std::string& context)
{
  if (count / MaxSymbolsPerByte(bits) > size + 8)
  {
    throw FormatError(context + ": " + std::to_string(count) + " symbols cannot come from " + std::to_string(size) +
      " coded bytes (corrupt sizes)");
  }
  SymbolModel model(bits);
  RangeDecoder decoder(data, size, context);
  std::vector<std::uint32_t> symbols(count);
  for (auto& s : symbols)
  {
    s = model.Decode(decoder);
  }
  return symbols;
}

} // namespace animgc
