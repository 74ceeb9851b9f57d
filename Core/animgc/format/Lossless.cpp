#include "animgc/format/Lossless.h"

#include "animgc/Errors.h"

#include <zstd.h>

namespace animgc
{

namespace
{
constexpr int CompressionLevel = 9;
}

Bytes CompressLossless(const Bytes& raw)
{
  ByteWriter w;
  w.U64(raw.size());
  Bytes packed(ZSTD_compressBound(raw.size()));
  const std::size_t n = ZSTD_compress(packed.data(), packed.size(), raw.data(), raw.size(), CompressionLevel);
  if (ZSTD_isError(n))
  {
    throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
  }
  w.U64(n);
  w.Raw(packed.data(), n);
  return std::move(w.Data);
}

namespace
{
constexpr std::uint64_t MaxLosslessRatio = 32768;
}

Bytes DecompressLossless(ByteReader& reader, std::uint64_t maxRawSize, const std::string& context)
{
  const std::uint64_t rawSize = reader.U64();
  if (rawSize > maxRawSize)
  {
    reader.Fail(context + ": claims " + std::to_string(rawSize) + " bytes, more than the limit of " +
      std::to_string(maxRawSize));
  }
  const std::uint64_t packedSize = reader.U64();
  const std::uint8_t* packed = reader.Take(packedSize);
  // zstd's densest form, an RLE block, codes at most 128 KiB in 4 bytes.
  if (rawSize / MaxLosslessRatio > packedSize + 64)
  {
    reader.Fail(context + ": claims " + std::to_string(rawSize) + " bytes from " + std::to_string(packedSize) +
      " compressed ones (corrupt sizes)");
  }
  Bytes raw(static_cast<std::size_t>(rawSize));
  const std::size_t n = ZSTD_decompress(raw.data(), raw.size(), packed, packedSize);
  if (ZSTD_isError(n) || n != rawSize)
  {
    reader.Fail(context + ": lossless data does not decompress");
  }
  return raw;
}

} // namespace animgc
