// Spatial layer decomposition of a triangle mesh by patch decimation
// (thesis 3.4.1, eq. 3.16-3.17): each pass removes the centres of
// non-overlapping patches of valence 3-6 and retriangulates each hole with
// the triangulation whose ring valences deviate least from 6. It depends on
// the connectivity alone, so the decoder repeats it on the decoded cells.
#pragma once

#include "animgc/Sequence.h"

#include <array>
#include <cstdint>
#include <vector>

namespace animgc
{

using Triangle = std::array<std::int64_t, 3>;

struct SpatialLayers
{
  int Count = 1; // S; layer 1 is the base, layer S holds every point
  /// Layer of each point, 1..S: the layer whose pass removed it, 1 if never removed.
  std::vector<std::uint8_t> Layer;
  /// The triangles of the mesh of V_l for l = 1..S (index l - 1), in the
  /// input's point numbering. Layer S holds the input's triangle cells.
  std::vector<std::vector<Triangle>> Triangles;
  /// For each point of a layer above the base: its 1-ring when it was
  /// removed, all in the layer below (CSR over points; empty for base points).
  std::vector<std::int64_t> RingOffsets;
  std::vector<std::int64_t> Rings;

  std::int64_t NumberOfPoints() const { return static_cast<std::int64_t>(Layer.size()); }
  /// V_l: the points of layers 1..l, ascending.
  std::vector<std::int64_t> PointsUpTo(int l) const;
  /// R_l: the points of layer l exactly, ascending.
  std::vector<std::int64_t> PointsOf(int l) const;
};

/// layers >= 1. Points of cells other than triangles (and of triangles that
/// are not part of a closed manifold fan) are never removed: they stay in the
/// base layer, so non-manifold and boundary regions are skipped, not broken.
SpatialLayers DecomposeSpatialLayers(const Topology& cells, std::int64_t numberOfPoints, int layers);

/// The triangle cells of a topology (polygons of three points, VTK_TRIANGLE
/// cells), and a mark on the points used by any other cell.
std::vector<Triangle> TriangleCells(const Topology& cells, std::int64_t numberOfPoints, std::vector<bool>& pinned);

/// The cells of the mesh of layer l over points (V_l ascending, as
/// PointsUpTo(l)), renumbered to their positions there: the cells other
/// than triangles as they are (their points are in every layer), then the
/// layer's triangles.
Topology LayerTopology(const Topology& cells, const SpatialLayers& layers, int l, const std::vector<std::int64_t>& points);

} // namespace animgc
