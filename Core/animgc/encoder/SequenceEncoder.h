// The encoder's front end: a Sequence to a single-block .agc file with the
// chosen method. The method's analysis (PCA spectrum, clusters, SVD
// spectrum and layers) runs once, then the file is made at any rate; the
// dispatch from a method to its analysis and payload coder is here only,
// for the serial and the distributed encoder alike.
#pragma once

#include "animgc/Progress.h"
#include "animgc/Rate.h"
#include "animgc/Sequence.h"
#include "animgc/encoder/ArrayErrors.h"
#include "animgc/format/FileWriter.h"
#include "animgc/methods/ClusteredCodec.h"
#include "animgc/methods/PcaCodec.h"
#include "animgc/methods/SvdCodec.h"

#include <array>
#include <optional>
#include <cstdint>
#include <vector>

namespace animgc
{

struct VertexCorrections;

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
  /// PCA, CPCA, S-CPCA, OPCA: how the coefficient levels are coded, and
  /// whether the mean and eigen-trajectory levels are predicted in time
  /// (the decoded geometry is the same either way; CoefficientPrediction.h).
  CoefficientPrediction Prediction = CoefficientPrediction::LeastSquares;
  bool TemporalPrediction = true;
  /// Threads for the analysis and the coding (0: every core); the file is
  /// the same bytes whatever the count (parallel/Threads.h).
  int Threads = 0;
};

/// The file of sequence at the options' own rate (the analysis keeps only
/// what that rate selects).
EncodedFile EncodeSequence(
  const Sequence& sequence, const EncoderOptions& options, const ProgressCallback& progress = {});

/// The array bounds of a file of sequence: options.Arrays, or ArrayErrors
/// resolved over sequence alone.
ArrayBounds ArrayBoundsOf(const Sequence& sequence, const EncoderOptions& options);

/// The options of an analysis encoded at their own rate only: each cluster
/// keeps just the basis vectors that rate can select.
EncoderOptions AnalysedForOneRate(const EncoderOptions& options);

/// A block's prediction as the options give it: PRED's payload (empty
/// without a prediction) and whether it needs the mesh or predicts in time.
/// Points without neighbours (a point cloud) predict nothing along the mesh.
struct BlockPrediction
{
  Bytes Payload;
  CoefficientPrediction Coefficients = CoefficientPrediction::None;
  bool Temporal = false;
  bool NeedsMesh() const { return Coefficients != CoefficientPrediction::None; }
  /// What the payload coders predict, with the mesh built when NeedsMesh()
  /// and, when built with the analysis, its plan for the clusters.
  GeometryPrediction With(
    const std::optional<PredictionMesh>& mesh, const std::optional<PredictionPlan>& plan = std::nullopt) const
  {
    return { mesh ? &*mesh : nullptr, Coefficients == CoefficientPrediction::LeastSquares, Temporal,
      plan ? &*plan : nullptr };
  }
};
BlockPrediction PredictionFor(
  Method codec, bool pointsHaveNeighbours, std::int64_t numberOfPoints, const EncoderOptions& options);
/// Whether some cell has two points or more.
bool AnyCellJoinsPoints(const Topology& cells);

/// Encodes one sequence at many rates: the side data is serialized and the
/// sequence analysed once, in the constructor.
class SequenceEncoder
{
public:
  SequenceEncoder(const Sequence& sequence, const EncoderOptions& options, const ProgressCallback& progress = {});
  // SvdInput may point into this object.
  SequenceEncoder(const SequenceEncoder&) = delete;
  SequenceEncoder& operator=(const SequenceEncoder&) = delete;
  /// corrections: the chunk VCOR (MaxVertexError), or none.
  EncodedFile Encode(const Rate& rate, const VertexCorrections* corrections = nullptr) const;
  struct Measured
  {
    EncodedFile File;
    /// SquaredError and MaxError of what a reader outputs (the caller adds
    /// the spreads), when the method's payload says its geometry directly
    /// (PCA, CPCA, S-CPCA, OPCA): measured with trials' Measure on the
    /// geometry the encoder holds, cluster by cluster, a cluster coded at
    /// the same bits by an earlier call reused. Otherwise none.
    std::optional<ErrorSummary> Errors;
  };
  /// Encode without corrections, measured.
  Measured EncodeMeasured(const Rate& rate, ClusterTrials& trials) const;
  /// The components a rate keeps, per cluster (PCA: one): two rates that
  /// keep the same ones at the same bits make the same geometry. Empty
  /// where that is not known (SVD, no geometry coded).
  std::vector<std::int64_t> ComponentsAt(const Rate& rate) const;
  const Sequence& Input() const { return Source; }
  /// Whether the points are a reference plus a displacement array (PREF).
  bool PointsFromArray() const { return FromArray; }
  const EncoderOptions& Options() const { return Settings; }

private:
  Measured Encoded(const Rate& rate, const VertexCorrections* corrections, ClusterTrials* trials) const;
  const Sequence& Source;
  EncoderOptions Settings;
  std::vector<SideChunk> SideChunks; // TOPO, then one ARAY or BARY per array
  std::array<double, 6> Bounds{}; // of the geometry, for every file's header
  PrincipalTrajectories Spectrum; // PCA
  ClusterModel Clusters;          // CPCA, S-CPCA, OPCA
  SvdModel Svd;                   // SVD
  Eigen::MatrixXd WidenedForSvd;  // SVD of a float32 B: its values as doubles (SVD reads B in double)
  const Eigen::MatrixXd* SvdInput = nullptr; // SVD: B's doubles, or WidenedForSvd
  bool FromArray = false;         // the side chunks hold a PREF: no geometry is coded
  std::optional<PredictionPlan> Plan; // with a coefficient prediction: the mesh's plan for the analysis's clusters (PCA: one)
  BlockPrediction Prediction;
};

/// The components a rate keeps of a method's analysis, per cluster (PCA:
/// one; SVD: none known), for SearchRate's keep.
std::vector<std::int64_t> ComponentsAt(
  Method codec, const PrincipalTrajectories& spectrum, const ClusterModel& clusters, const Rate& rate);

/// The clustering of a clustered method (CPCA, S-CPCA; OPCA with the given
/// object labels of the rows).
ClusteredSettings ClusteringOf(const EncoderOptions& options, std::vector<int> objectLabels = {});

/// A payload coder's output as the geometry of a block file. The
/// encodings must outlive the BlockGeometry.
/// prediction: the block's, whose PRED chunk precedes the payload.
BlockGeometry GeometryOf(const PcaEncoding& pca, const BlockPrediction& prediction);
BlockGeometry GeometryOf(Method codec, const ClusteredEncoding& clustered, const BlockPrediction& prediction);
BlockGeometry GeometryOf(const SvdEncoding& layered);

} // namespace animgc
