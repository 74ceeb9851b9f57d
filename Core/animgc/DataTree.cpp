#include "animgc/DataTree.h"

#include <algorithm>

namespace animgc
{

namespace
{
// Deeper trees are not written by any reader we know of; the limit keeps a
// corrupt file from recursing without bound.
constexpr int MaxTreeDepth = 64;
constexpr std::int64_t MaxExtent = std::int64_t(1) << 31;
constexpr std::uint8_t LastKind = static_cast<std::uint8_t>(TreeKind::StructuredGrid);

/// Node is TreeNode or const TreeNode: the leaves, in depth-first order.
template <typename Node>
void CollectLeaves(Node& node, std::vector<Node*>& leaves)
{
  if (IsComposite(node.Kind))
  {
    for (Node& child : node.Children)
    {
      CollectLeaves(child, leaves);
    }
  }
  else if (node.Kind != TreeKind::Empty)
  {
    leaves.push_back(&node);
  }
}

void WriteNode(ByteWriter& w, const TreeNode& node)
{
  w.U8(static_cast<std::uint8_t>(node.Kind));
  w.U8(node.Named ? 1 : 0);
  w.String(node.Name);
  if (IsComposite(node.Kind))
  {
    w.String(node.Assembly);
    w.U64(node.Children.size());
    for (const TreeNode& child : node.Children)
    {
      WriteNode(w, child);
    }
    return;
  }
  if (node.Kind == TreeKind::Empty)
  {
    return;
  }
  w.I64(node.Points);
  w.I64(node.Cells);
  w.U64(node.Absent.size());
  for (const AbsentArray& a : node.Absent)
  {
    w.U8(static_cast<std::uint8_t>(a.Where));
    w.String(a.Name);
  }
  w.U64(node.FieldArrays.size());
  for (const std::string& name : node.FieldArrays)
  {
    w.String(name);
  }
  if (!IsStructured(node.Kind))
  {
    return;
  }
  for (std::int64_t e : node.Extent)
  {
    w.I64(e);
  }
  if (node.Kind == TreeKind::ImageData)
  {
    for (double v : node.Origin)
    {
      w.F64(v);
    }
    for (double v : node.Spacing)
    {
      w.F64(v);
    }
    for (double v : node.Direction)
    {
      w.F64(v);
    }
  }
  else if (node.Kind == TreeKind::RectilinearGrid)
  {
    w.U8(static_cast<std::uint8_t>(node.CoordinateType));
    for (const std::vector<double>& axis : node.Coordinates)
    {
      w.U64(axis.size());
      for (double v : axis)
      {
        w.F64(v);
      }
    }
  }
}

TreeNode ReadNode(ByteReader& r, int depth)
{
  if (depth > MaxTreeDepth)
  {
    r.Fail("the block tree is deeper than " + std::to_string(MaxTreeDepth));
  }
  TreeNode node;
  const std::uint8_t kind = r.U8();
  if (kind < 1 || kind > LastKind)
  {
    r.Fail("unknown block kind " + std::to_string(kind));
  }
  node.Kind = static_cast<TreeKind>(kind);
  node.Named = r.U8() != 0;
  node.Name = r.String();
  if (IsComposite(node.Kind))
  {
    node.Assembly = r.String();
    const std::uint64_t children = r.Count(3); // kind, named, an empty name's count at least
    node.Children.reserve(children);
    for (std::uint64_t c = 0; c < children; ++c)
    {
      node.Children.push_back(ReadNode(r, depth + 1));
    }
    return node;
  }
  if (node.Kind == TreeKind::Empty)
  {
    return node;
  }
  node.Points = r.I64();
  node.Cells = r.I64();
  const std::uint64_t absent = r.Count(5);
  for (std::uint64_t a = 0; a < absent; ++a)
  {
    const std::uint8_t where = r.U8();
    if (where > static_cast<std::uint8_t>(Association::Cell))
    {
      r.Fail("an absent array's association is " + std::to_string(where));
    }
    node.Absent.push_back({ static_cast<Association>(where), r.String() });
  }
  const std::uint64_t fieldArrays = r.Count(4);
  for (std::uint64_t a = 0; a < fieldArrays; ++a)
  {
    node.FieldArrays.push_back(r.String());
  }
  if (!IsStructured(node.Kind))
  {
    return node;
  }
  for (std::int64_t& e : node.Extent)
  {
    e = r.I64();
    if (e < -MaxExtent || e > MaxExtent)
    {
      r.Fail("a structured extent of " + std::to_string(e));
    }
  }
  if (node.Kind == TreeKind::ImageData)
  {
    for (double& v : node.Origin)
    {
      v = r.F64();
    }
    for (double& v : node.Spacing)
    {
      v = r.F64();
    }
    for (double& v : node.Direction)
    {
      v = r.F64();
    }
  }
  else if (node.Kind == TreeKind::RectilinearGrid)
  {
    const std::uint8_t type = r.U8();
    if (type != static_cast<std::uint8_t>(ScalarType::Float) && type != static_cast<std::uint8_t>(ScalarType::Double))
    {
      r.Fail("rectilinear coordinates of element type " + std::to_string(type));
    }
    node.CoordinateType = static_cast<ScalarType>(type);
    for (std::vector<double>& axis : node.Coordinates)
    {
      axis.resize(static_cast<std::size_t>(r.Count(8)));
      for (double& v : axis)
      {
        v = r.F64();
      }
    }
  }
  return node;
}

void ValidateNode(const TreeNode& node, const std::string& where)
{
  if (!IsComposite(node.Kind))
  {
    if (node.Kind == TreeKind::Empty)
    {
      return;
    }
    if (node.Points < 0 || node.Cells < 0)
    {
      throw FormatError("a negative count in the block " + where);
    }
    const auto dims = ExtentDimensions(node.Extent);
    if (IsStructured(node.Kind) && (*std::max_element(dims.begin(), dims.end()) > MaxExtent || dims[0] * dims[1] > MaxExtent || dims[0] * dims[1] * dims[2] > MaxExtent))
    {
      throw FormatError("the structured block " + where + " has more than 2^31 points");
    }
    if (IsStructured(node.Kind) &&
      (node.Points != StructuredPoints(node.Extent) || node.Cells != StructuredCells(node.Extent)))
    {
      throw FormatError("the structured block " + where + " has counts its extent does not give");
    }
    if (node.Kind == TreeKind::RectilinearGrid)
    {
      for (int axis = 0; axis < 3; ++axis)
      {
        if (static_cast<std::int64_t>(node.Coordinates[axis].size()) != dims[axis])
        {
          throw FormatError("the rectilinear block " + where + " has coordinates its extent does not give");
        }
      }
    }
    return;
  }
  for (std::size_t c = 0; c < node.Children.size(); ++c)
  {
    const TreeNode& child = node.Children[c];
    const std::string at = where + "/" + std::to_string(c);
    if (!MayHold(node.Kind, child.Kind))
    {
      throw FormatError("the block " + at + " cannot be a child of its parent's kind");
    }
    ValidateNode(child, at);
  }
}
} // namespace

const char* ClassName(TreeKind kind)
{
  switch (kind)
  {
    case TreeKind::MultiBlock:
      return "vtkMultiBlockDataSet";
    case TreeKind::PartitionedCollection:
      return "vtkPartitionedDataSetCollection";
    case TreeKind::Partitioned:
      return "vtkPartitionedDataSet";
    case TreeKind::MultiPiece:
      return "vtkMultiPieceDataSet";
    case TreeKind::PolyData:
      return "vtkPolyData";
    case TreeKind::ImageData:
      return "vtkImageData";
    case TreeKind::RectilinearGrid:
      return "vtkRectilinearGrid";
    case TreeKind::StructuredGrid:
      return "vtkStructuredGrid";
    case TreeKind::UnstructuredGrid:
      return "vtkUnstructuredGrid";
    case TreeKind::Empty:
      break;
  }
  return "none";
}

bool IsComposite(TreeKind kind)
{
  return kind == TreeKind::MultiBlock || kind == TreeKind::PartitionedCollection || kind == TreeKind::Partitioned ||
    kind == TreeKind::MultiPiece;
}

bool MayHold(TreeKind parent, TreeKind child)
{
  switch (parent)
  {
    case TreeKind::MultiBlock:
      return true;
    case TreeKind::PartitionedCollection:
      return child == TreeKind::Partitioned || child == TreeKind::Empty;
    case TreeKind::Partitioned:
    case TreeKind::MultiPiece:
      return !IsComposite(child);
    default:
      return false;
  }
}

bool IsStructured(TreeKind kind)
{
  return kind == TreeKind::ImageData || kind == TreeKind::RectilinearGrid || kind == TreeKind::StructuredGrid;
}

bool HasExplicitPoints(TreeKind kind)
{
  return kind == TreeKind::PolyData || kind == TreeKind::UnstructuredGrid || kind == TreeKind::StructuredGrid;
}

bool TreeNode::operator==(const TreeNode& o) const
{
  return Kind == o.Kind && Named == o.Named && Name == o.Name && Children == o.Children && Assembly == o.Assembly &&
    Points == o.Points && Cells == o.Cells && Absent == o.Absent && FieldArrays == o.FieldArrays && Extent == o.Extent && Origin == o.Origin &&
    Spacing == o.Spacing && Direction == o.Direction && CoordinateType == o.CoordinateType &&
    Coordinates == o.Coordinates;
}

std::string LeafFieldArrayName(std::size_t leaf, const std::string& name)
{
  return "block " + std::to_string(leaf) + " field data: " + name;
}

std::array<std::int64_t, 3> ExtentDimensions(const std::array<std::int64_t, 6>& extent)
{
  std::array<std::int64_t, 3> dims{};
  for (int axis = 0; axis < 3; ++axis)
  {
    dims[axis] = std::max<std::int64_t>(0, extent[2 * axis + 1] - extent[2 * axis] + 1);
  }
  return dims;
}

std::int64_t StructuredPoints(const std::array<std::int64_t, 6>& extent)
{
  const auto d = ExtentDimensions(extent);
  return d[0] * d[1] * d[2];
}

std::int64_t StructuredCells(const std::array<std::int64_t, 6>& extent)
{
  const auto d = ExtentDimensions(extent);
  if (d[0] * d[1] * d[2] == 0)
  {
    return 0;
  }
  // An axis of one point adds no cell layer (a 2D or 1D grid, or one vertex).
  return std::max<std::int64_t>(d[0] - 1, 1) * std::max<std::int64_t>(d[1] - 1, 1) * std::max<std::int64_t>(d[2] - 1, 1);
}

std::optional<std::vector<double>> ImpliedPoints(const TreeNode& root)
{
  std::vector<double> xyz;
  for (const TreeNode* leaf : LeavesOf(root))
  {
    if (leaf->Points == 0)
    {
      continue;
    }
    if (leaf->Kind != TreeKind::ImageData && leaf->Kind != TreeKind::RectilinearGrid)
    {
      return std::nullopt;
    }
    const auto d = ExtentDimensions(leaf->Extent);
    if (d[0] * d[1] * d[2] != leaf->Points)
    {
      return std::nullopt;
    }
    for (std::int64_t k = 0; k < d[2]; ++k)
    {
      for (std::int64_t j = 0; j < d[1]; ++j)
      {
        for (std::int64_t i = 0; i < d[0]; ++i)
        {
          const std::int64_t local[3] = { i, j, k };
          for (int axis = 0; axis < 3; ++axis)
          {
            if (leaf->Kind == TreeKind::RectilinearGrid)
            {
              const std::vector<double>& c = leaf->Coordinates[static_cast<std::size_t>(axis)];
              if (static_cast<std::int64_t>(c.size()) != d[static_cast<std::size_t>(axis)])
              {
                return std::nullopt;
              }
              xyz.push_back(c[static_cast<std::size_t>(local[axis])]);
              continue;
            }
            // origin + direction (spacing * index), the index within the extent (its start included).
            double x = leaf->Origin[static_cast<std::size_t>(axis)];
            for (int b = 0; b < 3; ++b)
            {
              const double index = static_cast<double>(local[b] + leaf->Extent[static_cast<std::size_t>(2 * b)]);
              x += leaf->Direction[static_cast<std::size_t>(3 * axis + b)] * (index * leaf->Spacing[static_cast<std::size_t>(b)]);
            }
            xyz.push_back(x);
          }
        }
      }
    }
  }
  return xyz;
}

std::vector<const TreeNode*> LeavesOf(const TreeNode& root)
{
  std::vector<const TreeNode*> leaves;
  CollectLeaves(root, leaves);
  return leaves;
}

std::vector<TreeNode*> LeavesOf(TreeNode& root)
{
  std::vector<TreeNode*> leaves;
  CollectLeaves(root, leaves);
  return leaves;
}

bool NeedsPointOrder(const TreeNode& root)
{
  const std::vector<const TreeNode*> leaves = LeavesOf(root);
  return leaves.size() > 1 || std::any_of(leaves.begin(), leaves.end(), [](const TreeNode* leaf) { return IsStructured(leaf->Kind); });
}

void ValidateTree(const TreeNode& root, std::int64_t numberOfPoints, std::int64_t numberOfCells)
{
  ValidateNode(root, "0");
  std::int64_t points = 0, cells = 0;
  for (const TreeNode* leaf : LeavesOf(root))
  {
    points += leaf->Points;
    cells += leaf->Cells;
    if (points > numberOfPoints || cells > numberOfCells)
    {
      break; // checked below; stops an overflow of the sums
    }
  }
  if (points != numberOfPoints || cells != numberOfCells)
  {
    throw FormatError("the blocks of the tree hold " + std::to_string(points) + " points and " +
      std::to_string(cells) + " cells, the mesh " + std::to_string(numberOfPoints) + " and " +
      std::to_string(numberOfCells));
  }
}

Bytes SerializeTree(const TreeNode& root)
{
  ByteWriter w;
  WriteNode(w, root);
  return std::move(w.Data);
}

TreeNode ParseTree(ByteReader r)
{
  TreeNode root = ReadNode(r, 0);
  if (!r.AtEnd())
  {
    r.Fail("bytes after the block tree");
  }
  return root;
}

} // namespace animgc
