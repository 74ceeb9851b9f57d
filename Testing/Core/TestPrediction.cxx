// The coefficient prediction along the mesh and the temporal prediction of
// the trajectories (PRED): exact where their closed forms say so, lossless
// for the decoded geometry, and safe on corrupt streams.
#include "TestSupport.h"

#include "animgc/Errors.h"
#include "animgc/encoder/RateControl.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/file/FileReader.h"
#include "animgc/format/Container.h"
#include "animgc/methods/CoefficientPrediction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <numeric>
#include <random>
#include <thread>

using namespace animgc;

namespace
{
std::vector<const std::vector<std::uint32_t>*> Pointers(const std::vector<std::vector<std::uint32_t>>& columns)
{
  std::vector<const std::vector<std::uint32_t>*> pointers;
  for (const auto& c : columns)
  {
    pointers.push_back(&c);
  }
  return pointers;
}
} // namespace

TEST(Prediction, ParallelogramsPredictALinearFieldExactly)
{
  // On a grid, a + b - c of a field linear in the grid's coordinates is the
  // field itself: only the traversal's first points cost anything.
  const int nx = 60, ny = 50;
  const PredictionMesh mesh(test::GridTriangles(nx, ny), nx * ny);
  const auto whole = WholeMeshPlan(&mesh);
  const PredictionPlan::Cluster& plan = whole->Clusters.at(0);
  ASSERT_EQ(plan.Order.size(), static_cast<std::size_t>(nx * ny));
  std::vector<std::vector<std::uint32_t>> linear(2, std::vector<std::uint32_t>(nx * ny));
  std::vector<std::vector<std::uint32_t>> random(2, std::vector<std::uint32_t>(nx * ny));
  std::mt19937 rng(3);
  for (int i = 0; i < nx * ny; ++i)
  {
    linear[0][i] = static_cast<std::uint32_t>(7 * (i % nx) + 3 * (i / nx) + 100);
    linear[1][i] = static_cast<std::uint32_t>(1000 - 2 * (i % nx) + 5 * (i / nx));
    random[0][i] = rng() % 4096;
    random[1][i] = rng() % 4096;
  }
  // Either residual coder: the adaptive one (before 1.11) and the counted
  // one (every stream counted from 2^1 values).
  for (std::uint8_t counted : { 0, 1 })
  {
    const LevelCoding coding{ &plan, false, nullptr, counted };
    const Bytes exact = EncodeLevelColumns(Pointers(linear), 12, coding);
    const Bytes noisy = EncodeLevelColumns(Pointers(random), 12, coding);
    // 6000 zero residuals: well under a bit each; random levels: near 12 bits.
    EXPECT_LT(exact.size(), 6000u / 8 / 4) << counted;
    EXPECT_GT(noisy.size(), 6000u * 11 / 8) << counted;
    for (const auto& [columns, stream] : { std::pair{ &linear, &exact }, std::pair{ &random, &noisy } })
    {
      EXPECT_EQ(DecodeLevelColumns(stream->data(), stream->size(), 2, nx * ny, 12, coding, "test"), *columns) << counted;
    }
  }
}

TEST(Prediction, LeastSquaresLearnsTheWeightsOfAnAffineMotion)
{
  // Points that move affinely (a rigid part) have trajectories, hence PCA
  // coefficients, that are linear in their rest positions: every column is
  // a + p . u for a position p of an irregular surface. a + b - c misses by
  // the parallelogram's defect, different at every point; affine weights of
  // four neighbours in general position reproduce 1 and p at once, so the
  // weights that fit the first columns predict the later ones up to the
  // levels' rounding (the least-squares predictor's premise). The first
  // column, with nothing to fit, is predicted by the parallelograms' mean.
  const int nx = 40, ny = 30, columns = 12;
  const PredictionMesh mesh(test::GridTriangles(nx, ny), nx * ny);
  const auto whole = WholeMeshPlan(&mesh);
  const PredictionPlan::Cluster& plan = whole->Clusters.at(0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3), height(0.0, 2.0), direction(-400.0, 400.0);
  std::vector<std::array<double, 3>> rest(nx * ny);
  for (int i = 0; i < nx * ny; ++i)
  {
    rest[i] = { i % nx + jitter(rng), i / nx + jitter(rng), height(rng) };
  }
  std::vector<std::vector<std::uint32_t>> affine(columns, std::vector<std::uint32_t>(nx * ny));
  for (auto& column : affine)
  {
    const double u[3] = { direction(rng), direction(rng), direction(rng) };
    for (int i = 0; i < nx * ny; ++i)
    {
      column[i] = static_cast<std::uint32_t>(std::lround(30000 + u[0] * rest[i][0] + u[1] * rest[i][1] + u[2] * rest[i][2]));
    }
  }
  const auto code = [&](bool leastSquares, std::size_t count)
  {
    CoefficientCoding coding(&plan, leastSquares, CountedResidualsLog2);
    const std::vector<std::vector<std::uint32_t>> head(affine.begin(), affine.begin() + count);
    return EncodeLevelColumns(Pointers(head), 16, coding.Coding());
  };
  EXPECT_EQ(code(true, 1), code(false, 1));
  const std::size_t parallelogram = code(false, columns).size(), leastSquares = code(true, columns).size();
  EXPECT_LT(2 * leastSquares, parallelogram) << leastSquares << " against " << parallelogram;
}

