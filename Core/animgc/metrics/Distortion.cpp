#include "animgc/metrics/Distortion.h"

#include "animgc/encoder/DistributedEncoder.h"
#include "animgc/Errors.h"
#include "animgc/metrics/KGError.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cstring>
#include <cmath>
#include <limits>
#include <numeric>

namespace animgc
{

namespace
{
constexpr double Pi = 3.14159265358979323846;

/// num / den with the limits the metrics intend: 0 / 0 = 0, x / 0 = inf.
double Ratio(double numerator, double denominator)
{
  if (numerator == 0.0)
  {
    return 0.0;
  }
  return denominator == 0.0 ? std::numeric_limits<double>::infinity() : numerator / denominator;
}

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

Points Frame(const Eigen::MatrixXd& b, Eigen::Index f)
{
  return b.middleCols(3 * f, 3);
}

Eigen::VectorXd EdgeLengths(const MeshGraph& g, const Points& p)
{
  Eigen::VectorXd el(g.NumberOfEdges());
  for (std::int64_t k = 0; k < g.NumberOfEdges(); ++k)
  {
    el[k] = (p.row(g.Edges[k][0]) - p.row(g.Edges[k][1])).norm();
  }
  return el;
}

/// Local roughness r_i (eq. 5.25-5.27): |Gaussian curvature - its
/// cotangent-weighted neighbour average|.
Eigen::VectorXd Roughness(const MeshGraph& g, const Points& p)
{
  const Eigen::Index nv = p.rows();
  Eigen::VectorXd angleSum = Eigen::VectorXd::Zero(nv);
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(g.NumberOfEdges());
  for (std::size_t t = 0; t < g.Triangles.size(); ++t)
  {
    const auto& tri = g.Triangles[t];
    for (int corner = 0; corner < 3; ++corner)
    {
      const std::int64_t i = tri[corner];
      const Eigen::RowVector3d u = p.row(tri[(corner + 1) % 3]) - p.row(i);
      const Eigen::RowVector3d v = p.row(tri[(corner + 2) % 3]) - p.row(i);
      const double cross = u.cross(v).norm();
      const double dot = u.dot(v);
      angleSum[i] += std::atan2(cross, dot);
      // Degenerate corners (zero area) give no cotangent weight.
      if (cross > 1e-12 * u.norm() * v.norm())
      {
        weight[g.TriangleEdges[t][corner]] += 0.5 * dot / cross;
      }
    }
  }
  const Eigen::VectorXd curvature = (2.0 * Pi - angleSum.array()).abs();
  Eigen::VectorXd weightedSum = Eigen::VectorXd::Zero(nv);
  Eigen::VectorXd weightTotal = Eigen::VectorXd::Zero(nv);
  for (std::int64_t k = 0; k < g.NumberOfEdges(); ++k)
  {
    const std::int64_t a = g.Edges[k][0], b = g.Edges[k][1];
    weightedSum[a] += weight[k] * curvature[b];
    weightedSum[b] += weight[k] * curvature[a];
    weightTotal[a] += weight[k];
    weightTotal[b] += weight[k];
  }
  Eigen::VectorXd r(nv);
  for (Eigen::Index i = 0; i < nv; ++i)
  {
    r[i] = weightTotal[i] != 0.0 ? std::abs(curvature[i] - weightedSum[i] / weightTotal[i]) : 0.0;
  }
  return r;
}

double Minkowski(const Eigen::VectorXd& values, double power)
{
  if (values.size() == 0)
  {
    return 0.0;
  }
  return std::pow(values.array().abs().pow(power).mean(), 1.0 / power);
}

double Angle(const Eigen::RowVector3d& a, const Eigen::RowVector3d& b)
{
  const double cross = a.cross(b).norm();
  return cross == 0.0 && a.dot(b) >= 0.0 ? 0.0 : std::atan2(cross, a.dot(b));
}
}

double DirectedHausdorff(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to)
{
  if (from.rows() == 0 || to.rows() == 0)
  {
    return 0.0;
  }
  const Eigen::RowVector3d lo = to.colwise().minCoeff();
  const Eigen::RowVector3d span = to.colwise().maxCoeff() - lo;
  const double largest = span.maxCoeff();
  if (!(largest > 0.0))
  {
    // All target points coincide.
    return (from.rowwise() - to.row(0)).rowwise().norm().maxCoeff();
  }
  // About one target point per cell; flat directions get at least a thin slab.
  const Eigen::Array3d extent = span.array().max(1e-3 * largest).transpose();
  const double cell = std::cbrt(extent.prod() / static_cast<double>(to.rows()));
  const Eigen::Array3i dims = (extent / cell).ceil().cast<int>().max(1);
  auto index = [&](const Eigen::RowVector3d& p)
  {
    Eigen::Array3i c;
    for (int k = 0; k < 3; ++k)
    {
      c[k] = std::clamp(static_cast<int>(std::floor((p[k] - lo[k]) / cell)), 0, dims[k] - 1);
    }
    return c;
  };
  auto flat = [&](int x, int y, int z) { return (static_cast<std::size_t>(z) * dims[1] + y) * dims[0] + x; };
  std::vector<std::vector<Eigen::Index>> buckets(static_cast<std::size_t>(dims.prod()));
  for (Eigen::Index j = 0; j < to.rows(); ++j)
  {
    const Eigen::Array3i c = index(to.row(j));
    buckets[flat(c[0], c[1], c[2])].push_back(j);
  }
  double worst = 0.0;
  for (Eigen::Index i = 0; i < from.rows(); ++i)
  {
    const Eigen::RowVector3d p = from.row(i);
    const Eigen::Array3i c = index(p);
    double best2 = std::numeric_limits<double>::infinity();
    // Shells of cells around p's (clamped) cell: shell r holds no point
    // closer than (r - 1) cells, wherever p lies in its cell or outside.
    for (int r = 0; r <= dims.maxCoeff(); ++r)
    {
      if (r > 0 && std::sqrt(best2) <= (r - 1) * cell)
      {
        break;
      }
      const int z0 = std::max(0, c[2] - r), z1 = std::min(dims[2] - 1, c[2] + r);
      const int y0 = std::max(0, c[1] - r), y1 = std::min(dims[1] - 1, c[1] + r);
      const int x0 = std::max(0, c[0] - r), x1 = std::min(dims[0] - 1, c[0] + r);
      for (int z = z0; z <= z1; ++z)
      {
        for (int y = y0; y <= y1; ++y)
        {
          const bool face = std::abs(z - c[2]) == r || std::abs(y - c[1]) == r;
          // Inside the shell only its two x ends are on it.
          for (int x = x0; x <= x1; x += (face || x1 == x0) ? 1 : std::max(1, x1 - x0))
          {
            if (!face && std::abs(x - c[0]) != r)
            {
              continue;
            }
            for (Eigen::Index j : buckets[flat(x, y, z)])
            {
              best2 = std::min(best2, (to.row(j) - p).squaredNorm());
            }
          }
        }
      }
    }
    worst = std::max(worst, std::sqrt(best2));
  }
  return worst;
}

double PointSetDiameter(const Eigen::MatrixXd& points)
{
  const Eigen::Index n = points.rows();
  if (n < 2)
  {
    return 0.0;
  }
  const Eigen::RowVector3d centre = 0.5 * (points.colwise().minCoeff() + points.colwise().maxCoeff());
  std::vector<std::pair<double, Eigen::Index>> radius(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
  {
    radius[i] = { (points.row(i) - centre).norm(), i };
  }
  std::sort(radius.begin(), radius.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  // A lower bound from a few farthest-point hops, then exact search among the
  // pairs that could beat it: |p - q| <= |p - c| + |q - c|.
  double best = 0.0;
  Eigen::Index from = radius.front().second;
  for (int hop = 0; hop < 4; ++hop)
  {
    Eigen::Index far = from;
    double distance = 0.0;
    for (Eigen::Index j = 0; j < n; ++j)
    {
      const double d = (points.row(j) - points.row(from)).norm();
      if (d > distance)
      {
        distance = d;
        far = j;
      }
    }
    best = std::max(best, distance);
    from = far;
  }
  for (std::size_t a = 0; a < radius.size(); ++a)
  {
    if (radius[a].first + radius.front().first < best)
    {
      break;
    }
    for (std::size_t b = a + 1; b < radius.size(); ++b)
    {
      if (radius[a].first + radius[b].first < best)
      {
        break;
      }
      best = std::max(best, (points.row(radius[a].second) - points.row(radius[b].second)).norm());
    }
  }
  return best;
}

namespace
{
/// The similarity of eq. 5.44-5.53 from the moments of the point pairs:
/// the means, the variance of `from` and the cross-covariance (eq. 5.48).
Similarity SimilarityFromMoments(const Eigen::RowVector3d& muFrom, const Eigen::RowVector3d& muTo,
  double varianceFrom, const Eigen::Matrix3d& covariance)
{
  Similarity s;
  if (!(varianceFrom > 0.0))
  {
    s.Translation = (muTo - muFrom).transpose();
    return s;
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d sign = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0)
  {
    sign[2] = -1.0; // eq. 5.50
  }
  s.Rotation = svd.matrixU() * sign.asDiagonal() * svd.matrixV().transpose();  // eq. 5.52
  s.Scale = svd.singularValues().dot(sign) / varianceFrom;                     // eq. 5.51
  s.Translation = muTo.transpose() - s.Scale * s.Rotation * muFrom.transpose(); // eq. 5.53
  return s;
}

/// Sums over the vertices and edges this process counts, added over the
/// processes: in a serial run all of them; in a parallel one the owned
/// vertices and the edges whose endpoint of smaller global id is owned.
class Pool
{
public:
  Pool(const MeshGraph& g, Eigen::Index nv, const DistortionPiece* piece)
    : Comm(piece ? piece->Comm : nullptr)
  {
    double counts[2] = { static_cast<double>(nv), static_cast<double>(g.NumberOfEdges()) };
    if (piece)
    {
      if (static_cast<Eigen::Index>(piece->Owned.size()) != nv ||
        static_cast<Eigen::Index>(piece->GlobalIds.size()) != nv)
      {
        throw InputError("the piece's owned flags or global ids do not match its points");
      }
      VertexMask = piece->Owned;
      EdgeMask.resize(static_cast<std::size_t>(g.NumberOfEdges()));
      for (std::int64_t k = 0; k < g.NumberOfEdges(); ++k)
      {
        const std::int64_t a = g.Edges[k][0], b = g.Edges[k][1];
        EdgeMask[static_cast<std::size_t>(k)] = VertexMask[static_cast<std::size_t>(
          piece->GlobalIds[static_cast<std::size_t>(a)] < piece->GlobalIds[static_cast<std::size_t>(b)] ? a : b)];
      }
      counts[0] = static_cast<double>(std::count(VertexMask.begin(), VertexMask.end(), 1));
      counts[1] = static_cast<double>(std::count(EdgeMask.begin(), EdgeMask.end(), 1));
      Sum(counts, 2);
    }
    Vertices = counts[0];
    Edges = counts[1];
  }
  bool Vertex(Eigen::Index i) const { return VertexMask.empty() || VertexMask[static_cast<std::size_t>(i)]; }
  bool Edge(std::int64_t k) const { return EdgeMask.empty() || EdgeMask[static_cast<std::size_t>(k)]; }
  bool Parallel() const { return Comm != nullptr; }
  const std::vector<std::uint8_t>& VertexFlags() const { return VertexMask; }
  void Sum(double* v, std::size_t n)
  {
    if (Comm)
    {
      Comm->Sum(v, n);
    }
  }
  void Sum(Eigen::VectorXd& v) { Sum(v.data(), static_cast<std::size_t>(v.size())); }
  void Maximum(double* v, std::size_t n)
  {
    if (Comm)
    {
      Comm->Maximum(v, n);
    }
  }
  /// Sum over the counted vertices of column c of m.
  double SumOfColumn(const Eigen::MatrixXd& m, Eigen::Index c) const
  {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < m.rows(); ++i)
    {
      sum += Vertex(i) ? m(i, c) : 0.0;
    }
    return sum;
  }
  /// Sum over the counted vertices of |values|^power.
  double SumOfPowers(const Eigen::VectorXd& values, double power) const
  {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < values.size(); ++i)
    {
      sum += Vertex(i) ? std::pow(std::abs(values[i]), power) : 0.0;
    }
    return sum;
  }
  /// The counted rows of m.
  Eigen::MatrixXd CountedRows(const Eigen::MatrixXd& m) const
  {
    if (VertexMask.empty())
    {
      return m;
    }
    Eigen::MatrixXd rows(std::count(VertexMask.begin(), VertexMask.end(), 1), m.cols());
    Eigen::Index k = 0;
    for (Eigen::Index i = 0; i < m.rows(); ++i)
    {
      if (Vertex(i))
      {
        rows.row(k++) = m.row(i);
      }
    }
    return rows;
  }

  Communicator* Comm;
  double Vertices = 0.0;
  double Edges = 0.0;

private:
  std::vector<std::uint8_t> VertexMask;
  std::vector<std::uint8_t> EdgeMask;
};

/// FitSimilarity over the counted vertices of all processes.
Similarity PooledSimilarity(const Points& from, const Points& to, Pool& pool)
{
  double sums[6] = {};
  for (Eigen::Index i = 0; i < from.rows(); ++i)
  {
    if (pool.Vertex(i))
    {
      for (int k = 0; k < 3; ++k)
      {
        sums[k] += from(i, k);
        sums[3 + k] += to(i, k);
      }
    }
  }
  pool.Sum(sums, 6);
  const double n = pool.Vertices;
  const Eigen::RowVector3d muFrom(sums[0] / n, sums[1] / n, sums[2] / n);
  const Eigen::RowVector3d muTo(sums[3] / n, sums[4] / n, sums[5] / n);
  double moments[10] = {}; // the variance of from, then the covariance
  for (Eigen::Index i = 0; i < from.rows(); ++i)
  {
    if (pool.Vertex(i))
    {
      const Eigen::RowVector3d x = from.row(i) - muFrom;
      const Eigen::RowVector3d y = to.row(i) - muTo;
      moments[0] += x.squaredNorm();
      Eigen::Map<Eigen::Matrix3d>(moments + 1) += y.transpose() * x;
    }
  }
  pool.Sum(moments, 10);
  return SimilarityFromMoments(muFrom, muTo, moments[0] / n, Eigen::Map<Eigen::Matrix3d>(moments + 1) / n);
}

double PooledBoundingBoxDiagonal(const Eigen::MatrixXd& b, Pool& pool)
{
  double extremes[6]; // -lo, hi: both maxima
  std::fill_n(extremes, 6, -std::numeric_limits<double>::infinity());
  for (Eigen::Index c = 0; c < b.cols(); ++c)
  {
    for (Eigen::Index i = 0; i < b.rows(); ++i)
    {
      extremes[c % 3] = std::max(extremes[c % 3], -b(i, c));
      extremes[3 + c % 3] = std::max(extremes[3 + c % 3], b(i, c));
    }
  }
  pool.Maximum(extremes, 6);
  return Eigen::Vector3d(extremes[3] + extremes[0], extremes[4] + extremes[1], extremes[5] + extremes[2]).norm();
}

/// KG and the other summaries of Metrics over the counted vertices of all processes.
ErrorSummary PooledErrors(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed, Pool& pool)
{
  return pool.Parallel() ? SummarizeErrors(original, reconstructed, pool.VertexFlags(), *pool.Comm)
                         : SummarizeErrors(original, reconstructed);
}

/// PointSetDiameter of the counted rows of all processes (gathered: exact).
double PooledDiameter(const Points& p, Pool& pool)
{
  const Eigen::MatrixXd mine = pool.CountedRows(p);
  if (!pool.Parallel())
  {
    return PointSetDiameter(mine);
  }
  using RowMajorPoints = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const RowMajorPoints rows = mine;
  ByteWriter w;
  w.Raw(rows.data(), sizeof(double) * static_cast<std::size_t>(rows.size()));
  std::vector<double> all; // copied out of the bytes, not read through them: no aliasing
  for (const Bytes& part : pool.Comm->AllGather(w.Data))
  {
    const std::size_t at = all.size();
    all.resize(at + part.size() / sizeof(double));
    std::memcpy(all.data() + at, part.data(), part.size());
  }
  return PointSetDiameter(
    Eigen::Map<const RowMajorPoints>(all.data(), static_cast<Eigen::Index>(all.size() / 3), 3));
}
}

Similarity FitSimilarity(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to)
{
  const Eigen::Index n = from.rows();
  const Eigen::RowVector3d muFrom = from.colwise().mean();
  const Eigen::RowVector3d muTo = to.colwise().mean();
  const Eigen::MatrixXd x = from.rowwise() - muFrom;
  const Eigen::MatrixXd y = to.rowwise() - muTo;
  return SimilarityFromMoments(
    muFrom, muTo, x.squaredNorm() / static_cast<double>(n), y.transpose() * x / static_cast<double>(n));
}

DistortionReport ComputeDistortion(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed,
  const MeshGraph& g, const DistortionOptions& o, const ProgressCallback& progress, const DistortionPiece* piece)
{
  const Eigen::Index nv = original.rows();
  const Eigen::Index nf = original.cols() / 3;
  const std::int64_t ne = g.NumberOfEdges();
  DistortionReport r;
  if (piece && o.ComputeAHD)
  {
    throw InputError("AHD compares whole vertex sets and is not computed in a parallel run");
  }
  // Means over vertices and norms over edges are pooled: local sums of the
  // counted vertices and edges, added over the processes of a parallel run.
  Pool pool(g, nv, piece);
  const double vertices = pool.Vertices;

  // Non-perceptual metrics.
  const ErrorSummary summary = PooledErrors(original, reconstructed, pool);
  r.KGError = summary.KGError;
  r.KGErrorTemporalMean = summary.KGErrorTemporalMean;
  r.MaxError = summary.MaxError;
  r.RMS = summary.RMS;
  const double squaredError = summary.SquaredError;
  double energy = pool.CountedRows(original).squaredNorm();
  pool.Sum(&energy, 1);
  r.MSE = squaredError / (3.0 * vertices * static_cast<double>(nf));          // eq. 5.8
  r.SNR = squaredError == 0.0 ? std::numeric_limits<double>::infinity()            // eq. 5.9
                              : 10.0 * std::log10(energy / squaredError);
  r.VertexError = VertexDistances(original, reconstructed);
  r.FrameRMS.setZero(nf);
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    r.FrameRMS[f] = pool.SumOfPowers(r.VertexError.col(f), 2.0);
  }
  pool.Sum(r.FrameRMS);
  r.FrameRMS = (r.FrameRMS / vertices).cwiseSqrt();
  r.ARMS = r.FrameRMS.mean(); // eq. 5.1

