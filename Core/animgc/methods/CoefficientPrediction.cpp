#include "animgc/methods/CoefficientPrediction.h"

#include "animgc/Errors.h"
#include "animgc/GroupByKey.h"
#include "animgc/analysis/MeshGraph.h"
#include "animgc/coding/CountedCoder.h"
#include "animgc/coding/MeshConnectivity.h"
#include "animgc/coding/Quantizer.h"
#include "animgc/coding/RangeCoder.h"
#include "animgc/parallel/Threads.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace animgc
{

namespace
{
/// floor(a / b) for b > 0.
inline std::int64_t FloorDivide(std::int64_t a, std::int64_t b)
{
  const std::int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

/// The mean of n terms whose sum is sum, rounded half up: floor((2 sum + n) / 2n).
/// For the usual counts (1-6 terms of levels below 2^32) by a product with
/// the divisor's reciprocal, without a branch on n: the jump table a switch
/// on n made was the closed-loop decode's costliest line (its mispredictions).
std::int64_t RoundedMean(std::int64_t sum, std::int64_t n)
{
  constexpr int MaxFastTerms = 6;
  constexpr std::int64_t maxSum = std::int64_t(MaxFastTerms) * 2 * (std::int64_t(1) << 32);
  if (n > MaxFastTerms || sum >= maxSum || sum <= -maxSum)
  {
    return FloorDivide(2 * sum + n, 2 * n);
  }
  // x = 2 sum + n + bias 2n >= 0 and below 2^41; floor(x / d) = (x M_d) >> 45
  // for M_d = floor(2^45 / d) + 1: the product's error is below x / 2^45 <
  // 1/16, less than the 1/d a fraction of x / d stays below 1 by.
  constexpr std::int64_t bias = std::int64_t(1) << 37;
  constexpr int shift = 45;
  static constexpr std::array<std::uint64_t, MaxFastTerms + 1> reciprocal = [] {
    std::array<std::uint64_t, MaxFastTerms + 1> m{};
    for (int terms = 1; terms <= MaxFastTerms; ++terms)
    {
      m[terms] = (std::uint64_t(1) << shift) / std::uint64_t(2 * terms) + 1;
    }
    return m;
  }();
  const auto x = static_cast<std::uint64_t>(2 * sum + n + bias * 2 * n);
  const auto quotient = static_cast<std::int64_t>((static_cast<unsigned __int128>(x) * reciprocal[n]) >> shift);
  return quotient - bias;
}

/// The level the plan predicts at position k from the levels already known.
std::int64_t Predict(const PredictionPlan::Cluster& plan, std::size_t k, const std::vector<std::uint32_t>& levels,
  std::uint32_t maxLevel)
{
  const std::int64_t begin = plan.TermOffsets[k], end = plan.TermOffsets[k + 1];
  if (begin == end)
  {
    return 0;
  }
  std::int64_t sum = 0;
  for (std::int64_t t = begin; t < end; ++t)
  {
    const auto& [a, b, c] = plan.Terms[static_cast<std::size_t>(t)];
    sum += static_cast<std::int64_t>(levels[static_cast<std::size_t>(a)]) + levels[static_cast<std::size_t>(b)] -
      levels[static_cast<std::size_t>(c)];
  }
  // The mean, rounded half up, within the column's levels.
  const std::int64_t n = end - begin;
  return std::clamp<std::int64_t>(RoundedMean(sum, n), 0, maxLevel);
}
/// The points that predict position k (at most MaxStencil): those of its
/// parallelograms (whole terms, in the plan's order), then its other coded
/// neighbours; prior: the weights of the parallelograms' mean (sum 1).
constexpr int MaxStencil = 6;
constexpr int MaxWeights = MaxStencil - 1; // the stencil's first point is the base

/// The number of weights of position k of a stencil CSR (-1 for an empty stencil).
int WeightCount(const LargeVector<std::int64_t>& stencilOffsets, std::size_t k)
{
  return static_cast<int>(stencilOffsets[k + 1] - stencilOffsets[k]) - 1;
}
int StencilOf(const PredictionPlan::Cluster& plan, std::size_t k, std::array<std::int64_t, MaxStencil>& rows,
  std::array<double, MaxStencil>& prior)
{
  int count = 0;
  int terms = 0;
  std::array<int, MaxStencil> uses{};
  for (std::int64_t t = plan.TermOffsets[k]; t < plan.TermOffsets[k + 1]; ++t)
  {
    const auto& term = plan.Terms[static_cast<std::size_t>(t)];
    std::array<std::int64_t, MaxStencil> extended = rows;
    std::array<int, MaxStencil> extendedUses = uses;
    int extendedCount = count;
    bool fits = true;
    for (int corner = 0; corner < 3 && fits; ++corner)
    {
      const int sign = corner == 2 ? -1 : 1;
      int i = 0;
      while (i < extendedCount && extended[static_cast<std::size_t>(i)] != term[static_cast<std::size_t>(corner)])
      {
        ++i;
      }
      if (i == extendedCount)
      {
        if (extendedCount == MaxStencil)
        {
          fits = false;
          break;
        }
        extended[static_cast<std::size_t>(extendedCount++)] = term[static_cast<std::size_t>(corner)];
      }
      extendedUses[static_cast<std::size_t>(i)] += sign;
    }
    if (!fits)
    {
      break;
    }
    rows = extended;
    uses = extendedUses;
    count = extendedCount;
    ++terms;
  }
  for (int i = 0; i < count; ++i)
  {
    prior[static_cast<std::size_t>(i)] = static_cast<double>(uses[static_cast<std::size_t>(i)]) / terms;
  }
  // Then the other coded neighbours, with no weight in the prior.
  for (std::int64_t n = plan.NeighbourOffsets[k]; n < plan.NeighbourOffsets[k + 1] && count < MaxStencil; ++n)
  {
    const std::int64_t r = plan.Neighbours[static_cast<std::size_t>(n)];
    if (std::find(rows.begin(), rows.begin() + count, r) == rows.begin() + count)
    {
      rows[static_cast<std::size_t>(count)] = r;
      prior[static_cast<std::size_t>(count++)] = 0.0;
    }
  }
  return count;
}

/// The ridge weight, relative to the mean diagonal of the normal equations
/// (measured on cow: 1e-5 .. 1e-3 within 0.3 %, 3e-2 1.5 % larger files).
constexpr double RidgeFraction = 1e-4;

/// The temporal prediction of level i of a trajectory column (3 values per frame).
std::int64_t PredictInTime(const std::vector<std::uint32_t>& levels, std::size_t i, int order, std::uint32_t maxLevel)
{
  if (order == 0 || i < 3)
  {
    return 0;
  }
  const std::int64_t previous = levels[i - 3];
  if (order == 1 || i < 6)
  {
    return previous;
  }
  return std::clamp<std::int64_t>(2 * previous - levels[i - 6], 0, maxLevel);
}

constexpr int TemporalOrders = 3;

/// Estimated bits of a residual: its bit length, as IntegerModel codes it.
double ResidualCost(std::int64_t residual)
{
  return std::log2(1.0 + 2.0 * static_cast<double>(residual < 0 ? -residual : residual));
}

/// The triangles of cells that are all triangles (polygons of three points
/// in a vtkPolyData, VTK_TRIANGLE cells in an unstructured grid), none
/// degenerate and every corner a point; nothing otherwise. Their mesh
/// graph is then the triangles' edges alone.
std::optional<std::vector<std::array<std::int64_t, 3>>> PlainTriangles(const Topology& cells, std::int64_t points)
{
  // BuildMeshGraph reads a polydata's first four lists (vertices, lines,
  // polygons, strips) and an unstructured grid's one, where a cell without
  // a type is no triangle.
  std::size_t triangleList = 0;
  if (cells.Kind == DatasetKind::PolyData)
  {
    triangleList = 2;
    for (std::size_t l = 0; l < cells.Lists.size() && l < 4; ++l)
    {
      if (l != triangleList && cells.Lists[l].NumberOfCells() > 0)
      {
        return std::nullopt;
      }
    }
  }
  else if (cells.Lists.empty() || static_cast<std::int64_t>(cells.CellTypes.size()) != cells.Lists[0].NumberOfCells())
  {
    return std::nullopt;
  }
  if (triangleList >= cells.Lists.size() || !IsTriangleList(cells, triangleList))
  {
    return std::nullopt;
  }
  const CellList& list = cells.Lists[triangleList];
  std::vector<std::array<std::int64_t, 3>> out;
  out.reserve(static_cast<std::size_t>(list.NumberOfCells()));
  for (std::int64_t cell = 0; cell < list.NumberOfCells(); ++cell)
  {
    const std::int64_t begin = list.Offsets[static_cast<std::size_t>(cell)];
    if (begin < 0 || begin + 3 > static_cast<std::int64_t>(list.Connectivity.size()))
    {
      return std::nullopt;
    }
    const std::int64_t* ids = list.Connectivity.data() + begin;
    const std::array<std::int64_t, 3> t{ ids[0], ids[1], ids[2] };
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0] ||
      std::any_of(t.begin(), t.end(), [points](std::int64_t v) { return v < 0 || v >= points; }))
    {
      return std::nullopt;
    }
    out.push_back(t);
  }
  return out;
}

/// Points per piece of the neighbour lists' threads.
constexpr std::int64_t NeighbourPiece = 1 << 16;
} // namespace