TEST(Prediction, LeastSquaresFitIsKeptAcrossStreams)
{
  // A cluster's columns of several bit counts are several streams: the
  // decoder's fit, updated as it decodes them in order, predicts as the
  // encoder's did, on smooth and on random levels.
  const int nx = 25, ny = 20;
  const PredictionMesh mesh(test::GridTriangles(nx, ny), nx * ny);
  const auto whole = WholeMeshPlan(&mesh);
  const PredictionPlan::Cluster& plan = whole->Clusters.at(0);
  std::mt19937 rng(13);
  std::vector<std::vector<std::uint32_t>> first(3, std::vector<std::uint32_t>(nx * ny)), second = first;
  for (int i = 0; i < nx * ny; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      first[j][i] = static_cast<std::uint32_t>((3000 + (j + 1) * (i % nx) * (i / nx)) % 4000);
      second[j][i] = rng() % 1024;
    }
  }
  for (std::uint8_t counted : { 0, 1 })
  {
    CoefficientCoding encoding(&plan, true, counted);
    const Bytes a = EncodeLevelColumns(Pointers(first), 12, encoding.Coding());
    const Bytes b = EncodeLevelColumns(Pointers(second), 10, encoding.Coding());
    CoefficientCoding decoding(&plan, true, counted);
    EXPECT_EQ(DecodeLevelColumns(a.data(), a.size(), 3, nx * ny, 12, decoding.Coding(), "test"), first) << counted;
    EXPECT_EQ(DecodeLevelColumns(b.data(), b.size(), 3, nx * ny, 10, decoding.Coding(), "test"), second) << counted;
  }
}

namespace
{
/// The least-squares predictions of one cluster's columns as docs/FORMAT.md
/// (PRED, least squares) states them, one position at a time: the stencil
/// from the plan's terms and neighbours, the normal equations' sums, the
/// elimination without pivoting and the back substitution.
class FormatLeastSquares
{
public:
  explicit FormatLeastSquares(const PredictionPlan::Cluster& plan)
    : Plan(plan)
  {
    for (std::size_t k = 0; k < plan.Order.size(); ++k)
    {
      std::vector<std::int64_t> rows;
      std::vector<int> uses;
      int terms = 0;
      for (std::int64_t t = plan.TermOffsets[k]; t < plan.TermOffsets[k + 1]; ++t)
      {
        std::vector<std::int64_t> grown = rows;
        std::vector<int> grownUses = uses;
        for (int corner = 0; corner < 3; ++corner)
        {
          const std::int64_t r = plan.Terms[static_cast<std::size_t>(t)][static_cast<std::size_t>(corner)];
          const auto at = std::find(grown.begin(), grown.end(), r);
          const std::size_t i = static_cast<std::size_t>(at - grown.begin());
          if (at == grown.end())
          {
            grown.push_back(r);
            grownUses.push_back(0);
          }
          grownUses[i] += corner == 2 ? -1 : 1;
        }
        if (grown.size() > 6)
        {
          break;
        }
        rows = grown;
        uses = grownUses;
        ++terms;
      }
      std::vector<double> prior;
      for (int u : uses)
      {
        prior.push_back(static_cast<double>(u) / terms);
      }
      for (std::int64_t n = plan.NeighbourOffsets[k]; n < plan.NeighbourOffsets[k + 1] && rows.size() < 6; ++n)
      {
        const std::int64_t r = plan.Neighbours[static_cast<std::size_t>(n)];
        if (std::find(rows.begin(), rows.end(), r) == rows.end())
        {
          rows.push_back(r);
          prior.push_back(0.0);
        }
      }
      const std::size_t m = rows.empty() ? 0 : rows.size() - 1;
      Stencils.push_back({ rows, prior, std::vector<std::vector<double>>(m, std::vector<double>(m, 0.0)),
        std::vector<double>(m, 0.0) });
    }
  }

  std::int64_t Parallelogram(std::size_t k, const std::vector<std::uint32_t>& l, std::int64_t maxLevel) const
  {
    const std::int64_t n = Plan.TermOffsets[k + 1] - Plan.TermOffsets[k];
    if (n == 0)
    {
      return 0;
    }
    std::int64_t sum = 0;
    for (std::int64_t t = Plan.TermOffsets[k]; t < Plan.TermOffsets[k + 1]; ++t)
    {
      const auto& [a, b, c] = Plan.Terms[static_cast<std::size_t>(t)];
      sum += static_cast<std::int64_t>(l[a]) + l[b] - l[c];
    }
    const std::int64_t q = 2 * sum + n, d = 2 * n;
    return std::clamp<std::int64_t>(q / d - (q % d != 0 && q < 0 ? 1 : 0), 0, maxLevel);
  }

