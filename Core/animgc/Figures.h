// The figures of a compressed file that every layer reports (the writer's
// and the compression filter's properties, the CLI, the reader): declared
// and computed here only (thesis eq. 1.11 and 1.12).
#pragma once

#include <cstdint>
#include <string>

namespace animgc
{

/// Bits per vertex per frame (eq. 1.12): bytes over the vertex-frames (the
/// sum over frames of their point count; N_v N_f for an isomorphic sequence).
inline double BitsPerVertexFrame(std::uint64_t bytes, std::int64_t vertexFrames)
{
  return vertexFrames > 0 ? 8.0 * static_cast<double>(bytes) / static_cast<double>(vertexFrames) : 0.0;
}

inline double BitsPerVertexFrame(std::uint64_t bytes, std::int64_t numberOfPoints, std::int64_t numberOfFrames)
{
  return BitsPerVertexFrame(bytes, numberOfPoints * numberOfFrames);
}

/// How many times smaller than the raw float32 coordinates (eq. 1.11: 96
/// bits per vertex-frame).
inline double CompressionRatio(std::uint64_t bytes, std::int64_t vertexFrames)
{
  return bytes > 0 ? 12.0 * static_cast<double>(vertexFrames) / static_cast<double>(bytes) : 0.0;
}

/// What the encoder reports of a file it wrote.
struct FileFigures
{
  std::uint64_t CompressedBytes = 0;
  double BitsPerVertexFrame = 0.0;         // the whole file
  double GeometryBitsPerVertexFrame = 0.0; // its geometry chunks
  double CompressionRatio = 0.0;           // against the raw float32 geometry
  int NumberOfComponents = 0;              // in all clusters (and blocks' largest) together
  double SelectedEnergyThreshold = 0.0;    // the rate chosen (by a target, or as given)
  int SelectedQuantizationBits = 0;
  std::int64_t CorrectedVertices = 0;      // MaxVertexError's corrections
  bool TargetMet = true;
  std::string Note;                        // why a target was not met, or how close it came
};

/// The size figures of a file of fileBytes (geometryBytes of them geometry)
/// over vertexFrames vertex-frames; the rest is the caller's.
inline FileFigures SizeFigures(std::uint64_t fileBytes, std::uint64_t geometryBytes, std::int64_t vertexFrames)
{
  FileFigures f;
  f.CompressedBytes = fileBytes;
  f.BitsPerVertexFrame = BitsPerVertexFrame(fileBytes, vertexFrames);
  f.GeometryBitsPerVertexFrame = BitsPerVertexFrame(geometryBytes, vertexFrames);
  f.CompressionRatio = CompressionRatio(fileBytes, vertexFrames);
  return f;
}

} // namespace animgc