PredictionMesh::PredictionMesh(const Topology& cells, std::int64_t numberOfPoints)
  : Points(numberOfPoints)
{
  const std::size_t points = static_cast<std::size_t>(numberOfPoints);
  std::optional<std::vector<std::array<std::int64_t, 3>>> plain = PlainTriangles(cells, numberOfPoints);
  std::optional<MeshGraph> graph; // cells other than triangles: their edges are not the triangles'
  if (plain)
  {
    Triangles = std::move(*plain);
  }
  else
  {
    // The prediction never reads the triangles' edges.
    graph.emplace(BuildMeshGraph(cells, numberOfPoints, /*withTriangleEdges=*/false));
    Triangles = std::move(graph->Triangles);
  }
  // Each point's triangles (CSR).
  GroupByKey<std::int64_t>(points, [this](const auto& emit) {
    for (std::size_t t = 0; t < Triangles.size(); ++t)
    {
      for (std::int64_t v : Triangles[t])
      {
        emit(static_cast<std::size_t>(v), static_cast<std::int64_t>(t));
      }
    }
  }, PointTriangleOffsets, PointTriangles);

  // Each point's neighbours, ascending: the graph's edges in its order, or
  // the other corners of the point's triangles (the same set).
  NeighbourOffsets.assign(points + 1, 0);
  if (graph)
  {
    for (std::size_t p = 0; p < points; ++p)
    {
      NeighbourOffsets[p + 1] = graph->IncidentOffsets[p + 1];
    }
    Neighbours.resize(graph->IncidentEdges.size());
    for (std::size_t p = 0; p < points; ++p)
    {
      for (std::int64_t k = graph->IncidentOffsets[p]; k < graph->IncidentOffsets[p + 1]; ++k)
      {
        const auto& edge = graph->Edges[static_cast<std::size_t>(graph->IncidentEdges[static_cast<std::size_t>(k)])];
        Neighbours[static_cast<std::size_t>(k)] = edge[0] == static_cast<std::int64_t>(p) ? edge[1] : edge[0];
      }
    }
    graph.reset();
  }
  else
  {
    // Counted, then written: each piece of points sorts its own lists.
    const auto cornersOf = [this](std::int64_t p, std::vector<std::int64_t>& out)
    {
      out.clear();
      for (std::int64_t k = PointTriangleOffsets[static_cast<std::size_t>(p)];
           k < PointTriangleOffsets[static_cast<std::size_t>(p) + 1]; ++k)
      {
        for (std::int64_t v : Triangles[static_cast<std::size_t>(PointTriangles[static_cast<std::size_t>(k)])])
        {
          if (v != p)
          {
            out.push_back(v);
          }
        }
      }
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
    };
    ForEachRange(numberOfPoints, NeighbourPiece, [&](std::int64_t first, std::int64_t size) {
      std::vector<std::int64_t> corners;
      for (std::int64_t p = first; p < first + size; ++p)
      {
        cornersOf(p, corners);
        NeighbourOffsets[static_cast<std::size_t>(p) + 1] = static_cast<std::int64_t>(corners.size());
      }
    });
    std::partial_sum(NeighbourOffsets.begin(), NeighbourOffsets.end(), NeighbourOffsets.begin());
    Neighbours.resize(static_cast<std::size_t>(NeighbourOffsets.back()));
    ForEachRange(numberOfPoints, NeighbourPiece, [&](std::int64_t first, std::int64_t size) {
      std::vector<std::int64_t> corners;
      for (std::int64_t p = first; p < first + size; ++p)
      {
        cornersOf(p, corners);
        std::copy(corners.begin(), corners.end(), Neighbours.begin() + NeighbourOffsets[static_cast<std::size_t>(p)]);
      }
    });
  }

  // Breadth first over the points: a point's triangle corners, then its
  // other neighbours (edges of cells without triangles), so that a point's
  // coded neighbours usually close parallelograms around it.
  Position.assign(points, -1);
  Traversal.reserve(points);
  const auto reach = [&](std::int64_t v)
  {
    if (Position[static_cast<std::size_t>(v)] < 0)
    {
      Position[static_cast<std::size_t>(v)] = static_cast<std::int64_t>(Traversal.size());
      Traversal.push_back(v);
    }
  };
  std::size_t head = 0;
  for (std::int64_t seed = 0; seed < numberOfPoints; ++seed)
  {
    reach(seed);
    while (head < Traversal.size())
    {
      const std::int64_t p = Traversal[head++];
      for (std::int64_t k = PointTriangleOffsets[p]; k < PointTriangleOffsets[p + 1]; ++k)
      {
        for (std::int64_t v : Triangles[static_cast<std::size_t>(PointTriangles[static_cast<std::size_t>(k)])])
        {
          reach(v);
        }
      }
      for (std::int64_t k = NeighbourOffsets[p]; k < NeighbourOffsets[p + 1]; ++k)
      {
        reach(Neighbours[static_cast<std::size_t>(k)]);
      }
    }
  }
}

