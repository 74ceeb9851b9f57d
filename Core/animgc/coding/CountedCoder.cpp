#include "animgc/coding/CountedCoder.h"

#include <algorithm>
#include <array>

namespace animgc
{
namespace
{
constexpr std::uint32_t ScaleTotal = 1u << CountedScaleBits;
/// The states live in [StateLow, 2^32): a 16-bit word in or out
/// renormalizes, and one always suffices (no loop, no branch to mispredict).
constexpr std::uint32_t StateLow = 1u << 16;

int BitLength(std::uint32_t v)
{
  int length = 0;
  while (length < 32 && (v >> length) != 0)
  {
    ++length;
  }
  return length;
}

std::uint32_t SymbolOf(std::uint32_t value)
{
  return value < CountedDirectSymbols
    ? value
    : CountedDirectSymbols + static_cast<std::uint32_t>(BitLength(value) - CountedFirstLength);
}

/// The bits below the leading one of a value coded by its length.
int MantissaBits(std::uint32_t symbol)
{
  return symbol < CountedDirectSymbols ? 0
                                       : static_cast<int>(symbol - CountedDirectSymbols) + CountedFirstLength - 1;
}

/// Counts scaled to sum ScaleTotal, every symbol that occurs keeping at least 1.
std::array<std::uint32_t, CountedSymbols> ScaledFrequencies(const std::array<std::uint64_t, CountedSymbols>& counts)
{
  std::uint64_t total = 0;
  for (std::uint64_t c : counts)
  {
    total += c;
  }
  std::array<std::uint32_t, CountedSymbols> frequencies{};
  std::uint32_t sum = 0;
  for (int s = 0; s < CountedSymbols; ++s)
  {
    if (counts[s] > 0)
    {
      frequencies[s] = std::max<std::uint32_t>(
        1, static_cast<std::uint32_t>((counts[s] * ScaleTotal + total / 2) / total));
      sum += frequencies[s];
    }
  }
  // Rounding leaves the sum a little off: the largest frequencies take the
  // difference, where it costs the least.
  while (sum != ScaleTotal)
  {
    int largest = -1;
    for (int s = 0; s < CountedSymbols; ++s)
    {
      if ((sum < ScaleTotal || frequencies[s] > 1) && (largest < 0 || frequencies[s] > frequencies[largest]))
      {
        largest = s;
      }
    }
    if (sum < ScaleTotal)
    {
      ++frequencies[largest];
      ++sum;
    }
    else
    {
      --frequencies[largest];
      --sum;
    }
  }
  return frequencies;
}

class RawBitWriter
{
public:
  void Put(std::uint32_t bits, int count)
  {
    Buffer |= static_cast<std::uint64_t>(bits) << Filled;
    Filled += count;
    while (Filled >= 8)
    {
      Out.push_back(static_cast<std::uint8_t>(Buffer));
      Buffer >>= 8;
      Filled -= 8;
    }
  }
  Bytes Finish()
  {
    if (Filled > 0)
    {
      Out.push_back(static_cast<std::uint8_t>(Buffer));
    }
    return std::move(Out);
  }

private:
  Bytes Out;
  std::uint64_t Buffer = 0;
  int Filled = 0;
};

class RawBitReader
{
public:
  RawBitReader(const std::uint8_t* data, std::size_t size, const std::string& context)
    : Data(data)
    , Size(size)
    , Context(context)
  {
  }
  std::uint32_t Get(int count)
  {
    while (Filled < count)
    {
      if (Pos >= Size)
      {
        throw FormatError(Context + ": the counted stream's raw bits end early");
      }
      Buffer |= static_cast<std::uint64_t>(Data[Pos++]) << Filled;
      Filled += 8;
    }
    const auto bits = static_cast<std::uint32_t>(Buffer & ((std::uint64_t(1) << count) - 1));
    Buffer >>= count;
    Filled -= count;
    return bits;
  }
  /// Every byte used, and the last one's unused bits zero.
  bool Exhausted() const { return Pos == Size && Buffer == 0; }

private:
  const std::uint8_t* Data;
  std::size_t Size;
  std::size_t Pos = 0;
  std::uint64_t Buffer = 0;
  int Filled = 0;
  const std::string& Context;
};
} // namespace

Bytes EncodeCounted(const std::vector<std::uint32_t>& values)
{
  std::array<std::uint64_t, CountedSymbols> counts{};
  for (std::uint32_t v : values)
  {
    ++counts[SymbolOf(v)];
  }
  ByteWriter out;
  if (values.empty())
  {
    out.U8(0);
    return std::move(out.Data);
  }
  const std::array<std::uint32_t, CountedSymbols> frequencies = ScaledFrequencies(counts);
  std::array<std::uint32_t, CountedSymbols> starts{};
  std::uint32_t present = 0;
  for (int s = 0, start = 0; s < CountedSymbols; ++s)
  {
    starts[s] = static_cast<std::uint32_t>(start);
    start += static_cast<int>(frequencies[s]);
    present += frequencies[s] > 0 ? 1 : 0;
  }
  out.U8(static_cast<std::uint8_t>(present));
  for (int s = 0; s < CountedSymbols; ++s)
  {
    if (frequencies[s] > 0)
    {
      out.U8(static_cast<std::uint8_t>(s));
      out.U16(static_cast<std::uint16_t>(frequencies[s]));
    }
  }
  // ANS codes backwards: the last value first, each into the state of its
  // parity; the bytes come out reversed.
  Bytes reversed;
  std::uint32_t states[2] = { StateLow, StateLow };
  for (std::size_t i = values.size(); i-- > 0;)
  {
    const std::uint32_t s = SymbolOf(values[i]);
    std::uint32_t& x = states[i & 1];
    const std::uint64_t limit = std::uint64_t((StateLow >> CountedScaleBits) << 16) * frequencies[s];
    if (x >= limit)
    {
      reversed.push_back(static_cast<std::uint8_t>(x));
      reversed.push_back(static_cast<std::uint8_t>(x >> 8));
      x >>= 16;
    }
    x = ((x / frequencies[s]) << CountedScaleBits) + (x % frequencies[s]) + starts[s];
  }
  for (int k = 1; k >= 0; --k)
  {
    for (int b = 0; b < 4; ++b)
    {
      reversed.push_back(static_cast<std::uint8_t>(states[k] >> (8 * b)));
    }
  }
  out.U64(reversed.size());
  out.Data.insert(out.Data.end(), reversed.rbegin(), reversed.rend());
  RawBitWriter raw;
  for (std::uint32_t v : values)
  {
    if (const int bits = MantissaBits(SymbolOf(v)); bits > 0)
    {
      raw.Put(v & ((1u << bits) - 1), bits);
    }
  }
  const Bytes rawBytes = raw.Finish();
  out.Raw(rawBytes.data(), rawBytes.size());
  return std::move(out.Data);
}

std::vector<std::uint32_t> DecodeCounted(
  const std::uint8_t* data, std::size_t size, std::size_t count, const std::string& context)
{
  ByteReader in(data, size, context);
  const int present = in.U8();
  std::array<std::uint16_t, CountedSymbols> frequencies{};
  std::array<std::uint16_t, CountedSymbols> starts{};
  std::vector<std::uint8_t> symbolAt(ScaleTotal);
  std::uint32_t sum = 0;
  for (int k = 0, previous = -1; k < present; ++k)
  {
    const int s = in.U8();
    const std::uint16_t f = in.U16();
    if (s <= previous || s >= CountedSymbols || f == 0 || f > ScaleTotal - sum)
    {
      in.Fail("invalid counted frequency table (symbol " + std::to_string(s) + ", frequency " + std::to_string(f) + ")");
    }
    frequencies[s] = f;
    starts[s] = static_cast<std::uint16_t>(sum);
    std::fill(symbolAt.begin() + sum, symbolAt.begin() + sum + f, static_cast<std::uint8_t>(s));
    sum += f;
    previous = s;
  }
  std::vector<std::uint32_t> values(count);
  if (present == 0)
  {
    if (count != 0 || !in.AtEnd())
    {
      in.Fail("a counted stream of no symbols for " + std::to_string(count) + " values");
    }
    return values;
  }
  if (sum != ScaleTotal)
  {
    in.Fail("counted frequencies sum to " + std::to_string(sum));
  }
  const std::uint64_t ansSize = in.Count(1);
  const std::uint8_t* ans = in.Take(ansSize);
  if (ansSize < 8)
  {
    in.Fail("a counted stream without its two states");
  }
  const std::uint8_t* const ansEnd = ans + ansSize;
  std::uint32_t x0 = 0, x1 = 0;
  for (int b = 0; b < 4; ++b)
  {
    x0 = (x0 << 8) | ans[b];
    x1 = (x1 << 8) | ans[4 + b];
  }
  ans += 8;
  RawBitReader raw(data + (size - in.Remaining()), in.Remaining(), context);
  bool overrun = false;
  // One value from state x: its symbol's slot, the state's step back, a
  // word in when it fell below StateLow, chosen without a branch (a word
  // past the end reads 0 and marks the stream overrun).
  const auto next = [&](std::uint32_t& x)
  {
    const std::uint32_t slot = x & (ScaleTotal - 1);
    const std::uint32_t s = symbolAt[slot];
    x = frequencies[s] * (x >> CountedScaleBits) + slot - starts[s];
    const bool fell = x < StateLow;
    const bool inside = ansEnd - ans >= 2;
    const std::uint32_t word = inside ? (std::uint32_t(ans[0]) << 8) | ans[1] : 0;
    overrun |= fell && !inside;
    x = fell ? (x << 16) | word : x;
    ans += (fell && inside) ? 2 : 0;
    return s < CountedDirectSymbols ? s : ((1u << MantissaBits(s)) | raw.Get(MantissaBits(s)));
  };
  std::size_t i = 0;
  for (; i + 1 < count; i += 2)
  {
    values[i] = next(x0);
    values[i + 1] = next(x1);
  }
  if (i < count)
  {
    values[i] = next(x0);
  }
  if (overrun || ans != ansEnd || x0 != StateLow || x1 != StateLow || !raw.Exhausted())
  {
    throw FormatError(context + ": the counted stream does not end where its values do (corrupt)");
  }
  return values;
}

} // namespace animgc
