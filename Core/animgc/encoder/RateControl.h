// Rate control: the file a user asks for by size or by error, for every
// method, searched over the energy threshold and the quantization bits.
#pragma once

#include "animgc/Figures.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/metrics/KGError.h"

#include <functional>
#include <string>

namespace animgc
{

struct RateTarget
{
  double BitsPerVertexFrame = 0.0; // > 0: the best file of at most this bpvf (whole file)
  double KGError = 0.0;            // > 0: the smallest file of at most this KG error (percent)
  double MaxVertexError = 0.0;     // > 0: no decoded vertex farther than this from its original
  bool Active() const { return BitsPerVertexFrame > 0.0 || KGError > 0.0 || MaxVertexError > 0.0; }
};

/// The rate a search chose, and how the search went.
struct RateChoice
{
  double EnergyThreshold = 0.0;
  int QuantizationBits = 0;
  int Evaluations = 0;
  bool Met = true;
  std::string Note; // why a target was not met
};

struct RateOutcome : RateChoice
{
  EncodedFile File;
  std::int64_t VertexFrames = 0; // of the sequence the file holds
  ErrorSummary Errors; // of the decoded final file
  /// S-CPCA: the points' clusters, which the next window of the same
  /// points starts its K-means from (BlockStreamEncoder); else empty.
  std::vector<int> PointClusters;
  /// The coefficients' prediction of the file (KeepSmallerPrediction's
  /// choice), which the next window of the same cells keeps.
  CoefficientPrediction Prediction = CoefficientPrediction::None;
};

/// Adds the outcome of a part of a file (a block's, an object's) to the
/// whole file's: components, corrected vertices, evaluations, whether the
/// target was met, and the part's note under its label.
void AddPartOutcome(RateOutcome& total, const RateOutcome& part, const std::string& label);
/// The same for a rate and a file held apart (a parallel run's DistributedEncoding).
void AddPartOutcome(RateChoice& totalRate, EncodedFile& totalFile, const RateChoice& partRate,
  const EncodedFile& partFile, const std::string& label);

/// The figures of an outcome's file.
FileFigures FiguresOf(const RateOutcome& outcome);

/// One trial of the search: a file's size and its decoded KG error.
struct RateTrial
{
  std::uint64_t FileBytes = 0;
  double BitsPerVertexFrame = 0.0;
  double KGError = 0.0;
};
using RateTrialFunction = std::function<RateTrial(double energyThreshold, int quantizationBits)>;

/// The search of EncodeToTarget for a bpvf or a KG target, over energy
/// thresholds and quantization bits (starting near initialBits), each file
/// made and measured by trial. Deterministic: processes of a parallel run
/// whose trials agree make the same trials and the same choice.
/// keep (SequenceEncoder::ComponentsAt), if given, says which energy
/// thresholds give the same geometry at the same bits: their trials are
/// made once (the same choice, fewer files), and the choice's
/// EnergyThreshold is the one its trial was made at. concurrent: the bit
/// counts are searched side by side on CurrentThreads() (trial is then
/// called from several threads at once); the trials and the choice are the
/// same either way.
RateChoice SearchRate(const RateTarget& target, int initialBits, const RateTrialFunction& trial,
  const ProgressCallback& progress = {}, const std::function<std::vector<std::int64_t>(double energy)>& keep = {},
  bool concurrent = false);

/// Throws InputError for targets that cannot be combined: bpvf with KG, or
/// bpvf with MaxVertexError.
void CheckTarget(const RateTarget& target);

inline std::uint64_t FileSize(const EncodedFile& file) { return file.File.size(); }

/// SmallerPrediction (EncoderOptions): when the encoder (SequenceEncoder or
/// DistributedEncoder) predicts by least squares, file, made at rate, is
/// replaced by the encoder's file at rate with the parallelogram when that
/// is smaller. Both decode to the same geometry, so the errors hold.
/// Returns the coefficients' prediction of the file kept.
template <typename Encoder, typename File>
CoefficientPrediction KeepSmallerPrediction(const Encoder& encoder, const EncoderOptions& options, const Rate& rate, File& file)
{
  if (!options.SmallerPrediction || !encoder.PredictsByLeastSquares())
  {
    return options.Prediction;
  }
  File parallelogram = encoder.EncodeWithPrediction(rate, CoefficientPrediction::Parallelogram);
  if (FileSize(parallelogram) >= FileSize(file))
  {
    return options.Prediction;
  }
  file = std::move(parallelogram);
  return CoefficientPrediction::Parallelogram;
}

/// Encodes sequence to meet target. Without a bpvf or KG target the
/// options' own rate settings are used (and MaxVertexError applied to them).
/// A bpvf target together with MaxVertexError is refused (InputError): the
/// corrections' size cannot be bounded in advance.
RateOutcome EncodeToTarget(const Sequence& sequence, const EncoderOptions& options, const RateTarget& target,
  const ProgressCallback& progress = {});

/// EncodeToTarget for a block-isomorphic sequence: each block is encoded
/// on its own with the same options and target (so each method becomes its
/// segment-adaptive form, SA-PCA, SA-S-CPCA...) and the files are joined.
/// The targets hold for the whole file because they hold for every block:
/// bits and squared errors add, KG's denominators add. The reported energy
/// and bits are those of the block with the most vertex-frames.
RateOutcome EncodeBlocksToTarget(const std::vector<Sequence>& blocks, const EncoderOptions& options,
  const RateTarget& target, const ProgressCallback& progress = {});

/// EncodeBlocksToTarget's blocks given one at a time (a writer's windows,
/// BlockSequenceBuilder's sink): each is encoded when given and only its
/// bytes are kept. Options without resolved Arrays resolve each block's
/// bounds over the blocks given so far (ArrayRanges): a relative bound
/// holds for the whole sequence, and is tighter where the range seen up to
/// a block is smaller than the whole. A window that continues the previous
/// block's mesh (Sequence::ContinuesPreviousCells, its digest checked)
/// refers to that block's cells (TPRV), with S-CPCA, starts from its
/// clusters (ClusteredSettings::SeedLabels), and keeps its coefficients'
/// prediction (SmallerPrediction chooses on a mesh's first window only).
/// Not for M-OPCA and G-PCA, which code all blocks together (InputError).
class SharedErrorBudget;

class BlockStreamEncoder
{
public:
  BlockStreamEncoder(const EncoderOptions& options, const RateTarget& target);
  /// Two passes (SharedCoefficients.h), PCA with a KG target or none:
  /// directions, the sketch of the windows to come (CoefficientSketch), are
  /// coded as the coefficients of the first of them (the FewestColumnsFor
  /// the target, at the bits SharedErrorBudget::KeyCoefficientBits
  /// chooses), and each later window of the same mesh codes only its mean
  /// and eigen-trajectories against them (GPCS), at the share of the
  /// target SharedErrorBudget gives it, unless it cannot meet the target
  /// so: then it is coded on its own.
  void ShareCoefficients(std::shared_ptr<const SequenceDirections> directions);
  /// progress: of this block's encode.
  void Add(const Sequence& block, const ProgressCallback& progress = {});
  std::size_t Blocks() const { return Files.size(); }
  /// The single-block file of the block added last.
  const Bytes& LastBlockFile() const { return Files.back(); }
  /// The joined file; throws InputError when no block was added.
  RateOutcome Finish();

private:
  const EncoderOptions Given; // as the caller gave them
  EncoderOptions Options;     // this block's
  RateTarget Target;
  std::optional<ArrayRanges> Seen; // when the options leave the bounds to the blocks
  RateOutcome Total;
  std::vector<Bytes> Files;
  std::vector<ErrorSummary> Errors;
  std::int64_t VertexFramesAdded = 0;
  std::int64_t FramesAdded = 0;
  double Largest = -1.0; // vertex-frames of the largest block so far
  std::int64_t PreviousPoints = -1;   // of the block added last
  std::uint64_t PreviousCells = 0;    // its CellsDigest
  std::vector<int> PreviousClusters;  // its RateOutcome::PointClusters
  CoefficientPrediction PreviousPrediction = CoefficientPrediction::None; // its RateOutcome::Prediction
  std::shared_ptr<const Bytes> PreviousTopology; // the TOPO payload of its cells
  Bytes PreviousClustered; // its CPCA payload as coded (with the labels it may share), or empty
  std::optional<KeyColumns> KeyWith; // ShareCoefficients's directions and the fewest the target needs
  std::shared_ptr<const PcaGeometry> Key;          // the key window's decoded geometry, once coded
  std::size_t KeyIndex = 0;                         // its block
  std::shared_ptr<SharedErrorBudget> Budget; // the KG target's split over the windows, with KeyWith and a KG target
  /// The block's outcome coded as the options say, sharing coefficients where it can.
  RateOutcome EncodeSharing(const Sequence& block, bool sameCells, const ProgressCallback& progress);
};

} // namespace animgc
