#include "animgc/analysis/MeshGraph.h"

#include "animgc/GroupByKey.h"

#include <algorithm>
#include <numeric>

namespace animgc
{

namespace
{
using Pair = std::array<int, 2>;
// VTK cell type codes used here.
enum CellCode
{
  Vertex = 1, PolyVertex = 2, Line = 3, PolyLine = 4, Triangle = 5, TriangleStrip = 6, Polygon = 7,
  Pixel = 8, Quad = 9, Tetra = 10, Voxel = 11, Hexahedron = 12, Wedge = 13, Pyramid = 14,
  PentagonalPrism = 15, HexagonalPrism = 16, QuadraticEdge = 21, QuadraticTriangle = 22,
  QuadraticQuad = 23, QuadraticTetra = 24, QuadraticHexahedron = 25, QuadraticWedge = 26,
  QuadraticPyramid = 27, BiquadraticQuad = 28, TriquadraticHexahedron = 29, QuadraticLinearQuad = 30,
  QuadraticLinearWedge = 31, BiquadraticQuadraticWedge = 32, BiquadraticQuadraticHexahedron = 33,
  BiquadraticTriangle = 34, CubicLine = 35, QuadraticPolygon = 36, TriquadraticPyramid = 37, Polyhedron = 42,
  LagrangeCurve = 68, LagrangeTriangle = 69, LagrangeQuadrilateral = 70, LagrangeTetrahedron = 71,
  LagrangeHexahedron = 72, LagrangeWedge = 73, LagrangePyramid = 74, BezierCurve = 75, BezierTriangle = 76,
  BezierQuadrilateral = 77, BezierTetrahedron = 78, BezierHexahedron = 79, BezierWedge = 80, BezierPyramid = 81
};

const std::vector<Pair>& EdgeTable(int type)
{
  static const std::vector<Pair> none;
  static const std::vector<Pair> line{ { 0, 1 } };
  static const std::vector<Pair> triangle{ { 0, 1 }, { 1, 2 }, { 2, 0 } };
  static const std::vector<Pair> quad{ { 0, 1 }, { 1, 2 }, { 2, 3 }, { 3, 0 } };
  static const std::vector<Pair> pixel{ { 0, 1 }, { 1, 3 }, { 3, 2 }, { 2, 0 } };
  static const std::vector<Pair> tetra{ { 0, 1 }, { 1, 2 }, { 2, 0 }, { 0, 3 }, { 1, 3 }, { 2, 3 } };
  static const std::vector<Pair> voxel{ { 0, 1 }, { 2, 3 }, { 4, 5 }, { 6, 7 }, { 0, 2 }, { 1, 3 }, { 4, 6 },
    { 5, 7 }, { 0, 4 }, { 1, 5 }, { 2, 6 }, { 3, 7 } };
  static const std::vector<Pair> hexahedron{ { 0, 1 }, { 1, 2 }, { 2, 3 }, { 3, 0 }, { 4, 5 }, { 5, 6 },
    { 6, 7 }, { 7, 4 }, { 0, 4 }, { 1, 5 }, { 2, 6 }, { 3, 7 } };
  static const std::vector<Pair> wedge{ { 0, 1 }, { 1, 2 }, { 2, 0 }, { 3, 4 }, { 4, 5 }, { 5, 3 }, { 0, 3 },
    { 1, 4 }, { 2, 5 } };
  static const std::vector<Pair> pyramid{ { 0, 1 }, { 1, 2 }, { 2, 3 }, { 3, 0 }, { 0, 4 }, { 1, 4 }, { 2, 4 },
    { 3, 4 } };
  switch (type)
  {
    case Line:
    case QuadraticEdge:
      return line;
    case Triangle:
    case QuadraticTriangle:
      return triangle;
    case Quad:
    case QuadraticQuad:
      return quad;
    case Pixel:
      return pixel;
    case Tetra:
    case QuadraticTetra:
      return tetra;
    case Voxel:
      return voxel;
    case Hexahedron:
    case QuadraticHexahedron:
      return hexahedron;
    case Wedge:
    case QuadraticWedge:
      return wedge;
    case Pyramid:
    case QuadraticPyramid:
      return pyramid;
    default:
      return none;
  }
}

int CornerCount(int type)
{
  switch (type)
  {
    case QuadraticEdge: return 2;
    case QuadraticTriangle: return 3;
    case QuadraticQuad: return 4;
    case QuadraticTetra: return 4;
    case QuadraticHexahedron: return 8;
    case QuadraticWedge: return 6;
    case QuadraticPyramid: return 5;
    default: return 0;
  }
}

/// The pairs in ascending order: by their first point into buckets (a
/// counting pass: a large mesh has millions of edges), each bucket sorted;
/// a plain sort when a point is outside [0, points).
void SortPairs(std::vector<std::array<std::int64_t, 2>>& pairs, std::int64_t points)
{
  const bool inRange = points > 0 && std::all_of(pairs.begin(), pairs.end(),
    [points](const std::array<std::int64_t, 2>& e) { return e[0] >= 0 && e[0] < points; });
  if (!inRange || pairs.size() < static_cast<std::size_t>(points))
  {
    std::sort(pairs.begin(), pairs.end());
    return;
  }
  std::vector<std::int64_t> offsets;
  std::vector<std::array<std::int64_t, 2>> sorted;
  GroupByKey<std::array<std::int64_t, 2>>(static_cast<std::size_t>(points), [&pairs](const auto& emit) {
    for (const auto& e : pairs)
    {
      emit(static_cast<std::size_t>(e[0]), e);
    }
  }, offsets, sorted);
  std::vector<std::array<std::int64_t, 2>>().swap(pairs);
  for (std::int64_t p = 0; p < points; ++p)
  {
    std::sort(sorted.begin() + offsets[static_cast<std::size_t>(p)], sorted.begin() + offsets[static_cast<std::size_t>(p + 1)]);
  }
  pairs = std::move(sorted);
}

struct Collector
{
  std::vector<std::array<std::int64_t, 2>> Pairs;
  std::vector<std::array<std::int64_t, 3>> Triangles;

