// Segmentation of block-isomorphic sequences (thesis chapter 4): temporal
// segmentation into isomorphic multi-object (IMO) blocks (Algorithm 4.1,
// with an exact connectivity test), objects as connected components per
// block (Algorithm 4.2), objects tracked across blocks (section 4.5.1),
// static objects flagged and small objects merged with their nearest one.
#pragma once

#include "animgc/Sequence.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace animgc
{

struct SegmentationOptions
{
  /// An object is static when no point of it moves farther than this from
  /// its position in the object's first frame, in any of its frames.
  double StaticTolerance = 0.0;
  /// Objects with fewer points are merged with the nearest object that has
  /// at least this many (by the distance between their mean centroids over
  /// the block); 0 keeps every connected component.
  std::int64_t MinimumObjectPoints = 0;
};

struct SegmentedBlock
{
  std::int64_t FirstFrame = 0;
  std::int64_t LastFrame = 0;
  std::int64_t NumberOfPoints = 0;
  std::int64_t NumberOfCells = 0;
  /// Object of each point and cell (VTK cell order: verts, lines, polygons,
  /// strips), 0 .. objects-1, numbered by their smallest point index.
  std::vector<std::int32_t> PointObject;
  std::vector<std::int32_t> CellObject;
  /// Per object: its sequence-wide identity and whether it is static.
  std::vector<std::int32_t> UniqueObject;
  std::vector<bool> Static;
  /// The connected components before small ones were merged.
  std::int32_t NumberOfComponents = 0;
  std::int32_t NumberOfObjects() const { return static_cast<std::int32_t>(UniqueObject.size()); }
};

struct SegmentationResult
{
  std::vector<SegmentedBlock> Blocks;
  std::vector<std::int32_t> FrameBlock; // block of each frame
  std::int32_t NumberOfUniqueObjects = 0;
};

/// Consumes frames one at a time (a pipeline visits time steps in order),
/// keeping one frame of coordinates and the per-object bookkeeping.
class Segmenter
{
public:
  explicit Segmenter(SegmentationOptions options = {});
  ~Segmenter();
  Segmenter(Segmenter&&) noexcept;
  Segmenter& operator=(Segmenter&&) noexcept;

  /// xyz: 3 * numberOfPoints coordinates; cells index them.
  void AddFrame(std::int64_t numberOfPoints, const double* xyz, const Topology& cells);
  SegmentationResult Finish();

private:
  struct State;
  std::unique_ptr<State> Impl;
};

/// The objects of an isomorphic sequence (Segmenter over its frames, one
/// block): each point's object, small ones merged as the options say.
std::vector<int> ObjectLabels(const Sequence& sequence, std::int64_t minimumObjectPoints);

/// Connected components of the points through the cells (union-find,
/// O(points + indices)); points in no cell are components of their own.
/// Components are numbered by their smallest point index.
std::vector<std::int32_t> ConnectedComponents(std::int64_t numberOfPoints, const Topology& cells);

class Communicator;

/// The Segmenter of a parallel run, over a piece of an isomorphic
/// sequence: its objects are the whole mesh's connected components, merged
/// through the points the pieces share (same global id) and numbered by
/// their smallest global point index, as a serial run numbers them; an
/// object is static when no point of it on any piece moves farther than the
/// tolerance. One block only (the connectivity may not change), no merging
/// of small objects.
class PieceSegmenter
{
public:
  explicit PieceSegmenter(double staticTolerance);
  /// Throws InputError when the piece's points or cells change.
  void AddFrame(std::int64_t numberOfPoints, const double* xyz, const Topology& cells);
  /// Collective. globalIds: of the piece's points; ghostCells: nonzero for
  /// the cells another piece owns (not counted), or empty. The block's
  /// point and cell labels are the piece's, its counts the whole mesh's.
  SegmentationResult Finish(
    const std::vector<std::int64_t>& globalIds, const std::vector<std::uint8_t>& ghostCells, Communicator& comm);

private:
  double Tolerance;
  std::int64_t Frames = 0;
  std::int64_t Points = 0;
  Topology Cells;
  std::vector<double> First;        // the first frame
  std::vector<double> MaxDeviation; // of each point from it
};

} // namespace animgc