  // Neighbourhoods n_e(i, d) for STED.
  std::vector<std::int64_t> hoodOffsets, hoodEdges;
  g.NeighbourhoodEdges(o.TopologicalDistance, hoodOffsets, hoodEdges);

  r.STEDSpatialField.setZero(nv, nf);
  r.AISTEDSpatialField.setZero(nv, nf);
  r.AISTEDTemporalField.setZero(nv, nf);
  r.FrameSTEDSpatial.setZero(nf);
  r.FrameSpatialEdgeError.setZero(nf);
  r.FrameTemporalEdgeError.setZero(nf);
  r.DMPDRoughnessField.setZero(nv, nf);
  r.DMPDSpeedField.setZero(nv, nf);
  r.DMPDAngleField.setZero(nv, nf);
  r.FrameRoughness.setZero(nf);
  r.FrameSpeed.setZero(nf);
  r.FrameAngle.setZero(nf);

  const double diagonalOriginal = PooledBoundingBoxDiagonal(original, pool);
  const double diagonalReconstructed = PooledBoundingBoxDiagonal(reconstructed, pool);
  Points previousAligned;
  Eigen::VectorXd relative(ne);
  // Per frame: the squared norms behind the edge errors (eq. 5.57, 5.60), pooled after the loop.
  Eigen::VectorXd spatialError = Eigen::VectorXd::Zero(nf), spatialLength = Eigen::VectorXd::Zero(nf);
  Eigen::VectorXd temporalError = Eigen::VectorXd::Zero(nf), temporalLength = Eigen::VectorXd::Zero(nf);
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    const Points p = Frame(original, f);
    const Points q = Frame(reconstructed, f);
    const Eigen::VectorXd el = EdgeLengths(g, p);

