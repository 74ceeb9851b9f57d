#include "animgc/analysis/Clustering.h"

#include "animgc/TrajectoryMatrix.h"
#include "animgc/analysis/Pca.h"
#include "animgc/parallel/Threads.h"

#include <algorithm>
#include <array>
#include <functional>
#include <cmath>
#include <limits>
#include <random>
#include <map>
#include <numeric>
#include <optional>
#include <utility>

namespace animgc
{

namespace
{
/// K-means assigns rows by pieces of this many (a piece's distances to the
/// centres are one small matrix product).
constexpr Eigen::Index KMeansRowsPerPiece = 4096;

/// Each column scaled to [0, 1] (constant columns become 0), as the
/// subtractive clustering's hypercube normalization asks: x = (b - Low) * Scale.
struct ColumnScaling
{
  template <typename Stored>
  explicit ColumnScaling(const Stored& b)
    : ColumnScaling(b.colwise().minCoeff().template cast<double>(), b.colwise().maxCoeff().template cast<double>())
  {
  }
  ColumnScaling(const Eigen::RowVectorXd& low, const Eigen::RowVectorXd& high)
    : Low(low)
    , Scale(low.size())
  {
    const Eigen::RowVectorXd range = high - Low;
    for (Eigen::Index c = 0; c < Low.size(); ++c)
    {
      Scale[c] = range[c] > 0.0 ? 1.0 / range[c] : 0.0;
    }
  }

  Eigen::MatrixXd operator()(const Eigen::MatrixXd& rows) const
  {
    Eigen::MatrixXd scaled;
    Into(rows, scaled);
    return scaled;
  }

  /// Scales rows (any expression, e.g. a block of the matrix, of doubles
  /// or floats) into out, with no temporary copy of them.
  template <typename Rows>
  void Into(const Eigen::MatrixBase<Rows>& rows, Eigen::MatrixXd& out) const
  {
    out = ((rows.template cast<double>().rowwise() - Low).array().rowwise() * Scale.array()).matrix();
  }

  Eigen::RowVectorXd Low, Scale;
};

Eigen::MatrixXd Normalized(const Eigen::MatrixXd& b)
{
  return ColumnScaling(b)(b);
}

/// Points hashed into cubic cells of the first (up to) three coordinates.
class Grid
{
public:
  Grid(const Eigen::MatrixXd& points, double cellSize)
    : Points(points)
    , Dimensions(static_cast<int>(std::min<Eigen::Index>(3, points.cols())))
    , CellSize(cellSize)
  {
    for (Eigen::Index i = 0; i < points.rows(); ++i)
    {
      Cells[Cell(i)].push_back(i);
    }
  }

  /// Calls visit(j, squaredDistance) for every point within radius of point i.
  template <typename Visit>
  void Near(Eigen::Index i, double radius, Visit&& visit) const
  {
    NearPoint(Points.row(i), radius, visit);
  }

