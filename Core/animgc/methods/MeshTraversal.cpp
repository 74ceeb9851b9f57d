#include "animgc/methods/MeshTraversal.h"

#include "animgc/GroupByKey.h"
#include "animgc/analysis/MeshGraph.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>

namespace animgc
{

namespace
{
/// Neighbours of each tuple (CSR), each list ascending without repeats.
struct Adjacency
{
  std::vector<std::int64_t> Offsets;
  std::vector<std::int64_t> Indices;
};

Adjacency PointAdjacency(const Topology& cells, std::int64_t points)
{
  const MeshGraph graph = BuildMeshGraph(cells, points, false);
  Adjacency a;
  a.Offsets.assign(static_cast<std::size_t>(points + 1), 0);
  for (std::int64_t p = 0; p < points; ++p)
  {
    a.Offsets[static_cast<std::size_t>(p + 1)] = a.Offsets[static_cast<std::size_t>(p)] +
      graph.IncidentOffsets[static_cast<std::size_t>(p + 1)] - graph.IncidentOffsets[static_cast<std::size_t>(p)];
  }
  a.Indices.resize(static_cast<std::size_t>(a.Offsets.back()));
  for (std::int64_t p = 0; p < points; ++p)
  {
    std::int64_t* out = a.Indices.data() + a.Offsets[static_cast<std::size_t>(p)];
    for (std::int64_t k = graph.IncidentOffsets[static_cast<std::size_t>(p)];
         k < graph.IncidentOffsets[static_cast<std::size_t>(p + 1)]; ++k)
    {
      const auto& edge = graph.Edges[static_cast<std::size_t>(graph.IncidentEdges[static_cast<std::size_t>(k)])];
      *out++ = edge[0] == p ? edge[1] : edge[0];
    }
    std::sort(a.Indices.data() + a.Offsets[static_cast<std::size_t>(p)], out);
  }
  return a;
}

/// Cells are neighbours when they share as many points as a face of the
/// cell has at least (3 in a volume, 2 on a surface, 1 along a line).
Adjacency CellAdjacency(const Topology& cells, std::int64_t points)
{
  struct CellPoints
  {
    const std::int64_t* Begin;
    std::int64_t Size;
    int Shared;
  };
  std::vector<CellPoints> all;
  const int polyDataDimensions[4] = { 0, 1, 2, 2 }; // vertices, lines, polygons, strips
  for (std::size_t l = 0; l < cells.Lists.size(); ++l)
  {
    const CellList& list = cells.Lists[l];
    for (std::int64_t c = 0; c < list.NumberOfCells(); ++c)
    {
      const std::size_t index = all.size();
      const int dimension = cells.Kind == DatasetKind::PolyData ? polyDataDimensions[std::min<std::size_t>(l, 3)]
        : index < cells.CellTypes.size()                       ? CellDimension(cells.CellTypes[index])
                                                               : 2;
      const std::int64_t begin = list.Offsets[static_cast<std::size_t>(c)];
      all.push_back({ list.Connectivity.data() + begin, list.Offsets[static_cast<std::size_t>(c + 1)] - begin, dimension });
    }
  }
  const std::int64_t n = static_cast<std::int64_t>(all.size());
  // The cells of each point (CSR).
  std::vector<std::int64_t> pointOffsets, pointCells;
  GroupByKey<std::int64_t>(static_cast<std::size_t>(points), [&all, n](const auto& emit) {
    for (std::int64_t c = 0; c < n; ++c)
    {
      const CellPoints& cell = all[static_cast<std::size_t>(c)];
      for (std::int64_t k = 0; k < cell.Size; ++k)
      {
        emit(static_cast<std::size_t>(cell.Begin[k]), c);
      }
    }
  }, pointOffsets, pointCells);
  Adjacency a;
  a.Offsets.push_back(0);
  std::vector<std::int64_t> shared(static_cast<std::size_t>(n), 0), touched;
  for (std::int64_t c = 0; c < n; ++c)
  {
    const CellPoints& cell = all[static_cast<std::size_t>(c)];
    touched.clear();
    for (std::int64_t k = 0; cell.Shared > 0 && k < cell.Size; ++k)
    {
      const std::int64_t p = cell.Begin[k];
      for (std::int64_t j = pointOffsets[static_cast<std::size_t>(p)]; j < pointOffsets[static_cast<std::size_t>(p + 1)]; ++j)
      {
        const std::int64_t d = pointCells[static_cast<std::size_t>(j)];
        if (d != c && shared[static_cast<std::size_t>(d)]++ == 0)
        {
          touched.push_back(d);
        }
      }
    }
    std::sort(touched.begin(), touched.end());
    for (std::int64_t d : touched)
    {
      if (shared[static_cast<std::size_t>(d)] >= cell.Shared)
      {
        a.Indices.push_back(d);
      }
      shared[static_cast<std::size_t>(d)] = 0;
    }
    a.Offsets.push_back(static_cast<std::int64_t>(a.Indices.size()));
  }
  return a;
}

/// The points at the same coordinates, in their stored type bit for bit
/// (points of a non-finite coordinate are in none): groups of two or more,
/// each ascending.
std::vector<std::vector<std::int64_t>> CoincidentGroups(ExactPoints exact, std::int64_t points)
{
  struct Keyed
  {
    std::array<std::uint64_t, 3> Key;
    std::int64_t Point;
  };
  std::vector<Keyed> keyed;
  keyed.reserve(static_cast<std::size_t>(points));
  for (std::int64_t p = 0; p < points; ++p)
  {
    Keyed k{ {}, p };
    bool finite = true;
    for (int c = 0; c < 3; ++c)
    {
      const double x = (*exact.Coordinates)[static_cast<std::size_t>(3 * p + c)];
      finite = finite && std::isfinite(x);
      if (exact.Type == ScalarType::Float)
      {
        const float f = static_cast<float>(x);
        std::uint32_t bits = 0;
        std::memcpy(&bits, &f, sizeof bits);
        k.Key[static_cast<std::size_t>(c)] = bits;
      }
      else
      {
        std::memcpy(&k.Key[static_cast<std::size_t>(c)], &x, sizeof x);
      }
    }
    if (finite)
    {
      keyed.push_back(k);
    }
  }
  std::sort(keyed.begin(), keyed.end(),
    [](const Keyed& a, const Keyed& b) { return a.Key != b.Key ? a.Key < b.Key : a.Point < b.Point; });
  std::vector<std::vector<std::int64_t>> groups;
  for (std::size_t begin = 0, end = 0; begin < keyed.size(); begin = end)
  {
    for (end = begin + 1; end < keyed.size() && keyed[end].Key == keyed[begin].Key; ++end)
    {
    }
    if (end - begin > 1)
    {
      groups.emplace_back();
      for (std::size_t k = begin; k < end; ++k)
      {
        groups.back().push_back(keyed[k].Point);
      }
    }
  }
  return groups;
}

/// a with each group's members linked in a chain, so that a search that
/// reaches one reaches them all.
Adjacency WithCoincidentLinks(const Adjacency& a, const std::vector<std::vector<std::int64_t>>& groups)
{
  const std::size_t n = a.Offsets.size() - 1;
  std::vector<std::vector<std::int64_t>> extra(n);
  for (const std::vector<std::int64_t>& g : groups)
  {
    for (std::size_t k = 0; k + 1 < g.size(); ++k)
    {
      extra[static_cast<std::size_t>(g[k])].push_back(g[k + 1]);
      extra[static_cast<std::size_t>(g[k + 1])].push_back(g[k]);
    }
  }
  Adjacency out;
  out.Offsets.push_back(0);
  for (std::size_t p = 0; p < n; ++p)
  {
    std::vector<std::int64_t>& list = extra[p];
    list.insert(list.end(), a.Indices.begin() + a.Offsets[p], a.Indices.begin() + a.Offsets[p + 1]);
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    out.Indices.insert(out.Indices.end(), list.begin(), list.end());
    out.Offsets.push_back(static_cast<std::int64_t>(out.Indices.size()));
    std::vector<std::int64_t>().swap(list);
  }
  return out;
}

/// Partner of the traversal: each group's first visited member, for the others.
std::vector<std::int64_t> CoincidentPartners(const MeshTraversal& t, const std::vector<std::vector<std::int64_t>>& groups)
{
  std::vector<std::int64_t> position(t.Order.size());
  for (std::size_t k = 0; k < t.Order.size(); ++k)
  {
    position[static_cast<std::size_t>(t.Order[k])] = static_cast<std::int64_t>(k);
  }
  std::vector<std::int64_t> partner(t.Order.size(), -1);
  for (const std::vector<std::int64_t>& g : groups)
  {
    const std::int64_t first = *std::min_element(g.begin(), g.end(),
      [&](std::int64_t a, std::int64_t b) { return position[static_cast<std::size_t>(a)] < position[static_cast<std::size_t>(b)]; });
    for (std::int64_t p : g)
    {
      if (p != first)
      {
        partner[static_cast<std::size_t>(p)] = first;
      }
    }
  }
  return partner;
}

MeshTraversal BreadthFirst(const Adjacency& a, std::int64_t tuples)
{
  MeshTraversal t;
  t.Order.reserve(static_cast<std::size_t>(tuples));
  std::vector<std::int64_t> position(static_cast<std::size_t>(tuples), -1);
  std::vector<std::int64_t> discoverer(static_cast<std::size_t>(tuples), -1);
  std::deque<std::int64_t> queue;
  std::int64_t nextRoot = 0;
  while (static_cast<std::int64_t>(t.Order.size()) < tuples)
  {
    while (position[static_cast<std::size_t>(nextRoot)] >= 0)
    {
      ++nextRoot;
    }
    position[static_cast<std::size_t>(nextRoot)] = static_cast<std::int64_t>(t.Order.size());
    t.Order.push_back(nextRoot);
    queue.push_back(nextRoot);
    while (!queue.empty())
    {
      const std::int64_t i = queue.front();
      queue.pop_front();
      for (std::int64_t k = a.Offsets[static_cast<std::size_t>(i)]; k < a.Offsets[static_cast<std::size_t>(i + 1)]; ++k)
      {
        const std::int64_t j = a.Indices[static_cast<std::size_t>(k)];
        if (position[static_cast<std::size_t>(j)] < 0)
        {
          position[static_cast<std::size_t>(j)] = static_cast<std::int64_t>(t.Order.size());
          discoverer[static_cast<std::size_t>(j)] = i;
          t.Order.push_back(j);
          queue.push_back(j);
        }
      }
    }
  }
  t.ParentOffsets.reserve(static_cast<std::size_t>(tuples + 1));
  t.ParentOffsets.push_back(0);
  for (std::int64_t k = 0; k < tuples; ++k)
  {
    const std::int64_t i = t.Order[static_cast<std::size_t>(k)];
    std::int64_t parents = 0;
    for (std::int64_t e = a.Offsets[static_cast<std::size_t>(i)];
         e < a.Offsets[static_cast<std::size_t>(i + 1)] && parents < MeshTraversal::MaxParents; ++e)
    {
      const std::int64_t j = a.Indices[static_cast<std::size_t>(e)];
      if (position[static_cast<std::size_t>(j)] < k)
      {
        t.Parents.push_back(j);
        ++parents;
      }
    }
    t.ParentOffsets.push_back(static_cast<std::int64_t>(t.Parents.size()));
  }
  t.Discoverer = std::move(discoverer);
  return t;
}
} // namespace

std::shared_ptr<const MeshTraversal> TraversalOf(
  const Topology& cells, std::int64_t points, Association where, ExactPoints exact)
{
  const std::int64_t tuples = where == Association::Point ? points : cells.NumberOfCells();
  if (tuples <= 0 || points <= 0 || (where != Association::Point && where != Association::Cell))
  {
    return nullptr;
  }
  // The tables below are indexed by point: their memory follows the cells'
  // corners, not the point count a file claims (more points than corners:
  // most in no cell, no traversal worth building).
  std::uint64_t corners = cells.Faces.size();
  for (const CellList& list : cells.Lists)
  {
    corners += list.Connectivity.size();
  }
  if (static_cast<std::uint64_t>(points) > corners)
  {
    return nullptr;
  }
  cells.Validate(points); // the point indices the tables below are indexed by
  Adjacency a = where == Association::Point ? PointAdjacency(cells, points) : CellAdjacency(cells, points);
  std::vector<std::vector<std::int64_t>> groups;
  const bool coincident = where == Association::Point && exact.Coordinates &&
    exact.Coordinates->size() == static_cast<std::size_t>(3 * points);
  if (coincident)
  {
    groups = CoincidentGroups(exact, points);
    if (!groups.empty())
    {
      a = WithCoincidentLinks(a, groups);
    }
  }
  if (a.Offsets.size() != static_cast<std::size_t>(tuples + 1) || a.Indices.empty())
  {
    return nullptr;
  }
  auto t = std::make_shared<MeshTraversal>(BreadthFirst(a, tuples));
  if (!groups.empty())
  {
    t->Partner = CoincidentPartners(*t, groups);
  }
  return t;
}

BlockMesh::BlockMesh(const Topology& cells, std::int64_t points, ExactPoints exact)
  : Cells(cells)
  , Points(points)
  , Exact(exact)
{
}

std::shared_ptr<const MeshTraversal> BlockMesh::Traversal(Association where, std::int64_t tuples) const
{
  if (where != Association::Point && where != Association::Cell)
  {
    return nullptr;
  }
  const std::size_t k = where == Association::Point ? 0 : 1;
  std::lock_guard<std::mutex> lock(Building);
  if (!Built[k])
  {
    Built[k] = true;
    Traversals[k] = TraversalOf(Cells, Points, where, Exact);
  }
  return Traversals[k] && Traversals[k]->Tuples() == tuples ? Traversals[k] : nullptr;
}

} // namespace animgc
