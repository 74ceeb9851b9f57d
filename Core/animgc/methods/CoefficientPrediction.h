// Prediction of the PCA coefficients along the mesh (Coddyac, Váša & Skala
// 2007, thesis section 2.1 ref. [34]; chunk PRED, docs/FORMAT.md): the
// quantization levels of a coefficient column are coded as residuals from
// a prediction by the point's neighbours already coded, in the order of a
// traversal of the triangles. Each column has one uniform quantizer, so a
// prediction from decoded levels is exactly the decoder's closed loop: the
// decoded geometry does not change, only the bits do.
#pragma once

#include "animgc/Sequence.h"
#include "animgc/Bytes.h"
#include "animgc/LargeBuffer.h"

#include <algorithm>
#include <array>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <cstdint>
#include <vector>

namespace animgc
{

/// How the coefficient levels are coded (part of the file format: PRED's byte).
enum class CoefficientPrediction : std::uint8_t
{
  None = 0,          // the levels themselves
  Parallelogram = 1, // residuals from the mean of every parallelogram the coded neighbours close
  LeastSquares = 2,  // residuals from the neighbours' weights fitted to the columns coded before
};
constexpr CoefficientPrediction LastCoefficientPrediction = CoefficientPrediction::LeastSquares;

struct PredictionPlan;
struct FitStencil;

/// The connectivity side of the prediction, computed once per block: the
/// points in the order of a breadth-first traversal of the triangles
/// (restarting at the lowest point not yet reached), each point's
/// triangles and each point's mesh neighbours (MeshGraph's edges).
class PredictionMesh
{
public:
  PredictionMesh(const Topology& cells, std::int64_t numberOfPoints);
  std::int64_t NumberOfPoints() const { return Points; }
  /// The plan of these labels on this mesh: the one made last when its
  /// labels are these (the next window of a sequence that kept its
  /// clusters, plain PCA's every window), else a new one that replaces it.
  /// Safe from several threads.
  std::shared_ptr<const PredictionPlan> PlanFor(const std::vector<int>& labels, int clusters) const;

private:
  friend struct PredictionPlan;
  struct LastPlan
  {
    std::mutex Lock;
    std::vector<int> Labels;
    int Clusters = 0;
    std::shared_ptr<const PredictionPlan> Plan;
  };
  std::shared_ptr<LastPlan> Last = std::make_shared<LastPlan>(); // shared by copies: the same mesh
  std::int64_t Points = 0;
  std::vector<std::array<std::int64_t, 3>> Triangles; // MeshGraph's: the cells' triangles, none degenerate
  std::vector<std::int64_t> NeighbourOffsets, Neighbours; // CSR, each point's in ascending order
  std::vector<std::int64_t> Traversal;      // points in coding order
  std::vector<std::int64_t> Position;       // Position[Traversal[k]] = k
  std::vector<std::int64_t> PointTriangleOffsets, PointTriangles; // CSR, each point's in triangle order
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
    std::vector<std::int64_t> NeighbourOffsets;     // per position in Order, CSR into Neighbours
    std::vector<std::int64_t> Neighbours;           // member rows of its mesh neighbours coded before it

    /// The least-squares fit's stencil of this cluster, made on its first
    /// use and kept with the plan: every window that reuses the plan, and
    /// every trial of the encoder's rate search, shares it. Safe from
    /// several threads.
    const FitStencil& Stencil() const;

  private:
    struct StencilSlot
    {
      std::once_flag Made;
      std::shared_ptr<const FitStencil> Stencil;
    };
    std::unique_ptr<StencilSlot> Slot = std::make_unique<StencilSlot>();
  };
  std::vector<Cluster> Clusters;

  /// labels: each point's cluster (0 .. clusters - 1), all points.
  PredictionPlan(const PredictionMesh& mesh, const std::vector<int>& labels, int clusters);
};

/// Which coded points predict each position of a cluster's plan, and the
/// fit's layout there (LeastSquares): the part of the fit that depends on
/// the plan alone.
struct FitStencil
{
  // Huge-page buffers: at 10^7 points their growth faulted in 4 KB pages.
  LargeVector<std::int64_t> Offsets;    // per position, CSR into Rows and Prior
  LargeVector<std::int64_t> Rows;       // s_0 .. s_m
  LargeVector<double> Prior;            // their weights in the parallelograms' mean
  LargeVector<std::int64_t> SumOffsets; // per position, CSR into the fit's sums: m (m + 1) / 2 + m for m weights
  LargeVector<std::int64_t> SolveOrder; // the positions with weights, by ascending weight count

  explicit FitStencil(const PredictionPlan::Cluster& plan);
};

/// The least-squares neighbourhood predictor (LeastSquares; after Váša &
/// Skala's geometry-driven predictors, thesis section 2.1 ref. [51]): a
/// point's level is an affine combination of the levels of up to six coded
/// neighbours (its parallelograms' points first), with the weights that fit
/// the columns of its cluster coded before (ridge regularized towards the
/// parallelograms' mean, which also predicts the first column). A point
/// whose trajectory is an affine combination of its neighbours' (a rigid or
/// affine part) has the same weights in every column. The fit's sums are
/// updated after every column; they are integers' products summed in a
/// fixed order and solved by a fixed elimination, in IEEE double without
/// contraction (the file is compiled with -ffp-contract=off), so the
/// encoder and any decoder predict alike (docs/FORMAT.md, PRED).
class NeighbourhoodFit
{
public:
  explicit NeighbourhoodFit(const PredictionPlan::Cluster& plan);
  /// Adds the column learned last to the sums and solves every position's
  /// weights for the column about to be coded, once per column before its
  /// first Predict (on every core: the weights depend on the sums of the
  /// columns before, not on this column's levels).
  void BeginColumn();
  /// The prediction at position k of the plan from the levels already known.
  std::int64_t Predict(std::size_t k, const std::vector<std::uint32_t>& levels, std::uint32_t maxLevel) const;
  /// Takes a whole column's now known levels for the fit's sums. They are
  /// summed by the next BeginColumn, in the pass that solves the weights
  /// (one pass over the sums per column; a cluster's last column is never summed).
  void LearnColumn(const std::vector<std::uint32_t>& levels);

private:
  /// Adds the column's level at position k to the fit's sums.
  void Learn(std::size_t k, const std::vector<std::uint32_t>& levels);
  /// The weights of count (at most a vector's lanes) positions of at most M weights.
  template <int M>
  void SolveWeights(const std::int64_t* positions, int count);

