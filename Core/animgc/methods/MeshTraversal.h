// The order in which an array coder visits a block's points or cells along
// its mesh, and for each the neighbours visited before it: what a value may
// be predicted from when the file's order of points or cells says nothing
// (a solver's renumbering, a remeshed step). Built from the block's cells,
// which the reader has before any array (TOPO comes first), so the encoder
// and the decoder visit alike.
#pragma once

#include "animgc/Sequence.h"

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace animgc
{

struct MeshTraversal
{
  /// The tuples in visiting order: breadth first from the lowest tuple not
  /// yet visited, neighbours in ascending order.
  std::vector<std::int64_t> Order;
  /// Parents[ParentOffsets[k] .. ParentOffsets[k+1]): the neighbours of
  /// Order[k] visited before it, at most MaxParents of them.
  std::vector<std::int64_t> ParentOffsets;
  std::vector<std::int64_t> Parents;
  /// For each tuple, the tuple that led the breadth-first search to it (-1
  /// for the first of a part): a tuple, its discoverer and the
  /// discoverer's form a shortest path, about straight, along which a
  /// gradient extrapolates.
  std::vector<std::int64_t> Discoverer;
  /// With the block's exact points: for each point, the first point visited
  /// at its very coordinates if that was before it, else -1 (a DG field's
  /// value, a crack's or an interface's point: the same place in another
  /// cell). Empty without them.
  std::vector<std::int64_t> Partner;
  static constexpr std::int64_t MaxParents = 8;

  std::int64_t Tuples() const { return static_cast<std::int64_t>(Order.size()); }
};

/// The block's points as both sides of a file have them exactly (PREF): 3
/// per point, compared in their stored type.
struct ExactPoints
{
  const std::vector<double>* Coordinates = nullptr;
  ScalarType Type = ScalarType::Double;
};

/// The traversal of a block's points (neighbours: the ends of a cell's
/// edges, and with exact points, the points at the same coordinates) or
/// cells (neighbours: cells sharing a face, an edge for surface cells, a
/// point for lines), or null when no tuple has a neighbour or there are
/// more points than the cells' corners. Throws InputError when a cell's
/// point is not one of the points.
std::shared_ptr<const MeshTraversal> TraversalOf(
  const Topology& cells, std::int64_t points, Association where, ExactPoints exact = {});

/// A block's mesh as the array coders see it: its cells, and the traversals
/// built from them at most once for all of the block's arrays.
class BlockMesh
{
public:
  BlockMesh(const Topology& cells, std::int64_t points, ExactPoints exact = {});
  /// The traversal of the points or the cells; null when there is none or
  /// tuples is not their number.
  std::shared_ptr<const MeshTraversal> Traversal(Association where, std::int64_t tuples) const;

private:
  const Topology& Cells;
  std::int64_t Points;
  ExactPoints Exact;
  mutable std::mutex Building;
  mutable std::array<bool, 2> Built{ false, false };
  mutable std::array<std::shared_ptr<const MeshTraversal>, 2> Traversals;
};

} // namespace animgc
