// Lossless compression (zstd) of serialized side data: connectivity and arrays.
#pragma once

#include "animgc/Bytes.h"

#include <string>

namespace animgc
{

/// Returns [u64 raw size][zstd frame].
Bytes CompressLossless(const Bytes& raw);
/// Inverse of CompressLossless; refuses sizes above maxRawSize. Errors name context.
Bytes DecompressLossless(ByteReader& reader, std::uint64_t maxRawSize, const std::string& context);

} // namespace animgc