  std::int64_t Predict(std::size_t k, const std::vector<std::uint32_t>& l, std::int64_t maxLevel) const
  {
    const Stencil& s = Stencils[k];
    const int m = static_cast<int>(s.H.size());
    if (Columns == 0 || m < 1)
    {
      return Parallelogram(k, l, maxLevel);
    }
    double trace = 0.0;
    for (int i = 0; i < m; ++i)
    {
      trace += s.G[i][i];
    }
    const double mu = 1e-4 * trace / m + 1e-9;
    std::vector<std::vector<double>> a(m, std::vector<double>(m + 1));
    for (int i = 0; i < m; ++i)
    {
      for (int j = 0; j < m; ++j)
      {
        a[i][j] = s.G[std::min(i, j)][std::max(i, j)] + (i == j ? mu : 0.0);
      }
      a[i][m] = s.H[i] + mu * s.Prior[i + 1];
    }
    for (int p = 0; p < m; ++p)
    {
      for (int i = p + 1; i < m; ++i)
      {
        const double f = a[i][p] / a[p][p];
        for (int j = p; j <= m; ++j)
        {
          a[i][j] -= f * a[p][j];
        }
      }
    }
    std::vector<double> w(m);
    for (int i = m - 1; i >= 0; --i)
    {
      double r = a[i][m];
      for (int j = i + 1; j < m; ++j)
      {
        r -= a[i][j] * w[j];
      }
      w[i] = r / a[i][i];
    }
    const double base = l[s.Rows[0]];
    double y = base;
    for (int i = 0; i < m; ++i)
    {
      y += w[i] * (static_cast<double>(l[s.Rows[i + 1]]) - base);
    }
    if (!(std::abs(y) < 4.0 * static_cast<double>(maxLevel) + 4.0))
    {
      return Parallelogram(k, l, maxLevel);
    }
    return std::clamp<std::int64_t>(std::llround(y), 0, maxLevel);
  }

  int Weights(std::size_t k) const { return static_cast<int>(Stencils[k].H.size()); }

  void Learn(const std::vector<std::uint32_t>& l)
  {
    for (std::size_t k = 0; k < Stencils.size(); ++k)
    {
      Stencil& s = Stencils[k];
      const int m = static_cast<int>(s.H.size());
      for (int i = 0; i < m; ++i)
      {
        const double xi = static_cast<double>(l[s.Rows[i + 1]]) - static_cast<double>(l[s.Rows[0]]);
        for (int j = i; j < m; ++j)
        {
          s.G[i][j] += xi * (static_cast<double>(l[s.Rows[j + 1]]) - static_cast<double>(l[s.Rows[0]]));
        }
        s.H[i] += xi * (static_cast<double>(l[Plan.Order[k]]) - static_cast<double>(l[s.Rows[0]]));
      }
    }
    ++Columns;
  }

private:
  struct Stencil
  {
    std::vector<std::int64_t> Rows;
    std::vector<double> Prior;
    std::vector<std::vector<double>> G; // upper triangle used
    std::vector<double> H;
  };
  const PredictionPlan::Cluster& Plan;
  std::vector<Stencil> Stencils;
  int Columns = 0;
};
} // namespace

TEST(Prediction, LeastSquaresPredictsAsTheFormatSays)
{
  // Every position of every cluster, in every column, against the format's
  // statement of the predictor computed one position at a time: the fit
  // solves all positions' weights together, by vectors of positions with
  // padded systems, which must not change a bit. Triangles and quads in
  // clusters, in stripes or scattered, give systems of every size; the
  // levels are smooth along the rows, with noise.
  std::vector<int> sizes(7, 0);
  for (int run = 0; run < 6; ++run)
  {
    const int cells = run % 3; // triangles, quads, or four triangles around each square's centre
    const bool scattered = run >= 3;
    const int nx = 37, ny = 29, columns = 6;
    Topology topology = test::GridPolygons(nx, ny, cells == 1);
    int points = nx * ny;
    if (cells == 2)
    {
      // Corners of valence 8: more coded neighbours than the plain grid's.
      CellList& polys = topology.Lists[2];
      polys.Connectivity.clear();
      polys.Offsets = { 0 };
      for (int j = 0; j + 1 < ny; ++j)
      {
        for (int i = 0; i + 1 < nx; ++i)
        {
          const std::int64_t a = j * nx + i, b = a + 1, c = a + nx, d = c + 1, centre = points++;
          for (const auto& [p, q] : { std::pair{ a, b }, std::pair{ b, d }, std::pair{ d, c }, std::pair{ c, a } })
          {
            polys.Connectivity.insert(polys.Connectivity.end(), { p, q, centre });
            polys.Offsets.push_back(static_cast<std::int64_t>(polys.Connectivity.size()));
          }
        }
      }
    }
    const PredictionMesh mesh(topology, points);
    std::vector<int> labels(points);
    std::mt19937 rng(static_cast<unsigned>(run) + 5);
    for (int i = 0; i < points; ++i)
    {
      labels[i] = scattered ? static_cast<int>(rng() % 3) : (i % nx) / 13;
    }
    const PredictionPlan plan(mesh, labels, 3);
    for (const PredictionPlan::Cluster& cluster : plan.Clusters)
    {
      const std::size_t rows = cluster.Order.size();
      std::vector<std::vector<std::uint32_t>> levels(columns, std::vector<std::uint32_t>(rows));
      for (int c = 0; c < columns; ++c)
      {
        for (std::size_t r = 0; r < rows; ++r)
        {
          levels[c][r] = static_cast<std::uint32_t>((500 + 3 * (c + 1) * r + rng() % 40) % 4096);
        }
      }
      NeighbourhoodFit fit(cluster);
      FormatLeastSquares reference(cluster);
      int differing = 0;
      for (int c = 0; c < columns; ++c)
      {
        fit.BeginColumn();
        for (std::size_t k = 0; k < rows; ++k)
        {
          differing += fit.Predict(k, levels[c], 4095) != reference.Predict(k, levels[c], 4095);
        }
        fit.LearnColumn(levels[c]);
        reference.Learn(levels[c]);
      }
      EXPECT_EQ(differing, 0);
      for (std::size_t k = 0; k < rows; ++k)
      {
        ++sizes[static_cast<std::size_t>(reference.Weights(k))];
      }
    }
  }
  // Systems of 1 .. 4 weights were all met (so lanes of mixed sizes, padded).
  EXPECT_EQ(std::count_if(sizes.begin() + 1, sizes.begin() + 5, [](int n) { return n > 0; }), 4)
    << sizes[1] << " " << sizes[2] << " " << sizes[3] << " " << sizes[4];
}

