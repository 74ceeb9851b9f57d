// Prediction of the PCA coefficients along the mesh (Coddyac, Váša & Skala
// 2007, thesis section 2.1 ref. [51]; chunk PRED, docs/FORMAT.md): the
// quantization levels of a coefficient column are coded as residuals from
// a prediction by the point's neighbours already coded, in the order of a
// traversal of the triangles. Each column has one uniform quantizer, so a
// prediction from decoded levels is exactly the decoder's closed loop: the
// decoded geometry does not change, only the bits do.
#pragma once

#include "animgc/Sequence.h"
#include "animgc/analysis/MeshGraph.h"
#include "animgc/format/Bytes.h"

#include <algorithm>
#include <array>
#include <string>
#include <utility>
#include <cstdint>
#include <vector>

namespace animgc
{

/// How the coefficient levels are coded (part of the file format: PRED's byte).
enum class CoefficientPrediction : std::uint8_t
{
  None = 0,          // the levels themselves (no PRED chunk)
  Parallelogram = 1, // residuals from the mean of every parallelogram the coded neighbours close
};

const char* CoefficientPredictionName(CoefficientPrediction p);

/// The connectivity side of the prediction, computed once per block: the
/// points in the order of a breadth-first traversal of the triangles
/// (restarting at the lowest point not yet reached), each point's
/// triangles, the triangles of each edge and each point's edges.
class PredictionMesh
{
public:
  PredictionMesh(const Topology& cells, std::int64_t numberOfPoints);
  std::int64_t NumberOfPoints() const { return Graph.NumberOfPoints; }
  const std::vector<std::int64_t>& Order() const { return Traversal; }

private:
  friend struct PredictionPlan;
  MeshGraph Graph;
  std::vector<std::int64_t> Traversal;      // points in coding order
  std::vector<std::int64_t> Position;       // Position[Traversal[k]] = k
  std::vector<std::int64_t> PointTriangleOffsets, PointTriangles; // CSR
  std::vector<std::pair<std::uint64_t, std::int64_t>> EdgeTriangles; // (EdgeKey, triangle), sorted
  std::uint64_t EdgeKey(std::int64_t a, std::int64_t b) const
  {
    return static_cast<std::uint64_t>(std::min(a, b)) * static_cast<std::uint64_t>(Graph.NumberOfPoints) +
      static_cast<std::uint64_t>(std::max(a, b));
  }
};

/// The prediction of each member of each cluster (plain PCA: one cluster
/// of all points), from members of its own cluster coded before it: the
/// mean of a + b - c over the parallelograms (v, a, b) + (a, b, c) of its
/// triangles; without one, the mean of its coded triangle corners, else of
/// its coded mesh neighbours, else the member coded just before it.
struct PredictionPlan
{
  struct Cluster
  {
    std::vector<std::int64_t> Order;       // member rows (ascending members' indices) in coding order
    std::vector<std::int64_t> TermOffsets; // per position in Order, CSR into Terms
    std::vector<std::array<std::int64_t, 3>> Terms; // member rows (a, b, c): a + b - c
  };
  std::vector<Cluster> Clusters;

  /// labels: each point's cluster (0 .. clusters - 1), all points.
  PredictionPlan(const PredictionMesh& mesh, const std::vector<int>& labels, int clusters);
};

/// The plan of plain PCA: one cluster of every point.
PredictionPlan::Cluster WholeMeshPlan(const PredictionMesh& mesh);

/// One range-coded stream of the residuals of several columns of one
/// cluster with levels 0..maxLevel, column after column, each in the plan's
/// order; a column holds the levels by member row.
Bytes EncodePredictedLevels(const std::vector<const std::vector<std::uint32_t>*>& columns,
  const PredictionPlan::Cluster& plan, std::uint32_t maxLevel);

/// Inverse of EncodePredictedLevels: the columns' levels by member row;
/// levels above maxLevel (a corrupt stream) are format errors.
std::vector<std::vector<std::uint32_t>> DecodePredictedLevels(const std::uint8_t* data, std::size_t size,
  std::size_t columns, std::uint32_t maxLevel, const PredictionPlan::Cluster& plan, const char* what);

/// Trajectory columns (a mean trajectory or eigen-trajectory: x, y, z per
/// frame) coded with a temporal prediction of each level from the same
/// coordinate's earlier frames (COBRA, Váša & Skala 2009, thesis ref.
/// [52]): per column, the encoder picks the order (0: none, 1: the
/// previous frame, 2: linear extrapolation from the two previous) with the
/// fewest estimated bits. One stream, column after column, each its order
/// and then its residuals.
Bytes EncodeTrajectoryLevels(const std::vector<const std::vector<std::uint32_t>*>& columns, std::uint32_t maxLevel);

/// Inverse of EncodeTrajectoryLevels for columns of rows levels each.
std::vector<std::vector<std::uint32_t>> DecodeTrajectoryLevels(const std::uint8_t* data, std::size_t size,
  std::size_t columns, std::size_t rows, std::uint32_t maxLevel, const char* what);

/// What a block's PRED chunk says, with the mesh the decoder builds for it.
struct GeometryPrediction
{
  const PredictionMesh* Mesh = nullptr; // coefficients along the mesh (Parallelogram)
  bool InTime = false;                  // means and eigen-trajectories in time
  bool Any() const { return Mesh || InTime; }
};

/// PRED's payload: u8 CoefficientPrediction, u8 1 with the temporal prediction, else 0.
Bytes SerializePrediction(CoefficientPrediction coefficients, bool inTime);
/// Returns the coefficients' prediction and whether the trajectories are predicted in time.
std::pair<CoefficientPrediction, bool> ParsePrediction(ByteReader r);

/// How a group of level columns of one bit count is coded: with a mesh
/// plan (coefficients), in time (trajectories), or as plain symbols.
struct LevelCoding
{
  const PredictionPlan::Cluster* Mesh = nullptr;
  bool InTime = false;
};

/// One stream of the columns' levels (each of bits bits), column after column.
Bytes EncodeLevelColumns(const std::vector<const std::vector<std::uint32_t>*>& columns, int bits, const LevelCoding& coding);

/// Inverse of EncodeLevelColumns: columns of rows levels (a mesh plan gives
/// the rows itself); corrupt streams are format errors naming what.
std::vector<std::vector<std::uint32_t>> DecodeLevelColumns(const std::uint8_t* data, std::size_t size,
  std::size_t columns, std::size_t rows, int bits, const LevelCoding& coding, const std::string& what);

} // namespace animgc
