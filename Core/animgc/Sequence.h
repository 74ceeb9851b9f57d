// VTK-free description of a time-varying mesh: fixed topology, per-frame
// geometry and the other data arrays that travel with it.
#pragma once

#include "animgc/TrajectoryMatrix.h"
#include "animgc/Bytes.h"
#include "animgc/Windows.h"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace animgc
{

struct TreeNode;

/// Element types of stored arrays. The numbering is part of the file format.
enum class ScalarType : std::uint8_t
{
  Char = 1,
  SignedChar = 2,
  UnsignedChar = 3,
  Short = 4,
  UnsignedShort = 5,
  Int = 6,
  UnsignedInt = 7,
  Long = 8,
  UnsignedLong = 9,
  LongLong = 10,
  UnsignedLongLong = 11,
  Float = 12,
  Double = 13,
  IdType = 14,
  String = 15,
};

/// Bytes per element; 0 for String and for unknown codes.
int ScalarSize(ScalarType type);
bool IsKnownScalarType(std::uint8_t code);
/// Element k of numeric values of the given type, as a double.
double NumericValue(ScalarType type, const Bytes& values, std::size_t k);
/// Stores value as element k of float or double values (rounded to float for Float).
void SetFloatingValue(ScalarType type, Bytes& values, std::size_t k, double value);

enum class Association : std::uint8_t
{
  Point = 0,
  Cell = 1,
  Field = 2,
};

/// One array at one time step.
struct ArrayValues
{
  std::int64_t Tuples = 0;
  Bytes Values;                     // numeric arrays: Tuples * components * ScalarSize bytes
  std::vector<std::string> Strings; // String arrays: Tuples * components entries
  bool operator==(const ArrayValues& o) const
  {
    return Tuples == o.Tuples && Values == o.Values && Strings == o.Strings;
  }
};

struct ArrayInfo
{
  std::string Name;
  Association Where = Association::Point;
  ScalarType Type = ScalarType::Float;
  int Components = 1;
  std::vector<std::string> ComponentNames; // empty when the array has none
  /// The attribute the array is active as (VTK's numbering: 0 scalars,
  /// 1 vectors, 2 normals, 3 texture coordinates, ...), or NoRole.
  static constexpr std::uint8_t NoRole = 255;
  std::uint8_t Role = NoRole;
  bool SameLayout(const ArrayInfo& o) const
  {
    return Name == o.Name && Where == o.Where && Type == o.Type && Components == o.Components &&
      ComponentNames == o.ComponentNames && Role == o.Role;
  }
};

/// The tuples of numeric values put in another order: tuple j of values
/// becomes tuple destination[j] (a permutation of the tuples).
ArrayValues ScatterTuples(int components, ScalarType type, const ArrayValues& values,
  const std::vector<std::int64_t>& destination);
/// Points (3 values each) in another order, likewise: point j of xyz becomes point destination[j].
std::vector<double> ScatterPoints(const std::vector<double>& xyz, const std::vector<std::int64_t>& destination);

/// The tuples of values at the given indices, in that order (an array
/// over points restricted to some of its points).
ArrayValues SelectTuples(const ArrayInfo& info, const ArrayValues& values, const std::vector<std::int64_t>& tuples);

/// An array over all frames: stored once when it never changes.
struct ArrayTrack
{
  ArrayInfo Info;
  bool Constant = true;
  std::vector<ArrayValues> Frames; // one entry when Constant, else one per frame
};

enum class DatasetKind : std::uint8_t
{
  PolyData = 1,
  UnstructuredGrid = 2,
};

/// Cells in the offsets/connectivity layout (offsets has one more entry than cells).
struct CellList
{
  std::vector<std::int64_t> Offsets{ 0 };
  std::vector<std::int64_t> Connectivity;
  std::int64_t NumberOfCells() const { return static_cast<std::int64_t>(Offsets.size()) - 1; }
  bool operator==(const CellList& o) const { return Offsets == o.Offsets && Connectivity == o.Connectivity; }
};

struct Topology
{
  DatasetKind Kind = DatasetKind::PolyData;
  // PolyData: vertices, lines, polygons, strips. UnstructuredGrid: one list.
  std::vector<CellList> Lists;
  std::vector<std::uint8_t> CellTypes; // UnstructuredGrid only
  // Polyhedron faces (UnstructuredGrid), VTK's legacy face stream and locations.
  std::vector<std::int64_t> Faces;
  std::vector<std::int64_t> FaceLocations;

  std::int64_t NumberOfCells() const;
  bool operator==(const Topology& o) const
  {
    return Kind == o.Kind && Lists == o.Lists && CellTypes == o.CellTypes && Faces == o.Faces &&
      FaceLocations == o.FaceLocations;
  }
  /// Throws InputError if a point index is outside [0, numberOfPoints) or offsets are inconsistent.
  void Validate(std::int64_t numberOfPoints) const;
};

/// Whether some cell has two points or more (the points have neighbours).
bool AnyCellJoinsPoints(const Topology& cells);

/// A whole isomorphic sequence.
struct Sequence
{
  std::int64_t NumberOfPoints = 0;
  std::vector<double> Times;
  ScalarType PointType = ScalarType::Float;
  Topology Cells;
  std::vector<ArrayTrack> Arrays;
  /// Trajectory matrix B (thesis eq. 1.7-1.8): row i is vertex i,
  /// columns 3f..3f+2 its x, y, z in frame f.
  TrajectoryMatrix Trajectories;
  /// Set by ReorderToCoderOrder: a coded stream that decodes to the triangle
  /// list exactly, stored instead of coding it again.
  Bytes TrianglesInCoderOrder;
  /// The composite or structured dataset the frames were flattened from
  /// (DataTree.h); null for a plain mesh. The same in every frame of a block.
  std::shared_ptr<const TreeNode> Structure;
  /// Set by BlockSequenceBuilder on a window that continues the previous
  /// block's mesh (the same points and cells).
  bool ContinuesPreviousCells = false;

  std::int64_t NumberOfFrames() const { return static_cast<std::int64_t>(Times.size()); }
};

/// A digest of a topology (FNV-1a over its lists, cell types and faces):
/// equal cells give equal digests.
std::uint64_t CellsDigest(const Topology& cells);

/// Frame matrix A (eq. 1.5-1.6), 3N_v x N_f, from the trajectory matrix B.
Eigen::MatrixXd FrameMatrix(const Eigen::MatrixXd& trajectories);
/// Inverse of FrameMatrix.
Eigen::MatrixXd TrajectoriesOfFrames(const Eigen::MatrixXd& frames);

/// The vertex-frames of a block-isomorphic sequence: sum of N_v N_f over its blocks.
inline std::int64_t VertexFrames(const std::vector<Sequence>& blocks)
{
  std::int64_t total = 0;
  for (const Sequence& b : blocks)
  {
    total += b.NumberOfPoints * b.NumberOfFrames();
  }
  return total;
}

/// The rule that cuts a sequence into isomorphic blocks (thesis Algorithm
/// 4.1, compared exactly: Algorithm 4.1 compares N_v * N_t, counts and
/// connectivity compared exactly also catch permuted or compensating
/// changes): a frame continues the block when both are the same.
inline bool ContinuesBlock(
  std::int64_t blockPoints, const Topology& blockCells, std::int64_t numberOfPoints, const Topology& cells)
{
  return numberOfPoints == blockPoints && cells == blockCells;
}

/// Builds a Sequence frame by frame, checking that it is isomorphic and finite.
class SequenceBuilder
{
public:
  /// allowNoPoints: frames without points are accepted (a block of a
  /// block-isomorphic sequence may be empty). singleWhenFloat: float32
  /// points are held as float32 (TrajectoryMatrix); false holds doubles,
  /// for a consumer that reads B only in double (ReadsSinglePrecision).
  explicit SequenceBuilder(std::int64_t numberOfFrames, bool allowNoPoints = false, bool singleWhenFloat = true);
  /// points: 3 * numberOfPoints coordinates. Arrays whose name appears in
  /// excluded are skipped by the caller, not here.
  void AddFrame(double time, const double* points, std::int64_t numberOfPoints, ScalarType pointType,
    Topology&& topology, std::vector<std::pair<ArrayInfo, ArrayValues>>&& arrays);
  /// AddFrame for a frame whose cells the caller found equal to
  /// CurrentCells() (a reader gives each frame fresh cell arrays; comparing
  /// them in place saves a copy of the connectivity per frame).
  void AddFrameOnSameCells(double time, const double* points, std::int64_t numberOfPoints, ScalarType pointType,
    std::vector<std::pair<ArrayInfo, ArrayValues>>&& arrays);
  /// The cells of the frames added so far; nullptr before the first frame.
  const Topology* CurrentCells() const { return Added > 0 ? &Result.Cells : nullptr; }
  std::int64_t CurrentPoints() const { return Result.NumberOfPoints; }
  std::int64_t FramesAdded() const { return Added; }
  /// Finishes the sequence; throws InputError if frames are missing.
  Sequence Finish();
  /// Finishes after the frames added so far (at most the announced number).
  Sequence FinishEarly();
  /// Whether a frame with these points and cells continues the sequence.
  bool Continues(std::int64_t numberOfPoints, const Topology& topology) const
  {
    return Added == 0 || ContinuesBlock(Result.NumberOfPoints, Result.Cells, numberOfPoints, topology);
  }
  /// Sets the structure of the frames (before the first; null for a plain mesh).
  void SetStructure(std::shared_ptr<const TreeNode> structure) { Result.Structure = std::move(structure); }
  /// Whether frames of this structure continue the sequence.
  bool ContinuesStructure(const TreeNode* structure) const;
  const std::shared_ptr<const TreeNode>& CurrentStructure() const { return Result.Structure; }

private:
  /// topology: nullptr when the caller vouched for the current cells.
  void Add(double time, const double* points, std::int64_t numberOfPoints, ScalarType pointType,
    Topology* topology, std::vector<std::pair<ArrayInfo, ArrayValues>>&& arrays);
  Sequence Result;
  std::int64_t Expected;
  std::int64_t Added = 0;
  bool AllowNoPoints = false;
  bool SingleWhenFloat = true;
};

/// The raw bytes of one frame: its points and its arrays' values.
std::uint64_t FrameBytes(std::int64_t numberOfPoints, ScalarType pointType,
  const std::vector<std::pair<ArrayInfo, ArrayValues>>& arrays);

/// Builds a block-isomorphic sequence frame by frame: a new block, an
/// isomorphic Sequence of its own, starts whenever the number of points or
/// the connectivity changes (thesis Algorithm 4.1, compared exactly).
/// With windows, a builder whose first frame tells that the sequence does
/// not fit one window streams: a block also ends after a window's frames
/// (WindowFrames, from the frame's bytes at each block's first frame), and
/// each finished block goes to the sink instead of being kept.
class BlockSequenceBuilder
{
public:
  using BlockSink = std::function<void(Sequence& block)>;
  /// numberOfFrames when the frames keep coming until Finish (in situ):
  /// with windows and a sink only, and always streaming.
  static constexpr std::int64_t OpenEnded = -1;
  /// singleWhenFloat: as SequenceBuilder's, for every block. windows: none
  /// keeps every frame (no windows, no sink).
  explicit BlockSequenceBuilder(std::int64_t numberOfFrames, bool singleWhenFloat = true,
    std::optional<WindowSettings> windows = std::nullopt, BlockSink sink = {});
  /// structure: the frame's dataset tree (null for a plain mesh); a new
  /// block also starts when it differs from the current block's.
  void AddFrame(double time, const double* points, std::int64_t numberOfPoints, ScalarType pointType,
    Topology&& topology, std::vector<std::pair<ArrayInfo, ArrayValues>>&& arrays,
    std::shared_ptr<const TreeNode> structure = nullptr);
  /// As SequenceBuilder's: a frame that continues the current block, with
  /// its cells, as many points and its structure (std::logic_error otherwise).
  void AddFrameOnSameCells(double time, const double* points, std::int64_t numberOfPoints, ScalarType pointType,
    std::vector<std::pair<ArrayInfo, ArrayValues>>&& arrays);
  /// Whether a frame of this structure continues the current block.
  bool ContinuesStructure(const TreeNode* structure) const;
  /// The current block's cells (after a full window, that window's); nullptr before the first frame.
  const Topology* CurrentCells() const;
  std::int64_t CurrentPoints() const;
  std::int64_t FramesAdded() const { return Added; }
  /// Whether the blocks go to the sink (decided at the first frame).
  bool Streaming() const { return Streams; }
  /// The blocks in time order (none when streaming: the last went to the
  /// sink); throws InputError if frames are missing or no frame has points.
  std::vector<Sequence> Finish();

private:
  /// The current block ends: to the sink when streaming, else kept.
  void EndBlock();
  /// A block starts with a frame of these points and arrays.
  void StartBlock(std::int64_t numberOfPoints, ScalarType pointType,
    const std::vector<std::pair<ArrayInfo, ArrayValues>>& arrays, std::shared_ptr<const TreeNode> structure);
  bool WindowFull() const { return Streams && Current && Current->FramesAdded() == WindowLength; }
  /// A full window goes to the sink at once (in situ, the file has it
  /// before the next step comes); its mesh is held for the next window.
  void EndFullWindow();
  struct WindowMesh
  {
    Topology Cells;
    std::int64_t Points = 0;
    std::shared_ptr<const TreeNode> Structure;
  };
  std::optional<WindowMesh> Held; // the mesh of the window that ended full, until the next frame
  /// Throws InputError when the frame is one too many or its time does not increase.
  void CheckNext(double time) const;
  /// Throws InputError when a new block's data type is not the previous block's (the file has one).
  void CheckSameType(DatasetKind kind, const TreeNode* structure) const;
  std::vector<Sequence> Blocks;
  bool Streams = false;
  std::int64_t WindowLength = 0; // frames of the current block's window
  bool WindowContinues = false;  // the current block is a window cut from the previous one's mesh
  bool AnyPoints = false;
  bool Ended = false;            // a block has ended: the previous type is known
  DatasetKind PreviousKind = DatasetKind::PolyData;
  std::shared_ptr<const TreeNode> PreviousStructure;
  std::unique_ptr<SequenceBuilder> Current;
  std::int64_t Expected;
  std::int64_t Added = 0;
  double LastTime = 0.0;
  bool SingleWhenFloat = true;
  std::optional<WindowSettings> Windows;
  BlockSink Sink;
};

} // namespace animgc
