// Unique edges and surface triangles of a Topology, for the edge- and
// curvature-based metrics. Cell types use VTK's numbering.
#pragma once

#include "animgc/Sequence.h"

#include <array>
#include <vector>

namespace animgc
{

struct MeshGraph
{
  std::int64_t NumberOfPoints = 0;
  /// Unique undirected edges (a < b), sorted.
  std::vector<std::array<std::int64_t, 2>> Edges;
  /// Triangles of the 2D cells (polygons fanned, quads split, strips unrolled).
  std::vector<std::array<std::int64_t, 3>> Triangles;
  /// For each triangle, the indices in Edges of its edges (b,c), (c,a), (a,b):
  /// the edge opposite to each corner. Empty when built without them.
  std::vector<std::array<std::int64_t, 3>> TriangleEdges;
  /// Edges incident to each vertex (CSR: IncidentOffsets has N_v + 1 entries).
  std::vector<std::int64_t> IncidentOffsets;
  std::vector<std::int64_t> IncidentEdges;

  std::int64_t NumberOfEdges() const { return static_cast<std::int64_t>(Edges.size()); }
  /// Index of edge (a, b) in Edges, or -1.
  std::int64_t FindEdge(std::int64_t a, std::int64_t b) const;
  /// STED's n_e(i, d): the edges whose two end points both lie within
  /// topological distance d of vertex i, for every vertex (CSR).
  void NeighbourhoodEdges(int distance, std::vector<std::int64_t>& offsets, std::vector<std::int64_t>& edges) const;
};

/// Edges come from every cell type: linear cells by their edge tables,
/// quadratic cells split at their mid-edge nodes, polyhedra by their faces,
/// unknown types as a closed polygon through their points. Without
/// withTriangleEdges, TriangleEdges stays empty: only DMPD reads them, and
/// they are a tenth of a large mesh's graph.
MeshGraph BuildMeshGraph(const Topology& topology, std::int64_t numberOfPoints, bool withTriangleEdges = true);

/// The dimension of a VTK cell type: 0 for vertices, 1 for lines, 2 for
/// surface cells, 3 for volumes; 2 for types not known here.
int CellDimension(int vtkType);

} // namespace animgc
