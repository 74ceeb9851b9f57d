#include "animgc/encoder/RateControl.h"

#include "animgc/Errors.h"
#include "animgc/Figures.h"
#include "animgc/file/FileReader.h"
#include "animgc/methods/PcaCodec.h"
#include "animgc/metrics/KGError.h"
#include "animgc/encoder/SharedCoefficients.h"
#include "animgc/encoder/TrackedObjectEncoder.h"
#include "animgc/parallel/Threads.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <tuple>
#include <vector>

namespace animgc
{

namespace
{
/// Quality x in [MinQuality, MaxQuality] as an energy threshold:
/// 100 (1 - 10^-x) percent, so equal steps of x divide the residual energy
/// by equal factors.
constexpr double MinQuality = 0.3;
constexpr double MaxQuality = 9.0;
constexpr int BisectionSteps = 14;

double EnergyFor(double quality)
{
  return 100.0 * (1.0 - std::pow(10.0, -quality));
}

/// A decoded file's frames for SummarizeErrorsByFrames: what a reader outputs.
std::function<void(Eigen::Index, double*)> FramesOf(const CompressedSequence& decoded)
{
  return [&decoded](Eigen::Index f, double* xyz) { decoded.FramePoints(f, xyz); };
}

/// The errors of what a reader outputs for a file, decoded.
ErrorSummary ErrorsOfFile(const Sequence& sequence, const ErrorSummary& spreads, const EncodedFile& file)
{
  const CompressedSequence decoded = CompressedSequence::FromBytes(file.File);
  return SummarizeErrorsByFrames(sequence.Trajectories, spreads, FramesOf(decoded));
}

/// A cluster's errors as a reader outputs its points (rounded to the point
/// type), against its members' rows of the sequence.
ClusterTrials::Measure OnPointType(const Sequence& sequence)
{
  return [&sequence](const PcaGeometry& decoded, const std::vector<std::int64_t>& members)
  {
    return RowErrorsByFrames(sequence.Trajectories, members,
      [&](Eigen::Index f, double* xyz)
      {
        decoded.FramePoints(f, xyz);
        RoundToPointType(sequence.PointType, xyz, 3 * decoded.NumberOfPoints());
      });
  };
}

/// A file without corrections and the errors of what a reader outputs:
/// measured on the encoder's geometry where it has it (the reader's values,
/// without entropy decoding or a second mesh and prediction; the clusters
/// of earlier trials reused), else on the decoded file.
std::pair<EncodedFile, ErrorSummary> MeasuredFile(
  const SequenceEncoder& encoder, const Rate& rate, const ErrorSummary& spreads, ClusterTrials& trials)
{
  SequenceEncoder::Measured m = encoder.EncodeMeasured(rate, trials);
  const ErrorSummary errors =
    m.Errors ? CombineErrors({ spreads, *m.Errors }) : ErrorsOfFile(encoder.Input(), spreads, m.File);
  return { std::move(m.File), errors };
}

using KeepFunction = std::function<std::vector<std::int64_t>(double)>;

/// The trials of one bit count, each made once; with keep, the qualities
/// that keep the same components share one trial, made at the energy of
/// the first of them.
class BitsEvaluator
{
public:
  BitsEvaluator(int bits, const RateTrialFunction& trial, const KeepFunction& keep)
    : Bits(bits)
    , Trial(trial)
    , Keep(keep)
  {
  }

  const RateTrial& At(double quality) { return Find(quality).Trial; }
  /// The energy threshold the trial of quality was made at.
  double EnergyOf(double quality) { return Find(quality).Energy; }
  int Count = 0;

private:
  struct Made
  {
    double Energy = 0.0;
    RateTrial Trial;
  };