  void Edge(std::int64_t a, std::int64_t b)
  {
    if (a != b)
    {
      Pairs.push_back({ std::min(a, b), std::max(a, b) });
    }
  }
  void Cycle(const std::int64_t* ids, std::int64_t n)
  {
    for (std::int64_t k = 0; k < n && n > 1; ++k)
    {
      Edge(ids[k], ids[(k + 1) % n]);
    }
  }
  void Fan(const std::int64_t* ids, std::int64_t n)
  {
    for (std::int64_t k = 1; k + 1 < n; ++k)
    {
      Triangles.push_back({ ids[0], ids[k], ids[k + 1] });
    }
  }
  void Strip(const std::int64_t* ids, std::int64_t n)
  {
    for (std::int64_t k = 0; k + 1 < n; ++k)
    {
      Edge(ids[k], ids[k + 1]);
      if (k + 2 < n)
      {
        Edge(ids[k], ids[k + 2]);
        // Alternate the winding so every triangle keeps the strip's orientation.
        if (k % 2 == 0)
        {
          Triangles.push_back({ ids[k], ids[k + 1], ids[k + 2] });
        }
        else
        {
          Triangles.push_back({ ids[k + 1], ids[k], ids[k + 2] });
        }
      }
    }
  }
  void Cell(int type, const std::int64_t* ids, std::int64_t n)
  {
    switch (type)
    {
      case Vertex:
      case PolyVertex:
        return;
      case PolyLine:
        for (std::int64_t k = 0; k + 1 < n; ++k)
        {
          Edge(ids[k], ids[k + 1]);
        }
        return;
      case TriangleStrip:
        Strip(ids, n);
        return;
      case Polygon:
        Cycle(ids, n);
        Fan(ids, n);
        return;
      case PentagonalPrism:
      case HexagonalPrism:
      {
        const std::int64_t m = n / 2;
        Cycle(ids, m);
        Cycle(ids + m, m);
        for (std::int64_t k = 0; k < m; ++k)
        {
          Edge(ids[k], ids[k + m]);
        }
        return;
      }
      default:
        break;
    }
    const std::vector<Pair>& table = EdgeTable(type);
    if (table.empty())
    {
      Cycle(ids, n); // unknown type: a closed polygon through its points
      return;
    }
    const int corners = CornerCount(type);
    for (std::size_t k = 0; k < table.size(); ++k)
    {
      const auto [a, b] = table[k];
      if (a >= n || b >= n)
      {
        continue;
      }
      const std::int64_t mid = corners > 0 ? corners + static_cast<std::int64_t>(k) : -1;
      if (mid >= 0 && mid < n)
      {
        Edge(ids[a], ids[mid]);
        Edge(ids[mid], ids[b]);
      }
      else
      {
        Edge(ids[a], ids[b]);
      }
    }
    if ((type == Triangle || type == QuadraticTriangle) && n >= 3)
    {
      Triangles.push_back({ ids[0], ids[1], ids[2] });
    }
    else if ((type == Quad || type == QuadraticQuad) && n >= 4)
    {
      Triangles.push_back({ ids[0], ids[1], ids[2] });
      Triangles.push_back({ ids[0], ids[2], ids[3] });
    }
    else if (type == Pixel && n >= 4)
    {
      Triangles.push_back({ ids[0], ids[1], ids[3] });
      Triangles.push_back({ ids[0], ids[3], ids[2] });
    }
  }
};
}

std::int64_t MeshGraph::FindEdge(std::int64_t a, std::int64_t b) const
{
  const std::array<std::int64_t, 2> key{ std::min(a, b), std::max(a, b) };
  const auto it = std::lower_bound(Edges.begin(), Edges.end(), key);
  return it != Edges.end() && *it == key ? static_cast<std::int64_t>(it - Edges.begin()) : -1;
}

void MeshGraph::NeighbourhoodEdges(
  int distance, std::vector<std::int64_t>& offsets, std::vector<std::int64_t>& edges) const
{
  offsets.assign(1, 0);
  edges.clear();
  std::vector<int> depth(static_cast<std::size_t>(NumberOfPoints), -1);
  std::vector<std::int64_t> visited;
  for (std::int64_t i = 0; i < NumberOfPoints; ++i)
  {
    // Breadth-first search to the given depth.
    visited.assign(1, i);
    depth[i] = 0;
    for (std::size_t head = 0; head < visited.size(); ++head)
    {
      const std::int64_t v = visited[head];
      if (depth[v] == distance)
      {
        continue;
      }
      for (std::int64_t k = IncidentOffsets[v]; k < IncidentOffsets[v + 1]; ++k)
      {
        const auto& e = Edges[IncidentEdges[k]];
        const std::int64_t w = e[0] == v ? e[1] : e[0];
        if (depth[w] < 0)
        {
          depth[w] = depth[v] + 1;
          visited.push_back(w);
        }
      }
    }
    // Edges with both ends in the neighbourhood, each once (from its lower end).
    for (std::int64_t v : visited)
    {
      for (std::int64_t k = IncidentOffsets[v]; k < IncidentOffsets[v + 1]; ++k)
      {
        const auto& e = Edges[IncidentEdges[k]];
        if (e[0] == v && depth[e[1]] >= 0)
        {
          edges.push_back(IncidentEdges[k]);
        }
      }
    }
    for (std::int64_t v : visited)
    {
      depth[v] = -1;
    }
    offsets.push_back(static_cast<std::int64_t>(edges.size()));
  }
}

MeshGraph BuildMeshGraph(const Topology& topology, std::int64_t numberOfPoints, bool withTriangleEdges)
{
  Collector c;
  if (topology.Kind == DatasetKind::PolyData)
  {
    const int listTypes[4] = { PolyVertex, PolyLine, Polygon, TriangleStrip };
    for (std::size_t l = 0; l < topology.Lists.size() && l < 4; ++l)
    {
      const CellList& list = topology.Lists[l];
      for (std::int64_t cell = 0; cell < list.NumberOfCells(); ++cell)
      {
        const std::int64_t begin = list.Offsets[cell];
        c.Cell(listTypes[l], list.Connectivity.data() + begin, list.Offsets[cell + 1] - begin);
      }
    }
  }
  else if (!topology.Lists.empty())
  {
    const CellList& list = topology.Lists[0];
    for (std::int64_t cell = 0; cell < list.NumberOfCells(); ++cell)
    {
      const std::int64_t begin = list.Offsets[cell];
      const std::int64_t n = list.Offsets[cell + 1] - begin;
      const int type = cell < static_cast<std::int64_t>(topology.CellTypes.size()) ? topology.CellTypes[cell] : 0;
      if (type == Polyhedron && cell < static_cast<std::int64_t>(topology.FaceLocations.size()) &&
        topology.FaceLocations[cell] >= 0)
      {
        // Legacy face stream: face count, then per face its size and points.
        std::int64_t at = topology.FaceLocations[cell];
        const std::int64_t faces = at < static_cast<std::int64_t>(topology.Faces.size()) ? topology.Faces[at++] : 0;
        for (std::int64_t f = 0; f < faces && at < static_cast<std::int64_t>(topology.Faces.size()); ++f)
        {
          const std::int64_t size = topology.Faces[at++];
          if (at + size > static_cast<std::int64_t>(topology.Faces.size()))
          {
            break;
          }
          c.Cycle(topology.Faces.data() + at, size);
          at += size;
        }
        continue;
      }
      c.Cell(type, list.Connectivity.data() + begin, n);
    }
  }

  MeshGraph g;
  g.NumberOfPoints = numberOfPoints;
  SortPairs(c.Pairs, numberOfPoints);
  c.Pairs.erase(std::unique(c.Pairs.begin(), c.Pairs.end()), c.Pairs.end());
  c.Pairs.shrink_to_fit(); // it held every cell's edges, each shared edge twice
  g.Edges = std::move(c.Pairs);
  // In place: the mesh graph of a large mesh is a good part of an encoder's memory.
  g.Triangles = std::move(c.Triangles);
  g.Triangles.erase(std::remove_if(g.Triangles.begin(), g.Triangles.end(),
                      [](const std::array<std::int64_t, 3>& t) { return t[0] == t[1] || t[1] == t[2] || t[2] == t[0]; }),
    g.Triangles.end());
  g.Triangles.shrink_to_fit();
  if (withTriangleEdges)
  {
    g.TriangleEdges.reserve(g.Triangles.size());
    for (const auto& t : g.Triangles)
    {
      g.TriangleEdges.push_back({ g.FindEdge(t[1], t[2]), g.FindEdge(t[2], t[0]), g.FindEdge(t[0], t[1]) });
    }
  }
  GroupByKey<std::int64_t>(static_cast<std::size_t>(numberOfPoints), [&g](const auto& emit) {
    for (std::int64_t k = 0; k < g.NumberOfEdges(); ++k)
    {
      emit(static_cast<std::size_t>(g.Edges[k][0]), k);
      emit(static_cast<std::size_t>(g.Edges[k][1]), k);
    }
  }, g.IncidentOffsets, g.IncidentEdges);
  return g;
}

int CellDimension(int vtkType)
{
  switch (vtkType)
  {
    case Vertex:
    case PolyVertex:
      return 0;
    case Line:
    case PolyLine:
    case QuadraticEdge:
    case CubicLine:
    case LagrangeCurve:
    case BezierCurve:
      return 1;
    case Tetra:
    case Voxel:
    case Hexahedron:
    case Wedge:
    case Pyramid:
    case PentagonalPrism:
    case HexagonalPrism:
    case QuadraticTetra:
    case QuadraticHexahedron:
    case QuadraticWedge:
    case QuadraticPyramid:
    case TriquadraticHexahedron:
    case QuadraticLinearWedge:
    case BiquadraticQuadraticWedge:
    case BiquadraticQuadraticHexahedron:
    case TriquadraticPyramid:
    case Polyhedron:
    case LagrangeTetrahedron:
    case LagrangeHexahedron:
    case LagrangeWedge:
    case LagrangePyramid:
    case BezierTetrahedron:
    case BezierHexahedron:
    case BezierWedge:
    case BezierPyramid:
      return 3;
    default:
      return 2;
  }
}

} // namespace animgc
