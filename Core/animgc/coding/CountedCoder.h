// Unsigned integers coded under frequencies counted from the block itself
// (a semi-static model): range ANS with two interleaved states, the
// counts in the stream's head. Decoding costs a table look-up per value
// where the adaptive binary coder (RangeCoder.h) takes a binary decision
// per bit of the value's length and mantissa; it is what the closed-loop
// coefficient residuals use from format 1.11 (DECISIONS "Residuals under
// counted frequencies").
//
// Stream: u8 n, then n x (u8 symbol, u16 frequency) in ascending symbol
// order, the frequencies summing to 2^CountedScaleBits (nothing else when
// n = 0); u64 size and that many bytes of the ANS stream; the raw mantissa
// bits, least significant first, to the end. A value below
// CountedDirectSymbols is its own symbol; a larger one of bit length L is
// the symbol CountedDirectSymbols + L - CountedFirstLength followed by its
// L - 1 bits below the leading one, raw.
#pragma once

#include "animgc/Bytes.h"

#include <cstdint>
#include <string>
#include <vector>

namespace animgc
{

constexpr int CountedScaleBits = 12;
constexpr std::uint32_t CountedDirectSymbols = 32;
/// The bit length of CountedDirectSymbols, the shortest value coded by length.
constexpr int CountedFirstLength = 6;
constexpr int CountedSymbols = static_cast<int>(CountedDirectSymbols) + 32 - CountedFirstLength + 1;

Bytes EncodeCounted(const std::vector<std::uint32_t>& values);

/// Decodes count values; a stream that is not exactly what EncodeCounted
/// writes for count values (a table that does not sum, bytes missing or
/// left over, final states that are not the initial ones) is a
/// FormatError naming context.
std::vector<std::uint32_t> DecodeCounted(
  const std::uint8_t* data, std::size_t size, std::size_t count, const std::string& context);

} // namespace animgc
