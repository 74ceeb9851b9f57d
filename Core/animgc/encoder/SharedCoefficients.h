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
  /// Doubles per point and direction at the sketch's peak (Directions():
  /// its 2L columns, their 2L leading vectors, the L handed on).
  static constexpr double DoublesPerPointAndDirection = 5.0;
  /// Of a writer's memory budget, the share the sketch may take (the
  /// windows of the second pass hold the L directions besides theirs).
  static constexpr double ShareOfBudget = 0.25;
  /// budgetBytes > 0: fewer directions when the first window's points
  /// would make the sketch take more than ShareOfBudget of it.
  explicit CoefficientSketch(Eigen::Index directions = DefaultDirections, double budgetBytes = 0.0);
  /// The directions a sketch of this many points resolves within budgetBytes (at least 1).
  static Eigen::Index DirectionsWithin(Eigen::Index directions, std::int64_t points, double budgetBytes);
  /// A window of the sequence: its columns centred frame by frame.
  void Add(const Sequence& window);
  /// The whole sequence's directions, or null when its windows cannot
  /// share coefficients (their points or cells change, no point moves) or
  /// there is one window only (nothing to share).
  std::shared_ptr<const SequenceDirections> Directions() const;

private:
  Eigen::Index Resolved;
  double BudgetBytes = 0.0;
  std::optional<FrequentDirections> Sketch;
  std::int64_t Points = -1;
  std::uint64_t Cells = 0; // CellsDigest of the first window's
  bool OneMesh = true;
  int Windows = 0;
  std::int64_t Frames = 0;
};

/// Whether windows coded with these options towards this target can share
/// the first one's coefficients: PCA with a KG target or none (a bit-rate
/// target or MaxVertexError codes each window on its own).
bool CanShareCoefficients(const EncoderOptions& options, const RateTarget& target);

/// Of the truncation and the quantization, the share of a KG target's
/// squared error the key block's directions may leave (the rest is for
/// quantization). With SharedErrorBudget's split, 0.5 and 0.6 made larger
/// files (DECISIONS "Windows sharing the first block's coefficients").
constexpr double TruncationShareOfTarget = 0.7;

/// The residual of the whole sequence off its leading `columns`
/// directions, estimated from the sketch (the lower end of what it can be).
double EstimatedResidual(const SequenceDirections& directions, Eigen::Index columns);

/// The residual of the whole sequence off these coefficients (a key's
/// decoded ones), estimated from the sketch as EstimatedResidual is.
double EstimatedResidualOff(const SequenceDirections& directions, const Eigen::MatrixXd& coefficients);

/// The fewest leading directions whose estimate of the whole sequence's
/// residual is within TruncationShareOfTarget of target's KG error (all
/// of them when none is; 0 without a KG target).
Eigen::Index FewestColumnsFor(const SequenceDirections& directions, const RateTarget& target);

/// A KG target's squared error split over the windows that share a key's
/// coefficients, as they come. Each window may leave its residual off the
/// shared coefficients (ResidualOffCoefficients), which no bits lower, and
/// its frames' share of what is left for quantization once the later
/// windows' residuals (estimated from the sketch, corrected by those
/// measured) are set aside: the quantization error spread evenly over the
/// frames, not the total, so that a window the coefficients fit well does
/// not spend what one they fit less well needs (DECISIONS).
class SharedErrorBudget
{
public:
  /// columns: how many of the directions the key codes.
  SharedErrorBudget(std::shared_ptr<const SequenceDirections> directions, double kgPercent, Eigen::Index columns);
  /// The bits of a key's coefficients (the leading columns of the
  /// directions) that make the smallest file by a model: a key window of
  /// frames frames coded at bits left quantization error of its mean and
  /// eigen-trajectories; each coefficient bit fewer leaves more residual
  /// over the sequence (EstimatedResidualOff), which every window's
  /// eigen-trajectories then pay for with finer bits, a quarter of the
  /// error a bit. bits when no fewer are worth it; fewer are tried until
  /// the model's cost rises.
  int KeyCoefficientBits(const Eigen::MatrixXd& columns, int bits, std::int64_t frames, double quantization) const;
  /// The key was coded: the sequence's residual off its decoded coefficients.
  void KeyCoded(double sequenceResidual);
  /// The squared error the next window, of frames frames and this residual, may leave.
  double Allowed(std::int64_t frames, double residual) const;
  /// The most it may leave: all but the later windows' residuals.
  double MostAllowed(double residual) const;
  /// Whether the key's directions leave the quantization its share: their
  /// estimated residual is within TruncationShareOfTarget of the target.
  bool Feasible() const;
  /// The squared error a window of this spread coded on its own (not
  /// sharing) may leave: its spread's share of what is left.
  double OnItsOwn(double spread) const;
  /// The next window was coded with this error and residual.
  void Spend(std::int64_t frames, double spread, double squaredError, double residual);

private:
  std::shared_ptr<const SequenceDirections> Directions;
  double Total = 0.0;     // the whole sequence's allowed squared error
  double Estimated = 0.0; // EstimatedResidual of the key's columns, then EstimatedResidualOff its decoded ones
  double Spent = 0.0;
  double SpreadSpent = 0.0;
  double ResidualSpent = 0.0;
  std::int64_t FramesSpent = 0;
};

} // namespace animgc
