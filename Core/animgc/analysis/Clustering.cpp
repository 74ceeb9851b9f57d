#include "animgc/analysis/Clustering.h"

#include "animgc/analysis/Pca.h"

#include <algorithm>
#include <array>
#include <functional>
#include <cmath>
#include <limits>
#include <random>
#include <map>
#include <numeric>
#include <optional>

namespace animgc
{

namespace
{
/// Each column scaled to [0, 1] (constant columns become 0), as the
/// subtractive clustering's hypercube normalization asks: x = (b - Low) * Scale.
struct ColumnScaling
{
  explicit ColumnScaling(const Eigen::MatrixXd& b)
    : ColumnScaling(b.colwise().minCoeff(), b.colwise().maxCoeff())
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

  /// Scales rows (any expression, e.g. a block of the matrix) into out,
  /// with no temporary copy of them.
  template <typename Rows>
  void Into(const Eigen::MatrixBase<Rows>& rows, Eigen::MatrixXd& out) const
  {
    out = ((rows.rowwise() - Low).array().rowwise() * Scale.array()).matrix();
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

std::vector<std::int64_t> SubtractiveCentres(const Eigen::MatrixXd& trajectories, int clusters,
  const SubtractiveOptions& o, const std::function<void(double)>& progress, const RowShare* share)
{
  Communicator* comm = share ? share->Comm : nullptr;
  const Eigen::Index rows = trajectories.rows(), cols = trajectories.cols();
  const Eigen::Index total = share ? static_cast<Eigen::Index>(share->TotalRows) : rows;
  // The index in the whole matrix of local row i.
  const auto whole = [&](Eigen::Index i) { return share ? share->Rows[static_cast<std::size_t>(i)] : std::int64_t(i); };
  // Reduced space: the leading principal coordinates of the normalized
  // trajectories; distances shrink by at most the discarded energy. The
  // normalized, centred matrix is made by blocks of rows, never whole.
  std::optional<ColumnScaling> scaling;
  Eigen::RowVectorXd columnMean;
  if (!comm)
  {
    scaling.emplace(trajectories);
    columnMean = trajectories.colwise().mean();
  }
  else
  {
    Eigen::MatrixXd low = Eigen::RowVectorXd::Constant(cols, std::numeric_limits<double>::infinity());
    Eigen::MatrixXd high = -low;
    if (rows > 0)
    {
      low = trajectories.colwise().minCoeff();
      high = trajectories.colwise().maxCoeff();
    }
    comm->Minimum(low.data(), static_cast<std::size_t>(cols));
    comm->Maximum(high.data(), static_cast<std::size_t>(cols));
    scaling.emplace(low.row(0), high.row(0));
    Eigen::MatrixXd sum = trajectories.colwise().sum();
    SumOver(*comm, sum);
    columnMean = sum.row(0) / static_cast<double>(total);
  }
  const Eigen::RowVectorXd mean = (*scaling)(columnMean);
  const auto source = [&](Eigen::Index first, Eigen::MatrixXd& block)
  {
    scaling->Into(trajectories.middleRows(first, block.rows()), block);
    block.rowwise() -= mean;
  };
  const Eigen::Index maxDims = std::min<Eigen::Index>(o.MaxReducedDimensions, std::min(total, cols));
  PrincipalTrajectories pca;
  if (comm || rows >= cols)
  {
    pca = PrincipalTrajectoriesByBlocks(rows, cols, source, maxDims, comm);
  }
  else
  {
    Eigen::MatrixXd centred(rows, cols);
    source(0, centred);
    pca = ComputePrincipalTrajectories(centred, maxDims);
  }
  Eigen::Index dims = o.ReducedEnergy >= 100.0 ? pca.Basis.cols() : ComponentsForEnergy(pca.Eigenvalues, o.ReducedEnergy);
  dims = std::max<Eigen::Index>(1, std::min<Eigen::Index>(dims, pca.Basis.cols()));
  Eigen::MatrixXd z(rows, dims);
  Eigen::MatrixXd block;
  const Eigen::Index rowsPerBlock = RowsPerBlock(cols);
  for (Eigen::Index first = 0; first < rows; first += rowsPerBlock)
  {
    block.resize(std::min(rowsPerBlock, rows - first), cols);
    source(first, block);
    z.middleRows(first, block.rows()) = block * pca.Basis.leftCols(dims);
  }
  // With a share: the chosen rows' reduced coordinates, on every process.
  const auto wholeRows = [&](const std::vector<std::int64_t>& wanted) { return WholeRows(z, *share, wanted); };

  const double ra2 = 0.25 * o.RadiusA * o.RadiusA; // (r_a / 2)^2
  const double rb = o.RadiusBFactor * o.RadiusA;
  const double rb2 = 0.25 * rb * rb;
  const double cutoffA = std::sqrt(o.Truncation * ra2);
  const double cutoffB = std::sqrt(o.Truncation * rb2);
  const Grid grid(z, cutoffA);
  Eigen::VectorXd potential = Eigen::VectorXd::Zero(z.rows());
  if (total <= o.ExactPotentialLimit)
  {
    // Every point is a source: a process needs all of them.
    Eigen::MatrixXd all;
    if (comm)
    {
      std::vector<std::int64_t> everyRow(static_cast<std::size_t>(total));
      std::iota(everyRow.begin(), everyRow.end(), std::int64_t(0));
      all = wholeRows(everyRow);
    }
    const Grid sources(comm ? all : z, cutoffA);
    for (Eigen::Index i = 0; i < z.rows(); ++i)
    {
      sources.NearPoint(z.row(i), cutoffA, [&](Eigen::Index, double d2) { potential[i] += std::exp(-d2 / ra2); }); // eq. 2.9
    }
  }
  else
  {
    // Eq. 2.9 over evenly spaced sources, by blocks of rows:
    // |z_i - z_s|^2 = |z_i|^2 + |z_s|^2 - 2 z_i.z_s as one matrix product.
    const Eigen::Index sources = std::max<Eigen::Index>(1, o.PotentialSources);
    const Eigen::Index stride = (total + sources - 1) / sources;
    std::vector<std::int64_t> picked;
    for (Eigen::Index i = 0; i < total; i += stride)
    {
      picked.push_back(i);
    }
    Eigen::MatrixXd source(static_cast<Eigen::Index>(picked.size()), z.cols());
    if (comm)
    {
      source = wholeRows(picked);
    }
    else
    {
      for (std::size_t s = 0; s < picked.size(); ++s)
      {
        source.row(static_cast<Eigen::Index>(s)) = z.row(picked[s]);
      }
    }
    const Eigen::RowVectorXd sourceNorms = source.rowwise().squaredNorm().transpose();
    const double weight = static_cast<double>(total) / static_cast<double>(picked.size());
    constexpr Eigen::Index BlockRows = 1024;
    for (Eigen::Index first = 0; first < z.rows(); first += BlockRows)
    {
      const Eigen::Index rows = std::min(BlockRows, z.rows() - first);
      Eigen::MatrixXd d2 = -2.0 * z.middleRows(first, rows) * source.transpose();
      d2.rowwise() += sourceNorms;
      d2.colwise() += z.middleRows(first, rows).rowwise().squaredNorm();
      // The exponentials in one linear (vectorized) pass, then summed source
      // by source: a row-wise sum of the expression would call exp one
      // element at a time.
      d2 = (-d2.cwiseMax(0.0) / ra2).array().exp().matrix();
      Eigen::VectorXd sum = d2.col(0);
      for (Eigen::Index s = 1; s < d2.cols(); ++s)
      {
        sum += d2.col(s);
      }
      potential.segment(first, rows) = weight * sum;
      if (progress && (first / BlockRows) % 64 == 0)
      {
        progress(static_cast<double>(first + rows) / static_cast<double>(z.rows()));
      }
    }
  }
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
  // The largest potential of all processes (ties: the first row, as
  // serially), its point subtracted around on every process.
  std::vector<std::int64_t> centres;
  for (int k = 0; k < clusters && k < total; ++k)
  {
    double best[2] = { -std::numeric_limits<double>::infinity(), 0.0 }; // potential, -row
    for (Eigen::Index i = 0; i < rows; ++i)
    {
      const double row = static_cast<double>(whole(i));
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
    for (const Bytes& part : comm->AllGather(mine.Data))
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
    subtractAround(wholeRows({ centre }).row(0), chosen[0]);
    for (Eigen::Index i = 0; i < rows; ++i)
    {
      if (whole(i) == centre)
      {
        potential[i] = -std::numeric_limits<double>::infinity();
      }
    }
  }
  return centres;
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

KMeansResult KMeans(const Eigen::MatrixXd& b, const Eigen::MatrixXd& initialCentres, int maxIterations, const RowShare* share)
{
  Communicator* comm = share ? share->Comm : nullptr;
  KMeansResult r;
  const Eigen::Index k = initialCentres.rows();
  r.Centres = initialCentres;
  r.Labels.assign(static_cast<std::size_t>(b.rows()), -1);
  const Eigen::VectorXd rowNorms = b.rowwise().squaredNorm();
  for (r.Iterations = 0; r.Iterations < maxIterations; ++r.Iterations)
  {
    // |t - c|^2 = |t|^2 - 2 t.c + |c|^2, for all pairs at once (eq. 2.16).
    const Eigen::MatrixXd cross = b * r.Centres.transpose();
    const Eigen::VectorXd centreNorms = r.Centres.rowwise().squaredNorm();
    bool changed = false;
    double objective = 0.0;
    for (Eigen::Index i = 0; i < b.rows(); ++i)
    {
      int best = 0;
      double bestDistance = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < k; ++j)
      {
        const double d = rowNorms[i] - 2.0 * cross(i, j) + centreNorms[j];
        if (d < bestDistance)
        {
          bestDistance = d;
          best = static_cast<int>(j);
        }
      }
      objective += std::max(bestDistance, 0.0);
      if (r.Labels[i] != best)
      {
        r.Labels[i] = best; // eq. 2.17
        changed = true;
      }
    }
    if (comm)
    {
      double flags[2] = { objective, changed ? 1.0 : 0.0 };
      comm->Sum(flags, 2);
      objective = flags[0];
      changed = flags[1] > 0.0;
    }
    r.Objective.push_back(objective);
    if (!changed)
    {
      break;
    }
    // eq. 2.19: centres become the means of their clusters.
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(k, b.cols());
    std::vector<std::int64_t> counts(static_cast<std::size_t>(k), 0);
    for (Eigen::Index i = 0; i < b.rows(); ++i)
    {
      sums.row(r.Labels[i]) += b.row(i);
      ++counts[r.Labels[i]];
    }
    if (comm)
    {
      SumOver(*comm, sums);
      std::vector<double> all(counts.begin(), counts.end());
      comm->Sum(all.data(), all.size());
      std::copy(all.begin(), all.end(), counts.begin());
    }
    for (Eigen::Index j = 0; j < k; ++j)
    {
      if (counts[j] > 0)
      {
        r.Centres.row(j) = sums.row(j) / static_cast<double>(counts[j]);
      }
    }
  }
  return r;
}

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
