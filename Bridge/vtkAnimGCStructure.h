// Composite and structured inputs: flattened into the one mesh the encoder
// takes, with their tree (animgc::TreeNode: kinds, block names, assembly,
// each leaf's share of the mesh); and a decoded frame of that mesh put back
// into the same tree. Not wrapped: it speaks Core types.
#ifndef vtkAnimGCStructure_h
#define vtkAnimGCStructure_h

#include "AnimGCBridgeModule.h"

#include "animgc/DataTree.h"

#include <vtkSmartPointer.h>

#include <memory>
#include <string>
#include <vector>

class vtkDataObject;
class vtkDataSet;
class vtkPointSet;

namespace animgc
{
namespace bridge
{

/// What the encoder compresses of one input frame.
struct FlatInput
{
  vtkSmartPointer<vtkPointSet> Mesh;
  std::shared_ptr<const TreeNode> Structure; // null for a vtkPolyData or vtkUnstructuredGrid input
};

/// A vtkPolyData or vtkUnstructuredGrid comes back as it is. A composite
/// (multiblock, partitioned collection, partitioned, multipiece) or a
/// structured dataset (image, rectilinear, structured grid) becomes one mesh
/// of its leaves in depth-first order, points not merged, and its tree.
/// Arrays that only some leaves have are padded on the others (with a value
/// of the array, so its range does not change) and listed in the leaf's
/// Absent; arrays whose type differs between leaves are named in dropped.
/// labelBlocks (the compression filter's view of the input): no tree, and
/// point and cell arrays BlockIndex, vtkPolyData when every leaf is one.
/// Throws InputError naming the type for anything else (AMR, tables, ...).
ANIMGCBRIDGE_EXPORT FlatInput FlattenInput(vtkDataObject* input, std::vector<std::string>& dropped, bool labelBlocks = false);

/// The leaves of a block's tree with their cells and structured frames but
/// no points or arrays, cut once from the block's flat topology.
struct LeafTemplates
{
  std::vector<vtkSmartPointer<vtkDataSet>> Leaves; // as LeavesOf orders them
  std::vector<std::int64_t> FirstPoint, FirstCell;  // of each leaf in the flat mesh
};
ANIMGCBRIDGE_EXPORT LeafTemplates CutLeaves(vtkPointSet* flatTopology, const TreeNode& root);

/// A decoded frame of the flat mesh (points, point, cell and field arrays)
/// put back into the tree: each leaf its points and arrays, the field
/// arrays on the root. withLeaves false: the same tree with no leaf (the
/// other processes of a parallel read, where the first shows it all).
ANIMGCBRIDGE_EXPORT vtkSmartPointer<vtkDataObject> AssembleFrame(
  const TreeNode& root, const LeafTemplates& templates, vtkPointSet* flatFrame, bool withLeaves = true);

} // namespace bridge
} // namespace animgc

#endif