  const Made& Find(double quality)
  {
    const double energy = EnergyFor(quality);
    std::vector<std::int64_t> kept;
    if (Keep)
    {
      kept = Keep(energy);
    }
    auto key = kept.empty() ? std::make_pair(quality, kept) : std::make_pair(0.0, kept);
    auto it = Cache.find(key);
    if (it != Cache.end())
    {
      return it->second;
    }
    ++Count;
    return Cache.emplace(std::move(key), Made{ energy, Trial(energy, Bits) }).first->second;
  }

  int Bits;
  const RateTrialFunction& Trial;
  const KeepFunction& Keep;
  std::map<std::pair<double, std::vector<std::int64_t>>, Made> Cache;
};

const std::vector<int>& CoarseBits()
{
  static const std::vector<int> bits{ 8, 10, 12, 14, 16 };
  return bits;
}
}

RateChoice SearchRate(const RateTarget& target, int initialBits, const RateTrialFunction& trial,
  const ProgressCallback& progress, const KeepFunction& keep, bool concurrent)
{
  std::map<int, BitsEvaluator> evaluators; // node-based: the pieces' references stay valid
  const auto evaluatorOf = [&](int bits) -> BitsEvaluator&
  { return evaluators.try_emplace(bits, bits, trial, keep).first->second; };
  const bool size = target.BitsPerVertexFrame > 0.0;
  RateChoice out;
  double bestQuality = 0.0;
  int bestBits = initialBits;
  bool found = false;

  // For one bit count, the quality that best meets the target, by bisection
  // (bpvf grows and KG falls with the quality). The end that must meet for
  // any quality to (the lowest for a size, the highest for an error) is
  // tried first; the other end only when every quality the bisection
  // tried met, the one case where it can be the answer.
  auto search = [&](BitsEvaluator& evaluate) -> std::pair<bool, double>
  {
    const auto meets = [&](double quality)
    {
      const RateTrial& t = evaluate.At(quality);
      return size ? t.BitsPerVertexFrame <= target.BitsPerVertexFrame : t.KGError <= target.KGError;
    };
    double good = size ? MinQuality : MaxQuality, bad = size ? MaxQuality : MinQuality;
    const double far = bad;
    if (!meets(good))
    {
      return { false, good };
    }
    bool allMet = true;
    for (int step = 0; step < BisectionSteps; ++step)
    {
      const double mid = 0.5 * (good + bad);
      if (meets(mid))
      {
        good = mid;
      }
      else
      {
        bad = mid;
        allMet = false;
      }
    }
    if (allMet && meets(far))
    {
      return { true, far };
    }
    return { true, good };
  };
  // Better: smaller KG at a size target, smaller file at an error target.
  auto better = [&](const RateTrial& a, const RateTrial& b)
  { return size ? a.KGError < b.KGError : a.FileBytes < b.FileBytes; };
  // Searches the bit counts (side by side when concurrent: each search's
  // trials depend on its bits alone), then weighs them in the given order.
  auto consider = [&](const std::vector<int>& batch, const ProgressCallback& done)
  {
    std::vector<int> valid;
    for (int bits : batch)
    {
      if (bits >= 2 && bits <= 24)
      {
        valid.push_back(bits);
        evaluatorOf(bits);
      }
    }
    std::vector<std::pair<bool, double>> results(valid.size());
    const auto work = [&](std::int64_t k) { results[k] = search(evaluators.at(valid[k])); };
    if (concurrent)
    {
      ForEachPiece(static_cast<std::int64_t>(valid.size()), work, done);
    }
    else
    {
      for (std::size_t k = 0; k < valid.size(); ++k)
      {
        work(static_cast<std::int64_t>(k));
        if (done)
        {
          done(static_cast<double>(k + 1) / static_cast<double>(valid.size()));
        }
      }
    }
    for (std::size_t k = 0; k < valid.size(); ++k)
    {
      const auto [ok, quality] = results[k];
      if (ok &&
        (!found || better(evaluators.at(valid[k]).At(quality), evaluators.at(bestBits).At(bestQuality))))
      {
        found = true;
        bestQuality = quality;
        bestBits = valid[k];
      }
    }
  };

  consider(CoarseBits(), progress);
  const int around = bestBits;
  consider({ around - 1, around + 1 }, {});
  // At the highest quality with the most bits tried, a size target may
  // still have room: more bits, up to 24.
  for (int bits = CoarseBits().back() + 2;
       size && found && bits <= 24 && bestQuality >= MaxQuality && bestBits >= bits - 2; bits += 2)
  {
    consider({ bits }, {});
  }
  if (!found)
  {
    // Nothing meets the target: report the closest file.
    bestBits = size ? CoarseBits().front() : CoarseBits().back();
    bestQuality = size ? MinQuality : MaxQuality;
    const RateTrial& closest = evaluatorOf(bestBits).At(bestQuality);
    out.Met = false;
    out.Note = size ? "the smallest file has " + std::to_string(closest.BitsPerVertexFrame) +
        " bpvf (connectivity and arrays included), above the target"
                    : "the best file reaches KG " + std::to_string(closest.KGError) + " %, above the target";
  }
  BitsEvaluator& chosenBits = evaluatorOf(bestBits);
  const RateTrial& chosen = chosenBits.At(bestQuality);
  if (size && out.Met && chosen.BitsPerVertexFrame < 0.97 * target.BitsPerVertexFrame)
  {
    out.Note = "the best file within the target has " + std::to_string(chosen.BitsPerVertexFrame) +
      " bpvf: more than 3 % below it" +
      (bestQuality >= MaxQuality ? " (the highest quality is reached)" : " (the next larger file is above it)");
  }
  out.EnergyThreshold = chosenBits.EnergyOf(bestQuality);
  out.QuantizationBits = bestBits;
  for (const auto& [bits, evaluator] : evaluators)
  {
    out.Evaluations += evaluator.Count;
  }
  return out;
}

void CheckTarget(const RateTarget& target)
{
  if (target.BitsPerVertexFrame > 0.0 && target.KGError > 0.0)
  {
    throw InputError("set either TargetBitsPerVertexFrame or TargetKGError, not both");
  }
  if (target.BitsPerVertexFrame > 0.0 && target.MaxVertexError > 0.0)
  {
    throw InputError("TargetBitsPerVertexFrame cannot be combined with MaxVertexError: the corrections' size is not "
                     "known in advance");
  }
}

RateOutcome EncodeToTarget(
  const Sequence& sequence, const EncoderOptions& options, const RateTarget& target, const ProgressCallback& progress)
{
  CheckTarget(target);
  // A size or error target searches the rate; otherwise the options' rate is used.
  const bool searched = target.BitsPerVertexFrame > 0.0 || target.KGError > 0.0;
  // The clusters keep the basis vectors those rates can select, no more.
  EncoderOptions analysed = AnalysedForOneRate(options);
  // Points that move less than the vertex bound are within it as their first frame.
  analysed.StaticWithin = searched ? 0.0 : target.MaxVertexError;
  if (searched)
  {
    analysed.Clustered.KeptEnergy = EnergyFor(MaxQuality);
    analysed.Clustered.KeptComponents = 0;
  }
  const SequenceEncoder encoder(sequence, analysed, [&](double p) { if (progress) progress(0.3 * p); });
  const ErrorSummary spreads = SpreadsOf(sequence.Trajectories);
  RateOutcome out;
  if (options.Codec == Method::SCPCA)
  {
    out.PointClusters = encoder.PointClusters();
  }
  // Each trial's file and its errors, by rate: the chosen one is the final
  // file (without corrections).
  std::map<std::pair<double, int>, std::pair<EncodedFile, ErrorSummary>> trials;
  std::mutex trialsLock;
  ClusterTrials clusterTrials(OnPointType(sequence));
  if (searched)
  {
    const RateTrialFunction trial = [&](double energy, int bits)
    {
      auto [file, errors] = MeasuredFile(encoder, { energy, 0, bits }, spreads, clusterTrials);
      RateTrial t;
      t.FileBytes = file.File.size();
      t.BitsPerVertexFrame = BitsPerVertexFrame(t.FileBytes, sequence.NumberOfPoints, sequence.NumberOfFrames());
      t.KGError = errors.KGError;
      const std::lock_guard<std::mutex> lock(trialsLock);
      trials.emplace(std::make_pair(energy, bits), std::make_pair(std::move(file), errors));
      return t;
    };
    // The bit counts are searched side by side on the options' threads.
    const ScopedThreads threads(options.Threads);
    static_cast<RateChoice&>(out) = SearchRate(
      target, options.Rate.QuantizationBits, trial, [&](double p) { if (progress) progress(0.3 + 0.5 * p); },
      [&encoder](double energy) { return encoder.ComponentsAt({ energy, 0, MinimumQuantizationBits }); }, true);
  }
  else
  {
    out.EnergyThreshold = options.Rate.EnergyThreshold;
    out.QuantizationBits = options.Rate.QuantizationBits;
  }

  const Rate rate{ out.EnergyThreshold, searched ? 0 : options.Rate.Components, out.QuantizationBits };
  const auto made = trials.find({ rate.EnergyThreshold, rate.QuantizationBits });
  if (made != trials.end())
  {
    out.File = std::move(made->second.first);
    out.Errors = made->second.second;
  }
  else if (target.MaxVertexError > 0.0)
  {
    out.File = encoder.Encode(rate); // measured below, with its corrections
  }
  else
  {
    std::tie(out.File, out.Errors) = MeasuredFile(encoder, rate, spreads, clusterTrials);
  }
  trials.clear();
  const CoefficientPrediction prediction = KeepSmallerPrediction(encoder, options, rate, out.File);
  out.Prediction = prediction;
  if (target.MaxVertexError > 0.0)
  {
    const CompressedSequence decoded = CompressedSequence::FromBytes(out.File.File);
    const VertexCorrections corrections = ComputeCorrections(sequence.Trajectories, decoded.UncorrectedTrajectories(),
      target.MaxVertexError, sequence.PointType == ScalarType::Float);
    out.File = encoder.EncodeWithPrediction(rate, prediction, &corrections);
    out.Errors = ErrorsOfFile(sequence, spreads, out.File);
  }
  const ErrorSummary& e = out.Errors;
  out.VertexFrames = sequence.NumberOfPoints * sequence.NumberOfFrames();
  if (target.MaxVertexError > 0.0 && e.MaxError > target.MaxVertexError)
  {
    out.Met = false;
    out.Note = "max vertex error " + std::to_string(e.MaxError) + " above the bound";
  }
  if (progress)
  {
    progress(1.0);
  }
  return out;
}

RateOutcome EncodeBlocksToTarget(const std::vector<Sequence>& blocks, const EncoderOptions& given,
  const RateTarget& target, const ProgressCallback& progress)
{
  EncoderOptions options = given;
  options.Arrays = ResolveArrayBounds(blocks, given.ArrayErrors);
  if (options.Codec == Method::MOPCA)
  {
    return EncodeMergedObjects(blocks, options, target, progress);
  }
  if (options.Codec == Method::GlobalPCA)
  {
    return EncodePaddedGlobal(blocks, options, target, progress);
  }
  if (blocks.size() == 1)
  {
    return EncodeToTarget(blocks.front(), options, target, progress);
  }
  if (blocks.empty())
  {
    throw InputError("the sequence has no block");
  }
  const double vertexFrames = static_cast<double>(VertexFrames(blocks));
  BlockStreamEncoder stream(options, target);
  double done = 0.0;
  for (const Sequence& block : blocks)
  {
    const double share = static_cast<double>(block.NumberOfPoints) * static_cast<double>(block.NumberOfFrames());
    stream.Add(block, [&](double p) { if (progress) progress((done + p * share) / vertexFrames); });
    done += share;
  }
  return stream.Finish();
}

BlockStreamEncoder::BlockStreamEncoder(const EncoderOptions& options, const RateTarget& target)
  : Given(options)
  , Options(options)
  , Target(target)
{
  if (options.Codec == Method::MOPCA || options.Codec == Method::GlobalPCA)
  {
    throw InputError(std::string(MethodName(options.Codec)) + " codes a whole sequence of blocks together, not block by block");
  }
  if (!options.Arrays)
  {
    Seen.emplace(options.ArrayErrors);
  }
}

void BlockStreamEncoder::Add(const Sequence& block, const ProgressCallback& progress)
{
  const double share = static_cast<double>(block.NumberOfPoints) * static_cast<double>(block.NumberOfFrames());
  FramesAdded += block.NumberOfFrames();
  if (FramesAdded > MaxFrames)
  {
    throw InputError("more than " + std::to_string(MaxFrames) + " time steps, the most a file holds");
  }
  if (Seen)
  {
    Seen->Add(block);
    Options.Arrays = Seen->Bounds();
  }
  const std::uint64_t cells = CellsDigest(block.Cells);
  const bool samePoints = block.NumberOfPoints == PreviousPoints;
  const bool sameCells = block.ContinuesPreviousCells && samePoints && cells == PreviousCells;
  PreviousPoints = block.NumberOfPoints;
  PreviousCells = cells;
  Options.Clustered.SeedLabels = sameCells ? std::move(PreviousClusters) : std::vector<int>{};
  PreviousClusters.clear();
  Options.CodedCells = sameCells ? PreviousTopology : nullptr;
  // A mesh's later windows code as its first chose: the choice costs a coding.
  Options.Prediction = sameCells ? PreviousPrediction : Given.Prediction;
  Options.SmallerPrediction = !sameCells && Given.SmallerPrediction;
  RateOutcome r;
  if (block.NumberOfPoints == 0)
  {
    r.File = SequenceEncoder(block, Options).Encode(Options.Rate);
  }
  else
  {
    r = EncodeSharing(block, sameCells, progress);
  }
  if (share > Largest)
  {
    Largest = share;
    Total.EnergyThreshold = r.EnergyThreshold;
    Total.QuantizationBits = r.QuantizationBits;
  }
  Total.File.GeometryBytes += r.File.GeometryBytes;
  Total.File.CorrectionBytes += r.File.CorrectionBytes;
  AddPartOutcome(Total, r, "block " + std::to_string(Files.size()));
  Errors.push_back(r.Errors);
  PreviousClusters = std::move(r.PointClusters);
  PreviousPrediction = r.Prediction;
  if (!sameCells)
  {
    Bytes cells = TopologyPayload(r.File.File);
    PreviousTopology = cells.empty() ? nullptr : std::make_shared<const Bytes>(std::move(cells));
  }
  // Encoded (and measured) as a file of its own, then joined referring to
  // the cells and the cluster labels before it when they are the same.
  Bytes file = sameCells ? WithPreviousCells(r.File.File) : std::move(r.File.File);
  Bytes clustered = ChunkPayload(file, chunk::ClusteredGeometry);
  const std::optional<Bytes> withoutLabels =
    samePoints && !clustered.empty() ? WithPreviousClusterLabels(clustered, PreviousClustered) : std::nullopt;
  if (withoutLabels)
  {
    file = WithChunkPayload(file, chunk::ClusteredGeometry, *withoutLabels);
    Total.File.GeometryBytes -= clustered.size() - withoutLabels->size();
  }
  else
  {
    PreviousClustered = std::move(clustered);
  }
  Files.push_back(std::move(file));
  VertexFramesAdded += block.NumberOfPoints * block.NumberOfFrames();
}

void BlockStreamEncoder::ShareCoefficients(std::shared_ptr<const SequenceDirections> directions)
{
  KeyWith.reset();
  Budget.reset();
  if (directions && CanShareCoefficients(Given, Target))
  {
    const Eigen::Index fewest = FewestColumnsFor(*directions, Target);
    if (Target.KGError > 0.0)
    {
      Budget = std::make_shared<SharedErrorBudget>(directions, Target.KGError, fewest);
      if (!Budget->Feasible())
      {
        Budget.reset();
        return; // too few directions sketched for the target: windows on their own
      }
    }
    KeyWith = KeyColumns{ std::move(directions), fewest };
  }
  Key.reset();
}

namespace
{
/// The KG target (percent) of a window that may leave nothing.
constexpr double MinimumSharedKG = 1e-9;
}

RateOutcome BlockStreamEncoder::EncodeSharing(const Sequence& block, bool sameCells, const ProgressCallback& progress)
{
  Options.KeyCoefficients.reset();
  Options.SharedCoefficients.reset();
  if (!KeyWith)
  {
    return EncodeToTarget(block, Options, Target, progress);
  }
  const double spread = SpreadsOf(block.Trajectories).Spread;
  // What the block leaves off these coefficients whatever its bits.
  const auto residualOf = [&block](const Eigen::MatrixXd& coefficients)
  { return block.Trajectories.Visit([&](const auto& b) { return ResidualOffCoefficients(b, coefficients); }); };
  // A squared error the block may leave as its KG target.
  const auto targetOf = [&](double allowed)
  {
    RateTarget t = Target;
    if (Budget && spread > 0.0)
    {
      // Nothing left still asks for the best the block can do, not for no target.
      t.KGError = std::max(100.0 * std::sqrt(std::max(allowed, 0.0) / spread), MinimumSharedKG);
    }
    return t;
  };
  // A window may be coded more than once: its progress only moves forward.
  double reached = 0.0;
  const ProgressCallback forward = [&reached, &progress](double p)
  {
    reached = std::max(reached, p);
    if (progress)
    {
      progress(reached);
    }
  };
  const std::int64_t frames = block.NumberOfFrames();
  const auto spent = [&](RateOutcome r, double residual)
  {
    if (Budget)
    {
      Budget->Spend(frames, spread, r.Errors.SquaredError, residual);
    }
    return r;
  };
  const bool shares = block.NumberOfPoints == KeyWith->Directions->Columns.rows();
  if (shares && Key && sameCells)
  {
    EncoderOptions shared = Options;
    shared.SharedCoefficients = EarlierCoefficients{ Key, static_cast<std::uint32_t>(Files.size() - KeyIndex) };
    shared.Prediction = CoefficientPrediction::None; // no coefficients to predict
    shared.SmallerPrediction = false;
    const double residual = Budget ? residualOf(Key->Coefficients) : 0.0;
    // The window's own share first, then all that the later windows'
    // residuals leave; below its residual no bits meet a target.
    std::vector<RateTarget> tries{ Target };
    if (Budget)
    {
      tries = { targetOf(Budget->Allowed(frames, residual)), targetOf(Budget->MostAllowed(residual)) };
      if (!(Budget->MostAllowed(residual) > residual))
      {
        tries.clear();
      }
    }
    for (const RateTarget& t : tries)
    {
      RateOutcome r = EncodeToTarget(block, shared, t, forward);
      if (r.Met)
      {
        r.Prediction = Options.Prediction; // the mesh's, for the windows after it
        return spent(std::move(r), residual);
      }
    }
  }
  if (!shares || Key)
  {
    return spent(EncodeToTarget(block, Options, targetOf(Budget ? Budget->OnItsOwn(spread) : 0.0), forward), 0.0);
  }
  Options.KeyCoefficients = KeyWith;
  RateOutcome r = EncodeToTarget(block, Options, Target, forward);
  Options.KeyCoefficients.reset();
  if (!r.Met)
  {
    // The directions cannot meet the target on the key's own window: none shares them.
    KeyWith.reset();
    Budget.reset();
    return EncodeToTarget(block, Options, Target, forward);
  }
  // The coefficients as a reader decodes them, for the windows after it.
  CompressedSequence decoded = CompressedSequence::FromBytes(r.File.File);
  const bool coded = std::any_of(decoded.Chunks.begin(), decoded.Chunks.end(),
    [](const ChunkSummary& c) { return c.Type == chunk::PcaGeometry; });
  if (coded && decoded.Geometry.Clusters.size() == 1)
  {
    Key = std::make_shared<const PcaGeometry>(std::move(decoded.Geometry.Clusters.front()));
    KeyIndex = Files.size();
  }
  if (!Budget)
  {
    return r;
  }
  if (!Key)
  {
    return spent(std::move(r), 0.0);
  }
  // The key's coefficients serve every window: coded at bits of their own
  // when the model says fewer than its window's make a smaller file.
  double residual = residualOf(Key->Coefficients);
  const Eigen::MatrixXd columns = KeyWith->Directions->Columns.leftCols(Key->Coefficients.cols());
  const int coefficientBits =
    Budget->KeyCoefficientBits(columns, r.QuantizationBits, frames, r.Errors.SquaredError - residual);
  if (columns.cols() > 0 && coefficientBits < r.QuantizationBits)
  {
    KeyColumns own = *KeyWith;
    own.Fewest = columns.cols();
    own.CoefficientBits = coefficientBits;
    Options.KeyCoefficients = own;
    // The coefficients as the key codes them at those bits, as a reader decodes them.
    const double coarserResidual = residualOf(QuantizedCoefficients(columns, coefficientBits));
    RateOutcome coarser = EncodeToTarget(block, Options, targetOf(Budget->Allowed(frames, coarserResidual)), forward);
    Options.KeyCoefficients.reset();
    if (coarser.Met)
    {
      r = std::move(coarser);
      residual = coarserResidual;
      Key = std::make_shared<const PcaGeometry>(
        std::move(CompressedSequence::FromBytes(r.File.File).Geometry.Clusters.front()));
    }
  }
  Budget->KeyCoded(EstimatedResidualOff(*KeyWith->Directions, Key->Coefficients));
  return spent(std::move(r), residual);
}

RateOutcome BlockStreamEncoder::Finish()
{
  if (Files.empty())
  {
    throw InputError("the sequence has no block");
  }
  RateOutcome total = std::move(Total);
  total.File.File = Files.size() == 1 ? std::move(Files.front()) : JoinBlockFiles(Files);
  total.Errors = CombineErrors(Errors);
  total.VertexFrames = VertexFramesAdded;
  Files.clear();
  Errors.clear();
  return total;
}

void AddPartOutcome(RateOutcome& total, const RateOutcome& part, const std::string& label)
{
  AddPartOutcome(total, total.File, part, part.File, label);
}

void AddPartOutcome(RateChoice& totalRate, EncodedFile& totalFile, const RateChoice& partRate,
  const EncodedFile& partFile, const std::string& label)
{
  totalFile.Components += partFile.Components;
  totalFile.CorrectedVertices += partFile.CorrectedVertices;
  totalRate.Evaluations += partRate.Evaluations;
  totalRate.Met = totalRate.Met && partRate.Met;
  if (!partRate.Note.empty())
  {
    totalRate.Note += (totalRate.Note.empty() ? "" : "; ") + (label + ": " + partRate.Note);
  }
}

FileFigures FiguresOf(const RateOutcome& outcome)
{
  FileFigures f = SizeFigures(outcome.File.File.size(), outcome.File.GeometryBytes, outcome.VertexFrames);
  f.NumberOfComponents = static_cast<int>(outcome.File.Components);
  f.SelectedEnergyThreshold = outcome.EnergyThreshold;
  f.SelectedQuantizationBits = outcome.QuantizationBits;
  f.CorrectedVertices = outcome.File.CorrectedVertices;
  f.TargetMet = outcome.Met;
  f.Note = outcome.Note;
  return f;
}

} // namespace animgc