  const PredictionPlan::Cluster& Plan;
  const FitStencil& Stencil;    // the plan's
  LargeVector<double> Sums;     // per Stencil.SumOffsets: the normal equations' upper triangle, then the right-hand side
  LargeVector<double> Weights;  // per position, MaxStencil - 1: solved from Sums by BeginColumn
  std::vector<std::uint32_t> Learned; // the column LearnColumn took, for the next BeginColumn
  bool Unsummed = false;              // Learned is not in Sums yet
  std::int64_t Columns = 0;           // the columns in Sums
};

/// The plan of plain PCA, one cluster of every point; nothing without a mesh.
std::shared_ptr<const PredictionPlan> WholeMeshPlan(const PredictionMesh* mesh);

/// What a block's PRED chunk says, with the mesh the decoder builds for it.
struct GeometryPrediction
{
  const PredictionMesh* Mesh = nullptr; // coefficients along the mesh (Parallelogram, LeastSquares)
  bool LeastSquares = false;            // with the least-squares neighbourhood fit
  bool InTime = false;                  // means and eigen-trajectories in time
  const PredictionPlan* Plan = nullptr; // Mesh's plan for the clusters, when the encoder's analysis built it
  std::uint8_t CountedFromLog2 = 0;     // see PredictionChunk
};

/// The streams of residuals of at least 2^CountedResidualsLog2 values are
/// under counted frequencies (CountedCoder.h) in what this encoder writes:
/// below, the counted table's head (some 3 bytes a symbol present)
/// outweighs what it saves (the animations' streams of 300-7,000 values:
/// files 3-5 % larger) and the decode's time is small anyway.
constexpr std::uint8_t CountedResidualsLog2 = 14;
/// The largest threshold PRED may state (2^40 values: beyond any stream).
constexpr std::uint8_t MaxCountedFromLog2 = 40;

/// Whether a stream of residuals of this many values is under counted frequencies.
inline bool IsCounted(std::size_t values, std::uint8_t countedFromLog2)
{
  return countedFromLog2 != 0 && values >= (std::size_t(1) << countedFromLog2);
}

/// What PRED says.
struct PredictionChunk
{
  CoefficientPrediction Coefficients = CoefficientPrediction::None;
  bool InTime = false;
  /// Streams of residuals of at least 2^CountedFromLog2 values are under
  /// counted frequencies, the others adaptive; 0: all adaptive (before 1.11).
  std::uint8_t CountedFromLog2 = 0;
};

/// PRED's payload: u8 CoefficientPrediction, u8 1 with the temporal
/// prediction, else 0; with a prediction along the mesh (from 1.11) a
/// third u8, CountedFromLog2 (0..MaxCountedFromLog2; a PRED of two bytes means 0).
Bytes SerializePrediction(const PredictionChunk& prediction);
PredictionChunk ParsePrediction(ByteReader r);

/// How a group of level columns of one bit count is coded: with a mesh
/// plan (coefficients: residuals in the plan's order), in time
/// (trajectories, x, y, z per frame: per column the order 0, 1 or 2 with
/// the fewest estimated bits, then the residuals from the same coordinate's
/// earlier frames; COBRA, Váša & Skala 2009, thesis ref. [9]), or as
/// plain symbols.
struct LevelCoding
{
  const PredictionPlan::Cluster* Mesh = nullptr;
  bool InTime = false;
  NeighbourhoodFit* Fit = nullptr; // with a mesh plan (LeastSquares): kept over all of a cluster's coefficient streams
  std::uint8_t CountedFromLog2 = 0; // with a mesh plan: which streams' residuals are counted (IsCounted)
};

/// The coding of one cluster's coefficient columns: its plan, and the
/// least-squares fit over all its streams (coded in column order).
class CoefficientCoding
{
public:
  CoefficientCoding(const PredictionPlan::Cluster* plan, bool leastSquares, std::uint8_t countedFromLog2);
  /// Plain PCA's: one cluster of every point, as the block's PRED says.
  explicit CoefficientCoding(const GeometryPrediction& prediction);
  CoefficientCoding(const CoefficientCoding&) = delete;
  CoefficientCoding& operator=(const CoefficientCoding&) = delete;
  LevelCoding Coding();

private:
  std::shared_ptr<const PredictionPlan> WholeMesh;
  const PredictionPlan::Cluster* Plan;
  std::optional<NeighbourhoodFit> Fit;
  std::uint8_t CountedFromLog2;
};

/// One stream of the columns' levels (each of bits bits), column after column.
Bytes EncodeLevelColumns(const std::vector<const std::vector<std::uint32_t>*>& columns, int bits, const LevelCoding& coding);

/// Inverse of EncodeLevelColumns: columns of rows levels (a mesh plan gives
/// the rows itself); corrupt streams are format errors naming what.
std::vector<std::vector<std::uint32_t>> DecodeLevelColumns(const std::uint8_t* data, std::size_t size,
  std::size_t columns, std::size_t rows, int bits, const LevelCoding& coding, const std::string& what);

} // namespace animgc