std::shared_ptr<const PredictionPlan> PredictionMesh::PlanFor(const std::vector<int>& labels, int clusters) const
{
  const std::lock_guard<std::mutex> hold(Last->Lock);
  if (!Last->Plan || Last->Clusters != clusters || Last->Labels != labels)
  {
    Last->Plan.reset(); // before the new one is made: one plan at a time
    Last->Plan = std::make_shared<const PredictionPlan>(*this, labels, clusters);
    Last->Labels = labels;
    Last->Clusters = clusters;
  }
  return Last->Plan;
}

PredictionPlan::PredictionPlan(const PredictionMesh& mesh, const std::vector<int>& labels, int clusters)
{
  const std::size_t points = static_cast<std::size_t>(mesh.NumberOfPoints());
  if (labels.size() != points)
  {
    throw InputError("the prediction's labels are not one per point");
  }
  // Each point's row among its cluster's members (ascending indices).
  std::vector<std::int64_t> row(points);
  std::vector<std::int64_t> count(static_cast<std::size_t>(clusters), 0);
  for (std::size_t p = 0; p < points; ++p)
  {
    row[p] = count[static_cast<std::size_t>(labels[p])]++;
  }
  Clusters.resize(static_cast<std::size_t>(clusters));
  // Each cluster's members in traversal order, so that a cluster's thread
  // does not read every point's label.
  std::vector<std::int64_t> memberOffsets, traversed;
  GroupByKey<std::int64_t>(static_cast<std::size_t>(clusters), [&mesh, &labels](const auto& emit) {
    for (std::int64_t v : mesh.Traversal)
    {
      emit(static_cast<std::size_t>(labels[static_cast<std::size_t>(v)]), v);
    }
  }, memberOffsets, traversed);
  const auto& triangles = mesh.Triangles;
  // A cluster's plan reads its own members in traversal order alone: a cluster per thread.
  ForEachPiece(clusters, [&](std::int64_t j) {
    const int label = static_cast<int>(j);
    Cluster& plan = Clusters[static_cast<std::size_t>(j)];
    plan.Order.reserve(static_cast<std::size_t>(count[static_cast<std::size_t>(j)]));
    plan.TermOffsets.reserve(static_cast<std::size_t>(count[static_cast<std::size_t>(j)]) + 1);
    plan.NeighbourOffsets.reserve(static_cast<std::size_t>(count[static_cast<std::size_t>(j)]) + 1);
    plan.TermOffsets.push_back(0);
    plan.NeighbourOffsets.push_back(0);
    for (std::int64_t member = memberOffsets[static_cast<std::size_t>(j)]; member < memberOffsets[static_cast<std::size_t>(j) + 1]; ++member)
    {
      const std::int64_t v = traversed[static_cast<std::size_t>(member)];
      const std::int64_t position = mesh.Position[static_cast<std::size_t>(v)];
      const auto coded = [&](std::int64_t u)
      { return labels[static_cast<std::size_t>(u)] == label && mesh.Position[static_cast<std::size_t>(u)] < position; };
      const std::size_t first = plan.Terms.size();
      const auto term = [&](std::int64_t a, std::int64_t b, std::int64_t c)
      {
        plan.Terms.push_back(
          { row[static_cast<std::size_t>(a)], row[static_cast<std::size_t>(b)], row[static_cast<std::size_t>(c)] });
      };
      const std::int64_t* own = mesh.PointTriangles.data() + mesh.PointTriangleOffsets[v];
      const std::int64_t* ownEnd = mesh.PointTriangles.data() + mesh.PointTriangleOffsets[v + 1];
      for (const std::int64_t* t = own; t != ownEnd; ++t)
      {
        const auto& tri = triangles[static_cast<std::size_t>(*t)];
        const int corner = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
        const std::int64_t a = tri[(corner + 1) % 3], b = tri[(corner + 2) % 3];
        if (!coded(a) || !coded(b))
        {
          continue;
        }
        // The triangles across the edge (a, b) opposite to v: a's triangles
        // that have b, in triangle order (a quad's diagonal is no edge of the
        // graph, so the graph's edges cannot say).
        for (std::int64_t k = mesh.PointTriangleOffsets[a]; k < mesh.PointTriangleOffsets[a + 1]; ++k)
        {
          const auto& across = triangles[static_cast<std::size_t>(mesh.PointTriangles[static_cast<std::size_t>(k)])];
          if (across[0] != b && across[1] != b && across[2] != b)
          {
            continue;
          }
          for (std::int64_t c : across)
          {
            if (c != a && c != b && c != v && coded(c))
            {
              term(a, b, c);
            }
          }
        }
      }
      if (plan.Terms.size() == first)
      {
        for (const std::int64_t* t = own; t != ownEnd; ++t)
        {
          for (std::int64_t u : triangles[static_cast<std::size_t>(*t)])
          {
            if (u != v && coded(u))
            {
              term(u, u, u);
            }
          }
        }
      }
      if (plan.Terms.size() == first)
      {
        for (std::int64_t k = mesh.NeighbourOffsets[v]; k < mesh.NeighbourOffsets[v + 1]; ++k)
        {
          const std::int64_t u = mesh.Neighbours[static_cast<std::size_t>(k)];
          if (coded(u))
          {
            term(u, u, u);
          }
        }
      }
      if (plan.Terms.size() == first && !plan.Order.empty())
      {
        const std::int64_t previous = plan.Order.back();
        plan.Terms.push_back({ previous, previous, previous });
      }
      for (std::int64_t k = mesh.NeighbourOffsets[v]; k < mesh.NeighbourOffsets[v + 1]; ++k)
      {
        const std::int64_t u = mesh.Neighbours[static_cast<std::size_t>(k)];
        if (coded(u))
        {
          plan.Neighbours.push_back(row[static_cast<std::size_t>(u)]);
        }
      }
      plan.Order.push_back(row[static_cast<std::size_t>(v)]);
      plan.TermOffsets.push_back(static_cast<std::int64_t>(plan.Terms.size()));
      plan.NeighbourOffsets.push_back(static_cast<std::int64_t>(plan.Neighbours.size()));
    }
    // Their growth left up to twice the room: the plan lives through the encode.
    plan.Terms.shrink_to_fit();
    plan.Neighbours.shrink_to_fit();
  });
}

