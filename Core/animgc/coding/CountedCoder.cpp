#include "animgc/coding/CountedCoder.h"

#include <algorithm>
#include <array>
#include <cmath>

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
  /// The value of a symbol coded by length: its leading one and raw bits.
  /// Out of line: most values are direct symbols.
  [[gnu::noinline]] std::uint32_t ValueOfLength(std::uint32_t symbol)
  {
    const int bits = MantissaBits(symbol);
    return (1u << bits) | Get(bits);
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

constexpr std::uint32_t MaxContexts = 8;
/// Symbols above this count as this in a context (which saturates at
/// MaxContexts - 1 from a sum of 11).
constexpr std::uint32_t ContextCap = 15;

/// A value's context from the symbols of the two values before it (0
/// before the first values): min(floor(2 log2(q + 1)), contexts - 1) for
/// q the sum of the two, each at most ContextCap. As a table of the two
/// capped symbols, so that decoding a value waits on one look-up.
class ContextTable
{
public:
  explicit ContextTable(std::uint32_t contexts)
  {
    for (std::uint32_t a = 0; a <= ContextCap; ++a)
    {
      for (std::uint32_t b = 0; b <= ContextCap; ++b)
      {
        const std::uint64_t x = a + b + 1;
        const auto level = static_cast<std::uint32_t>(63 - __builtin_clzll(x * x));
        Context[a * (ContextCap + 1) + b] = static_cast<std::uint8_t>(std::min(level, contexts - 1));
      }
    }
  }
  std::uint32_t Of(std::uint32_t previousSymbol, std::uint32_t beforePreviousSymbol) const
  {
    return Context[std::min(previousSymbol, ContextCap) * (ContextCap + 1) + std::min(beforePreviousSymbol, ContextCap)];
  }

private:
  std::array<std::uint8_t, (ContextCap + 1) * (ContextCap + 1)> Context{};
};

void PutVarint(ByteWriter& out, std::uint64_t v)
{
  while (v >= 0x80)
  {
    out.U8(static_cast<std::uint8_t>(v | 0x80));
    v >>= 7;
  }
  out.U8(static_cast<std::uint8_t>(v));
}

std::uint64_t GetVarint(ByteReader& in)
{
  std::uint64_t v = 0;
  for (int shift = 0; shift < 64; shift += 7)
  {
    const std::uint8_t byte = in.U8();
    v |= std::uint64_t(byte & 0x7F) << shift;
    if ((byte & 0x80) == 0)
    {
      return v;
    }
  }
  in.Fail("a varint of more than 64 bits");
}

using Counts = std::array<std::uint64_t, CountedSymbols>;
using Frequencies = std::array<std::uint32_t, CountedSymbols>;

/// m, the symbols a table covers: up to the last one of a frequency.
int TableLength(const Frequencies& f)
{
  int m = CountedSymbols;
  while (m > 0 && f[static_cast<std::size_t>(m - 1)] == 0)
  {
    --m;
  }
  return m;
}

/// The table's bytes in the head: u8 m, then m varint frequencies.
std::size_t TableBytes(const Frequencies& f)
{
  const int m = TableLength(f);
  std::size_t bytes = 1;
  for (int s = 0; s < m; ++s)
  {
    bytes += f[static_cast<std::size_t>(s)] < 0x80 ? 1 : 2;
  }
  return bytes;
}

/// The coded size in bits of these counts under their scaled frequencies, head included.
double CodedBits(const Counts& counts, const Frequencies& f)
{
  double bits = 8.0 * static_cast<double>(TableBytes(f));
  for (int s = 0; s < CountedSymbols; ++s)
  {
    if (counts[s] > 0)
    {
      bits -= static_cast<double>(counts[s]) * std::log2(f[s] / double(ScaleTotal));
    }
  }
  return bits;
}
} // namespace