TEST(Prediction, AFitOfHugePageBuffersPredictsAsTheFormatSays)
{
  // A cluster of 340 x 320 points: its fit's weights (MaxStencil - 1 = 5
  // doubles a position, CoefficientPrediction.h) and sums pass
  // LargeBufferBytes, so they take the huge-page buffers, which are
  // aligned to a huge page; the predictions stay the format's.
  const int nx = 340, ny = 320, columns = 3;
  const PredictionMesh mesh(test::GridPolygons(nx, ny, false), nx * ny);
  const PredictionPlan plan(mesh, std::vector<int>(nx * ny, 0), 1);
  const PredictionPlan::Cluster& cluster = plan.Clusters[0];
  ASSERT_GE(cluster.Order.size() * 5 * sizeof(double), LargeBufferBytes);
  std::mt19937 rng(17);
  std::vector<std::vector<std::uint32_t>> levels(columns, std::vector<std::uint32_t>(cluster.Order.size()));
  for (int c = 0; c < columns; ++c)
  {
    for (std::size_t r = 0; r < levels[c].size(); ++r)
    {
      levels[c][r] = static_cast<std::uint32_t>((700 + (c + 2) * (r % nx) + 5 * (r / nx) + rng() % 30) % 4096);
    }
  }
  NeighbourhoodFit fit(cluster);
  FormatLeastSquares reference(cluster);
  std::int64_t differing = 0;
  for (int c = 0; c < columns; ++c)
  {
    fit.BeginColumn();
    for (std::size_t k = 0; k < levels[c].size(); ++k)
    {
      differing += fit.Predict(k, levels[c], 4095) != reference.Predict(k, levels[c], 4095);
    }
    fit.LearnColumn(levels[c]);
    reference.Learn(levels[c]);
  }
  EXPECT_EQ(differing, 0);

  const LargeVector<double> large(LargeBufferBytes / sizeof(double), 0.25);
  const LargeVector<double> small(100, 0.5);
  EXPECT_EQ(std::count(large.begin(), large.end(), 0.25), static_cast<std::ptrdiff_t>(large.size()));
  EXPECT_EQ(std::count(small.begin(), small.end(), 0.5), 100);
#if defined(__linux__)
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(large.data()) % HugePageBytes, 0u);
#endif
}

TEST(Prediction, ClustersPredictFromTheirOwnMembersOnly)
{
  // Two clusters interleaved in stripes: a member's levels index its own
  // cluster's rows, and a cluster's plan never names a row beyond them.
  const int nx = 30, ny = 20;
  const PredictionMesh mesh(test::GridTriangles(nx, ny), nx * ny);
  std::vector<int> labels(nx * ny);
  for (int i = 0; i < nx * ny; ++i)
  {
    labels[i] = (i % nx) / 5 % 2;
  }
  const PredictionPlan plan(mesh, labels, 2);
  for (int k = 0; k < 2; ++k)
  {
    const auto& c = plan.Clusters[k];
    const std::int64_t members = std::count(labels.begin(), labels.end(), k);
    ASSERT_EQ(static_cast<std::int64_t>(c.Order.size()), members);
    for (const auto& term : c.Terms)
    {
      for (std::int64_t row : term)
      {
        EXPECT_GE(row, 0);
        EXPECT_LT(row, members);
      }
    }
    // Every member but the first predicts from something.
    for (std::size_t p = 1; p < c.Order.size(); ++p)
    {
      EXPECT_LT(c.TermOffsets[p], c.TermOffsets[p + 1]);
    }
    // Levels linear in the position within the stripe pattern round trip.
    std::vector<std::uint32_t> levels(static_cast<std::size_t>(members));
    for (std::size_t r = 0; r < levels.size(); ++r)
    {
      levels[r] = static_cast<std::uint32_t>((r * 37) % 1024);
    }
    const Bytes coded = EncodeLevelColumns({ &levels }, 10, LevelCoding{ &c, false });
    EXPECT_EQ(DecodeLevelColumns(coded.data(), coded.size(), 1, levels.size(), 10, LevelCoding{ &c, false }, "test")[0],
      levels);
  }
}