const FitStencil& PredictionPlan::Cluster::Stencil() const
{
  std::call_once(Slot->Made, [&] { Slot->Stencil = std::make_shared<const FitStencil>(*this); });
  return *Slot->Stencil;
}

FitStencil::FitStencil(const PredictionPlan::Cluster& plan)
{
  std::array<std::int64_t, MaxStencil> rows{};
  std::array<double, MaxStencil> prior{};
  Offsets.reserve(plan.Order.size() + 1);
  SumOffsets.reserve(plan.Order.size() + 1);
  Offsets.push_back(0);
  SumOffsets.push_back(0);
  for (std::size_t k = 0; k < plan.Order.size(); ++k)
  {
    const int count = StencilOf(plan, k, rows, prior);
    Rows.insert(Rows.end(), rows.begin(), rows.begin() + count);
    Prior.insert(Prior.end(), prior.begin(), prior.begin() + count);
    Offsets.push_back(static_cast<std::int64_t>(Rows.size()));
    const std::int64_t m = std::max(0, count - 1);
    SumOffsets.push_back(SumOffsets.back() + m * (m + 1) / 2 + m);
    if (m >= 1)
    {
      SolveOrder.push_back(static_cast<std::int64_t>(k));
    }
  }
  // Kept with the plan: without the room their growth left.
  Rows.shrink_to_fit();
  Prior.shrink_to_fit();
  SolveOrder.shrink_to_fit();
  std::stable_sort(SolveOrder.begin(), SolveOrder.end(), [&](std::int64_t p, std::int64_t q) {
    return WeightCount(Offsets, static_cast<std::size_t>(p)) < WeightCount(Offsets, static_cast<std::size_t>(q));
  });
}

