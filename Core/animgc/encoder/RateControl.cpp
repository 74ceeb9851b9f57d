#include "animgc/encoder/RateControl.h"

#include "animgc/Errors.h"
#include "animgc/Figures.h"
#include "animgc/format/FileReader.h"
#include "animgc/metrics/KGError.h"
#include "animgc/encoder/TrackedObjectEncoder.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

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

/// Trials by bits and quality, each made once; with keep, qualities that
/// keep the same components share a trial.
class Evaluator
{
public:
  Evaluator(const RateTrialFunction& trial, const std::function<std::vector<std::int64_t>(double)>& keep)
    : Trial(trial)
    , Keep(keep)
  {
  }

  const RateTrial& At(double quality, int bits)
  {
    const double energy = EnergyFor(quality);
    std::vector<std::int64_t> kept;
    if (Keep)
    {
      kept = Keep(energy);
    }
    auto key = kept.empty() ? std::make_tuple(bits, quality, kept) : std::make_tuple(bits, 0.0, kept);
    auto it = Cache.find(key);
    if (it != Cache.end())
    {
      return it->second;
    }
    ++Count;
    return Cache.emplace(std::move(key), Trial(energy, bits)).first->second;
  }
  int Count = 0;

private:
  const RateTrialFunction& Trial;
  const std::function<std::vector<std::int64_t>(double)>& Keep;
  std::map<std::tuple<int, double, std::vector<std::int64_t>>, RateTrial> Cache;
};

const std::vector<int>& CoarseBits()
{
  static const std::vector<int> bits{ 8, 10, 12, 14, 16 };
  return bits;
}
}