namespace
{
void ExpectSamePlans(const PredictionPlan& a, const PredictionPlan& b)
{
  ASSERT_EQ(a.Clusters.size(), b.Clusters.size());
  for (std::size_t j = 0; j < a.Clusters.size(); ++j)
  {
    EXPECT_EQ(a.Clusters[j].Order, b.Clusters[j].Order);
    EXPECT_EQ(a.Clusters[j].TermOffsets, b.Clusters[j].TermOffsets);
    EXPECT_EQ(a.Clusters[j].Terms, b.Clusters[j].Terms);
    EXPECT_EQ(a.Clusters[j].NeighbourOffsets, b.Clusters[j].NeighbourOffsets);
    EXPECT_EQ(a.Clusters[j].Neighbours, b.Clusters[j].Neighbours);
  }
}
} // namespace

TEST(Prediction, ATriangleMeshPlansAsItsMeshGraphDoes)
{
  // Triangles alone take a shorter way to their neighbours than the mesh
  // graph of any cells; a vertex cell (no edge, no triangle) sends the same
  // triangles the graph's way. Shuffled point numbers and three clusters.
  const int nx = 23, ny = 17, points = nx * ny;
  std::vector<std::int64_t> shuffled(points);
  std::iota(shuffled.begin(), shuffled.end(), 0);
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(7));
  Topology triangles = test::GridTriangles(nx, ny);
  for (std::int64_t& id : triangles.Lists[2].Connectivity)
  {
    id = shuffled[static_cast<std::size_t>(id)];
  }
  Topology withVertex = triangles;
  withVertex.Lists[0].Connectivity = { 0 };
  withVertex.Lists[0].Offsets = { 0, 1 };
  std::vector<int> labels(points);
  std::mt19937 rng(11);
  for (int& label : labels)
  {
    label = static_cast<int>(rng() % 3);
  }
  ExpectSamePlans(PredictionPlan(PredictionMesh(triangles, points), labels, 3),
    PredictionPlan(PredictionMesh(withVertex, points), labels, 3));
  // The same triangles as VTK_TRIANGLE cells of an unstructured grid.
  Topology grid;
  grid.Kind = DatasetKind::UnstructuredGrid;
  grid.Lists = { triangles.Lists[2] };
  grid.CellTypes.assign(static_cast<std::size_t>(grid.Lists[0].NumberOfCells()), 5);
  ExpectSamePlans(PredictionPlan(PredictionMesh(grid, points), labels, 3),
    PredictionPlan(PredictionMesh(withVertex, points), labels, 3));
}

TEST(Prediction, AMeshKeepsItsLastPlanForTheSameLabels)
{
  const int nx = 20, ny = 15, points = nx * ny;
  const PredictionMesh mesh(test::GridTriangles(nx, ny), points);
  std::vector<int> labels(points);
  for (int i = 0; i < points; ++i)
  {
    labels[i] = (i % nx) / 4 % 3;
  }
  const std::shared_ptr<const PredictionPlan> first = mesh.PlanFor(labels, 3);
  ExpectSamePlans(*first, PredictionPlan(mesh, labels, 3));
  // The same labels (a copy of the mesh too): the plan made before.
  EXPECT_EQ(mesh.PlanFor(std::vector<int>(labels), 3), first);
  EXPECT_EQ(PredictionMesh(mesh).PlanFor(labels, 3), first);
  // One point moved: a new plan, the plan of the new labels.
  std::vector<int> moved = labels;
  moved[37] = (moved[37] + 1) % 3;
  const std::shared_ptr<const PredictionPlan> second = mesh.PlanFor(moved, 3);
  EXPECT_NE(second, first);
  ExpectSamePlans(*second, PredictionPlan(mesh, moved, 3));
  // The same labels counted as more clusters: another plan as well.
  EXPECT_EQ(mesh.PlanFor(moved, 4)->Clusters.size(), 4u);
  // The first plan lives on with whoever holds it.
  ExpectSamePlans(*first, PredictionPlan(mesh, labels, 3));
}