NeighbourhoodFit::NeighbourhoodFit(const PredictionPlan::Cluster& plan)
  : Plan(plan)
  , Stencil(plan.Stencil())
  , Sums(static_cast<std::size_t>(Stencil.SumOffsets.back()), 0.0)
{
}

std::int64_t NeighbourhoodFit::Predict(std::size_t k, const std::vector<std::uint32_t>& levels, std::uint32_t maxLevel) const
{
  const std::int64_t* rows = Stencil.Rows.data() + Stencil.Offsets[k];
  const int m = WeightCount(Stencil.Offsets, k);
  if (Columns == 0 || m < 1)
  {
    return animgc::Predict(Plan, k, levels, maxLevel);
  }
  const double* w = Weights.data() + k * MaxWeights;
  const double base = levels[static_cast<std::size_t>(rows[0])];
  double prediction = base;
  for (int i = 0; i < m; ++i)
  {
    prediction += w[i] * (static_cast<double>(levels[static_cast<std::size_t>(rows[i + 1])]) - base);
  }
  if (!(std::abs(prediction) < 4.0 * static_cast<double>(maxLevel) + 4.0))
  {
    return animgc::Predict(Plan, k, levels, maxLevel);
  }
  return std::clamp<std::int64_t>(std::llround(prediction), 0, maxLevel);
}

void NeighbourhoodFit::Learn(std::size_t k, const std::vector<std::uint32_t>& levels)
{
  const std::int64_t* rows = Stencil.Rows.data() + Stencil.Offsets[k];
  const int m = WeightCount(Stencil.Offsets, k);
  if (m < 1)
  {
    return;
  }
  const double base = levels[static_cast<std::size_t>(rows[0])];
  double x[MaxWeights];
  for (int i = 0; i < m; ++i)
  {
    x[i] = static_cast<double>(levels[static_cast<std::size_t>(rows[i + 1])]) - base;
  }
  const double target = static_cast<double>(levels[static_cast<std::size_t>(Plan.Order[k])]) - base;
  double* sums = Sums.data() + Stencil.SumOffsets[k];
  for (int i = 0, u = 0; i < m; ++i)
  {
    for (int j = i; j < m; ++j, ++u)
    {
      sums[u] += x[i] * x[j];
    }
  }
  for (int i = 0; i < m; ++i)
  {
    sums[m * (m + 1) / 2 + i] += x[i] * target;
  }
}

namespace
{
/// Positions solved together, one per lane of a vector.
constexpr int Lanes = 4;
using LaneVector = double __attribute__((vector_size(Lanes * sizeof(double))));

/// Positions per piece of the fit's passes on every core (a multiple of Lanes).
constexpr std::int64_t PiecePositions = 1 << 14;
}