Bytes EncodeCounted(const std::vector<std::uint32_t>& values)
{
  ByteWriter out;
  if (values.empty())
  {
    out.U8(0);
    return std::move(out.Data);
  }
  // The counts in each of the finest contexts; fewer contexts merge the
  // highest ones. The count of contexts is the one of the smallest stream.
  std::vector<std::uint32_t> symbols(values.size());
  std::transform(values.begin(), values.end(), symbols.begin(), SymbolOf);
  const auto before = [&symbols](std::size_t i, std::size_t back) { return i >= back ? symbols[i - back] : 0u; };
  std::array<Counts, MaxContexts> finest{};
  const ContextTable finestContexts(MaxContexts);
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    ++finest[finestContexts.Of(before(i, 1), before(i, 2))][symbols[i]];
  }
  std::uint32_t contexts = 1;
  std::array<Frequencies, MaxContexts> frequencies{};
  double best = 0.0;
  for (std::uint32_t candidate = 1; candidate <= MaxContexts; ++candidate)
  {
    std::array<Frequencies, MaxContexts> tried{};
    double bits = 0.0;
    for (std::uint32_t c = 0; c < candidate; ++c)
    {
      Counts merged = finest[c];
      for (std::uint32_t higher = candidate; c == candidate - 1 && higher < MaxContexts; ++higher)
      {
        for (int s = 0; s < CountedSymbols; ++s)
        {
          merged[s] += finest[higher][s];
        }
      }
      if (std::any_of(merged.begin(), merged.end(), [](std::uint64_t n) { return n > 0; }))
      {
        tried[c] = ScaledFrequencies(merged);
        bits += CodedBits(merged, tried[c]);
      }
      else
      {
        bits += 8.0; // an empty table
      }
    }
    if (candidate == 1 || bits < best)
    {
      best = bits;
      contexts = candidate;
      frequencies = tried;
    }
  }
  std::array<std::array<std::uint32_t, CountedSymbols>, MaxContexts> starts{};
  out.U8(static_cast<std::uint8_t>(contexts));
  for (std::uint32_t c = 0; c < contexts; ++c)
  {
    const int m = TableLength(frequencies[c]);
    out.U8(static_cast<std::uint8_t>(m));
    std::uint32_t start = 0;
    for (int s = 0; s < m; ++s)
    {
      PutVarint(out, frequencies[c][s]);
      starts[c][s] = start;
      start += frequencies[c][s];
    }
  }
  // ANS codes backwards: the last value first, each into the state of its
  // parity; the bytes come out reversed.
  Bytes reversed;
  std::uint32_t states[2] = { StateLow, StateLow };
  const ContextTable contextOf(contexts);
  for (std::size_t i = values.size(); i-- > 0;)
  {
    const std::uint32_t c = contextOf.Of(before(i, 1), before(i, 2));
    const std::uint32_t s = symbols[i];
    const std::uint32_t f = frequencies[c][s];
    std::uint32_t& x = states[i & 1];
    const std::uint64_t limit = std::uint64_t((StateLow >> CountedScaleBits) << 16) * f;
    if (x >= limit)
    {
      reversed.push_back(static_cast<std::uint8_t>(x));
      reversed.push_back(static_cast<std::uint8_t>(x >> 8));
      x >>= 16;
    }
    x = ((x / f) << CountedScaleBits) + (x % f) + starts[c][s];
  }
  for (int k = 1; k >= 0; --k)
  {
    for (int b = 0; b < 4; ++b)
    {
      reversed.push_back(static_cast<std::uint8_t>(states[k] >> (8 * b)));
    }
  }
  PutVarint(out, reversed.size());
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
  const std::uint32_t contexts = in.U8();
  std::vector<std::uint32_t> values(count);
  if (contexts == 0)
  {
    if (count != 0 || !in.AtEnd())
    {
      in.Fail("a counted stream of no contexts for " + std::to_string(count) + " values");
    }
    return values;
  }
  if (contexts > MaxContexts)
  {
    in.Fail(std::to_string(contexts) + " contexts in a counted stream (at most " + std::to_string(MaxContexts) + ")");
  }
  // Per context: each slot's symbol, and each symbol's frequency and start.
  std::vector<std::uint8_t> symbolAt(contexts * ScaleTotal, 0);
  std::vector<std::uint32_t> frequencies(contexts * CountedSymbols, 0), starts(contexts * CountedSymbols, 0);
  std::array<bool, MaxContexts> empty{};
  for (std::uint32_t c = 0; c < contexts; ++c)
  {
    const int m = in.U8();
    if (m > CountedSymbols)
    {
      in.Fail("a counted table of " + std::to_string(m) + " symbols");
    }
    empty[c] = m == 0;
    std::uint32_t sum = 0;
    for (int s = 0; s < m; ++s)
    {
      const std::uint64_t f = GetVarint(in);
      if (f > ScaleTotal - sum || (s == m - 1 && f == 0))
      {
        in.Fail("invalid counted frequency table (symbol " + std::to_string(s) + ", frequency " + std::to_string(f) + ")");
      }
      frequencies[c * CountedSymbols + s] = static_cast<std::uint32_t>(f);
      starts[c * CountedSymbols + s] = sum;
      std::fill_n(symbolAt.begin() + c * ScaleTotal + sum, f, static_cast<std::uint8_t>(s));
      sum += static_cast<std::uint32_t>(f);
    }
    if (m > 0 && sum != ScaleTotal)
    {
      in.Fail("counted frequencies sum to " + std::to_string(sum));
    }
  }
  const std::uint64_t ansSize = GetVarint(in);
  if (ansSize < 8 || ansSize > in.Remaining())
  {
    in.Fail("a counted stream's ANS size " + std::to_string(ansSize) + " (" + std::to_string(in.Remaining()) + " left)");
  }
  const std::uint8_t* ans = in.Take(ansSize);
  const std::uint8_t* const ansEnd = ans + ansSize;
  std::uint32_t x0 = 0, x1 = 0;
  for (int b = 0; b < 4; ++b)
  {
    x0 = (x0 << 8) | ans[b];
    x1 = (x1 << 8) | ans[4 + b];
  }
  ans += 8;
  RawBitReader raw(data + (size - in.Remaining()), in.Remaining(), context);
  bool invalid = false;
  const ContextTable contextOf(contexts);
  std::uint32_t previous = 0, beforePrevious = 0; // symbols
  // One value from state x: its context's slot, the state's step back, a
  // word in when it fell below StateLow, chosen without a branch (a word
  // past the end reads 0 and marks the stream invalid, as does a value in
  // an empty context).
  const auto next = [&](std::uint32_t& x) __attribute__((always_inline))
  {
    const std::uint32_t c = contextOf.Of(previous, beforePrevious);
    invalid |= empty[c];
    const std::uint32_t slot = x & (ScaleTotal - 1);
    const std::uint32_t s = symbolAt[c * ScaleTotal + slot];
    x = frequencies[c * CountedSymbols + s] * (x >> CountedScaleBits) + slot - starts[c * CountedSymbols + s];
    const bool fell = x < StateLow;
    const bool inside = ansEnd - ans >= 2;
    const std::uint32_t word = inside ? (std::uint32_t(ans[0]) << 8) | ans[1] : 0;
    invalid |= fell && !inside;
    x = fell ? (x << 16) | word : x;
    ans += (fell && inside) ? 2 : 0;
    beforePrevious = previous;
    previous = s;
    return s < CountedDirectSymbols ? s : raw.ValueOfLength(s);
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
  if (invalid || ans != ansEnd || x0 != StateLow || x1 != StateLow || !raw.Exhausted())
  {
    throw FormatError(context + ": the counted stream does not end where its values do (corrupt)");
  }
  return values;
}

} // namespace animgc
