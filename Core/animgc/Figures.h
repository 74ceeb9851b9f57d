// The figures of a compressed file that every layer reports: computed here
// only (thesis eq. 1.12 for the rate).
#pragma once

#include <cstdint>

namespace animgc
{

/// Bits per vertex per frame: bytes over the vertex-frames (the sum over
/// frames of their point count; N_v N_f for an isomorphic sequence).
inline double BitsPerVertexFrame(std::uint64_t bytes, std::int64_t vertexFrames)
{
  return vertexFrames > 0 ? 8.0 * static_cast<double>(bytes) / static_cast<double>(vertexFrames) : 0.0;
}

inline double BitsPerVertexFrame(std::uint64_t bytes, std::int64_t numberOfPoints, std::int64_t numberOfFrames)
{
  return BitsPerVertexFrame(bytes, numberOfPoints * numberOfFrames);
}

/// How many times smaller than raw float32 coordinates (96 bits per vertex-frame).
inline double CompressionRatio(double bitsPerVertexFrame)
{
  return bitsPerVertexFrame > 0.0 ? 96.0 / bitsPerVertexFrame : 0.0;
}

} // namespace animgc
