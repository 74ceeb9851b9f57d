#include "animgc/methods/ClusteredCodec.h"

#include "animgc/Errors.h"
#include "animgc/coding/Quantizer.h"
#include "animgc/coding/RangeCoder.h"
#include "animgc/parallel/Threads.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <numeric>
#include <cmath>
#include <limits>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>

namespace animgc
{

namespace
{
constexpr int MaxClusters = 255;
/// CPCA's iterations reconstruct each vertex from the components of its
/// cluster that hold this much energy (thesis 2.3, step 3).
constexpr double IterationEnergy = 99.9;

template <typename Stored>
Eigen::MatrixXd Rows(const Stored& b, const std::vector<std::int64_t>& members)
{
  Eigen::MatrixXd m(static_cast<Eigen::Index>(members.size()), b.cols());
  GatherRowsInto(b, members.data(), m);
  return m;
}

/// The members' rows of b summed, column by column (each column in member order).
template <typename Stored>
Eigen::RowVectorXd SumOfRows(const Stored& b, const std::vector<std::int64_t>& members)
{
  Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(b.cols());
  for (Eigen::Index c = 0; c < b.cols(); ++c)
  {
    const auto* column = b.col(c).data();
    for (std::int64_t i : members)
    {
      sum[c] += column[i];
    }
  }
  return sum;
}

template <typename Stored>
Eigen::RowVectorXd MeanOfRows(const Stored& b, const std::vector<std::int64_t>& members)
{
  return SumOfRows(b, members) / static_cast<double>(members.size());
}

/// Members first .. first + block.rows() - 1 of b, minus mean, into block.
template <typename Stored>
void GatherCentred(const Stored& b, const std::vector<std::int64_t>& members, const Eigen::RowVectorXd& mean,
  Eigen::Index first, Eigen::MatrixXd& block)
{
  GatherRowsInto(b, members.data() + first, block);
  block.rowwise() -= mean;
}

/// Members on all processes (a share's) or here.
std::int64_t CountMembers(const std::vector<std::int64_t>& members, const RowShare* share)
{
  double count = static_cast<double>(members.size());
  if (share)
  {
    share->Comm->Sum(&count, 1);
  }
  return static_cast<std::int64_t>(count);
}

/// MeanOfRows over the members of all processes (rank 0's for all).
template <typename Stored>
Eigen::RowVectorXd MeanOfMembers(const Stored& b, const std::vector<std::int64_t>& members, const RowShare* share)
{
  if (!share)
  {
    return MeanOfRows(b, members);
  }
  Eigen::MatrixXd sum = SumOfRows(b, members);
  SumOver(*share->Comm, sum);
  sum /= static_cast<double>(CountMembers(members, share));
  BroadcastMatrix(*share->Comm, sum);
  return sum.row(0);
}

/// A cluster's mean and the PCA of its centred rows; a cluster larger than
/// the trajectory length is summed by blocks, never copied whole (large
/// sequences). With a share: the members of all processes (their Gram
/// matrices added, rank 0's decomposition for all; collective). need:
/// the leading part of the spectrum its rates can select.
template <typename Stored>
void AnalyzeCluster(const Stored& b, ClusterModel::Cluster& cluster, Eigen::Index maxComponents,
  const SpectrumNeed& need, const RowShare* share = nullptr)
{
  const std::vector<std::int64_t>& members = cluster.Members;
  cluster.Mean = MeanOfMembers(b, members, share);
  const Eigen::RowVectorXd& mean = cluster.Mean;
  const Eigen::Index n = static_cast<Eigen::Index>(members.size());
  const Eigen::Index kept = std::min({ static_cast<Eigen::Index>(CountMembers(members, share)), b.cols(), maxComponents });
  const auto source = [&](Eigen::Index first, Eigen::MatrixXd& block) { GatherCentred(b, members, mean, first, block); };
  if (share || n >= b.cols())
  {
    cluster.Pca = PrincipalTrajectoriesByBlocks(n, b.cols(), source, kept, share ? share->Comm : nullptr, need);
    return;
  }
  Eigen::MatrixXd centred(n, b.cols());
  source(0, centred);
  cluster.Pca = ComputePrincipalTrajectories(centred, kept, need);
}

/// A quantization range stored as two float32: widened outward so every
/// value stays inside after rounding to float.
UniformQuantizer WidenedToFloat(UniformQuantizer q)
{
  float lo = static_cast<float>(q.Minimum), hi = static_cast<float>(q.Maximum);
  if (lo > q.Minimum)
  {
    lo = std::nextafter(lo, -std::numeric_limits<float>::infinity());
  }
  if (hi < q.Maximum)
  {
    hi = std::nextafter(hi, std::numeric_limits<float>::infinity());
  }
  q.Minimum = lo;
  q.Maximum = hi;
  return q;
}

void PutFloat(ByteWriter& w, double v)
{
  const float f = static_cast<float>(v);
  std::uint32_t bits;
  std::memcpy(&bits, &f, 4);
  w.U32(bits);
}

double GetFloat(ByteReader& r)
{
  const std::uint32_t bits = r.U32();
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

/// Quantizes column j of m with bits[j] bits in place; returns the levels.
/// The range is the column's, or with a share the column's over all processes.
std::vector<std::uint32_t> QuantizeColumn(
  Eigen::MatrixXd& m, Eigen::Index j, int bits, ByteWriter& ranges, const RowShare* share = nullptr)
{
  UniformQuantizer q = UniformQuantizer::ForValues(m.col(j).data(), static_cast<std::size_t>(m.rows()), bits);
  if (share)
  {
    double range[2] = { m.rows() > 0 ? -q.Minimum : -std::numeric_limits<double>::infinity(),
      m.rows() > 0 ? q.Maximum : -std::numeric_limits<double>::infinity() };
    share->Comm->Maximum(range, 2);
    q.Minimum = -range[0];
    q.Maximum = range[1];
  }
  q = WidenedToFloat(q);
  PutFloat(ranges, q.Minimum);
  PutFloat(ranges, q.Maximum);
  std::vector<std::uint32_t> levels(static_cast<std::size_t>(m.rows()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
  {
    levels[i] = q.Quantize(m(i, j));
    m(i, j) = q.Dequantize(levels[i]);
  }
  return levels;
}

/// Writes, for each distinct bit count (descending), one stream with the
/// levels of all columns of that count: the block arithmetic coding, the
/// levels coded as the coding says.
void WriteBlocks(const std::vector<std::vector<std::uint32_t>>& columns, const std::vector<int>& bits, ByteWriter& out,
  const LevelCoding& coding)
{
  std::map<int, std::vector<const std::vector<std::uint32_t>*>, std::greater<int>> blocks;
  for (std::size_t j = 0; j < columns.size(); ++j)
  {
    blocks[bits[j]].push_back(&columns[j]);
  }
  for (const auto& [q, block] : blocks)
  {
    out.Blob(EncodeLevelColumns(block, q, coding));
  }
}

/// The streams WriteBlocks wrote, taken from the payload and not yet
/// decoded: per bit count (most bits first), its columns and its stream.
struct BlockStreams
{
  struct Group
  {
    int Bits;
    std::vector<Eigen::Index> Columns;
    const std::uint8_t* Data;
    std::uint64_t Size;
  };
  std::vector<Group> Groups;
  Eigen::Index Columns = 0;
};

BlockStreams TakeBlocks(ByteReader& in, const std::vector<int>& bits)
{
  std::map<int, std::vector<Eigen::Index>, std::greater<int>> blocks;
  for (std::size_t j = 0; j < bits.size(); ++j)
  {
    blocks[bits[j]].push_back(static_cast<Eigen::Index>(j));
  }
  BlockStreams taken;
  taken.Columns = static_cast<Eigen::Index>(bits.size());
  for (auto& [q, columns] : blocks)
  {
    const std::uint64_t size = in.Count(1);
    const std::uint8_t* coded = in.Take(size);
    taken.Groups.push_back({ q, std::move(columns), coded, size });
  }
  return taken;
}

/// One stream's columns, dequantized into their columns of m (rows x all columns).
void DecodeGroupInto(const BlockStreams::Group& group, const std::vector<UniformQuantizer>& ranges, const char* what,
  const LevelCoding& coding, Eigen::MatrixXd& m)
{
  const Eigen::Index rows = m.rows();
  const std::vector<std::vector<std::uint32_t>> levels = DecodeLevelColumns(
    group.Data, group.Size, group.Columns.size(), static_cast<std::size_t>(rows), group.Bits, coding, what);
  for (std::size_t k = 0; k < group.Columns.size(); ++k)
  {
    const Eigen::Index column = group.Columns[k];
    for (Eigen::Index i = 0; i < rows; ++i)
    {
      m(i, column) = ranges[static_cast<std::size_t>(column)].Dequantize(levels[k][static_cast<std::size_t>(i)]);
    }
  }
}

Eigen::MatrixXd DecodeBlocks(const BlockStreams& taken, Eigen::Index rows, const std::vector<UniformQuantizer>& ranges,
  const char* what, const LevelCoding& coding)
{
  Eigen::MatrixXd m(rows, taken.Columns);
  for (const BlockStreams::Group& group : taken.Groups)
  {
    DecodeGroupInto(group, ranges, what, coding, m);
  }
  return m;
}

Eigen::MatrixXd ReadBlocks(ByteReader& in, Eigen::Index rows, const std::vector<int>& bits,
  const std::vector<UniformQuantizer>& ranges, const char* what, const LevelCoding& coding)
{
  return DecodeBlocks(TakeBlocks(in, bits), rows, ranges, what, coding);
}

/// Squared reconstruction error of every row of b in every cluster (eq. 2.8),
/// by blocks of rows.
template <typename Stored>
Eigen::MatrixXd ReconstructionErrors(const Stored& b, const std::vector<Eigen::RowVectorXd>& means,
  const std::vector<Eigen::MatrixXd>& bases)
{
  Eigen::MatrixXd e(b.rows(), static_cast<Eigen::Index>(means.size()));
  ForEachRange(b.rows(), RowsPerBlock(b.cols()),
    [&](Eigen::Index first, Eigen::Index rows)
    {
      for (std::size_t j = 0; j < means.size(); ++j)
      {
        const Eigen::MatrixXd centred = b.middleRows(first, rows).template cast<double>().rowwise() - means[j];
        e.col(static_cast<Eigen::Index>(j)).segment(first, rows) =
          centred.rowwise().squaredNorm() - (centred * bases[j]).rowwise().squaredNorm();
      }
    });
  return e;
}
}

std::vector<int> AllocateBits(const Eigen::VectorXd& eigenvalues, int referenceBits, BitAllocation allocation)
{
  std::vector<int> bits;
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i)
  {
    int q = referenceBits;
    if (allocation == BitAllocation::NonUniform)
    {
      if (!(eigenvalues[i] > 0.0))
      {
        break;
      }
      q = referenceBits - static_cast<int>(std::ceil(0.5 * std::log2(eigenvalues[0] / eigenvalues[i]) - 1e-12));
    }
    if (q < MinimumQuantizationBits)
    {
      break;
    }
    bits.push_back(q);
  }
  return bits;
}

namespace
{
/// Drops the basis vectors that no rate of the settings selects (see
/// ClusteredSettings::KeptEnergy): an energy threshold below 100 never
/// needs more than ComponentsForEnergy of it.
void DropUnselectable(PrincipalTrajectories& pca, const ClusteredSettings& s)
{
  if (s.KeptEnergy >= 100.0)
  {
    return;
  }
  const Eigen::Index kept = std::min<Eigen::Index>(pca.Basis.cols(),
    std::max<Eigen::Index>(ComponentsForEnergy(pca, s.KeptEnergy), s.KeptComponents));
  if (kept < pca.Basis.cols())
  {
    pca.Basis = pca.Basis.leftCols(kept).eval();
  }
}

/// A seeded K-means stops when fewer than this share of the points (1 in
/// SeededSettledShare) changes cluster.
constexpr Eigen::Index SeededSettledShare = 1000;

/// A seeded window keeps the previous window's labels when its K-means
/// moves fewer than 1 in SeededKeptShare points: the decoder then reuses
/// the previous window's prediction plan (PredictionMesh::PlanFor), and the
/// points' moves would buy little (docs/DECISIONS.md, "Windows of frames").
constexpr Eigen::Index SeededKeptShare = 20;

/// Whether fewer than bound labels differ between a and b (of one size).
bool MovedFewerThan(const std::vector<int>& a, const std::vector<int>& b, Eigen::Index bound)
{
  Eigen::Index moved = 0;
  for (std::size_t i = 0; i < a.size() && moved < bound; ++i)
  {
    moved += a[i] != b[i];
  }
  return moved < bound;
}

/// S-CPCA's centres from a previous clustering of the same rows (SeedLabels):
/// its clusters' means on these trajectories; none (zero rows) when there is
/// no usable one.
template <typename Stored>
Eigen::MatrixXd SeedCentres(const Stored& b, const ClusteredSettings& s, int k, const RowShare* share)
{
  const bool labelsEveryRow = static_cast<Eigen::Index>(s.SeedLabels.size()) == b.rows() &&
    std::all_of(s.SeedLabels.begin(), s.SeedLabels.end(), [k](int label) { return label >= 0 && label < k; });
  if (s.Method != Clusterer::Subtractive || share || !labelsEveryRow)
  {
    return {};
  }
  LabelMeans seeded = MeansByLabel(b, s.SeedLabels, k);
  const bool noneEmpty = std::all_of(seeded.Counts.begin(), seeded.Counts.end(), [](std::int64_t n) { return n > 0; });
  return noneEmpty ? std::move(seeded.Means) : Eigen::MatrixXd();
}
}

template <typename Stored>
ClusterModel AnalyzeClusters(
  const Stored& b, const ClusteredSettings& s, const ProgressCallback& progress, const RowShare* share)
{
  const Eigen::Index allRows = share ? static_cast<Eigen::Index>(share->TotalRows) : b.rows();
  if (s.Method == Clusterer::Fixed)
  {
    if (static_cast<Eigen::Index>(s.Labels.size()) != b.rows() || allRows == 0)
    {
      throw InputError("the given clusters do not label every vertex");
    }
    // The label range over all processes' rows: -smallest and largest.
    double range[2] = { -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity() };
    for (int label : s.Labels)
    {
      range[0] = std::max(range[0], -static_cast<double>(label));
      range[1] = std::max(range[1], static_cast<double>(label));
    }
    if (share)
    {
      share->Comm->Maximum(range, 2);
    }
    const int k = static_cast<int>(range[1]) + 1;
    if (range[0] > 0.0 || k > MaxClusters)
    {
      throw InputError("OPCA stores at most " + std::to_string(MaxClusters) + " objects per block, the input has " +
        std::to_string(k) + " (raise MinimumObjectPoints to merge small ones)");
    }
    ClusterModel model;
    model.Labels = s.Labels;
    std::vector<ClusterModel::Cluster> clusters(static_cast<std::size_t>(k));
    for (std::size_t i = 0; i < s.Labels.size(); ++i)
    {
      clusters[static_cast<std::size_t>(s.Labels[i])].Members.push_back(static_cast<std::int64_t>(i));
    }
    for (std::size_t c = 0; c < clusters.size(); ++c)
    {
      AnalyzeCluster(b, clusters[c], b.cols(), SelectableSpectrum(s), share);
      DropUnselectable(clusters[c].Pca, s);
      ReportProgress(progress, static_cast<double>(c + 1) / static_cast<double>(clusters.size()));
    }
    model.Clusters = std::move(clusters);
    return model;
  }
  if (s.Clusters < 1 || s.Clusters > MaxClusters)
  {
    throw InputError("NumberOfClusters must be within 1.." + std::to_string(MaxClusters));
  }
  const int k = static_cast<int>(std::min<Eigen::Index>(s.Clusters, allRows));
  ClusterModel model;
  Eigen::MatrixXd centres = SeedCentres(b, s, k, share);
  const bool seeded = centres.rows() > 0;
  if (!seeded)
  {
    std::vector<std::int64_t> seeds = s.Method == Clusterer::Subtractive
      ? SubtractiveCentres(b, k, s.Subtractive, [&progress](double p) { ReportProgress(progress, 0.3 * p); }, share)
      : RandomCentres(allRows, k, s.RandomSeed);
    centres = share ? WholeRows(b, *share, seeds) : Rows(b, seeds);
  }
  ReportProgress(progress, 0.3);
  // Both start from the nearest-centre assignment around the seed trajectories.
  // From a previous window's clusters, the labels settle within a few
  // iterations and then a few points trade places for many more.
  const KMeansResult kmeans = KMeans(b, centres, s.Method == Clusterer::Subtractive ? s.MaxIterations : 1, share,
    seeded ? allRows / SeededSettledShare : 0);
  model.Labels = seeded && MovedFewerThan(kmeans.Labels, s.SeedLabels, allRows / SeededKeptShare) ? s.SeedLabels
                                                                                                  : kmeans.Labels;
  model.Iterations = kmeans.Iterations;
  ReportProgress(progress, 0.5);

  // Iterations only need the leading components; the final analysis keeps
  // all that the settings' rates can select.
  auto analyze = [&](const std::vector<int>& labels, Eigen::Index maxComponents, bool final)
  {
    std::vector<ClusterModel::Cluster> clusters(static_cast<std::size_t>(k));
    for (std::size_t i = 0; i < labels.size(); ++i)
    {
      clusters[labels[i]].Members.push_back(static_cast<std::int64_t>(i));
    }
    for (auto& c : clusters)
    {
      if (CountMembers(c.Members, share) > 0)
      {
        AnalyzeCluster(b, c, maxComponents, final ? SelectableSpectrum(s) : SpectrumNeed{ IterationEnergy, 0 }, share);
        if (final)
        {
          DropUnselectable(c.Pca, s);
        }
      }
    }
    return clusters;
  };

  if (s.Method == Clusterer::ReconstructionError)
  {
    // CPCA: alternate per-cluster PCA and assignment by reconstruction error
    // until the mean error settles (thesis 2.3, steps 2-5).
    double previous = std::numeric_limits<double>::infinity();
    for (int iteration = 0; iteration < s.MaxIterations; ++iteration)
    {
      std::vector<ClusterModel::Cluster> clusters = analyze(model.Labels, 64, false);
      std::vector<Eigen::RowVectorXd> means;
      std::vector<Eigen::MatrixXd> bases;
      for (auto& c : clusters)
      {
        if (CountMembers(c.Members, share) == 0)
        {
          means.push_back(Eigen::RowVectorXd::Constant(b.cols(), std::numeric_limits<double>::infinity()));
          bases.push_back(Eigen::MatrixXd::Zero(b.cols(), 0));
          continue;
        }
        means.push_back(c.Mean);
        const Eigen::Index count = std::min<Eigen::Index>(
          ComponentsForEnergy(c.Pca, IterationEnergy), c.Pca.Basis.cols());
        bases.push_back(c.Pca.Basis.leftCols(count));
      }
      const Eigen::MatrixXd errors = ReconstructionErrors(b, means, bases);
      double total = 0.0;
      bool changed = false;
      for (Eigen::Index i = 0; i < b.rows(); ++i)
      {
        Eigen::Index best = 0;
        total += errors.row(i).minCoeff(&best);
        changed = changed || model.Labels[i] != static_cast<int>(best);
        model.Labels[i] = static_cast<int>(best);
      }
      if (share)
      {
        double sums[2] = { total, changed ? 1.0 : 0.0 };
        share->Comm->Sum(sums, 2);
        total = sums[0];
        changed = sums[1] > 0.0;
      }
      const double mean = total / static_cast<double>(allRows);
      model.Iterations = iteration + 1;
      if (!changed || std::abs(previous - mean) <= s.Tolerance * std::max(mean, 1e-300))
      {
        break;
      }
      previous = mean;
      ReportProgress(progress, 0.5 + 0.4 * (iteration + 1) / s.MaxIterations);
    }
  }
  model.Clusters = analyze(model.Labels, b.cols(), true);
  ReportProgress(progress, 1.0);
  return model;
}

namespace
{
/// The values of the rows of all processes, in the order of the whole
/// (their indices), on rank 0; elsewhere empty. Without a share: values.
std::vector<std::uint32_t> InWholeOrder(
  const std::vector<std::uint32_t>& values, const std::vector<std::int64_t>& rows, const RowShare* share)
{
  if (!share)
  {
    return values;
  }
  ByteWriter w;
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    w.I64(share->Rows[static_cast<std::size_t>(rows[i])]);
    w.U32(values[i]);
  }
  std::vector<std::pair<std::int64_t, std::uint32_t>> all;
  for (const Bytes& part : share->Comm->Gather(w.Data))
  {
    ByteReader r(part.data(), part.size(), "the levels of a process");
    while (!r.AtEnd())
    {
      const std::int64_t row = r.I64();
      all.emplace_back(row, r.U32());
    }
  }
  std::sort(all.begin(), all.end());
  std::vector<std::uint32_t> ordered;
  for (const auto& [row, value] : all)
  {
    ordered.push_back(value);
  }
  return ordered;
}

/// One cluster's part of the payload (steps xi-xiii: its mean with q_ref
/// bits, its bits per component, their ranges and block-coded levels);
/// decoded, if given, is set to what a reader decodes from it.
template <typename Stored>
void EncodeCluster(const Stored& b, const ClusterModel::Cluster& cluster, int referenceBits,
  const std::vector<int>& bits, const RowShare* share, const PredictionPlan::Cluster* plan,
  const GeometryPrediction& prediction, const LevelCoding& inTime, ByteWriter& out, PcaGeometry* decoded)
{
  // Mean trajectory, uniformly quantized with q_ref bits (step xi).
  Eigen::MatrixXd mean = cluster.Mean.transpose();
  ByteWriter meanRanges;
  const std::vector<std::uint32_t> meanLevels = QuantizeColumn(mean, 0, referenceBits, meanRanges);
  out.Raw(meanRanges.Data.data(), meanRanges.Data.size());
  out.Blob(EncodeLevelColumns({ &meanLevels }, referenceBits, inTime));

  const Eigen::Index c = static_cast<Eigen::Index>(bits.size());
  out.U32(static_cast<std::uint32_t>(c));
  for (int q : bits)
  {
    out.U8(static_cast<std::uint8_t>(q));
  }
  if (decoded)
  {
    // QuantizeColumn left each matrix dequantized, as DecodeClusteredGeometry reads it.
    decoded->Mean = mean.col(0).transpose();
    decoded->Basis.resize(b.cols(), 0);
    decoded->Coefficients.resize(static_cast<Eigen::Index>(cluster.Members.size()), 0);
  }
  if (c == 0)
  {
    return;
  }
  Eigen::MatrixXd basis = cluster.Pca.Basis.leftCols(c);
  ByteWriter ranges;
  std::vector<std::vector<std::uint32_t>> basisLevels;
  for (Eigen::Index k = 0; k < c; ++k)
  {
    basisLevels.push_back(QuantizeColumn(basis, k, bits[k], ranges));
  }
  // Closed loop, as for PCA: coefficients fit the dequantized basis (and
  // the dequantized mean), by blocks of the cluster's rows.
  const Eigen::LDLT<Eigen::MatrixXd> gram(basis.transpose() * basis);
  const Eigen::Index n = static_cast<Eigen::Index>(cluster.Members.size());
  Eigen::MatrixXd coefficients(n, c);
  ForEachRange(n, RowsPerBlock(b.cols()),
    [&](Eigen::Index first, Eigen::Index rows)
    {
      Eigen::MatrixXd block(rows, b.cols());
      GatherCentred(b, cluster.Members, mean.col(0).transpose(), first, block);
      coefficients.middleRows(first, rows) = gram.solve(basis.transpose() * block.transpose()).transpose();
    });
  std::vector<std::vector<std::uint32_t>> coefficientLevels;
  for (Eigen::Index k = 0; k < c; ++k)
  {
    coefficientLevels.push_back(
      InWholeOrder(QuantizeColumn(coefficients, k, bits[k], ranges, share), cluster.Members, share));
  }
  out.Raw(ranges.Data.data(), ranges.Data.size());
  WriteBlocks(basisLevels, bits, out, inTime);
  CoefficientCoding coding(plan, prediction.LeastSquares, prediction.CountedFromLog2);
  WriteBlocks(coefficientLevels, bits, out, coding.Coding());
  if (decoded)
  {
    decoded->Basis = std::move(basis);
    decoded->Coefficients = std::move(coefficients);
  }
}
}

template <typename Stored>
ClusteredEncoding EncodeClusteredGeometry(const Stored& b, const ClusterModel& model, const Rate& rate,
  BitAllocation allocation, const RowShare* share, const GeometryPrediction& prediction, ClusterTrials* trials)
{
  rate.Validate("clustered PCA");
  if (trials && share)
  {
    throw std::logic_error("a share's rows are not the decoded file's");
  }
  ByteWriter out;
  const int k = static_cast<int>(model.Clusters.size());
  out.U8(static_cast<std::uint8_t>(k));
  out.U8(static_cast<std::uint8_t>(rate.QuantizationBits));
  out.U8(static_cast<std::uint8_t>(allocation));
  // The cluster index vector, arithmetic coded (step xii).
  const int labelBits = std::max(1, static_cast<int>(std::ceil(std::log2(std::max(k, 2)))));
  std::vector<std::int64_t> everyRow(model.Labels.size());
  std::iota(everyRow.begin(), everyRow.end(), std::int64_t(0));
  const std::vector<std::uint32_t> labels =
    InWholeOrder(std::vector<std::uint32_t>(model.Labels.begin(), model.Labels.end()), everyRow, share);
  out.Blob(EncodeSymbols(labels, labelBits));
  // The payload's levels are in whole order on rank 0 only: it predicts.
  std::optional<PredictionPlan> built;
  const PredictionPlan* plan = prediction.Plan;
  if (!plan && prediction.Mesh && (!share || share->Comm->Rank() == 0))
  {
    plan = &built.emplace(*prediction.Mesh, std::vector<int>(labels.begin(), labels.end()), k);
  }
  const LevelCoding inTime{ nullptr, prediction.InTime };

  ClusteredEncoding result;
  std::vector<ErrorSummary> clusterErrors;
  for (std::size_t j = 0; j < model.Clusters.size(); ++j)
  {
    const ClusterModel::Cluster& cluster = model.Clusters[j];
    if (CountMembers(cluster.Members, share) == 0)
    {
      result.ComponentsPerCluster.push_back(0);
      continue;
    }
    // Components by energy (or fixed), then bits by eq. 2.15.
    const std::vector<int> bits = AllocateBits(
      cluster.Pca.Eigenvalues.head(ComponentsAtRate(cluster.Pca, rate)), rate.QuantizationBits, allocation);
    result.ComponentsPerCluster.push_back(static_cast<int>(bits.size()));
    const ClusterTrials::Coded* made = trials ? trials->Find(j, rate.QuantizationBits, bits) : nullptr;
    if (made)
    {
      out.Raw(made->Payload.data(), made->Payload.size());
      clusterErrors.push_back(made->Errors);
      continue;
    }
    ByteWriter part;
    PcaGeometry geometry;
    EncodeCluster(b, cluster, rate.QuantizationBits, bits, share, plan ? &plan->Clusters[j] : nullptr,
      prediction, inTime, part, trials ? &geometry : nullptr);
    out.Raw(part.Data.data(), part.Data.size());
    if (trials)
    {
      clusterErrors.push_back(
        trials->Add(j, rate.QuantizationBits, bits, std::move(part.Data), geometry, cluster.Members));
    }
  }
  result.Errors = CombineErrors(clusterErrors);
  result.Payload = std::move(out.Data);
  return result;
}

template ClusterModel AnalyzeClusters(
  const Eigen::MatrixXd&, const ClusteredSettings&, const ProgressCallback&, const RowShare*);
template ClusterModel AnalyzeClusters(
  const Eigen::MatrixXf&, const ClusteredSettings&, const ProgressCallback&, const RowShare*);
template ClusteredEncoding EncodeClusteredGeometry(const Eigen::MatrixXd&, const ClusterModel&, const Rate&,
  BitAllocation, const RowShare*, const GeometryPrediction&, ClusterTrials*);
template ClusteredEncoding EncodeClusteredGeometry(const Eigen::MatrixXf&, const ClusterModel&, const Rate&,
  BitAllocation, const RowShare*, const GeometryPrediction&, ClusterTrials*);

const ClusterTrials::Coded* ClusterTrials::Find(
  std::size_t cluster, int referenceBits, const std::vector<int>& bits) const
{
  const std::lock_guard<std::mutex> lock(Lock);
  const auto it = Made.find(Key{ cluster, referenceBits, bits });
  return it == Made.end() ? nullptr : &it->second;
}

ErrorSummary ClusterTrials::Add(std::size_t cluster, int referenceBits, const std::vector<int>& bits, Bytes payload,
  const PcaGeometry& decoded, const std::vector<std::int64_t>& members)
{
  Coded coded{ std::move(payload), MeasureCluster(decoded, members) };
  const ErrorSummary errors = coded.Errors;
  const std::lock_guard<std::mutex> lock(Lock);
  Made.emplace(Key{ cluster, referenceBits, bits }, std::move(coded));
  return errors;
}

ClusteredGeometry ClusteredGeometry::FromPca(PcaGeometry pca)
{
  ClusteredGeometry g;
  g.NumberOfPoints = pca.NumberOfPoints();
  g.NumberOfFrames = pca.NumberOfFrames();
  g.Labels.assign(static_cast<std::size_t>(g.NumberOfPoints), 0);
  g.Members.resize(1);
  for (Eigen::Index i = 0; i < g.NumberOfPoints; ++i)
  {
    g.Members[0].push_back(i);
  }
  g.Clusters.push_back(std::move(pca));
  return g;
}

namespace
{
template <typename Coordinate>
void FramePointsByPieces(const ClusteredGeometry& g, Eigen::Index f, Coordinate* xyz, bool roundToFloat)
{
  // Every cluster's pieces in one loop: a cluster alone is often too small
  // to share out, the frame is not (the clusters write disjoint points).
  struct Piece
  {
    std::size_t Cluster;
    Eigen::Index First, Count;
  };
  std::vector<Piece> pieces;
  for (std::size_t j = 0; j < g.Clusters.size(); ++j)
  {
    const auto n = static_cast<Eigen::Index>(g.Members[j].size());
    for (Eigen::Index first = 0; first < n; first += PcaGeometry::PiecePoints)
    {
      pieces.push_back({ j, first, std::min(PcaGeometry::PiecePoints, n - first) });
    }
  }
  const ScopedThreads threads(pieces.size() >= 2 ? DecoderThreads() : 1);
  ForEachPiece(static_cast<std::int64_t>(pieces.size()), [&](std::int64_t p) {
    const Piece& piece = pieces[static_cast<std::size_t>(p)];
    g.Clusters[piece.Cluster].FramePointsOf(
      f, piece.First, piece.Count, xyz, g.Members[piece.Cluster].data(), roundToFloat);
  });
}
} // namespace

void ClusteredGeometry::FramePoints(Eigen::Index f, double* xyz, bool roundToFloat) const
{
  FramePointsByPieces(*this, f, xyz, roundToFloat);
}

void ClusteredGeometry::FramePoints(Eigen::Index f, float* xyz) const
{
  FramePointsByPieces(*this, f, xyz, true);
}

ClusteredGeometry ClusteredGeometry::Restricted(const std::vector<std::int64_t>& points) const
{
  ClusteredGeometry g;
  g.NumberOfPoints = static_cast<Eigen::Index>(points.size());
  g.NumberOfFrames = NumberOfFrames;
  g.Members.resize(Clusters.size());
  std::vector<std::vector<Eigen::Index>> rows(Clusters.size());
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    const std::size_t j = static_cast<std::size_t>(Labels[static_cast<std::size_t>(points[k])]);
    g.Labels.push_back(static_cast<int>(j));
    g.Members[j].push_back(static_cast<std::int64_t>(k));
    rows[j].push_back(std::lower_bound(Members[j].begin(), Members[j].end(), points[k]) - Members[j].begin());
  }
  for (std::size_t j = 0; j < Clusters.size(); ++j)
  {
    PcaGeometry c;
    c.Mean = Clusters[j].Mean;
    c.Basis = Clusters[j].Basis;
    c.Coefficients.resize(static_cast<Eigen::Index>(rows[j].size()), Clusters[j].Coefficients.cols());
    for (std::size_t r = 0; r < rows[j].size(); ++r)
    {
      c.Coefficients.row(static_cast<Eigen::Index>(r)) = Clusters[j].Coefficients.row(rows[j][r]);
    }
    g.Clusters.push_back(std::move(c));
  }
  return g;
}

Eigen::MatrixXd ClusteredGeometry::Trajectories() const
{
  Eigen::MatrixXd b(NumberOfPoints, 3 * NumberOfFrames);
  for (std::size_t j = 0; j < Clusters.size(); ++j)
  {
    if (Members[j].empty())
    {
      continue;
    }
    ScatterRowsInto(Clusters[j].Trajectories(), Members[j].data(), b);
  }
  return b;
}

int ClusteredGeometry::TotalComponents() const
{
  int total = 0;
  for (const PcaGeometry& c : Clusters)
  {
    total += static_cast<int>(c.Basis.cols());
  }
  return total;
}

namespace
{
/// The start of a CPCA payload: K, the reference bits, the allocation, checked.
struct ClusteredParameters
{
  int K, ReferenceBits, Allocation;
};
ClusteredParameters ReadClusteredParameters(ByteReader& in)
{
  ClusteredParameters p;
  p.K = in.U8();
  p.ReferenceBits = in.U8();
  p.Allocation = in.U8();
  if (p.K < 1 || p.ReferenceBits < MinimumQuantizationBits || p.ReferenceBits > MaximumQuantizationBits ||
    p.Allocation > 1)
  {
    in.Fail("invalid clustered PCA parameters");
  }
  return p;
}

/// The coded labels after the parameters (or none: the previous block's).
std::vector<int> ReadClusterLabels(ByteReader& in, int k, Eigen::Index numberOfPoints, const std::vector<int>* previous)
{
  const std::uint64_t labelSize = in.Count(1);
  std::vector<int> labels;
  if (labelSize == 0 && numberOfPoints > 0)
  {
    if (!previous)
    {
      in.Fail("the cluster indices are the previous block's, and there is no previous clustered block");
    }
    if (static_cast<Eigen::Index>(previous->size()) != numberOfPoints)
    {
      in.Fail("the cluster indices are the previous block's, of " + std::to_string(previous->size()) +
        " points, not " + std::to_string(numberOfPoints));
    }
    labels = *previous;
  }
  else
  {
    const int labelBits = std::max(1, static_cast<int>(std::ceil(std::log2(std::max(k, 2)))));
    const std::uint8_t* labelStream = in.Take(labelSize);
    const std::vector<std::uint32_t> coded =
      DecodeSymbols(labelStream, labelSize, static_cast<std::size_t>(numberOfPoints), labelBits, "cluster indices");
    labels.assign(coded.begin(), coded.end());
  }
  for (std::size_t i = 0; i < labels.size(); ++i)
  {
    if (labels[i] < 0 || labels[i] >= k)
    {
      in.Fail("cluster index " + std::to_string(labels[i]) + " of vertex " + std::to_string(i) + " exceeds K");
    }
  }
  return labels;
}
} // namespace

bool TakesPreviousClusterLabels(ByteReader reader)
{
  ReadClusteredParameters(reader);
  return reader.Count(1) == 0;
}

std::vector<int> DecodeClusterLabels(ByteReader reader, Eigen::Index numberOfPoints)
{
  const ClusteredParameters p = ReadClusteredParameters(reader);
  return ReadClusterLabels(reader, p.K, numberOfPoints, nullptr);
}

std::optional<Bytes> WithPreviousClusterLabels(const Bytes& payload, const Bytes& previous)
{
  // K, the bits, the allocation (3 bytes), then the label stream's u64 size and bytes.
  constexpr std::size_t SizeAt = 3, StreamAt = SizeAt + 8;
  const auto streamEnd = [](const Bytes& p) -> std::size_t
  {
    if (p.size() < StreamAt)
    {
      return 0;
    }
    ByteReader sizeField(p.data() + SizeAt, 8, "CPCA");
    const std::uint64_t size = sizeField.U64();
    return size == 0 || size > p.size() - StreamAt ? 0 : StreamAt + static_cast<std::size_t>(size);
  };
  const std::size_t end = streamEnd(payload);
  if (end == 0 || end != streamEnd(previous) || payload[0] != previous[0] ||
    !std::equal(payload.begin() + StreamAt, payload.begin() + static_cast<std::ptrdiff_t>(end), previous.begin() + StreamAt))
  {
    return std::nullopt;
  }
  Bytes shorter(payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(StreamAt));
  std::fill(shorter.begin() + SizeAt, shorter.end(), std::uint8_t(0));
  shorter.insert(shorter.end(), payload.begin() + static_cast<std::ptrdiff_t>(end), payload.end());
  return shorter;
}

ClusteredGeometry DecodeClusteredGeometry(ByteReader& in, Eigen::Index numberOfPoints, Eigen::Index numberOfFrames,
  const GeometryPrediction& prediction, const std::vector<int>* previousLabels)
{
  ClusteredGeometry g;
  g.NumberOfPoints = numberOfPoints;
  g.NumberOfFrames = numberOfFrames;
  const ClusteredParameters parameters = ReadClusteredParameters(in);
  const int k = parameters.K, referenceBits = parameters.ReferenceBits;
  g.Labels = ReadClusterLabels(in, k, numberOfPoints, previousLabels);
  g.Members.resize(static_cast<std::size_t>(k));
  for (std::size_t i = 0; i < g.Labels.size(); ++i)
  {
    g.Members[static_cast<std::size_t>(g.Labels[i])].push_back(static_cast<std::int64_t>(i));
  }
  const ScopedThreads threads(DecoderThreads());
  // A window that kept the previous window's clusters reuses its plan.
  const std::shared_ptr<const PredictionPlan> plan =
    prediction.Mesh ? prediction.Mesh->PlanFor(g.Labels, k) : nullptr;
  const LevelCoding inTime{ nullptr, prediction.InTime };
  // The clusters' coefficients (most of the work: the closed-loop
  // prediction) are decoded after the payload is read, a cluster per thread.
  std::vector<BlockStreams> coefficientStreams(static_cast<std::size_t>(k));
  std::vector<std::vector<UniformQuantizer>> coefficientRangesOf(static_cast<std::size_t>(k));
  for (int j = 0; j < k; ++j)
  {
    PcaGeometry c;
    const Eigen::Index members = static_cast<Eigen::Index>(g.Members[j].size());
    if (members == 0)
    {
      g.Clusters.push_back(c);
      continue;
    }
    UniformQuantizer meanRange;
    meanRange.Bits = referenceBits;
    meanRange.Minimum = GetFloat(in);
    meanRange.Maximum = GetFloat(in);
    c.Mean = ReadBlocks(in, 3 * numberOfFrames, { referenceBits }, { meanRange }, "cluster mean", inTime).transpose();
    const std::uint32_t components = in.U32();
    if (components > std::min<Eigen::Index>(members, 3 * numberOfFrames))
    {
      in.Fail("cluster " + std::to_string(j) + " claims " + std::to_string(components) + " components");
    }
    std::vector<int> bits(components);
    for (auto& q : bits)
    {
      q = in.U8();
      if (q < MinimumQuantizationBits || q > referenceBits)
      {
        in.Fail("invalid component bits in cluster " + std::to_string(j));
      }
    }
    std::vector<UniformQuantizer> basisRanges(components), coefficientRanges(components);
    for (auto* ranges : { &basisRanges, &coefficientRanges })
    {
      for (std::uint32_t col = 0; col < components; ++col)
      {
        UniformQuantizer& q = (*ranges)[col];
        q.Bits = bits[col];
        q.Minimum = GetFloat(in);
        q.Maximum = GetFloat(in);
        if (!std::isfinite(q.Minimum) || !std::isfinite(q.Maximum) || q.Maximum < q.Minimum)
        {
          in.Fail("invalid quantization range in cluster " + std::to_string(j));
        }
      }
    }
    c.Basis = ReadBlocks(in, 3 * numberOfFrames, bits, basisRanges, "cluster eigen-trajectories", inTime);
    coefficientStreams[static_cast<std::size_t>(j)] = TakeBlocks(in, bits);
    coefficientRangesOf[static_cast<std::size_t>(j)] = std::move(coefficientRanges);
    g.Clusters.push_back(std::move(c));
  }
  if (!in.AtEnd())
  {
    in.Fail("unexpected bytes after the clustered geometry");
  }
  // Without the least-squares fit, which learns from a cluster's columns
  // in turn, each stream of a cluster decodes alone: the threads take
  // streams, not clusters (5 clusters on 2 threads took 3 clusters' time).
  // The largest decodes first, so that the threads finish together; the
  // levels do not depend on the order.
  struct Task
  {
    std::size_t Cluster;
    std::size_t FirstGroup, EndGroup; // its streams, decoded in turn with one coding
    std::size_t Work;
  };
  std::vector<Task> tasks;
  for (std::size_t j = 0; j < static_cast<std::size_t>(k); ++j)
  {
    const std::size_t rows = g.Members[j].size();
    const std::vector<BlockStreams::Group>& groups = coefficientStreams[j].Groups;
    if (rows == 0)
    {
      continue;
    }
    g.Clusters[j].Coefficients.resize(static_cast<Eigen::Index>(rows), coefficientStreams[j].Columns);
    const std::size_t perTask = prediction.LeastSquares ? groups.size() : 1;
    for (std::size_t first = 0; first < groups.size(); first += perTask)
    {
      std::size_t columns = 0;
      for (std::size_t group = first; group < first + perTask; ++group)
      {
        columns += groups[group].Columns.size();
      }
      tasks.push_back({ j, first, first + perTask, rows * columns });
    }
  }
  std::stable_sort(tasks.begin(), tasks.end(), [](const Task& a, const Task& b) { return a.Work > b.Work; });
  ForEachPiece(static_cast<std::int64_t>(tasks.size()), [&](std::int64_t piece) {
    const Task& task = tasks[static_cast<std::size_t>(piece)];
    CoefficientCoding coding(
      plan ? &plan->Clusters[task.Cluster] : nullptr, prediction.LeastSquares, prediction.CountedFromLog2);
    for (std::size_t group = task.FirstGroup; group < task.EndGroup; ++group)
    {
      DecodeGroupInto(coefficientStreams[task.Cluster].Groups[group], coefficientRangesOf[task.Cluster],
        "cluster coefficients", coding.Coding(), g.Clusters[task.Cluster].Coefficients);
    }
  });
  return g;
}

} // namespace animgc
