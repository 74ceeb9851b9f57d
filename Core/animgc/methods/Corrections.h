// Per-vertex corrections that bound the reconstruction error (MaxVertexError;
// chunk VCOR): every decoded vertex whose distance to its original exceeds the
// bound gets its residual, uniformly quantized, added back.
#pragma once

#include "animgc/TrajectoryMatrix.h"
#include "animgc/Bytes.h"
#include "animgc/parallel/Communicator.h"

#include <Eigen/Core>

#include <vector>

namespace animgc
{

struct VertexCorrections
{
  double Step = 0.0;                      // quantization step of the residual coordinates
  std::vector<std::int64_t> FrameOffsets; // N_f + 1 offsets into Vertices
  std::vector<std::int64_t> Vertices;     // corrected vertices, ascending within a frame
  std::vector<std::int32_t> Levels;       // 3 per corrected vertex

  std::int64_t Count() const { return static_cast<std::int64_t>(Vertices.size()); }
  /// Adds the corrections of frame f to xyz (3 * N_v values).
  void Apply(std::int64_t f, double* xyz) const;
  /// The same for the given points only (ascending; xyz holds 3 per point).
  void Apply(std::int64_t f, const std::vector<std::int64_t>& points, double* xyz) const;
  Bytes Serialize() const;
  static VertexCorrections Parse(ByteReader& reader, std::int64_t numberOfPoints, std::int64_t numberOfFrames);
};

/// Corrections for decoded so that every vertex is within bound of original
/// after the output's rounding to float32 (roundToFloat) or not. Throws
/// InputError when the bound is below what float32 coordinates can hold.
/// With a share (collective): the rows are this process's, and rank 0
/// receives the whole file's corrections (the other processes none).
VertexCorrections ComputeCorrections(const TrajectoryMatrix& original, const Eigen::MatrixXd& decoded, double bound,
  bool roundToFloat, const RowShare* share = nullptr);

} // namespace animgc