RateChoice SearchRate(const RateTarget& target, int initialBits, const RateTrialFunction& trial,
  const ProgressCallback& progress, const std::function<std::vector<std::int64_t>(double energy)>& keep)
{
  Evaluator evaluate(trial, keep);
  RateChoice out;
  double bestQuality = 0.0;
  int bestBits = initialBits;
  bool found = false;

  // For one bit count, the quality that best meets the target, by bisection
  // (bpvf grows and KG falls with the quality).
  auto search = [&](int bits) -> std::pair<bool, double>
  {
    double lo = MinQuality, hi = MaxQuality;
    if (target.BitsPerVertexFrame > 0.0)
    {
      if (evaluate.At(lo, bits).BitsPerVertexFrame > target.BitsPerVertexFrame)
      {
        return { false, lo };
      }
      if (evaluate.At(hi, bits).BitsPerVertexFrame <= target.BitsPerVertexFrame)
      {
        return { true, hi };
      }
      for (int step = 0; step < BisectionSteps; ++step)
      {
        const double mid = 0.5 * (lo + hi);
        (evaluate.At(mid, bits).BitsPerVertexFrame <= target.BitsPerVertexFrame ? lo : hi) = mid;
      }
      return { true, lo };
    }
    if (evaluate.At(hi, bits).KGError > target.KGError)
    {
      return { false, hi };
    }
    if (evaluate.At(lo, bits).KGError <= target.KGError)
    {
      return { true, lo };
    }
    for (int step = 0; step < BisectionSteps; ++step)
    {
      const double mid = 0.5 * (lo + hi);
      (evaluate.At(mid, bits).KGError <= target.KGError ? hi : lo) = mid;
    }
    return { true, hi };
  };
  // Better: smaller KG at a size target, smaller file at an error target.
  auto better = [&](const RateTrial& a, const RateTrial& b)
  {
    return target.BitsPerVertexFrame > 0.0 ? a.KGError < b.KGError : a.FileBytes < b.FileBytes;
  };
  auto consider = [&](int bits)
  {
    if (bits < 2 || bits > 24)
    {
      return;
    }
    const auto [ok, quality] = search(bits);
    if (ok && (!found || better(evaluate.At(quality, bits), evaluate.At(bestQuality, bestBits))))
    {
      found = true;
      bestQuality = quality;
      bestBits = bits;
    }
  };

  const auto& coarse = CoarseBits();
  for (std::size_t k = 0; k < coarse.size(); ++k)
  {
    consider(coarse[k]);
    if (progress)
    {
      progress(static_cast<double>(k + 1) / static_cast<double>(coarse.size()));
    }
  }
  const int around = bestBits;
  consider(around - 1);
  consider(around + 1);
  // At the highest quality with the most bits tried, a size target may
  // still have room: more bits, up to 24.
  for (int bits = CoarseBits().back() + 2; target.BitsPerVertexFrame > 0.0 && found && bits <= 24 &&
       bestQuality >= MaxQuality && bestBits >= bits - 2;
       bits += 2)
  {
    consider(bits);
  }
  if (!found)
  {
    // Nothing meets the target: report the closest file.
    const bool size = target.BitsPerVertexFrame > 0.0;
    bestBits = size ? CoarseBits().front() : CoarseBits().back();
    bestQuality = size ? MinQuality : MaxQuality;
    const RateTrial& closest = evaluate.At(bestQuality, bestBits);
    out.Met = false;
    out.Note = size ? "the smallest file has " + std::to_string(closest.BitsPerVertexFrame) +
        " bpvf (connectivity and arrays included), above the target"
                    : "the best file reaches KG " + std::to_string(closest.KGError) + " %, above the target";
  }
  const RateTrial& chosen = evaluate.At(bestQuality, bestBits);
  if (target.BitsPerVertexFrame > 0.0 && out.Met && chosen.BitsPerVertexFrame < 0.97 * target.BitsPerVertexFrame)
  {
    out.Note = "the best file within the target has " + std::to_string(chosen.BitsPerVertexFrame) +
      " bpvf: more than 3 % below it (the highest quality is reached)";
  }
  out.EnergyThreshold = EnergyFor(bestQuality);
  out.QuantizationBits = bestBits;
  out.Evaluations = evaluate.Count;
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
  if (searched)
  {
    analysed.Clustered.KeptEnergy = EnergyFor(MaxQuality);
    analysed.Clustered.KeptComponents = 0;
  }
  const SequenceEncoder encoder(sequence, analysed, [&](double p) { if (progress) progress(0.3 * p); });
  const ErrorSummary spreads = SpreadsOf(sequence.Trajectories);
  RateOutcome out;
  if (searched)
  {
    const RateTrialFunction trial = [&](double energy, int bits)
    {
      const EncodedFile file = encoder.Encode({ energy, 0, bits });
      // Measured on what a reader decodes, not on the encoder's bookkeeping,
      // frame by frame (no second trajectory matrix); only the figures are
      // kept: the chosen file is encoded again at the end.
      const CompressedSequence decoded = CompressedSequence::FromBytes(file.File);
      RateTrial t;
      t.FileBytes = file.File.size();
      t.BitsPerVertexFrame = BitsPerVertexFrame(t.FileBytes, sequence.NumberOfPoints, sequence.NumberOfFrames());
      t.KGError = SummarizeErrorsByFrames(sequence.Trajectories, spreads, FramesOf(decoded)).KGError;
      return t;
    };
    static_cast<RateChoice&>(out) = SearchRate(
      target, options.Rate.QuantizationBits, trial, [&](double p) { if (progress) progress(0.3 + 0.5 * p); },
      [&encoder](double energy) { return encoder.ComponentsAt({ energy, 0, MinimumQuantizationBits }); });
  }
  else
  {
    out.EnergyThreshold = options.Rate.EnergyThreshold;
    out.QuantizationBits = options.Rate.QuantizationBits;
  }

  const Rate rate{ out.EnergyThreshold, searched ? 0 : options.Rate.Components, out.QuantizationBits };
  out.File = encoder.Encode(rate);
  if (target.MaxVertexError > 0.0)
  {
    const CompressedSequence decoded = CompressedSequence::FromBytes(out.File.File);
    const VertexCorrections corrections = ComputeCorrections(sequence.Trajectories, decoded.UncorrectedTrajectories(),
      target.MaxVertexError, sequence.PointType == ScalarType::Float);
    out.File = encoder.Encode(rate, &corrections);
  }
  const CompressedSequence final = CompressedSequence::FromBytes(out.File.File);
  out.Errors = SummarizeErrorsByFrames(sequence.Trajectories, spreads, FramesOf(final));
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
  RateOutcome total;
  std::vector<Bytes> files;
  std::vector<ErrorSummary> errors;
  double done = 0.0, largest = -1.0;
  for (std::size_t i = 0; i < blocks.size(); ++i)
  {
    const Sequence& block = blocks[i];
    const double share = static_cast<double>(block.NumberOfPoints) * static_cast<double>(block.NumberOfFrames());
    RateOutcome r;
    if (block.NumberOfPoints == 0)
    {
      r.File = SequenceEncoder(block, options).Encode(options.Rate);
    }
    else
    {
      r = EncodeToTarget(block, options, target, [&](double p)
        { if (progress) progress((done + p * share) / vertexFrames); });
    }
    done += share;
    if (share > largest)
    {
      largest = share;
      total.EnergyThreshold = r.EnergyThreshold;
      total.QuantizationBits = r.QuantizationBits;
    }
    total.File.GeometryBytes += r.File.GeometryBytes;
    total.File.CorrectionBytes += r.File.CorrectionBytes;
    AddPartOutcome(total, r, "block " + std::to_string(i));
    errors.push_back(r.Errors);
    files.push_back(std::move(r.File.File));
  }
  total.File.File = JoinBlockFiles(files);
  total.Errors = CombineErrors(errors);
  total.VertexFrames = VertexFrames(blocks);
  return total;
}

void AddPartOutcome(RateOutcome& total, const RateOutcome& part, const std::string& label)
{
  total.File.Components += part.File.Components;
  total.File.CorrectedVertices += part.File.CorrectedVertices;
  total.Evaluations += part.Evaluations;
  total.Met = total.Met && part.Met;
  if (!part.Note.empty())
  {
    total.Note += (total.Note.empty() ? "" : "; ") + (label + ": " + part.Note);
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