template <int M>
void NeighbourhoodFit::SolveWeights(const std::int64_t* positions, int count)
{
  // (G + mu I) w = h + mu prior, by Gaussian elimination in a fixed order,
  // for Lanes positions at once. A position of m < M weights is padded with
  // identity rows and zero columns: its real unknowns then see exactly the
  // operations they would alone (the padding adds and subtracts zeros), so
  // its weights are the same to the bit in any lane and with any M.
  LaneVector a[M][M + 1];
  for (int i = 0; i < M; ++i)
  {
    for (int j = 0; j <= M; ++j)
    {
      a[i][j] = LaneVector{};
    }
  }
  for (int l = 0; l < Lanes; ++l)
  {
    const std::int64_t k = positions[std::min(l, count - 1)];
    const int m = l < count ? WeightCount(Stencil.Offsets, static_cast<std::size_t>(k)) : 0;
    const double* sums = Sums.data() + Stencil.SumOffsets[k];
    const double* prior = Stencil.Prior.data() + Stencil.Offsets[k];
    double trace = 0.0;
    for (int i = 0, u = 0; i < m; ++i)
    {
      for (int j = i; j < m; ++j, ++u)
      {
        a[i][j][l] = sums[u];
        a[j][i][l] = sums[u];
      }
      trace += a[i][i][l];
    }
    const double mu = m > 0 ? RidgeFraction * trace / m + 1e-9 : 0.0;
    for (int i = 0; i < m; ++i)
    {
      a[i][i][l] += mu;
      a[i][M][l] = sums[m * (m + 1) / 2 + i] + mu * prior[i + 1];
    }
    for (int i = m; i < M; ++i)
    {
      a[i][i][l] = 1.0;
    }
  }
  for (int p = 0; p < M; ++p)
  {
    for (int i = p + 1; i < M; ++i)
    {
      const LaneVector f = a[i][p] / a[p][p];
      for (int j = p; j <= M; ++j)
      {
        a[i][j] -= f * a[p][j];
      }
    }
  }
  LaneVector w[M];
  for (int i = M - 1; i >= 0; --i)
  {
    LaneVector r = a[i][M];
    for (int j = i + 1; j < M; ++j)
    {
      r -= a[i][j] * w[j];
    }
    w[i] = r / a[i][i];
  }
  for (int l = 0; l < count; ++l)
  {
    double* out = Weights.data() + positions[l] * MaxWeights;
    for (int i = 0; i < M; ++i)
    {
      out[i] = w[i][l];
    }
  }
}

void NeighbourhoodFit::LearnColumn(const std::vector<std::uint32_t>& levels)
{
  Learned.assign(levels.begin(), levels.end());
  Unsummed = true;
}

void NeighbourhoodFit::BeginColumn()
{
  if (!Unsummed)
  {
    return;
  }
  Weights.resize(Plan.Order.size() * MaxWeights);
  // SolveOrder holds every position with weights (the only ones Learn
  // sums), by ascending weight count: a group of lanes is solved at the
  // count of its last position, so padding is rare. Each group's sums are
  // summed and solved while in cache; each position's sums are its own.
  ForEachRange(static_cast<std::int64_t>(Stencil.SolveOrder.size()), PiecePositions,
    [&](std::int64_t first, std::int64_t size)
    {
      for (std::int64_t g = first; g < first + size; g += Lanes)
      {
        const int count = static_cast<int>(std::min<std::int64_t>(Lanes, first + size - g));
        const std::int64_t* positions = Stencil.SolveOrder.data() + g;
        for (int l = 0; l < count; ++l)
        {
          Learn(static_cast<std::size_t>(positions[l]), Learned);
        }
        switch (WeightCount(Stencil.Offsets, static_cast<std::size_t>(positions[count - 1])))
        {
          case 1: SolveWeights<1>(positions, count); break;
          case 2: SolveWeights<2>(positions, count); break;
          case 3: SolveWeights<3>(positions, count); break;
          case 4: SolveWeights<4>(positions, count); break;
          default: SolveWeights<MaxWeights>(positions, count); break;
        }
      }
    });
  Unsummed = false;
  ++Columns;
}

CoefficientCoding::CoefficientCoding(const PredictionPlan::Cluster* plan, bool leastSquares, std::uint8_t countedFromLog2)
  : Plan(plan)
  , CountedFromLog2(countedFromLog2)
{
  if (plan && leastSquares)
  {
    Fit.emplace(*plan);
  }
}

CoefficientCoding::CoefficientCoding(const GeometryPrediction& prediction)
  : WholeMesh(prediction.Plan ? nullptr : WholeMeshPlan(prediction.Mesh))
  , Plan(prediction.Plan ? &prediction.Plan->Clusters.at(0) : WholeMesh ? &WholeMesh->Clusters.at(0) : nullptr)
  , CountedFromLog2(prediction.CountedFromLog2)
{
  if (Plan && prediction.LeastSquares)
  {
    Fit.emplace(*Plan);
  }
}

LevelCoding CoefficientCoding::Coding()
{
  return LevelCoding{ Plan, false, Fit ? &*Fit : nullptr, CountedFromLog2 };
}

std::shared_ptr<const PredictionPlan> WholeMeshPlan(const PredictionMesh* mesh)
{
  if (!mesh)
  {
    return nullptr;
  }
  return mesh->PlanFor(std::vector<int>(static_cast<std::size_t>(mesh->NumberOfPoints()), 0), 1);
}

