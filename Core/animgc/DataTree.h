// The shape of a reader's output that the encoder flattens into one mesh: a
// composite dataset's tree (multiblock, partitioned collection with its
// assembly, partitioned) with its block names, and each leaf's type and its
// share of the flat mesh, so that the decoder gives back the same structure.
#pragma once

#include "animgc/Bytes.h"
#include "animgc/Sequence.h"

#include <array>
#include <cstdint>
#include <string>
#include <optional>
#include <vector>

namespace animgc
{

/// Node kinds; the numbering is part of the file format (TREE).
enum class TreeKind : std::uint8_t
{
  MultiBlock = 1,            // vtkMultiBlockDataSet
  PartitionedCollection = 2, // vtkPartitionedDataSetCollection
  Partitioned = 3,           // vtkPartitionedDataSet
  MultiPiece = 4,            // vtkMultiPieceDataSet
  Empty = 5,                 // a null block or partition
  PolyData = 6,
  UnstructuredGrid = 7,
  ImageData = 8,             // points implicit: extent, origin, spacing, direction
  RectilinearGrid = 9,       // points implicit: extent and three coordinate lists
  StructuredGrid = 10,       // extent; its points are the flat mesh's
};

/// The VTK class a node of this kind is read back as (the decoder's output type).
const char* ClassName(TreeKind kind);
bool IsComposite(TreeKind kind);
/// Whether a node of kind parent may hold a child of kind child, as VTK's
/// types allow: a multiblock anything, a partitioned collection
/// partitioned datasets, a partitioned or multipiece dataset leaves.
bool MayHold(TreeKind parent, TreeKind child);
bool IsStructured(TreeKind kind);
/// Whether the leaf's points are stored in the flat mesh and used (not implied by the type).
bool HasExplicitPoints(TreeKind kind);

/// An array the flat mesh has but a leaf did not: padded there by the
/// encoder, removed by the decoder.
struct AbsentArray
{
  Association Where = Association::Point;
  std::string Name;
  bool operator==(const AbsentArray& o) const { return Where == o.Where && Name == o.Name; }
};

struct TreeNode
{
  TreeKind Kind = TreeKind::Empty;
  bool Named = false; // the parent's metadata gives it a name
  std::string Name;
  std::vector<TreeNode> Children; // composite kinds
  std::string Assembly;           // PartitionedCollection: its vtkDataAssembly as XML, or empty
  // Leaves: their points and cells are the next ones of the flat mesh, in depth-first order.
  std::int64_t Points = 0;
  std::int64_t Cells = 0;
  std::vector<AbsentArray> Absent;
  /// The leaf's own field arrays, stored among the flat mesh's under LeafFieldArrayName.
  std::vector<std::string> FieldArrays;
  // Structured leaves.
  std::array<std::int64_t, 6> Extent{ 0, -1, 0, -1, 0, -1 };
  std::array<double, 3> Origin{ 0.0, 0.0, 0.0 };
  std::array<double, 3> Spacing{ 1.0, 1.0, 1.0 };
  std::array<double, 9> Direction{ 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0 };
  ScalarType CoordinateType = ScalarType::Double; // RectilinearGrid
  std::array<std::vector<double>, 3> Coordinates;  // RectilinearGrid: x, y, z

  bool operator==(const TreeNode& o) const;
  bool operator!=(const TreeNode& o) const { return !(*this == o); }
};

/// The name under which leaf number leaf's field array name travels in the
/// flat mesh's field data (the flat mesh has one field data, the tree one per leaf).
std::string LeafFieldArrayName(std::size_t leaf, const std::string& name);

/// Points along each axis of a structured extent (0 for an empty one).
std::array<std::int64_t, 3> ExtentDimensions(const std::array<std::int64_t, 6>& extent);
/// The points and cells a structured leaf of this extent has, as VTK counts them.
std::int64_t StructuredPoints(const std::array<std::int64_t, 6>& extent);
std::int64_t StructuredCells(const std::array<std::int64_t, 6>& extent);

/// The leaves in depth-first order (the order of their points in the flat mesh).
std::vector<const TreeNode*> LeavesOf(const TreeNode& root);
std::vector<TreeNode*> LeavesOf(TreeNode& root);

/// The points of a tree whose every leaf with points is an image or a
/// rectilinear grid, in the flat mesh's order (3 per point: the leaves one
/// after another, x fastest), computed from their extents, origins,
/// spacings, directions or coordinates; nothing when a leaf's points are
/// explicit. The encoder uses them only where they equal the input's.
std::optional<std::vector<double>> ImpliedPoints(const TreeNode& root);

/// Whether the flat mesh's point order carries the structure (several
/// leaves, or a structured one): then the encoder keeps it whatever
/// PreservePointOrder says.
bool NeedsPointOrder(const TreeNode& root);

/// Throws FormatError unless the leaves' points and cells add up to the
/// block's, each structured leaf's counts are its extent's, and every
/// composite has only the children its kind allows.
void ValidateTree(const TreeNode& root, std::int64_t numberOfPoints, std::int64_t numberOfCells);

/// TREE's payload (docs/FORMAT.md).
Bytes SerializeTree(const TreeNode& root);
/// Throws FormatError on a malformed or too deep tree.
TreeNode ParseTree(ByteReader r);

} // namespace animgc
