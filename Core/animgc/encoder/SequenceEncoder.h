// The encoder's front end: a Sequence to a single-block .agc file with the
// chosen method. The method's analysis (methods/GeometryMethod.h: PCA
// spectrum, clusters, SVD spectrum and layers) runs once, then the file is
// made at any rate.
#pragma once

#include "animgc/Progress.h"
#include "animgc/Rate.h"
#include "animgc/Sequence.h"
#include "animgc/file/FileWriter.h"
#include "animgc/methods/EncoderOptions.h"
#include "animgc/methods/GeometryMethod.h"

#include <array>
#include <memory>
#include <optional>
#include <cstdint>
#include <vector>

namespace animgc
{

struct VertexCorrections;

/// The file of sequence at the options' own rate (the analysis keeps only
/// what that rate selects).
EncodedFile EncodeSequence(
  const Sequence& sequence, const EncoderOptions& options, const ProgressCallback& progress = {});

/// The array bounds of a file of sequence: options.Arrays, or ArrayErrors
/// resolved over sequence alone.
ArrayBounds ArrayBoundsOf(const Sequence& sequence, const EncoderOptions& options);

/// A block's geometry chunks as the file writer takes them: PRED (when the
/// block predicts) before the method's own.
BlockGeometry WithPrediction(BlockGeometry geometry, const BlockPrediction& prediction);

/// Encodes one sequence at many rates: the side data is serialized and the
/// sequence analysed once, in the constructor.
class SequenceEncoder
{
public:
  SequenceEncoder(const Sequence& sequence, const EncoderOptions& options, const ProgressCallback& progress = {});
  SequenceEncoder(const SequenceEncoder&) = delete;
  SequenceEncoder& operator=(const SequenceEncoder&) = delete;
  /// corrections: the chunk VCOR (MaxVertexError), or none.
  EncodedFile Encode(const Rate& rate, const VertexCorrections* corrections = nullptr) const;
  /// Whether the block's coefficients are predicted by least squares, so
  /// that the parallelogram may code them in fewer bytes (SmallerPrediction).
  bool PredictsByLeastSquares() const { return Prediction.Coefficients == CoefficientPrediction::LeastSquares; }
  /// Encode with the coefficients' prediction replaced by coefficients
  /// (the same geometry, other level streams; a block without a mesh
  /// prediction keeps none).
  EncodedFile EncodeWithPrediction(
    const Rate& rate, CoefficientPrediction coefficients, const VertexCorrections* corrections = nullptr) const;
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
  /// The points' clusters of a clustered method's analysis (PCA: one of
  /// every point); empty when no geometry is coded.
  std::vector<int> PointClusters() const;
  const Sequence& Input() const { return Source; }
  /// Whether the points are a reference plus a displacement array (PREF).
  bool PointsFromArray() const { return FromArray; }
  const EncoderOptions& Options() const { return Settings; }

private:
  Measured Encoded(const Rate& rate, const VertexCorrections* corrections, ClusterTrials* trials,
    const BlockPrediction& prediction) const;
  const Sequence& Source;
  EncoderOptions Settings;
  std::vector<SideChunk> SideChunks; // TOPO, then one ARAY or BARY per array
  std::array<double, 6> Bounds{}; // of the geometry, for every file's header
  std::unique_ptr<BlockAnalysis> Analysis; // the method's; none when no geometry is coded
  bool FromArray = false;         // the side chunks hold a PREF: no geometry is coded
  std::optional<PredictionPlan> Plan; // with a coefficient prediction: the mesh's plan for the analysis's clusters (PCA: one)
  BlockPrediction Prediction;
};

} // namespace animgc
