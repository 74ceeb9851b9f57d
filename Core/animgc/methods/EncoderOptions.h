// What a user sets for an encode, read by every method's analysis and
// coder (GeometryMethod.h), and the prediction a block's coefficients get.
#pragma once

#include "animgc/Bytes.h"
#include "animgc/Rate.h"
#include "animgc/Sequence.h"
#include "animgc/Windows.h"
#include "animgc/format/FileHeader.h"
#include "animgc/methods/ArrayBounds.h"
#include "animgc/methods/ClusteredCodec.h"
#include "animgc/methods/CoefficientPrediction.h"
#include "animgc/methods/SvdCodec.h"

#include <cstdint>
#include <memory>
#include <optional>

namespace animgc
{

/// Two passes over a sequence of windows (DECISIONS "Windows sharing the
/// first block's coefficients"): the whole sequence's leading directions,
/// from a first pass, which a key block codes as its coefficients.
struct SequenceDirections
{
  Eigen::MatrixXd Columns;     // N_v x r: the directions times their singular values, leading first
  Eigen::VectorXd Energies;    // their squared singular values, descending
  double SequenceEnergy = 0.0; // |A|_F^2 of the whole sequence centred frame by frame
  double ShrunkEnergy = 0.0;   // what the sketch may have lost of a direction's energy (FD's shrinks)
  std::int64_t Frames = 0;     // of the whole sequence
};

/// A key block's coefficients: the leading directions, at least Fewest of them.
struct KeyColumns
{
  std::shared_ptr<const SequenceDirections> Directions;
  Eigen::Index Fewest = 0;
  int CoefficientBits = 0; // the coefficients' own bits; 0: the rate's
};

/// The decoded coefficients of a key block, which a later block takes.
struct EarlierCoefficients
{
  std::shared_ptr<const PcaGeometry> Key;
  std::uint32_t BlocksBack = 1; // the key is this many blocks before the block coded
};

struct EncoderOptions
{
  Method Codec = Method::PCA;
  animgc::Rate Rate; // every method's rate settings
  ClusteredSettings Clustered;
  BitAllocation Allocation = BitAllocation::NonUniform; // CPCA, S-CPCA, OPCA, SVD
  std::int64_t MinimumObjectPoints = 0; // OPCA, M-OPCA: smaller objects join their nearest object
  double StaticTolerance = 0.0;          // M-OPCA: objects that move less are stored once
  bool OmitGeometry = false;             // M-OPCA's blocks: their geometry is in OBJS
  SvdLayerSettings Svd;                  // SVD: spatial and temporal layers
  ArrayErrorSettings ArrayErrors; // the user's bounds on the arrays' errors
  /// The arrays coded under a bound, the others exactly: ArrayErrors
  /// resolved over all the blocks of a sequence (EncodeBlocksToTarget sets
  /// it); unset, the encoder resolves ArrayErrors over its own sequence.
  std::optional<ArrayBounds> Arrays;
  /// PCA, CPCA, S-CPCA, OPCA: when a bounded point array is the points minus
  /// a reference constant in time (a solver's displacement), store the
  /// reference once and no geometry: the points decode as the reference plus
  /// the decoded array (FindPointReference).
  bool PointsFromDisplacement = true;
  /// PCA, CPCA, S-CPCA, OPCA: points that never move farther than this
  /// from their first frame are stored once, as that frame (0: only points
  /// that never move at all). The rate control sets it to MaxVertexError
  /// when that is the only target (StaticPoints).
  double StaticWithin = 0.0;
  /// PCA, CPCA, S-CPCA, OPCA: how the coefficient levels are coded, and
  /// whether the mean and eigen-trajectory levels are predicted in time
  /// (the decoded geometry is the same either way; CoefficientPrediction.h).
  CoefficientPrediction Prediction = CoefficientPrediction::LeastSquares;
  bool TemporalPrediction = true;
  /// Streams of coefficient residuals of at least 2^this values are coded
  /// under counted frequencies, the others adaptively (0: all adaptive,
  /// as before format 1.11; the decoded geometry is the same either way).
  /// Not a user setting: tests and fuzz seeds lower it to reach the
  /// counted coder on small meshes.
  std::uint8_t CountedResidualsFromLog2 = CountedResidualsLog2;
  /// With LeastSquares: a block whose coefficient levels the parallelogram
  /// codes in fewer bytes is written with the parallelogram (the rate
  /// control's chosen file, coded once more; the same decoded geometry).
  /// Few columns per cluster leave the fit little to learn from: the waving
  /// sheet's files are 5-8 % smaller so, and open in less time (DECISIONS
  /// "The smaller of the two predictions").
  bool SmallerPrediction = true;
  /// Threads for the analysis and the coding (0: every core); the file is
  /// the same bytes whatever the count (parallel/Threads.h).
  int Threads = 0;
  /// How many frames a writer holds before it codes them as a block of the
  /// file (Windows.h; BlockSequenceBuilder).
  WindowSettings Windows;
  /// The TOPO payload of these very cells, coded for the window before
  /// (BlockStreamEncoder, which checked that the cells are the same):
  /// stored instead of coding them again. Null: the cells are coded.
  std::shared_ptr<const Bytes> CodedCells;
  /// PCA, two passes: the block is a key block whose coefficients are the
  /// leading of these directions (BlockStreamEncoder::ShareCoefficients).
  std::optional<KeyColumns> KeyCoefficients;
  /// PCA, two passes: the block codes no coefficients but takes these (GPCS).
  std::optional<EarlierCoefficients> SharedCoefficients;
};

/// The options a user starts from (the defaults of the plugin's settings,
/// of Python's compress and of the CLI): the defaults above with the
/// thesis's method, S-CPCA.
inline EncoderOptions UserOptions()
{
  EncoderOptions options;
  options.Codec = Method::SCPCA;
  return options;
}

/// The options of an analysis encoded at their own rate only: each cluster
/// keeps just the basis vectors that rate can select.
inline EncoderOptions AnalysedForOneRate(const EncoderOptions& options)
{
  EncoderOptions analysed = options;
  analysed.Clustered.KeptEnergy = options.Rate.EnergyThreshold;
  analysed.Clustered.KeptComponents = options.Rate.Components;
  return analysed;
}

/// A block's prediction as the options give it: PRED's payload (empty
/// without a prediction) and whether it needs the mesh or predicts in time.
/// Points without neighbours (a point cloud) predict nothing along the mesh.
struct BlockPrediction
{
  Bytes Payload;
  CoefficientPrediction Coefficients = CoefficientPrediction::None;
  bool Temporal = false;
  std::uint8_t CountedFromLog2 = 0; // EncoderOptions::CountedResidualsFromLog2
  bool NeedsMesh() const { return Coefficients != CoefficientPrediction::None; }
  Bytes SerializedPayload() const { return SerializePrediction({ Coefficients, Temporal, CountedFromLog2 }); }
  /// The same with the coefficients predicted otherwise (the payload to
  /// match); a block without a prediction along the mesh keeps none.
  BlockPrediction Replaced(CoefficientPrediction coefficients) const
  {
    if (!NeedsMesh())
    {
      return *this;
    }
    BlockPrediction p = *this;
    p.Coefficients = coefficients;
    p.Payload = p.SerializedPayload();
    return p;
  }
  /// What the payload coders predict, with the mesh built when NeedsMesh()
  /// and, when built with the analysis, its plan for the clusters.
  GeometryPrediction With(
    const std::optional<PredictionMesh>& mesh, const std::optional<PredictionPlan>& plan = std::nullopt) const
  {
    return { mesh ? &*mesh : nullptr, Coefficients == CoefficientPrediction::LeastSquares, Temporal,
      plan ? &*plan : nullptr, CountedFromLog2 };
  }
};
/// None for a method whose geometry is no PCA coefficients (GeometryMethod.h).
BlockPrediction PredictionFor(
  Method codec, bool pointsHaveNeighbours, std::int64_t numberOfPoints, const EncoderOptions& options);

} // namespace animgc
