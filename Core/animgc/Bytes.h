// Little-endian serialization with bounds-checked reading.
#pragma once

#include "animgc/Errors.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace animgc
{

using Bytes = std::vector<std::uint8_t>;

class ByteWriter
{
public:
  void U8(std::uint8_t v) { Data.push_back(v); }
  void U16(std::uint16_t v) { PutLittleEndian(v, 2); }
  void U32(std::uint32_t v) { PutLittleEndian(v, 4); }
  void U64(std::uint64_t v) { PutLittleEndian(v, 8); }
  void I64(std::int64_t v) { U64(static_cast<std::uint64_t>(v)); }
  void F64(double v)
  {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    U64(bits);
  }
  void Raw(const void* data, std::size_t size)
  {
    const auto* p = static_cast<const std::uint8_t*>(data);
    Data.insert(Data.end(), p, p + size);
  }
  void String(const std::string& s)
  {
    U32(static_cast<std::uint32_t>(s.size()));
    Raw(s.data(), s.size());
  }
  /// A length-prefixed byte block.
  void Blob(const Bytes& b)
  {
    U64(b.size());
    Raw(b.data(), b.size());
  }

  Bytes Data;

private:
  void PutLittleEndian(std::uint64_t v, int n)
  {
    for (int i = 0; i < n; ++i)
    {
      Data.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    }
  }
};

/// Reads a byte range; every read is checked and a failure names the context
/// (usually the chunk) and the absolute file offset.
class ByteReader
{
public:
  ByteReader(const std::uint8_t* data, std::size_t size, std::string context, std::uint64_t baseOffset = 0)
    : Data(data)
    , Size(size)
    , Context(std::move(context))
    , BaseOffset(baseOffset)
  {
  }

  std::uint8_t U8() { return static_cast<std::uint8_t>(GetLittleEndian(1)); }
  std::uint16_t U16() { return static_cast<std::uint16_t>(GetLittleEndian(2)); }
  std::uint32_t U32() { return static_cast<std::uint32_t>(GetLittleEndian(4)); }
  std::uint64_t U64() { return GetLittleEndian(8); }
  std::int64_t I64() { return static_cast<std::int64_t>(U64()); }
  double F64()
  {
    std::uint64_t bits = U64();
    double v;
    std::memcpy(&v, &bits, 8);
    return v;
  }
  std::string String()
  {
    const std::uint32_t n = U32();
    const std::uint8_t* p = Take(n);
    return std::string(reinterpret_cast<const char*>(p), n);
  }
  Bytes Blob()
  {
    const std::uint64_t n = U64();
    const std::uint8_t* p = Take(n);
    return Bytes(p, p + n);
  }
  /// Returns a pointer to the next n bytes and advances past them.
  const std::uint8_t* Take(std::uint64_t n)
  {
    if (n > Size - Pos)
    {
      Fail("truncated: needs " + std::to_string(n) + " bytes, " + std::to_string(Size - Pos) + " left");
    }
    const std::uint8_t* p = Data + Pos;
    Pos += static_cast<std::size_t>(n);
    return p;
  }
  /// A count that must fit in the remaining bytes at minElementSize bytes each.
  std::uint64_t Count(std::uint64_t minElementSize)
  {
    const std::uint64_t n = U64();
    if (minElementSize > 0 && n > (Size - Pos) / minElementSize)
    {
      Fail("count " + std::to_string(n) + " exceeds the remaining data");
    }
    return n;
  }
  [[noreturn]] void Fail(const std::string& what) const
  {
    throw FormatError(Context + " at offset " + std::to_string(BaseOffset + Pos) + ": " + what);
  }
  bool AtEnd() const { return Pos == Size; }
  std::size_t Remaining() const { return Size - Pos; }
  std::uint64_t Offset() const { return BaseOffset + Pos; }

private:
  std::uint64_t GetLittleEndian(int n)
  {
    const std::uint8_t* p = Take(n);
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i)
    {
      v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
    }
    return v;
  }

  const std::uint8_t* Data;
  std::size_t Size;
  std::size_t Pos = 0;
  std::string Context;
  std::uint64_t BaseOffset;
};

/// A list of indices: its length, then each as an int64.
inline void WriteIds(ByteWriter& w, const std::vector<std::int64_t>& ids)
{
  w.U64(ids.size());
  for (std::int64_t id : ids)
  {
    w.I64(id);
  }
}

inline std::vector<std::int64_t> ReadIds(ByteReader& r)
{
  std::vector<std::int64_t> ids(static_cast<std::size_t>(r.Count(8)));
  for (std::int64_t& id : ids)
  {
    id = r.I64();
  }
  return ids;
}

} // namespace animgc
