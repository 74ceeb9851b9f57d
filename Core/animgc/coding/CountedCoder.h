// Unsigned integers coded under frequencies counted from the block itself
// (a semi-static model) in up to 8 contexts of the two values before:
// range ANS with two interleaved states, the tables in the stream's head.
// Decoding costs a table look-up per value where the adaptive binary coder
// (RangeCoder.h) takes a binary decision per bit of the value's length and
// mantissa; it is what the large streams of closed-loop coefficient
// residuals use from format 1.11 (docs/FORMAT.md "Counted frequencies",
// DECISIONS "Residuals under counted frequencies"). A value below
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
