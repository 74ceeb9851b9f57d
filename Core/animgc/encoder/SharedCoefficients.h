// Windows sharing the first window's coefficients (issue 32; DECISIONS
// "Windows sharing the first block's coefficients"): a first pass over the
// windows sketches the whole sequence's per-point directions; in the
// second, BlockStreamEncoder::ShareCoefficients codes them once, as the
// first window's coefficients, and every later window of the same mesh
// codes only its mean and eigen-trajectories against them (GPCS).
#pragma once

#include "animgc/Sequence.h"
#include "animgc/analysis/FrequentDirections.h"
#include "animgc/encoder/RateControl.h"
#include "animgc/methods/EncoderOptions.h"

#include <cstdint>
#include <memory>
#include <optional>

namespace animgc
{

/// The first pass: the windows in the order the second pass gives them.
class CoefficientSketch
{
public:
  /// The directions resolved (L: the sketch holds 2L columns of N_v
  /// doubles, 2 KiB a point at 128): at 64 the cow's windows needed more
  /// columns than one block keeps, or fell back to their own (BENCHMARKS
  /// "Windows sharing the first window's coefficients").
  static constexpr Eigen::Index DefaultDirections = 128;
  explicit CoefficientSketch(Eigen::Index directions = DefaultDirections);
  /// A window of the sequence: its columns centred frame by frame.
  void Add(const Sequence& window);
  /// The whole sequence's directions, or null when its windows cannot
  /// share coefficients (their points or cells change, no point moves) or
  /// there is one window only (nothing to share).
  std::shared_ptr<const SequenceDirections> Directions() const;

private:
  Eigen::Index Resolved;
  std::optional<FrequentDirections> Sketch;
  std::int64_t Points = -1;
  std::uint64_t Cells = 0; // CellsDigest of the first window's
  bool OneMesh = true;
  int Windows = 0;
};

/// Whether windows coded with these options towards this target can share
/// the first one's coefficients: PCA with a KG target or none (a bit-rate
/// target or MaxVertexError codes each window on its own).
bool CanShareCoefficients(const EncoderOptions& options, const RateTarget& target);

/// Of the truncation and the quantization, the share of a KG target's
/// squared error the key block's directions may leave (the rest is for
/// quantization). 0.3 and 0.7 made larger files of three of the four
/// animations (BENCHMARKS "Windows sharing the first window's coefficients").
constexpr double TruncationShareOfTarget = 0.5;

/// The fewest leading directions whose estimate of the whole sequence's
/// residual is within TruncationShareOfTarget of target's KG error (all
/// of them when none is; 0 without a KG target).
Eigen::Index FewestColumnsFor(const SequenceDirections& directions, const RateTarget& target);

} // namespace animgc
