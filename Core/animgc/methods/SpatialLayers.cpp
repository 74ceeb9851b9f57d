#include "animgc/methods/SpatialLayers.h"

#include "animgc/Errors.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace animgc
{
namespace
{
constexpr std::uint8_t TriangleCellType = 5; // VTK_TRIANGLE
constexpr int MaxPatchValence = 6;
constexpr int MinPatchValence = 3;
constexpr int MinRingValence = 3; // no removal may leave a neighbour with fewer edges

std::uint64_t EdgeKey(std::int64_t a, std::int64_t b)
{
  if (a > b)
  {
    std::swap(a, b);
  }
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
}

/// All triangulations of a convex polygon with corners 0..d-1, each as
/// triangles (i, j, k), i < j < k, which keeps the polygon's orientation.
void Triangulate(int first, int last, std::vector<std::array<int, 3>>& current,
  std::vector<std::vector<std::array<int, 3>>>& out, std::vector<std::pair<int, int>> pending)
{
  // Triangulates the sub-polygon first..last (a chord or the closing edge),
  // then the sub-polygons still pending.
  if (last - first < 2)
  {
    if (pending.empty())
    {
      out.push_back(current);
      return;
    }
    const std::pair<int, int> next = pending.back();
    pending.pop_back();
    Triangulate(next.first, next.second, current, out, pending);
    return;
  }
  for (int apex = first + 1; apex < last; ++apex)
  {
    current.push_back({ first, apex, last });
    std::vector<std::pair<int, int>> more = pending;
    more.emplace_back(apex, last);
    Triangulate(first, apex, current, out, more);
    current.pop_back();
  }
}

const std::vector<std::vector<std::array<int, 3>>>& Triangulations(int d)
{
  static const std::vector<std::vector<std::vector<std::array<int, 3>>>> all = []
  {
    std::vector<std::vector<std::vector<std::array<int, 3>>>> t(MaxPatchValence + 1);
    for (int n = MinPatchValence; n <= MaxPatchValence; ++n)
    {
      std::vector<std::array<int, 3>> current;
      Triangulate(0, n - 1, current, t[static_cast<std::size_t>(n)], {});
    }
    return t;
  }();
  return all[static_cast<std::size_t>(d)];
}

/// Whether cell cellIndex (in list l, of size points) is a triangle: a
/// polygon of three points, or a VTK_TRIANGLE cell.
bool IsTriangleCell(const Topology& cells, std::size_t l, std::int64_t points, std::int64_t cellIndex)
{
  return points == 3 &&
    (cells.Kind == DatasetKind::PolyData ? l == 2 : cells.CellTypes[static_cast<std::size_t>(cellIndex)] == TriangleCellType);
}

/// The mesh one decimation pass works on.
class Decimator
{
public:
  Decimator(std::vector<Triangle> triangles, std::int64_t numberOfPoints, std::vector<bool> pinned)
    : Triangles(std::move(triangles))
    , Alive(Triangles.size(), true)
    , Incident(static_cast<std::size_t>(numberOfPoints))
    , Pinned(std::move(pinned))
  {
    for (std::size_t t = 0; t < Triangles.size(); ++t)
    {
      AddIncidence(t);
    }
  }

  /// One pass: removes an independent set of patch centres; returns them
  /// with their rings (in the same order).
  std::vector<std::pair<std::int64_t, std::vector<std::int64_t>>> Pass()
  {
    std::vector<std::pair<std::int64_t, std::vector<std::int64_t>>> removed;
    std::vector<bool> blocked(Incident.size(), false);
    for (std::int64_t v = 0; v < static_cast<std::int64_t>(Incident.size()); ++v)
    {
      if (blocked[static_cast<std::size_t>(v)] || Pinned[static_cast<std::size_t>(v)])
      {
        continue;
      }
      std::vector<std::int64_t> ring;
      if (!ClosedRing(v, ring) || !Remove(v, ring))
      {
        continue;
      }
      blocked[static_cast<std::size_t>(v)] = true;
      for (std::int64_t r : ring)
      {
        blocked[static_cast<std::size_t>(r)] = true;
      }
      Pinned[static_cast<std::size_t>(v)] = true; // gone from the mesh
      removed.emplace_back(v, std::move(ring));
    }
    return removed;
  }

  std::vector<Triangle> Current() const
  {
    std::vector<Triangle> out;
    for (std::size_t t = 0; t < Triangles.size(); ++t)
    {
      if (Alive[t])
      {
        out.push_back(Triangles[t]);
      }
    }
    return out;
  }

private:
  void AddIncidence(std::size_t t)
  {
    const Triangle& tri = Triangles[t];
    for (int k = 0; k < 3; ++k)
    {
      Incident[static_cast<std::size_t>(tri[k])].push_back(static_cast<std::int64_t>(t));
      Edges.insert(EdgeKey(tri[k], tri[(k + 1) % 3]));
    }
  }

  std::size_t Valence(std::int64_t v) const
  {
    // On a closed manifold fan, as many edges as triangles.
    return Incident[static_cast<std::size_t>(v)].size();
  }

  /// The ordered 1-ring of v if its triangles form one closed, consistently
  /// oriented fan of 3..6 triangles.
  bool ClosedRing(std::int64_t v, std::vector<std::int64_t>& ring) const
  {
    const std::vector<std::int64_t>& fan = Incident[static_cast<std::size_t>(v)];
    const int d = static_cast<int>(fan.size());
    if (d < MinPatchValence || d > MaxPatchValence)
    {
      return false;
    }
    std::array<std::int64_t, MaxPatchValence> from{}, to{};
    for (int i = 0; i < d; ++i)
    {
      const Triangle& tri = Triangles[static_cast<std::size_t>(fan[static_cast<std::size_t>(i)])];
      const int k = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
      from[i] = tri[(k + 1) % 3];
      to[i] = tri[(k + 2) % 3];
      if (from[i] == v || to[i] == v || from[i] == to[i])
      {
        return false; // a degenerate triangle
      }
    }
    ring.assign(1, from[0]);
    std::int64_t at = to[0];
    for (int step = 1; step < d; ++step)
    {
      int next = -1;
      for (int i = 0; i < d; ++i)
      {
        if (from[i] == at)
        {
          if (next >= 0)
          {
            return false; // two triangles leave the same ring vertex
          }
          next = i;
        }
      }
      if (next < 0 || std::find(ring.begin(), ring.end(), at) != ring.end())
      {
        return false;
      }
      ring.push_back(at);
      at = to[next];
    }
    return at == ring.front();
  }

  bool FaceExists(std::int64_t a, std::int64_t b, std::int64_t c) const
  {
    for (std::int64_t t : Incident[static_cast<std::size_t>(a)])
    {
      const Triangle& tri = Triangles[static_cast<std::size_t>(t)];
      if (std::count(tri.begin(), tri.end(), b) == 1 && std::count(tri.begin(), tri.end(), c) == 1)
      {
        return true;
      }
    }
    return false;
  }

  /// Removes v and fills its ring with the cheapest valid triangulation (eq. 3.17).
  bool Remove(std::int64_t v, const std::vector<std::int64_t>& ring)
  {
    const int d = static_cast<int>(ring.size());
    const std::vector<std::array<int, 3>>* best = nullptr;
    double bestCost = 0.0;
    for (const std::vector<std::array<int, 3>>& tau : Triangulations(d))
    {
      std::array<int, MaxPatchValence> added{};
      bool valid = true;
      for (const std::array<int, 3>& t : tau)
      {
        for (int k = 0; k < 3 && valid; ++k)
        {
          const int a = t[k], b = t[(k + 1) % 3];
          const bool side = (b - a + d) % d == 1 || (a - b + d) % d == 1;
          if (!side && a < b)
          {
            // A chord: each appears in two triangles, counted once here.
            valid = Edges.count(EdgeKey(ring[a], ring[b])) == 0;
            ++added[a];
            ++added[b];
          }
        }
        valid = valid && !(d == 3 && FaceExists(ring[0], ring[1], ring[2]));
      }
      if (!valid)
      {
        continue;
      }
      double cost = 0.0;
      for (int i = 0; i < d && valid; ++i)
      {
        const int valence = static_cast<int>(Valence(ring[i])) - 1 + added[i];
        valid = valence >= MinRingValence;
        cost += std::abs(valence - 6);
      }
      if (valid && (!best || cost < bestCost))
      {
        best = &tau;
        bestCost = cost;
      }
    }
    if (!best)
    {
      return false;
    }
    for (std::int64_t t : Incident[static_cast<std::size_t>(v)])
    {
      Alive[static_cast<std::size_t>(t)] = false;
      const Triangle& tri = Triangles[static_cast<std::size_t>(t)];
      for (int k = 0; k < 3; ++k)
      {
        if (tri[k] != v)
        {
          auto& list = Incident[static_cast<std::size_t>(tri[k])];
          list.erase(std::find(list.begin(), list.end(), t));
        }
      }
    }
    Incident[static_cast<std::size_t>(v)].clear();
    for (std::int64_t r : ring)
    {
      Edges.erase(EdgeKey(v, r));
    }
    for (const std::array<int, 3>& t : *best)
    {
      Triangles.push_back({ ring[t[0]], ring[t[1]], ring[t[2]] });
      Alive.push_back(true);
      AddIncidence(Triangles.size() - 1);
    }
    return true;
  }

  std::vector<Triangle> Triangles;
  std::vector<bool> Alive;
  std::vector<std::vector<std::int64_t>> Incident;
  std::vector<bool> Pinned;
  std::unordered_set<std::uint64_t> Edges;
};
}

std::vector<Triangle> TriangleCells(const Topology& cells, std::int64_t numberOfPoints, std::vector<bool>& pinned)
{
  pinned.assign(static_cast<std::size_t>(numberOfPoints), false);
  std::vector<Triangle> triangles;
  std::int64_t cellIndex = 0;
  for (std::size_t l = 0; l < cells.Lists.size(); ++l)
  {
    const CellList& list = cells.Lists[l];
    for (std::int64_t c = 0; c < list.NumberOfCells(); ++c, ++cellIndex)
    {
      const std::int64_t begin = list.Offsets[static_cast<std::size_t>(c)];
      const std::int64_t end = list.Offsets[static_cast<std::size_t>(c) + 1];
      if (IsTriangleCell(cells, l, end - begin, cellIndex))
      {
        const std::int64_t* p = &list.Connectivity[static_cast<std::size_t>(begin)];
        triangles.push_back({ p[0], p[1], p[2] });
        continue;
      }
      for (std::int64_t k = begin; k < end; ++k)
      {
        pinned[static_cast<std::size_t>(list.Connectivity[static_cast<std::size_t>(k)])] = true;
      }
    }
  }
  // Polyhedron faces reference points of their cells, already pinned.
  return triangles;
}

SpatialLayers DecomposeSpatialLayers(const Topology& cells, std::int64_t numberOfPoints, int layers)
{
  if (layers < 1 || layers > 255)
  {
    throw InputError("SpatialLayers must be within 1..255");
  }
  if (numberOfPoints >= (std::int64_t(1) << 32))
  {
    throw InputError("spatial layers take at most 2^32 points");
  }
  SpatialLayers result;
  result.Count = layers;
  result.Layer.assign(static_cast<std::size_t>(numberOfPoints), 1);
  result.Triangles.resize(static_cast<std::size_t>(layers));
  std::vector<bool> pinned;
  std::vector<Triangle> triangles = TriangleCells(cells, numberOfPoints, pinned);
  result.Triangles.back() = triangles;
  std::vector<std::vector<std::int64_t>> rings(static_cast<std::size_t>(numberOfPoints));
  Decimator mesh(std::move(triangles), numberOfPoints, std::move(pinned));
  for (int l = layers; l >= 2; --l)
  {
    auto removed = mesh.Pass();
    for (auto& [v, ring] : removed)
    {
      result.Layer[static_cast<std::size_t>(v)] = static_cast<std::uint8_t>(l);
      rings[static_cast<std::size_t>(v)] = std::move(ring);
    }
    result.Triangles[static_cast<std::size_t>(l - 2)] = mesh.Current();
    if (removed.empty())
    {
      // The mesh no longer changes, so neither would later passes: the
      // coarser layers are this one (and a file claiming 255 layers of
      // points without triangles costs one pass, not 255).
      for (int coarser = l - 1; coarser >= 2; --coarser)
      {
        result.Triangles[static_cast<std::size_t>(coarser - 2)] = result.Triangles[static_cast<std::size_t>(l - 2)];
      }
      break;
    }
  }
  result.RingOffsets.assign(1, 0);
  for (const std::vector<std::int64_t>& ring : rings)
  {
    result.Rings.insert(result.Rings.end(), ring.begin(), ring.end());
    result.RingOffsets.push_back(static_cast<std::int64_t>(result.Rings.size()));
  }
  return result;
}

Topology LayerTopology(const Topology& cells, const SpatialLayers& layers, int l, const std::vector<std::int64_t>& points)
{
  std::vector<std::int64_t> index(layers.Layer.size(), -1);
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    index[static_cast<std::size_t>(points[i])] = static_cast<std::int64_t>(i);
  }
  const auto renumber = [&index](std::int64_t p)
  {
    const std::int64_t q = index[static_cast<std::size_t>(p)];
    if (q < 0)
    {
      throw FormatError("a cell refers to a point outside its spatial layer");
    }
    return q;
  };
  Topology out;
  out.Kind = cells.Kind;
  out.Lists.resize(cells.Lists.size());
  const bool polyhedra = !cells.Faces.empty();
  std::int64_t cellIndex = 0;
  for (std::size_t list = 0; list < cells.Lists.size(); ++list)
  {
    const CellList& in = cells.Lists[list];
    CellList& o = out.Lists[list];
    for (std::int64_t c = 0; c < in.NumberOfCells(); ++c, ++cellIndex)
    {
      const std::int64_t begin = in.Offsets[static_cast<std::size_t>(c)];
      const std::int64_t end = in.Offsets[static_cast<std::size_t>(c) + 1];
      if (IsTriangleCell(cells, list, end - begin, cellIndex))
      {
        continue;
      }
      for (std::int64_t k = begin; k < end; ++k)
      {
        o.Connectivity.push_back(renumber(in.Connectivity[static_cast<std::size_t>(k)]));
      }
      o.Offsets.push_back(static_cast<std::int64_t>(o.Connectivity.size()));
      if (cells.Kind == DatasetKind::UnstructuredGrid)
      {
        out.CellTypes.push_back(cells.CellTypes[static_cast<std::size_t>(cellIndex)]);
      }
      if (polyhedra)
      {
        // VTK's legacy face stream: count of faces, then each face's count and points.
        const std::int64_t at = cells.FaceLocations[static_cast<std::size_t>(cellIndex)];
        if (at < 0)
        {
          out.FaceLocations.push_back(-1);
          continue;
        }
        out.FaceLocations.push_back(static_cast<std::int64_t>(out.Faces.size()));
        std::size_t k = static_cast<std::size_t>(at);
        const std::int64_t faces = cells.Faces.at(k++);
        out.Faces.push_back(faces);
        for (std::int64_t face = 0; face < faces; ++face)
        {
          const std::int64_t n = cells.Faces.at(k++);
          out.Faces.push_back(n);
          for (std::int64_t v = 0; v < n; ++v)
          {
            out.Faces.push_back(renumber(cells.Faces.at(k++)));
          }
        }
      }
    }
  }
  CellList& triangles = out.Lists[cells.Kind == DatasetKind::PolyData ? 2 : 0];
  for (const Triangle& t : layers.Triangles.at(static_cast<std::size_t>(l - 1)))
  {
    for (std::int64_t p : t)
    {
      triangles.Connectivity.push_back(renumber(p));
    }
    triangles.Offsets.push_back(static_cast<std::int64_t>(triangles.Connectivity.size()));
    if (cells.Kind == DatasetKind::UnstructuredGrid)
    {
      out.CellTypes.push_back(TriangleCellType);
      if (polyhedra)
      {
        out.FaceLocations.push_back(-1);
      }
    }
  }
  return out;
}

namespace
{
template <typename Predicate>
std::vector<std::int64_t> PointsWhere(const std::vector<std::uint8_t>& layer, Predicate keep)
{
  std::vector<std::int64_t> points;
  for (std::size_t i = 0; i < layer.size(); ++i)
  {
    if (keep(layer[i]))
    {
      points.push_back(static_cast<std::int64_t>(i));
    }
  }
  return points;
}
}

std::vector<std::int64_t> SpatialLayers::PointsUpTo(int l) const
{
  return PointsWhere(Layer, [l](std::uint8_t layer) { return layer <= l; });
}

std::vector<std::int64_t> SpatialLayers::PointsOf(int l) const
{
  return PointsWhere(Layer, [l](std::uint8_t layer) { return layer == l; });
}

} // namespace animgc