    if (o.ComputeSTED)
    {
      // STED spatial (eq. 5.14-5.17): relative edge differences, weighted by
      // the original edge lengths, their deviation over n_e(i, d).
      const Eigen::VectorXd elq = EdgeLengths(g, q);
      for (std::int64_t k = 0; k < ne; ++k)
      {
        relative[k] = el[k] > 0.0 ? std::abs(el[k] - elq[k]) / el[k] : 0.0;
      }
      for (Eigen::Index i = 0; i < nv; ++i)
      {
        double total = 0.0, mean = 0.0;
        for (std::int64_t k = hoodOffsets[i]; k < hoodOffsets[i + 1]; ++k)
        {
          total += el[hoodEdges[k]];
          mean += relative[hoodEdges[k]] * el[hoodEdges[k]];
        }
        double deviation = 0.0;
        if (total > 0.0)
        {
          mean /= total;
          for (std::int64_t k = hoodOffsets[i]; k < hoodOffsets[i + 1]; ++k)
          {
            const double d = relative[hoodEdges[k]] - mean;
            deviation += d * d * el[hoodEdges[k]];
          }
          deviation = std::sqrt(deviation / total);
        }
        r.STEDSpatialField(i, f) = deviation;
      }
      r.FrameSTEDSpatial[f] = pool.SumOfColumn(r.STEDSpatialField, f);

    }
    if (o.ComputeAISTED)
    {
      // AISTED (eq. 5.54-5.60): undo the best similarity transform of the
      // reconstructed frame, then compare unique edges and temporal edges.
      // Identical frames need no alignment (and would pick up SVD rounding).
      Points aligned = q;
      double differs = p != q ? 1.0 : 0.0;
      pool.Maximum(&differs, 1);
      if (differs > 0.0)
      {
        const Similarity sim = PooledSimilarity(p, q, pool);
        if (sim.Scale > 0.0 && std::isfinite(sim.Scale))
        {
          aligned = ((q.rowwise() - sim.Translation.transpose()) * sim.Rotation) / sim.Scale;
        }
      }
      const Eigen::VectorXd ela = EdgeLengths(g, aligned);
      for (std::int64_t k = 0; k < ne; ++k)
      {
        if (pool.Edge(k))
        {
          spatialError[f] += (el[k] - ela[k]) * (el[k] - ela[k]);
          spatialLength[f] += el[k] * el[k];
        }
      }
      for (Eigen::Index i = 0; i < nv; ++i)
      {
        double sum = 0.0;
        int count = 0;
        for (std::int64_t k = g.IncidentOffsets[i]; k < g.IncidentOffsets[i + 1]; ++k)
        {
          const std::int64_t e = g.IncidentEdges[k];
          if (el[e] > 0.0)
          {
            sum += std::abs(el[e] - ela[e]) / el[e];
            ++count;
          }
        }
        r.AISTEDSpatialField(i, f) = count ? sum / count : 0.0;
      }
      if (f > 0)
      {
        const Eigen::VectorXd tel = (p - Frame(original, f - 1)).rowwise().norm();
        const Eigen::VectorXd tela = (aligned - previousAligned).rowwise().norm();
        temporalError[f] = pool.SumOfPowers(tel - tela, 2.0);
        temporalLength[f] = pool.SumOfPowers(tel + tela, 2.0);
        for (Eigen::Index i = 0; i < nv; ++i)
        {
          r.AISTEDTemporalField(i, f) = Ratio(std::abs(tel[i] - tela[i]), tel[i] + tela[i]);
        }
      }
      previousAligned = aligned;
    }