TEST(Prediction, FitsOfOnePlanShareItsStencilAndNothingElse)
{
  // A cluster's stencil is made once, whichever thread asks first, and kept
  // with the plan; a fit on it after another fit predicts as a fit on a
  // plan of its own (the sums stay each fit's).
  const int nx = 24, ny = 18, points = nx * ny;
  const PredictionMesh mesh(test::GridTriangles(nx, ny), points);
  std::vector<int> labels(points);
  for (int i = 0; i < points; ++i)
  {
    labels[i] = (i / nx) / 6;
  }
  const std::shared_ptr<const PredictionPlan> kept = mesh.PlanFor(labels, 3);
  const PredictionPlan::Cluster& cluster = kept->Clusters.at(1);
  std::vector<const FitStencil*> seen(4, nullptr);
  {
    std::vector<std::thread> askers;
    for (std::size_t t = 0; t < seen.size(); ++t)
    {
      askers.emplace_back([&, t] { seen[t] = &cluster.Stencil(); });
    }
    for (std::thread& asker : askers)
    {
      asker.join();
    }
  }
  for (const FitStencil* stencil : seen)
  {
    EXPECT_EQ(stencil, seen[0]);
  }
  EXPECT_EQ(&mesh.PlanFor(labels, 3)->Clusters.at(1).Stencil(), seen[0]);

  const std::size_t members = cluster.Order.size();
  std::mt19937 rng(17);
  std::vector<std::vector<std::uint32_t>> earlier(4, std::vector<std::uint32_t>(members)), later = earlier;
  for (std::size_t i = 0; i < members; ++i)
  {
    for (std::size_t j = 0; j < earlier.size(); ++j)
    {
      earlier[j][i] = rng() % 2048;
      later[j][i] = static_cast<std::uint32_t>((500 + (j + 2) * (i % nx) * (i / nx + 1)) % 2048);
    }
  }
  CoefficientCoding first(&cluster, true, CountedResidualsLog2);
  EncodeLevelColumns(Pointers(earlier), 11, first.Coding());
  CoefficientCoding second(&cluster, true, CountedResidualsLog2);
  const Bytes shared = EncodeLevelColumns(Pointers(later), 11, second.Coding());
  const PredictionPlan own(mesh, labels, 3);
  EXPECT_NE(&own.Clusters.at(1).Stencil(), seen[0]);
  CoefficientCoding alone(&own.Clusters.at(1), true, CountedResidualsLog2);
  EXPECT_EQ(shared, EncodeLevelColumns(Pointers(later), 11, alone.Coding()));
}

TEST(Prediction, ADegenerateTrianglesEdgeStillJoinsItsPoints)
{
  // (2, 2, 3) has no area but joins 2 and 3, as the mesh graph's edges say:
  // 3 is reached from 2 and predicts from it as its neighbour.
  Topology cells;
  cells.Lists.resize(4);
  cells.Lists[2].Connectivity = { 0, 1, 2, 2, 2, 3 };
  cells.Lists[2].Offsets = { 0, 3, 6 };
  const PredictionMesh mesh(cells, 4);
  const auto whole = WholeMeshPlan(&mesh);
  const PredictionPlan::Cluster& plan = whole->Clusters.at(0);
  ASSERT_EQ(plan.Order, (std::vector<std::int64_t>{ 0, 1, 2, 3 }));
  EXPECT_EQ(std::vector<std::int64_t>(plan.Neighbours.begin() + plan.NeighbourOffsets[3],
              plan.Neighbours.begin() + plan.NeighbourOffsets[4]),
    (std::vector<std::int64_t>{ 2 }));
  // Its prediction is 2's level alone (no parallelogram through the degenerate one).
  ASSERT_EQ(plan.TermOffsets[4] - plan.TermOffsets[3], 1);
  EXPECT_EQ(plan.Terms[static_cast<std::size_t>(plan.TermOffsets[3])], (std::array<std::int64_t, 3>{ 2, 2, 2 }));
}

TEST(Prediction, TimeExtrapolationPredictsLinearMotionExactly)
{
  // A trajectory column moving linearly in time costs almost nothing with
  // the second order; a random one round trips.
  const std::size_t frames = 400;
  std::vector<std::vector<std::uint32_t>> linear(1, std::vector<std::uint32_t>(3 * frames));
  std::vector<std::vector<std::uint32_t>> random(1, std::vector<std::uint32_t>(3 * frames));
  std::mt19937 rng(5);
  for (std::size_t f = 0; f < frames; ++f)
  {
    for (std::size_t k = 0; k < 3; ++k)
    {
      linear[0][3 * f + k] = static_cast<std::uint32_t>(50 + (k + 1) * 9 * f);
      random[0][3 * f + k] = rng() % 65536;
    }
  }
  const LevelCoding inTime{ nullptr, true };
  const Bytes exact = EncodeLevelColumns(Pointers(linear), 16, inTime);
  const Bytes plain = EncodeLevelColumns(Pointers(linear), 16, LevelCoding{});
  EXPECT_LT(exact.size() * 20, plain.size());
  for (const auto& columns : { linear, random })
  {
    const Bytes coded = EncodeLevelColumns(Pointers(columns), 16, inTime);
    EXPECT_EQ(DecodeLevelColumns(coded.data(), coded.size(), 1, 3 * frames, 16, inTime, "test"), columns);
  }
}

TEST(Prediction, DecodedGeometryIsTheSameAndTheFileSmaller)
{
  // Prediction changes how levels are coded, not which: every method that
  // predicts decodes to the same trajectories as without it.
  const int nx = 24, ny = 18, frames = 30;
  Sequence s;
  s.NumberOfPoints = nx * ny;
  s.Trajectories = test::WavingSheet(nx, ny, frames);
  for (int f = 0; f < frames; ++f)
  {
    s.Times.push_back(f);
  }
  for (const Topology& cells : { test::GridTriangles(nx, ny), test::GridPolygons(nx, ny, true) })
  for (Method method : { Method::PCA, Method::CPCA, Method::SCPCA, Method::OPCA })
  for (CoefficientPrediction prediction : { CoefficientPrediction::Parallelogram, CoefficientPrediction::LeastSquares })
  {
    s.Cells = cells;
    EncoderOptions plain;
    plain.Codec = method;
    plain.Rate = { 99.99, 0, 14 };
    plain.Prediction = CoefficientPrediction::None;
    plain.TemporalPrediction = false;
    EncoderOptions predicted = plain;
    predicted.Prediction = prediction;
    predicted.TemporalPrediction = true;
    const EncodedFile a = EncodeSequence(s, plain);
    const EncodedFile b = EncodeSequence(s, predicted);
    const CompressedSequence da = CompressedSequence::FromBytes(a.File);
    const CompressedSequence db = CompressedSequence::FromBytes(b.File);
    EXPECT_EQ(da.Trajectories(), db.Trajectories()) << MethodName(method);
    EXPECT_LT(b.GeometryBytes, a.GeometryBytes) << MethodName(method);
    const bool hasPrediction = std::any_of(
      db.Chunks.begin(), db.Chunks.end(), [](const ChunkSummary& c) { return c.Type == "PRED"; });
    EXPECT_TRUE(hasPrediction) << MethodName(method);
  }
}

