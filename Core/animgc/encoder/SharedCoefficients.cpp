#include "animgc/encoder/SharedCoefficients.h"

#include "animgc/Errors.h"
#include "animgc/TrajectoryMatrix.h"

#include <algorithm>
#include <cmath>

namespace animgc
{

CoefficientSketch::CoefficientSketch(Eigen::Index directions)
  : Resolved(directions)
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
  window.Trajectories.Visit([&](const auto& b)
    { Sketch->Append(b.template cast<double>().rowwise() - ColumnMeans(b)); });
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
  return d;
}

bool CanShareCoefficients(const EncoderOptions& options, const RateTarget& target)
{
  return options.Codec == Method::PCA && target.BitsPerVertexFrame == 0.0 && target.MaxVertexError == 0.0;
}

Eigen::Index FewestColumnsFor(const SequenceDirections& directions, const RateTarget& target)
{
  if (target.KGError <= 0.0)
  {
    return 0;
  }
  const double share = TruncationShareOfTarget * std::pow(target.KGError / 100.0, 2);
  const double allowed = share * directions.SequenceEnergy;
  // Each direction holds at least its sketched energy and at most the
  // sketch's shrinks more: the residual of c of them is estimated by its
  // lower end (the upper end, SequenceEnergy minus the sketched energies,
  // asked for 91 columns of the cow where one block keeps 57).
  double left = directions.SequenceEnergy;
  Eigen::Index c = 0;
  while (c < directions.Energies.size() && left - static_cast<double>(c) * directions.ShrunkEnergy > allowed)
  {
    left -= directions.Energies[c++];
  }
  return c;
}

} // namespace animgc