  /// The same around any point p.
  template <typename Visit>
  void NearPoint(const Eigen::RowVectorXd& p, double radius, Visit&& visit) const
  {
    const std::array<long long, 3> centre = CellOf(p);
    const long long reach = static_cast<long long>(std::ceil(radius / CellSize));
    const double radius2 = radius * radius;
    std::array<long long, 3> c{};
    const long long lo0 = centre[0] - reach, hi0 = centre[0] + reach;
    const long long lo1 = Dimensions > 1 ? centre[1] - reach : 0, hi1 = Dimensions > 1 ? centre[1] + reach : 0;
    const long long lo2 = Dimensions > 2 ? centre[2] - reach : 0, hi2 = Dimensions > 2 ? centre[2] + reach : 0;
    for (c[0] = lo0; c[0] <= hi0; ++c[0])
    {
      for (c[1] = lo1; c[1] <= hi1; ++c[1])
      {
        for (c[2] = lo2; c[2] <= hi2; ++c[2])
        {
          const auto it = Cells.find(c);
          if (it == Cells.end())
          {
            continue;
          }
          for (Eigen::Index j : it->second)
          {
            const double d2 = (p - Points.row(j)).squaredNorm();
            if (d2 < radius2)
            {
              visit(j, d2);
            }
          }
        }
      }
    }
  }

private:
  std::array<long long, 3> Cell(Eigen::Index i) const { return CellOf(Points.row(i)); }
  std::array<long long, 3> CellOf(const Eigen::RowVectorXd& p) const
  {
    std::array<long long, 3> c{ 0, 0, 0 };
    for (int d = 0; d < Dimensions; ++d)
    {
      c[d] = static_cast<long long>(std::floor(p[d] / CellSize));
    }
    return c;
  }
  const Eigen::MatrixXd& Points;
  int Dimensions;
  double CellSize;
  // Keyed by the exact cell: a hash that merged cells would count points twice.
  std::map<std::array<long long, 3>, std::vector<Eigen::Index>> Cells;
};

std::vector<std::int64_t> SelectCentres(Eigen::VectorXd& potential, int clusters,
  const std::function<void(Eigen::Index, double)>& subtract)
{
  std::vector<std::int64_t> centres;
  for (int k = 0; k < clusters && k < potential.size(); ++k)
  {
    Eigen::Index best = 0;
    potential.maxCoeff(&best); // first maximum: deterministic ties
    centres.push_back(best);
    subtract(best, potential[best]);
  }
  return centres;
}
}

namespace
{
/// The part of the normalized trajectories' spectrum the reduced space uses.
SpectrumNeed ReducedSpectrum(const SubtractiveOptions& o)
{
  return SpectrumNeed{ o.ReducedEnergy, 0 };
}

/// The reduced space's dimensions: those holding ReducedEnergy of the
/// normalized trajectories' energy, at least one.
Eigen::Index ReducedDimensions(const PrincipalTrajectories& pca, const SubtractiveOptions& o)
{
  const Eigen::Index dims =
    o.ReducedEnergy >= 100.0 ? pca.Basis.cols() : ComponentsForEnergy(pca, o.ReducedEnergy);
  return std::max<Eigen::Index>(1, std::min<Eigen::Index>(dims, pca.Basis.cols()));
}

/// Subtractive clustering (eq. 2.9-2.11) on the given rows alone, every
/// row a source and a candidate, in their PCA space (reduced as options
/// say); returns indices into rows. scaling maps them into the unit cube.
/// The rows are scaled in place and freed once projected: the potentials'
/// blocks come after, at the clustering's peak.
std::vector<std::int64_t> CentresOfSample(Eigen::MatrixXd rows, const ColumnScaling& scaling, int clusters,
  const SubtractiveOptions& o, const std::function<void(double)>& progress)
{
  Eigen::MatrixXd& x = rows;
  scaling.Into(x, x); // coefficient-wise: in place is safe
  x.rowwise() -= x.colwise().mean();
  const Eigen::Index maxDims = std::min<Eigen::Index>(o.MaxReducedDimensions, std::min(x.rows(), x.cols()));
  const PrincipalTrajectories pca = ComputePrincipalTrajectories(x, maxDims, ReducedSpectrum(o));
  const Eigen::Index dims = ReducedDimensions(pca, o);
  const Eigen::MatrixXd z = x * pca.Basis.leftCols(dims);
  x.resize(0, 0);
  const double ra2 = 0.25 * o.RadiusA * o.RadiusA; // (r_a / 2)^2
  const double rb = o.RadiusBFactor * o.RadiusA;
  const double rb2 = 0.25 * rb * rb;
  // |z_i - z_s|^2 = |z_i|^2 + |z_s|^2 - 2 z_i.z_s as matrix products, by blocks of rows.
  const Eigen::VectorXd norms = z.rowwise().squaredNorm();
  const auto squaredDistances = [&](Eigen::Index first, Eigen::Index count)
  {
    Eigen::MatrixXd d2 = -2.0 * z.middleRows(first, count) * z.transpose();
    d2.rowwise() += norms.transpose();
    d2.colwise() += norms.segment(first, count);
    d2 = d2.cwiseMax(0.0); // in place: a block is up to 128 x 8,192 doubles
    return d2;
  };
  Eigen::VectorXd potential(z.rows());
  // 8 MB of potentials per thread; a row's values do not depend on its block.
  constexpr Eigen::Index potentialRows = 128;
  ForEachRange(z.rows(), potentialRows,
    [&](Eigen::Index first, Eigen::Index count)
    {
      // The exponentials in one linear (vectorized) pass, in place, then
      // summed source by source: a row-wise sum of the expression would
      // call exp one element at a time.
      Eigen::MatrixXd e = squaredDistances(first, count);
      e = (-e / ra2).array().exp().matrix(); // eq. 2.9
      Eigen::VectorXd sum = e.col(0);
      for (Eigen::Index s = 1; s < e.cols(); ++s)
      {
        sum += e.col(s);
      }
      potential.segment(first, count) = sum;
    },
    progress);
  return SelectCentres(potential, clusters,
    [&](Eigen::Index centre, double peak)
    {
      const Eigen::VectorXd d2 = squaredDistances(centre, 1).row(0).transpose();
      potential -= (peak * (-d2 / rb2).array().exp()).matrix(); // eq. 2.11
      potential[centre] = -std::numeric_limits<double>::infinity();
    });
}
}

namespace
{
/// The columns' scaling to the unit hypercube, over every process's rows.
template <typename Stored>
ColumnScaling ScalingOf(const Stored& trajectories, Communicator* comm)
{
  if (!comm)
  {
    return ColumnScaling(trajectories);
  }
  const Eigen::Index rows = trajectories.rows(), cols = trajectories.cols();
  Eigen::MatrixXd low = Eigen::RowVectorXd::Constant(cols, std::numeric_limits<double>::infinity());
  Eigen::MatrixXd high = -low;
  if (rows > 0)
  {
    low = trajectories.colwise().minCoeff().template cast<double>();
    high = trajectories.colwise().maxCoeff().template cast<double>();
  }
  comm->Minimum(low.data(), static_cast<std::size_t>(cols));
  comm->Maximum(high.data(), static_cast<std::size_t>(cols));
  return ColumnScaling(low.row(0), high.row(0));
}

/// Eq. 2.9-2.11 on evenly spaced vertices alone, each both a source and a
/// candidate centre: a cost that does not grow with the sequence (the same
/// rows, and so the same centres, on every process).
template <typename Stored>
std::vector<std::int64_t> SampledCentres(const Stored& trajectories, Eigen::Index total, const ColumnScaling& scaling,
  int clusters, const SubtractiveOptions& o, const std::function<void(double)>& progress, const RowShare* share)
{
  const Eigen::Index stride = (total + o.PotentialSources - 1) / std::max<Eigen::Index>(1, o.PotentialSources);
  std::vector<std::int64_t> picked;
  for (Eigen::Index i = 0; i < total; i += stride)
  {
    picked.push_back(i);
  }
  Eigen::MatrixXd sample;
  if (share)
  {
    sample = WholeRows(trajectories, *share, picked);
  }
  else
  {
    sample.resize(static_cast<Eigen::Index>(picked.size()), trajectories.cols());
    GatherRowsInto(trajectories, picked.data(), sample);
  }
  std::vector<std::int64_t> centres = CentresOfSample(std::move(sample), scaling, clusters, o, progress);
  for (std::int64_t& c : centres)
  {
    c = picked[static_cast<std::size_t>(c)];
  }
  return centres;
}

/// The reduced space: the leading principal coordinates of the normalized,
/// centred trajectories (made by blocks of rows, never whole); distances
/// shrink by at most the discarded energy.
template <typename Stored>
Eigen::MatrixXd ReducedCoordinates(const Stored& trajectories, const ColumnScaling& scaling, Eigen::Index total,
  const SubtractiveOptions& o, Communicator* comm)
{
  const Eigen::Index rows = trajectories.rows(), cols = trajectories.cols();
  Eigen::RowVectorXd columnMean;
  if (!comm)
  {
    columnMean = ColumnMeans(trajectories);
  }
  else
  {
    Eigen::MatrixXd sum = trajectories.template cast<double>().colwise().sum();
    SumOver(*comm, sum);
    columnMean = sum.row(0) / static_cast<double>(total);
  }
  const Eigen::RowVectorXd mean = scaling(columnMean);
  const auto source = [&](Eigen::Index first, Eigen::MatrixXd& block)
  {
    scaling.Into(trajectories.middleRows(first, block.rows()), block);
    block.rowwise() -= mean;
  };
  const Eigen::Index maxDims = std::min<Eigen::Index>(o.MaxReducedDimensions, std::min(total, cols));
  PrincipalTrajectories pca;
  if (comm || rows >= cols)
  {
    pca = PrincipalTrajectoriesByBlocks(rows, cols, source, maxDims, comm, ReducedSpectrum(o));
  }
  else
  {
    Eigen::MatrixXd centred(rows, cols);
    source(0, centred);
    pca = ComputePrincipalTrajectories(centred, maxDims, ReducedSpectrum(o));
  }
  const Eigen::Index dims = ReducedDimensions(pca, o);
  Eigen::MatrixXd z(rows, dims);
  Eigen::MatrixXd block;
  const Eigen::Index rowsPerBlock = RowsPerBlock(cols);
  for (Eigen::Index first = 0; first < rows; first += rowsPerBlock)
  {
    block.resize(std::min(rowsPerBlock, rows - first), cols);
    source(first, block);
    z.middleRows(first, block.rows()) = block * pca.Basis.leftCols(dims);
  }
  return z;
}

/// A parallel run's centres: each the largest potential of all processes
/// (ties: the first row, as serially), subtracted around on every process.
std::vector<std::int64_t> CollectiveCentres(Eigen::VectorXd& potential, Eigen::Index total, int clusters,
  const RowShare& share, const std::function<void(const Eigen::RowVectorXd&, double)>& subtractAround,
  const Eigen::MatrixXd& z)
{
  Communicator& comm = *share.Comm;
  const Eigen::Index rows = potential.size();
  std::vector<std::int64_t> centres;
  for (int k = 0; k < clusters && k < total; ++k)
  {
    double best[2] = { -std::numeric_limits<double>::infinity(), 0.0 }; // potential, -row
    for (Eigen::Index i = 0; i < rows; ++i)
    {
      const double row = static_cast<double>(share.Rows[static_cast<std::size_t>(i)]);
      if (potential[i] > best[0] || (potential[i] == best[0] && -row > best[1]))
      {
        best[0] = potential[i];
        best[1] = -row;
      }
    }
    ByteWriter mine;
    mine.F64(best[0]);
    mine.F64(best[1]);
    double chosen[2] = { -std::numeric_limits<double>::infinity(), 0.0 };
    for (const Bytes& part : comm.AllGather(mine.Data))
    {
      ByteReader r(part.data(), part.size(), "a process's largest potential");
      const double value = r.F64(), row = r.F64();
      if (value > chosen[0] || (value == chosen[0] && row > chosen[1]))
      {
        chosen[0] = value;
        chosen[1] = row;
      }
    }
    const std::int64_t centre = static_cast<std::int64_t>(-chosen[1]);
    centres.push_back(centre);
    subtractAround(WholeRows(z, share, { centre }).row(0), chosen[0]);
    for (Eigen::Index i = 0; i < rows; ++i)
    {
      if (share.Rows[static_cast<std::size_t>(i)] == centre)
      {
        potential[i] = -std::numeric_limits<double>::infinity();
      }
    }
  }
  return centres;
}
}

template <typename Stored>
std::vector<std::int64_t> SubtractiveCentres(const Stored& trajectories, int clusters,
  const SubtractiveOptions& o, const std::function<void(double)>& progress, const RowShare* share)
{
  Communicator* comm = share ? share->Comm : nullptr;
  const Eigen::Index total = share ? static_cast<Eigen::Index>(share->TotalRows) : trajectories.rows();
  const ColumnScaling scaling = ScalingOf(trajectories, comm);
  if (total > o.ExactPotentialLimit)
  {
    return SampledCentres(trajectories, total, scaling, clusters, o, progress, share);
  }
  const Eigen::MatrixXd z = ReducedCoordinates(trajectories, scaling, total, o, comm);

  const double ra2 = 0.25 * o.RadiusA * o.RadiusA; // (r_a / 2)^2
  const double rb = o.RadiusBFactor * o.RadiusA;
  const double rb2 = 0.25 * rb * rb;
  const double cutoffA = std::sqrt(o.Truncation * ra2);
  const double cutoffB = std::sqrt(o.Truncation * rb2);
  const Grid grid(z, cutoffA);
  Eigen::VectorXd potential = Eigen::VectorXd::Zero(z.rows());
  // Every point is a source: a process needs all of them.
  Eigen::MatrixXd all;
  if (comm)
  {
    std::vector<std::int64_t> everyRow(static_cast<std::size_t>(total));
    std::iota(everyRow.begin(), everyRow.end(), std::int64_t(0));
    all = WholeRows(z, *share, everyRow);
  }
  const Grid sources(comm ? all : z, cutoffA);
  ForEachRange(z.rows(), 256,
    [&](Eigen::Index first, Eigen::Index count)
    {
      for (Eigen::Index i = first; i < first + count; ++i)
      {
        sources.NearPoint(z.row(i), cutoffA, [&](Eigen::Index, double d2) { potential[i] += std::exp(-d2 / ra2); }); // eq. 2.9
      }
    },
    progress);
  const auto subtractAround = [&](const Eigen::RowVectorXd& centre, double peak)
  { grid.NearPoint(centre, cutoffB, [&](Eigen::Index j, double d2) { potential[j] -= peak * std::exp(-d2 / rb2); }); };
  if (!comm)
  {
    return SelectCentres(potential, clusters,
      [&](Eigen::Index centre, double peak)
      {
        subtractAround(z.row(centre), peak);
        potential[centre] = -std::numeric_limits<double>::infinity();
      });
  }
  return CollectiveCentres(potential, total, clusters, *share, subtractAround, z);
}

std::vector<std::int64_t> SubtractiveCentresLiteral(
  const Eigen::MatrixXd& trajectories, int clusters, const SubtractiveOptions& o)
{
  const Eigen::MatrixXd x = Normalized(trajectories);
  const double ra2 = 0.25 * o.RadiusA * o.RadiusA;
  const double rb = o.RadiusBFactor * o.RadiusA;
  const double rb2 = 0.25 * rb * rb;
  Eigen::VectorXd potential = Eigen::VectorXd::Zero(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i)
  {
    for (Eigen::Index j = 0; j < x.rows(); ++j)
    {
      potential[i] += std::exp(-(x.row(i) - x.row(j)).squaredNorm() / ra2);
    }
  }
  return SelectCentres(potential, clusters,
    [&](Eigen::Index centre, double peak)
    {
      for (Eigen::Index j = 0; j < x.rows(); ++j)
      {
        potential[j] -= peak * std::exp(-(x.row(j) - x.row(centre)).squaredNorm() / rb2); // eq. 2.11
      }
      potential[centre] = -std::numeric_limits<double>::infinity();
    });
}

namespace
{
/// The products t.c of the rows first .. first + count of b with every
/// centre, column by column of b (vectorized axpys, four columns of b per
/// pass over a product, added in column order): a matrix product would
/// pack the block, a copy of b per pass, for k = 5 columns.
template <typename Stored>
Eigen::MatrixXd CentreProducts(const Stored& b, Eigen::Index first, Eigen::Index count,
  const Eigen::MatrixXd& centres)
{
  Eigen::MatrixXd cross = Eigen::MatrixXd::Zero(count, centres.rows());
  const auto column = [&](Eigen::Index c) { return b.col(c).segment(first, count).template cast<double>(); };
  Eigen::Index c = 0;
  for (; c + 4 <= b.cols(); c += 4)
  {
    for (Eigen::Index j = 0; j < centres.rows(); ++j)
    {
      cross.col(j) = (((cross.col(j) + centres(j, c) * column(c)) + centres(j, c + 1) * column(c + 1)) +
                       centres(j, c + 2) * column(c + 2)) +
        centres(j, c + 3) * column(c + 3);
    }
  }
  for (; c < b.cols(); ++c)
  {
    for (Eigen::Index j = 0; j < centres.rows(); ++j)
    {
      cross.col(j) += centres(j, c) * column(c);
    }
  }
  return cross;
}

/// Columns summed together by AddRowsByLabel: independent chains of
/// additions for the processor to overlap.
constexpr Eigen::Index SumColumns = 8;

/// sums(label of i, c) += b(i, c) for the columns first .. first + count
/// (at most SumColumns), rows in order. The running sums of the current
/// label stay in registers while the label repeats, as it does along a
/// mesh: the same additions in the same order as one at a time.
template <typename Stored>
void AddRowsByLabel(const Stored& b, const std::vector<int>& labels, Eigen::Index first, Eigen::Index count,
  Eigen::MatrixXd& sums)
{
  double running[SumColumns] = {};
  int current = -1;
  const auto flush = [&]()
  {
    for (Eigen::Index t = 0; t < count && current >= 0; ++t)
    {
      sums(current, first + t) = running[t];
    }
  };
  for (Eigen::Index i = 0; i < b.rows(); ++i)
  {
    if (labels[static_cast<std::size_t>(i)] != current)
    {
      flush();
      current = labels[static_cast<std::size_t>(i)];
      for (Eigen::Index t = 0; t < count; ++t)
      {
        running[t] = sums(current, first + t);
      }
    }
    for (Eigen::Index t = 0; t < count; ++t)
    {
      running[t] += b(i, first + t);
    }
  }
  flush();
}
}

template <typename Stored>
LabelMeans MeansByLabel(const Stored& b, const std::vector<int>& labels, Eigen::Index k, const RowShare* share)
{
  // Each column summed down the rows (the matrix is column-major).
  LabelMeans out;
  out.Means = Eigen::MatrixXd::Zero(k, b.cols());
  out.Counts.assign(static_cast<std::size_t>(k), 0);
  for (Eigen::Index i = 0; i < b.rows(); ++i)
  {
    ++out.Counts[labels[i]];
  }
  ForEachRange(b.cols(), SumColumns,
    [&](Eigen::Index first, Eigen::Index count) { AddRowsByLabel(b, labels, first, count, out.Means); });
  if (share)
  {
    SumOver(*share->Comm, out.Means);
    std::vector<double> all(out.Counts.begin(), out.Counts.end());
    share->Comm->Sum(all.data(), all.size());
    std::copy(all.begin(), all.end(), out.Counts.begin());
  }
  for (Eigen::Index j = 0; j < k; ++j)
  {
    if (out.Counts[j] > 0)
    {
      out.Means.row(j) /= static_cast<double>(out.Counts[j]);
    }
  }
  return out;
}

template LabelMeans MeansByLabel(const Eigen::MatrixXd&, const std::vector<int>&, Eigen::Index, const RowShare*);
template LabelMeans MeansByLabel(const Eigen::MatrixXf&, const std::vector<int>&, Eigen::Index, const RowShare*);

template <typename Stored>
KMeansResult KMeans(const Stored& b, const Eigen::MatrixXd& initialCentres, int maxIterations, const RowShare* share,
  std::int64_t settledMoves)
{
  Communicator* comm = share ? share->Comm : nullptr;
  KMeansResult r;
  const Eigen::Index k = initialCentres.rows();
  r.Centres = initialCentres;
  r.Labels.assign(static_cast<std::size_t>(b.rows()), -1);
  const Eigen::VectorXd rowNorms = b.template cast<double>().rowwise().squaredNorm();
  std::vector<double> distances(static_cast<std::size_t>(b.rows()));
  std::vector<char> moved(static_cast<std::size_t>(b.rows()));
  for (r.Iterations = 0; r.Iterations < maxIterations; ++r.Iterations)
  {
    // |t - c|^2 = |t|^2 - 2 t.c + |c|^2, for all pairs of a block of rows at once (eq. 2.16).
    const Eigen::VectorXd centreNorms = r.Centres.rowwise().squaredNorm();
    ForEachRange(b.rows(), KMeansRowsPerPiece,
      [&](Eigen::Index first, Eigen::Index count)
      {
        const Eigen::MatrixXd cross = CentreProducts(b, first, count, r.Centres);
        for (Eigen::Index i = first; i < first + count; ++i)
        {
          int best = 0;
          double bestDistance = std::numeric_limits<double>::infinity();
          for (Eigen::Index j = 0; j < k; ++j)
          {
            const double d = rowNorms[i] - 2.0 * cross(i - first, j) + centreNorms[j];
            if (d < bestDistance)
            {
              bestDistance = d;
              best = static_cast<int>(j);
            }
          }
          distances[static_cast<std::size_t>(i)] = std::max(bestDistance, 0.0);
          moved[static_cast<std::size_t>(i)] = r.Labels[i] != best;
          r.Labels[i] = best; // eq. 2.17
        }
      });
    // Summed in row order whatever the threads.
    double objective = 0.0;
    double movedRows = 0.0;
    for (std::size_t i = 0; i < distances.size(); ++i)
    {
      objective += distances[i];
      movedRows += moved[i];
    }
    if (comm)
    {
      double sums[2] = { objective, movedRows };
      comm->Sum(sums, 2);
      objective = sums[0];
      movedRows = sums[1];
    }
    r.Objective.push_back(objective);
    if (movedRows <= static_cast<double>(settledMoves))
    {
      break;
    }
    // eq. 2.19: centres become the means of their clusters.
    const LabelMeans means = MeansByLabel(b, r.Labels, k, share);
    for (Eigen::Index j = 0; j < k; ++j)
    {
      if (means.Counts[j] > 0)
      {
        r.Centres.row(j) = means.Means.row(j);
      }
    }
  }
  return r;
}

template std::vector<std::int64_t> SubtractiveCentres(const Eigen::MatrixXd&, int, const SubtractiveOptions&,
  const std::function<void(double)>&, const RowShare*);
template std::vector<std::int64_t> SubtractiveCentres(const Eigen::MatrixXf&, int, const SubtractiveOptions&,
  const std::function<void(double)>&, const RowShare*);
template KMeansResult KMeans(const Eigen::MatrixXd&, const Eigen::MatrixXd&, int, const RowShare*, std::int64_t);
template KMeansResult KMeans(const Eigen::MatrixXf&, const Eigen::MatrixXd&, int, const RowShare*, std::int64_t);

std::vector<std::int64_t> RandomCentres(std::int64_t numberOfPoints, int clusters, std::uint64_t seed)
{
  // mt19937_64's sequence is fixed by the standard; the modulo keeps the
  // choice independent of the library's distribution implementations.
  std::mt19937_64 rng(seed);
  std::vector<std::int64_t> chosen;
  while (static_cast<int>(chosen.size()) < std::min<std::int64_t>(clusters, numberOfPoints))
  {
    const auto candidate = static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(numberOfPoints));
    if (std::find(chosen.begin(), chosen.end(), candidate) == chosen.end())
    {
      chosen.push_back(candidate);
    }
  }
  return chosen;
}

} // namespace animgc
