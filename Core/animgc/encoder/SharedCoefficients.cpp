#include "animgc/encoder/SharedCoefficients.h"

#include "animgc/Errors.h"
#include "animgc/TrajectoryMatrix.h"
#include "animgc/methods/PcaCodec.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace animgc
{

CoefficientSketch::CoefficientSketch(Eigen::Index directions, double budgetBytes)
  : Resolved(directions)
  , BudgetBytes(budgetBytes)
{
  if (directions < 1)
  {
    throw InputError("a coefficient sketch needs at least one direction");
  }
}

void CoefficientSketch::Add(const Sequence& window)
{
  if (!OneMesh)
  {
    return;
  }
  const std::uint64_t cells = CellsDigest(window.Cells);
  if (Points < 0)
  {
    Points = window.NumberOfPoints;
    Cells = cells;
    if (Points > 0)
    {
      Resolved = DirectionsWithin(Resolved, Points, BudgetBytes);
      Sketch.emplace(Points, Resolved);
    }
  }
  else if (window.NumberOfPoints != Points || cells != Cells)
  {
    OneMesh = false;
    Sketch.reset();
    return;
  }
  if (!Sketch)
  {
    return;
  }
  ++Windows;
  Frames += window.NumberOfFrames();
  window.Trajectories.Visit([&](const auto& b)
    { Sketch->Append(b.template cast<double>().rowwise() - ColumnMeans(b)); });
}

Eigen::Index CoefficientSketch::DirectionsWithin(Eigen::Index directions, std::int64_t points, double budgetBytes)
{
  if (!(budgetBytes > 0.0) || points < 1)
  {
    return directions;
  }
  const double bytesPerDirection = DoublesPerPointAndDirection * sizeof(double) * static_cast<double>(points);
  const double fits = std::floor(ShareOfBudget * budgetBytes / bytesPerDirection);
  return std::max<Eigen::Index>(1, std::min<double>(static_cast<double>(directions), fits));
}

std::shared_ptr<const SequenceDirections> CoefficientSketch::Directions() const
{
  if (!OneMesh || !Sketch || Sketch->AppendedEnergy() == 0.0 || Windows < 2)
  {
    return nullptr;
  }
  FrequentDirections::Directions leading = Sketch->Leading();
  // The L it resolves; those after them are what its shrinks left.
  const Eigen::Index kept = std::min(Resolved, leading.SquaredValues.size());
  auto d = std::make_shared<SequenceDirections>();
  d->Columns = leading.Vectors.leftCols(kept);
  d->Energies = leading.SquaredValues.head(kept);
  d->Columns *= d->Energies.cwiseSqrt().asDiagonal();
  d->SequenceEnergy = Sketch->AppendedEnergy();
  d->ShrunkEnergy = Sketch->LostEnergyBound();
  d->Frames = Frames;
  return d;
}

bool CanShareCoefficients(const EncoderOptions& options, const RateTarget& target)
{
  return options.Codec == Method::PCA && target.BitsPerVertexFrame == 0.0 && target.MaxVertexError == 0.0;
}

double EstimatedResidual(const SequenceDirections& directions, Eigen::Index columns)
{
  // Each direction holds at least its sketched energy and at most the
  // sketch's shrinks more: the lower end (the upper end, SequenceEnergy
  // minus the sketched energies, asked for 91 columns of the cow where one
  // block keeps 57).
  columns = std::min(columns, directions.Energies.size());
  const double left = directions.SequenceEnergy - directions.Energies.head(columns).sum();
  return std::max(0.0, left - static_cast<double>(columns) * directions.ShrunkEnergy);
}

double EstimatedResidualOff(const SequenceDirections& directions, const Eigen::MatrixXd& coefficients)
{
  // Off the sketched directions, what they hold beyond the coefficients' span; the rest of the energy is outside both.
  const double outside = directions.SequenceEnergy - directions.Columns.squaredNorm();
  const double left = outside + ResidualOffCoefficients(directions.Columns, coefficients);
  return std::max(0.0, left - static_cast<double>(coefficients.cols()) * directions.ShrunkEnergy);
}

Eigen::Index FewestColumnsFor(const SequenceDirections& directions, const RateTarget& target)
{
  if (target.KGError <= 0.0)
  {
    return 0;
  }
  const double allowed = TruncationShareOfTarget * std::pow(target.KGError / 100.0, 2) * directions.SequenceEnergy;
  Eigen::Index c = 0;
  while (c < directions.Energies.size() && EstimatedResidual(directions, c) > allowed)
  {
    ++c;
  }
  return c;
}

SharedErrorBudget::SharedErrorBudget(
  std::shared_ptr<const SequenceDirections> directions, double kgPercent, Eigen::Index columns)
  : Directions(std::move(directions))
  , Total(std::pow(kgPercent / 100.0, 2) * Directions->SequenceEnergy)
  , Estimated(EstimatedResidual(*Directions, columns))
{
}

int SharedErrorBudget::KeyCoefficientBits(
  const Eigen::MatrixXd& columns, int bits, std::int64_t frames, double quantization) const
{
  const double points = static_cast<double>(columns.rows());
  const double sequenceFrames = static_cast<double>(Directions->Frames);
  // Every frame's mean and eigen-trajectories quantized as the key window's are.
  const double quantizationAtBits = std::max(quantization, 0.0) * sequenceFrames / static_cast<double>(frames);
  int best = bits;
  double cheapest = std::numeric_limits<double>::infinity();
  for (int coefficientBits = bits; coefficientBits >= MinimumQuantizationBits; --coefficientBits)
  {
    const double left = Total - Spent - EstimatedResidualOff(*Directions, QuantizedCoefficients(columns, coefficientBits));
    if (!(left > 0.0))
    {
      break;
    }
    const double finer = quantizationAtBits > 0.0 ? std::ceil(std::log(quantizationAtBits / left) / std::log(4.0)) : 0.0;
    const double basisBits = std::max<double>(MinimumQuantizationBits, bits + finer);
    if (basisBits > MaximumQuantizationBits)
    {
      break;
    }
    // Per component: the key's coefficients, and every frame's eigen-trajectory values.
    const double cost = points * coefficientBits + 3.0 * sequenceFrames * basisBits;
    if (!(cost < cheapest))
    {
      break; // each projection costs N_v L c: stop at the model's first minimum
    }
    cheapest = cost;
    best = coefficientBits;
  }
  return best;
}

void SharedErrorBudget::KeyCoded(double sequenceResidual)
{
  Estimated = sequenceResidual;
}

double SharedErrorBudget::MostAllowed(double residual) const
{
  const double later = std::max(0.0, Estimated - ResidualSpent - residual);
  return Total - Spent - later;
}

double SharedErrorBudget::Allowed(std::int64_t frames, double residual) const
{
  const double most = MostAllowed(residual);
  const std::int64_t left = Directions->Frames - FramesSpent;
  if (frames >= left || most <= residual)
  {
    return most;
  }
  return residual + (most - residual) * static_cast<double>(frames) / static_cast<double>(left);
}

bool SharedErrorBudget::Feasible() const
{
  return Estimated <= TruncationShareOfTarget * Total;
}

double SharedErrorBudget::OnItsOwn(double spread) const
{
  const double left = Directions->SequenceEnergy - SpreadSpent;
  return left > spread ? (Total - Spent) * spread / left : Total - Spent;
}

void SharedErrorBudget::Spend(std::int64_t frames, double spread, double squaredError, double residual)
{
  FramesSpent += frames;
  SpreadSpent += spread;
  Spent += squaredError;
  ResidualSpent += residual;
}

} // namespace animgc