namespace
{
/// Refuses more levels than a stream of size bytes can hold, before allocating.
void CheckLevelCount(std::size_t rows, std::size_t columns, std::size_t size, const char* what)
{
  if (columns > 0 && rows > 0 && rows * columns / MaxSymbolsPerByte(1) > size + 1)
  {
    throw FormatError(std::string(what) + ": " + std::to_string(rows * columns) + " levels cannot be coded in " +
      std::to_string(size) + " bytes");
  }
}

/// A decoded prediction plus residual, which a corrupt stream can put outside the levels.
std::uint32_t CheckedLevel(std::int64_t level, std::uint32_t maxLevel, const char* what)
{
  if (level < 0 || level > maxLevel)
  {
    throw FormatError(std::string(what) + ": a level outside 0.." + std::to_string(maxLevel));
  }
  return static_cast<std::uint32_t>(level);
}

/// The prediction at position k: the parallelograms' mean, or the fit's.
std::int64_t PredictAt(const PredictionPlan::Cluster& plan, const NeighbourhoodFit* fit, std::size_t k,
  const std::vector<std::uint32_t>& levels, std::uint32_t maxLevel)
{
  return fit ? fit->Predict(k, levels, maxLevel) : Predict(plan, k, levels, maxLevel);
}

/// The zigzagged residuals of the columns, column after column, each in the plan's order.
std::vector<std::uint32_t> PredictionResiduals(const std::vector<const std::vector<std::uint32_t>*>& columns,
  const PredictionPlan::Cluster& plan, NeighbourhoodFit* fit, std::uint32_t maxLevel)
{
  std::vector<std::uint32_t> residuals;
  residuals.reserve(columns.size() * plan.Order.size());
  for (const std::vector<std::uint32_t>* levels : columns)
  {
    if (fit)
    {
      fit->BeginColumn();
    }
    for (std::size_t k = 0; k < plan.Order.size(); ++k)
    {
      const std::int64_t level = (*levels)[static_cast<std::size_t>(plan.Order[k])];
      residuals.push_back(ZigZag(static_cast<std::int32_t>(level - PredictAt(plan, fit, k, *levels, maxLevel))));
    }
    if (fit)
    {
      fit->LearnColumn(*levels);
    }
  }
  return residuals;
}

Bytes EncodePredictedLevels(const std::vector<const std::vector<std::uint32_t>*>& columns,
  const PredictionPlan::Cluster& plan, NeighbourhoodFit* fit, std::uint32_t maxLevel, std::uint8_t countedFromLog2)
{
  const std::vector<std::uint32_t> residuals = PredictionResiduals(columns, plan, fit, maxLevel);
  if (IsCounted(residuals.size(), countedFromLog2))
  {
    return EncodeCounted(residuals);
  }
  RangeEncoder encoder;
  IntegerModel model;
  for (std::uint32_t r : residuals)
  {
    model.Encode(encoder, r);
  }
  return encoder.Finish();
}

/// The residuals' next value: from the counted ones decoded beforehand, or
/// the adaptive stream's next.
class ResidualSource
{
public:
  ResidualSource(
    const std::uint8_t* data, std::size_t size, std::size_t count, std::uint8_t countedFromLog2, const char* what)
  {
    if (IsCounted(count, countedFromLog2))
    {
      Counted = DecodeCounted(data, size, count, what);
    }
    else
    {
      CheckLevelCount(count, 1, size, what);
      Adaptive.emplace(data, size, what);
    }
  }
  std::uint32_t Next() { return Adaptive ? Model.Decode(*Adaptive) : Counted[Position++]; }

private:
  std::vector<std::uint32_t> Counted;
  std::size_t Position = 0;
  std::optional<RangeDecoder> Adaptive;
  IntegerModel Model;
};

std::vector<std::vector<std::uint32_t>> DecodePredictedLevels(const std::uint8_t* data, std::size_t size,
  std::size_t columns, std::uint32_t maxLevel, const PredictionPlan::Cluster& plan, NeighbourhoodFit* fit,
  std::uint8_t countedFromLog2, const char* what)
{
  const std::size_t rows = plan.Order.size();
  // The plan's rows are the cluster's points and the caller holds their
  // columns already: a counted stream's count needs no bound of its own.
  ResidualSource residuals(data, size, rows * columns, countedFromLog2, what);
  std::vector<std::vector<std::uint32_t>> levels(columns, std::vector<std::uint32_t>(rows));
  for (std::vector<std::uint32_t>& column : levels)
  {
    if (fit)
    {
      fit->BeginColumn();
    }
    for (std::size_t k = 0; k < rows; ++k)
    {
      column[static_cast<std::size_t>(plan.Order[k])] = CheckedLevel(
        PredictAt(plan, fit, k, column, maxLevel) + UnZigZag(residuals.Next()), maxLevel, what);
    }
    if (fit)
    {
      fit->LearnColumn(column);
    }
  }
  return levels;
}

Bytes EncodeTrajectoryLevels(const std::vector<const std::vector<std::uint32_t>*>& columns, std::uint32_t maxLevel)
{
  RangeEncoder encoder;
  IntegerModel orders, residuals;
  for (const std::vector<std::uint32_t>* levels : columns)
  {
    int best = 0;
    double bestCost = 0.0;
    for (int order = 0; order < TemporalOrders; ++order)
    {
      double cost = 0.0;
      for (std::size_t i = 0; i < levels->size(); ++i)
      {
        cost += ResidualCost((*levels)[i] - PredictInTime(*levels, i, order, maxLevel));
      }
      if (order == 0 || cost < bestCost)
      {
        best = order;
        bestCost = cost;
      }
    }
    orders.Encode(encoder, static_cast<std::uint32_t>(best));
    for (std::size_t i = 0; i < levels->size(); ++i)
    {
      const std::int64_t residual = (*levels)[i] - PredictInTime(*levels, i, best, maxLevel);
      residuals.Encode(encoder, ZigZag(static_cast<std::int32_t>(residual)));
    }
  }
  return encoder.Finish();
}

std::vector<std::vector<std::uint32_t>> DecodeTrajectoryLevels(const std::uint8_t* data, std::size_t size,
  std::size_t columns, std::size_t rows, std::uint32_t maxLevel, const char* what)
{
  CheckLevelCount(rows, columns, size, what);
  RangeDecoder decoder(data, size, what);
  IntegerModel orders, residuals;
  std::vector<std::vector<std::uint32_t>> levels(columns, std::vector<std::uint32_t>(rows));
  for (std::vector<std::uint32_t>& column : levels)
  {
    const std::uint32_t order = orders.Decode(decoder);
    if (order >= TemporalOrders)
    {
      throw FormatError(std::string(what) + ": unknown temporal prediction order " + std::to_string(order));
    }
    for (std::size_t i = 0; i < rows; ++i)
    {
      column[i] = CheckedLevel(
        PredictInTime(column, i, static_cast<int>(order), maxLevel) + UnZigZag(residuals.Decode(decoder)), maxLevel, what);
    }
  }
  return levels;
}
} // namespace