TEST(Prediction, ResidualsCountedOrAdaptiveDecodeToTheSameGeometry)
{
  // Which streams take the counted coder changes their bytes, not their
  // levels: files with none counted (as before 1.11), the default's
  // threshold (none of these streams reaches 2^14 values) and every stream
  // counted decode to the same trajectories, and PRED says which.
  const int nx = 24, ny = 18, frames = 30;
  Sequence s;
  s.NumberOfPoints = nx * ny;
  s.Trajectories = test::WavingSheet(nx, ny, frames);
  s.Cells = test::GridTriangles(nx, ny);
  for (int f = 0; f < frames; ++f)
  {
    s.Times.push_back(f);
  }
  for (Method method : { Method::PCA, Method::SCPCA })
  for (CoefficientPrediction prediction : { CoefficientPrediction::Parallelogram, CoefficientPrediction::LeastSquares })
  {
    SCOPED_TRACE(MethodName(method));
    EncoderOptions o;
    o.Codec = method;
    o.Rate = { 99.99, 0, 14 };
    o.Prediction = prediction;
    o.SmallerPrediction = false;
    std::vector<Bytes> files;
    for (std::uint8_t from : { std::uint8_t(0), CountedResidualsLog2, std::uint8_t(1) })
    {
      o.CountedResidualsFromLog2 = from;
      files.push_back(EncodeSequence(s, o).File);
      const std::vector<Chunk> chunks = ParseContainer(files.back());
      const auto pred = std::find_if(chunks.begin(), chunks.end(), [](const Chunk& c) { return c.Type == "PRED"; });
      ASSERT_NE(pred, chunks.end());
      ByteReader r = pred->Reader();
      EXPECT_EQ(ParsePrediction(r).CountedFromLog2, from);
    }
    EXPECT_EQ(files[0].size(), files[1].size()); // the same streams, PRED's third byte aside
    EXPECT_NE(files[2], files[1]);
    const Eigen::MatrixXd adaptive = CompressedSequence::FromBytes(files[0]).Trajectories();
    for (std::size_t k = 1; k < files.size(); ++k)
    {
      EXPECT_EQ(CompressedSequence::FromBytes(files[k]).Trajectories(), adaptive) << k;
    }
  }
}

TEST(Prediction, AParsedPredictionOfTwoBytesCodesItsResidualsAdaptively)
{
  // 1.10's PRED (two bytes) against 1.11's; a third byte for no prediction
  // along the mesh, or a threshold beyond 2^40, is refused.
  const auto parse = [](const Bytes& payload)
  { return ParsePrediction(ByteReader(payload.data(), payload.size(), "PRED")); };
  EXPECT_EQ(parse({ 1, 1 }).CountedFromLog2, 0);
  EXPECT_EQ(parse({ 2, 0, 14 }).CountedFromLog2, 14);
  EXPECT_EQ(parse(SerializePrediction({ CoefficientPrediction::LeastSquares, true, 9 })).CountedFromLog2, 9);
  EXPECT_EQ(SerializePrediction({ CoefficientPrediction::None, true, 14 }).size(), 2u);
  EXPECT_THROW(parse({ 0, 1, 14 }), FormatError);
  EXPECT_THROW(parse({ 2, 0, 41 }), FormatError);
  EXPECT_THROW(parse({ 2, 0, 14, 0 }), FormatError);
}

