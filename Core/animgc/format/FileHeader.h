// The header of a block (chunk HEAD, or BLCK for every block after the
// first): the geometry method, the dataset's kind and size, its time values
// and bounds, and the rate it was written at; the format's sanity limits.
#pragma once

#include "animgc/Rate.h"
#include "animgc/Sequence.h"
#include "animgc/Bytes.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace animgc
{

/// Geometry methods. The numbering is part of the file format; each is a
/// class of methods/ (GeometryMethod.h), which says its name and traits.
enum class Method : std::uint8_t
{
  PCA = 1,   // chunk GPCA ("geometry, PCA")
  CPCA = 2,  // chunk CPCA
  SCPCA = 3, // chunk CPCA
  OPCA = 4,  // PCA per object (connected component), chunk CPCA with the objects as clusters
  MOPCA = 5, // objects tracked across blocks, each coded once (chunks OMAP per block, OBJS once)
  GlobalPCA = 6, // G-PCA: one PCA over zero-padded blocks (the same chunks, one object)
  SVD = 7,   // scalable SVD of B (chunks SVDB, SVDS per spatial and SVDT per temporal layer, last)
};

/// Sanity limits checked before anything is allocated from header values.
constexpr std::int64_t MaxPoints = std::int64_t(1) << 31;
constexpr std::int64_t MaxFrames = std::int64_t(1) << 24;
/// N_v x N_f of one block: 2^36 is 768 GiB of float32 coordinates.
constexpr std::int64_t MaxVertexFrames = std::int64_t(1) << 36;
constexpr std::uint64_t MaxLosslessBytes = std::uint64_t(1) << 36;

struct FileHeader
{
  Method Codec = Method::PCA;
  DatasetKind Kind = DatasetKind::PolyData;
  ScalarType PointType = ScalarType::Float;
  std::int64_t NumberOfPoints = 0;
  std::int64_t NumberOfCells = 0;
  std::vector<double> Times;
  std::array<double, 6> Bounds{}; // xmin xmax ymin ymax zmin zmax over all frames
  Rate Written;                   // the rate settings the block was encoded with
  std::int64_t NumberOfFrames() const { return static_cast<std::int64_t>(Times.size()); }
};

Bytes SerializeHeader(const FileHeader& header);
/// Throws FormatError naming what is wrong; isMethod says which method
/// numbers there are (the registered methods, IsRegisteredMethod).
FileHeader ParseHeader(ByteReader r, bool (*isMethod)(Method));

/// Bounds over all frames of a trajectory matrix (zero for no points).
std::array<double, 6> BoundsOf(const TrajectoryMatrix& trajectories);

} // namespace animgc