Bytes SerializePrediction(const PredictionChunk& prediction)
{
  Bytes payload{ static_cast<std::uint8_t>(prediction.Coefficients), static_cast<std::uint8_t>(prediction.InTime ? 1 : 0) };
  if (prediction.Coefficients != CoefficientPrediction::None)
  {
    payload.push_back(prediction.CountedFromLog2);
  }
  return payload;
}

PredictionChunk ParsePrediction(ByteReader r)
{
  const std::uint8_t coefficients = r.U8();
  const std::uint8_t inTime = r.U8();
  const bool third = !r.AtEnd();
  const std::uint8_t counted = third ? r.U8() : 0;
  if (coefficients > static_cast<std::uint8_t>(LastCoefficientPrediction) || inTime > 1 || counted > MaxCountedFromLog2 ||
    (third && coefficients == static_cast<std::uint8_t>(CoefficientPrediction::None)) || !r.AtEnd())
  {
    r.Fail("unknown prediction " + std::to_string(coefficients) + ", " + std::to_string(inTime) + ", " +
      std::to_string(counted));
  }
  return { static_cast<CoefficientPrediction>(coefficients), inTime == 1, counted };
}

Bytes EncodeLevelColumns(const std::vector<const std::vector<std::uint32_t>*>& columns, int bits, const LevelCoding& coding)
{
  if (coding.Mesh)
  {
    return EncodePredictedLevels(columns, *coding.Mesh, coding.Fit, MaxLevelOf(bits), coding.CountedFromLog2);
  }
  if (coding.InTime)
  {
    return EncodeTrajectoryLevels(columns, MaxLevelOf(bits));
  }
  std::vector<std::uint32_t> levels;
  for (const std::vector<std::uint32_t>* column : columns)
  {
    levels.insert(levels.end(), column->begin(), column->end());
  }
  return EncodeSymbols(levels, bits);
}

std::vector<std::vector<std::uint32_t>> DecodeLevelColumns(const std::uint8_t* data, std::size_t size,
  std::size_t columns, std::size_t rows, int bits, const LevelCoding& coding, const std::string& what)
{
  if (coding.Mesh)
  {
    return DecodePredictedLevels(data, size, columns, MaxLevelOf(bits), *coding.Mesh, coding.Fit, coding.CountedFromLog2, what.c_str());
  }
  if (coding.InTime)
  {
    return DecodeTrajectoryLevels(data, size, columns, rows, MaxLevelOf(bits), what.c_str());
  }
  const std::vector<std::uint32_t> levels = DecodeSymbols(data, size, rows * columns, bits, what);
  std::vector<std::vector<std::uint32_t>> out;
  for (std::size_t j = 0; j < columns; ++j)
  {
    out.emplace_back(levels.begin() + static_cast<std::ptrdiff_t>(j * rows),
      levels.begin() + static_cast<std::ptrdiff_t>((j + 1) * rows));
  }
  return out;
}

} // namespace animgc