    if (o.ComputeDMPD)
    {
      // DMPD (eq. 5.25-5.37). Motion vectors: forward, backward in the last
      // frame; each sequence normalized by its own bounding-box diagonal.
      const Eigen::VectorXd roughP = Roughness(g, p);
      const Eigen::VectorXd roughQ = Roughness(g, q);
      const Eigen::Index next = f + 1 < nf ? f + 1 : f;
      const Eigen::Index last = f + 1 < nf ? f : std::max<Eigen::Index>(f - 1, 0);
      const Points motionP = (Frame(original, next) - Frame(original, last)) / (diagonalOriginal > 0 ? diagonalOriginal : 1.0);
      const Points motionQ =
        (Frame(reconstructed, next) - Frame(reconstructed, last)) / (diagonalReconstructed > 0 ? diagonalReconstructed : 1.0);
      Eigen::VectorXd roughnessDistance(nv), speedDistance(nv);
      for (Eigen::Index i = 0; i < nv; ++i)
      {
        const double dr = std::abs(roughP[i] - roughQ[i]) / (roughP[i] + roughQ[i] + o.RoughnessConstant); // 5.28
        const double speed = motionP.row(i).norm();
        double w = o.SlowSpeedWeight; // eq. 5.29
        if (speed > o.SpeedThreshold2)
        {
          w = o.FastSpeedWeight;
        }
        else if (speed > o.SpeedThreshold1)
        {
          w = o.SlowSpeedWeight -
            (o.SlowSpeedWeight - o.FastSpeedWeight) / (o.SpeedThreshold2 - o.SpeedThreshold1) * (speed - o.SpeedThreshold1);
        }
        roughnessDistance[i] = w * dr;
        const double sp = motionP.row(i).norm(), sq = motionQ.row(i).norm();
        speedDistance[i] = std::abs(sp - sq) / (sp + sq + o.SpeedConstant); // eq. 5.33
      }
      r.DMPDRoughnessField.col(f) = roughnessDistance;
      r.DMPDSpeedField.col(f) = speedDistance;
      r.FrameRoughness[f] = pool.SumOfPowers(roughnessDistance, 3.0);
      r.FrameSpeed[f] = pool.SumOfPowers(speedDistance, 5.0);
      if (f > 0 && f + 1 < nf)
      {
        // Angle between the motion into and out of frame f.
        Eigen::VectorXd angleDistance(nv);
        for (Eigen::Index i = 0; i < nv; ++i)
        {
          const double a = Angle(original.block<1, 3>(i, 3 * f) - original.block<1, 3>(i, 3 * f - 3),
            original.block<1, 3>(i, 3 * f + 3) - original.block<1, 3>(i, 3 * f));
          const double b = Angle(reconstructed.block<1, 3>(i, 3 * f) - reconstructed.block<1, 3>(i, 3 * f - 3),
            reconstructed.block<1, 3>(i, 3 * f + 3) - reconstructed.block<1, 3>(i, 3 * f));
          angleDistance[i] = std::abs(a - b) / (a + b + o.AngleConstant); // eq. 5.36
        }
        r.DMPDAngleField.col(f) = angleDistance;
        r.FrameAngle[f] = pool.SumOfPowers(angleDistance, 5.0);
      }
    }
    if (progress)
    {
      progress(0.9 * (f + 1) / nf);
    }
  }

  // The pooled per-frame sums: means over all vertices, Minkowski means
  // (eq. 5.30, 5.34, 5.37) and the edge errors (eq. 5.57, 5.60).
  for (Eigen::VectorXd* sums : { &r.FrameSTEDSpatial, &r.FrameRoughness, &r.FrameSpeed, &r.FrameAngle, &spatialError,
         &spatialLength, &temporalError, &temporalLength })
  {
    pool.Sum(*sums);
  }
  r.FrameSTEDSpatial /= vertices;
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    r.FrameRoughness[f] = std::pow(r.FrameRoughness[f] / vertices, 1.0 / 3.0);
    r.FrameSpeed[f] = std::pow(r.FrameSpeed[f] / vertices, 1.0 / 5.0);
    r.FrameAngle[f] = std::pow(r.FrameAngle[f] / vertices, 1.0 / 5.0);
    r.FrameSpatialEdgeError[f] = Ratio(std::sqrt(spatialError[f]), std::sqrt(spatialLength[f]));
    r.FrameTemporalEdgeError[f] = f > 0 ? Ratio(std::sqrt(temporalError[f]), std::sqrt(temporalLength[f])) : 0.0;
  }

  r.FrameHausdorff.setZero(nf);
  if (o.ComputeAHD)
  {
    for (Eigen::Index f = 0; f < nf; ++f)
    {
      const Points p = Frame(original, f);
      const Points q = Frame(reconstructed, f);
      r.FrameHausdorff[f] = std::max(DirectedHausdorff(p, q), DirectedHausdorff(q, p)); // eq. 5.2
    }
    r.AHD = r.FrameHausdorff.mean();
  }

  // STED temporal (eq. 5.19-5.22) over the N_f - 1 virtual temporal edges.
  r.STEDTemporalField.setZero(nv, nf);
  r.FrameSTEDTemporal.setZero(nf);
  if (nf > 1 && o.ComputeSTED)
  {
    const double ld = PooledDiameter(Frame(original, 0), pool);
    const double scale = ld > 0.0 ? ld : 1.0;
    const double dt2 = o.TemporalEdgeOffset * o.TemporalEdgeOffset;
    Eigen::MatrixXd tel(nv, nf - 1), telq(nv, nf - 1);
    for (Eigen::Index f = 0; f + 1 < nf; ++f)
    {
      tel.col(f) = (((Frame(original, f + 1) - Frame(original, f)) / scale).rowwise().squaredNorm().array() + dt2).sqrt();
      telq.col(f) =
        (((Frame(reconstructed, f + 1) - Frame(reconstructed, f)) / scale).rowwise().squaredNorm().array() + dt2).sqrt();
    }
    // s_t: mean of the temporal edges within w frames on either side.
    Eigen::MatrixXd prefix = Eigen::MatrixXd::Zero(nv, nf);
    for (Eigen::Index f = 0; f + 1 < nf; ++f)
    {
      prefix.col(f + 1) = prefix.col(f) + tel.col(f);
    }
    double sum = 0.0;
    for (Eigen::Index f = 0; f + 1 < nf; ++f)
    {
      const Eigen::Index lo = std::max<Eigen::Index>(0, f - o.TemporalWindow);
      const Eigen::Index hi = std::min<Eigen::Index>(nf - 2, f + o.TemporalWindow);
      const Eigen::VectorXd speed = (prefix.col(hi + 1) - prefix.col(lo)) / static_cast<double>(hi - lo + 1);
      for (Eigen::Index i = 0; i < nv; ++i)
      {
        const double ted = Ratio(std::abs(tel(i, f) - telq(i, f)), speed[i]);
        r.STEDTemporalField(i, f) = ted;
      }
      r.FrameSTEDTemporal[f] = pool.SumOfColumn(r.STEDTemporalField, f);
    }
    pool.Sum(r.FrameSTEDTemporal);
    sum = r.FrameSTEDTemporal.sum();
    r.FrameSTEDTemporal /= vertices;
    r.STEDTemporal = sum / (vertices * static_cast<double>(nf - 1));
    // The last frame has no forward edge: show the edge into it.
    r.STEDTemporalField.col(nf - 1) = r.STEDTemporalField.col(nf - 2);
  }
  if (nf > 1)
  {
    // AISTED's first frame shows the edge out of it.
    r.AISTEDTemporalField.col(0) = r.AISTEDTemporalField.col(1);
  }
  r.STEDSpatial = r.FrameSTEDSpatial.mean(); // eq. 5.18
  r.STED = std::sqrt(r.STEDSpatial * r.STEDSpatial + o.TemporalWeight * o.TemporalWeight * r.STEDTemporal * r.STEDTemporal);

  r.MEESpatial = r.FrameSpatialEdgeError.mean(); // eq. 5.58
  r.MEETemporal = nf > 1 ? r.FrameTemporalEdgeError.tail(nf - 1).mean() : 0.0; // eq. 5.61
  r.AistedWeight = o.AistedWeight >= 0.0 ? o.AistedWeight : pool.Edges / (pool.Edges + vertices);
  r.AISTED = std::sqrt(r.AistedWeight * r.MEESpatial * r.MEESpatial + (1.0 - r.AistedWeight) * r.MEETemporal * r.MEETemporal);

  // SWSPD: frames sorted by error, weighted by (rank / N_f)^pw (eq. 5.31-5.32).
  Eigen::VectorXd sorted = r.FrameRoughness;
  std::sort(sorted.data(), sorted.data() + nf);
  double weighted = 0.0, weights = 0.0;
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    const double w = std::pow(static_cast<double>(f + 1) / nf, o.FramePoolingExponent);
    weighted += w * sorted[f];
    weights += w;
  }
  r.SWSPD = weights > 0.0 ? weighted / weights : 0.0;
  r.SPPD = Minkowski(r.FrameSpeed, 3.0);                                   // eq. 5.35
  r.APD = nf > 2 ? Minkowski(r.FrameAngle.segment(1, nf - 2), 3.0) : 0.0; // eq. 5.38, interior frames
  r.DMPD = std::sqrt(o.RoughnessWeight * r.SWSPD * r.SWSPD + o.SpeedWeight * r.SPPD * r.SPPD +
    o.AngleWeight * r.APD * r.APD); // eq. 5.24
  if (progress)
  {
    progress(1.0);
  }
  return r;
}

} // namespace animgc