TEST(Prediction, TheRateControlKeepsTheSmallerOfTheTwoPredictions)
{
  // SmallerPrediction: with least squares asked for, the file is the
  // smaller of the files each prediction alone makes, byte for byte (both
  // decode to the same geometry, so the corrections of a vertex bound are
  // the same too). The waving sheet's few columns favour the parallelogram;
  // an irregular surface moving affinely favours the fit (its premise).
  const int nx = 24, ny = 18, frames = 30;
  Sequence waving;
  waving.NumberOfPoints = nx * ny;
  waving.Trajectories = test::WavingSheet(nx, ny, frames);
  Sequence affine = waving;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3), height(0.0, 3.0), entry(-1.0, 1.0);
  Eigen::MatrixXd rest(nx * ny, 3);
  for (int i = 0; i < nx * ny; ++i)
  {
    rest.row(i) << i % nx + jitter(rng), i / nx + jitter(rng), height(rng);
  }
  Eigen::MatrixXd moved(nx * ny, 3 * frames);
  for (int f = 0; f < frames; ++f)
  {
    Eigen::Matrix3d map = Eigen::Matrix3d::Identity();
    for (int k = 0; k < 9; ++k)
    {
      map(k / 3, k % 3) += 0.4 * entry(rng);
    }
    moved.middleCols(3 * f, 3) = rest * map.transpose();
  }
  affine.Trajectories = moved;
  int parallelogramKept = 0, leastSquaresKept = 0;
  for (Sequence* s : { &waving, &affine })
  {
    s->Cells = test::GridTriangles(nx, ny);
    s->Times.clear();
    for (int f = 0; f < frames; ++f)
    {
      s->Times.push_back(f);
    }
    for (Method method : { Method::PCA, Method::SCPCA })
    for (double bound : { 0.0, 0.002 })
    {
      EncoderOptions fit;
      fit.Codec = method;
      fit.Rate = { 99.99, 0, 12 };
      fit.SmallerPrediction = false;
      EncoderOptions parallelogram = fit;
      parallelogram.Prediction = CoefficientPrediction::Parallelogram;
      EncoderOptions smaller = fit;
      smaller.SmallerPrediction = true;
      RateTarget target;
      target.MaxVertexError = bound;
      const Bytes a = EncodeToTarget(*s, fit, target).File.File;
      const Bytes b = EncodeToTarget(*s, parallelogram, target).File.File;
      ASSERT_NE(a, b);
      EXPECT_EQ(EncodeToTarget(*s, smaller, target).File.File, b.size() < a.size() ? b : a)
        << MethodName(method) << " " << bound;
      EXPECT_EQ(CompressedSequence::FromBytes(a).Trajectories(), CompressedSequence::FromBytes(b).Trajectories());
      (b.size() < a.size() ? parallelogramKept : leastSquaresKept) += 1;
    }
  }
  // Both outcomes were met, so both paths were checked.
  EXPECT_GT(parallelogramKept, 0);
  EXPECT_GT(leastSquaresKept, 0);
}

TEST(Prediction, CorruptStreamsAreFormatErrorsNotCrashes)
{
  const int nx = 20, ny = 20;
  const PredictionMesh mesh(test::GridTriangles(nx, ny), nx * ny);
  const auto whole = WholeMeshPlan(&mesh);
  const PredictionPlan::Cluster& plan = whole->Clusters.at(0);
  std::vector<std::uint32_t> levels(nx * ny);
  for (std::size_t i = 0; i < levels.size(); ++i)
  {
    levels[i] = static_cast<std::uint32_t>((i * 13) % 256);
  }
  std::mt19937 rng(11);
  for (int kind = 0; kind < 3; ++kind)
  {
    // The least-squares fit learns while it decodes: a fresh one per stream.
    const auto coding = [&]
    {
      return std::make_unique<CoefficientCoding>(kind == 2 ? &plan : nullptr, true, CountedResidualsLog2);
    };
    const auto levelCoding = [&](CoefficientCoding& fit)
    { return kind == 0 ? LevelCoding{ &plan, false } : kind == 1 ? LevelCoding{ nullptr, true } : fit.Coding(); };
    const auto encoding = coding();
    const Bytes coded = EncodeLevelColumns({ &levels, &levels }, 8, levelCoding(*encoding));
    for (int trial = 0; trial < 200; ++trial)
    {
      Bytes broken = coded;
      broken[rng() % broken.size()] ^= static_cast<std::uint8_t>(1 + rng() % 255);
      broken.resize(broken.size() - rng() % (broken.size() / 2 + 1));
      try
      {
        const auto decoding = coding();
        const auto out =
          DecodeLevelColumns(broken.data(), broken.size(), 2, levels.size(), 8, levelCoding(*decoding), "broken");
        for (std::uint32_t v : out[0])
        {
          EXPECT_LE(v, 255u);
        }
      }
      catch (const FormatError&)
      {
      }
    }
    // Far more levels than the stream could hold are refused before decoding.
    const auto decoding = coding();
    EXPECT_THROW(
      DecodeLevelColumns(coded.data(), 1, 100000, levels.size(), 8, levelCoding(*decoding), "short"), FormatError);
  }
}

TEST(Prediction, PointCloudsFallBackToNoCoefficientPrediction)
{
  // Without cells a point has no neighbours: the coefficients are coded as
  // without prediction, so the file is the same whichever is asked for.
  Sequence s;
  s.Cells.Lists.resize(4);
  s.NumberOfPoints = 300;
  s.Trajectories = test::ExactRankTrajectories(300, 20, 4, 9);
  for (int f = 0; f < 20; ++f)
  {
    s.Times.push_back(f);
  }
  for (CoefficientPrediction prediction : { CoefficientPrediction::Parallelogram, CoefficientPrediction::LeastSquares })
  {
    EncoderOptions predicted;
    predicted.Codec = Method::SCPCA;
    predicted.Prediction = prediction;
    EncoderOptions none = predicted;
    none.Prediction = CoefficientPrediction::None;
    EXPECT_EQ(EncodeSequence(s, predicted).File, EncodeSequence(s, none).File);
  }
}
