#include "vtkAnimGCStructure.h"

#include "animgc/Errors.h"

#include <vtkAppendDataSets.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataAssembly.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkIndent.h>
#include <vtkInformation.h>
#include <vtkIntArray.h>
#include <vtkMatrix3x3.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkMultiPieceDataSet.h>
#include <vtkPartitionedDataSet.h>
#include <vtkPartitionedDataSetCollection.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRectilinearGrid.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <map>
#include <set>

namespace animgc
{
namespace bridge
{

namespace
{

[[noreturn]] void Unsupported(vtkDataObject* o)
{
  std::string advice;
  if (o->IsA("vtkUniformGridAMR"))
  {
    advice = ": AMR levels overlap; resample them first (Resample To Image), or extract one level";
  }
  else if (o->IsA("vtkHyperTreeGrid"))
  {
    advice = ": convert it first (Hyper Tree Grid To Dual Grid)";
  }
  else if (o->IsA("vtkDataSet") || o->IsA("vtkCompositeDataSet"))
  {
    advice = ": convert it to a vtkUnstructuredGrid first (Merge Blocks, or Clean to Grid)";
  }
  else
  {
    advice = ": it has no points and cells to compress";
  }
  throw InputError(std::string("AnimGC compresses vtkPolyData, vtkUnstructuredGrid, vtkImageData, "
                               "vtkRectilinearGrid, vtkStructuredGrid and multiblock or partitioned datasets of them, "
                               "not ") +
    o->GetClassName() + advice);
}

template <typename Parent>
void NameChild(Parent* parent, unsigned int i, TreeNode& child)
{
  if (parent->HasMetaData(i) && parent->GetMetaData(i)->Has(vtkCompositeDataSet::NAME()))
  {
    child.Named = true;
    child.Name = parent->GetMetaData(i)->Get(vtkCompositeDataSet::NAME());
  }
}

void DescribeLeaf(vtkDataSet* data, TreeNode& node)
{
  node.Points = data->GetNumberOfPoints();
  node.Cells = data->GetNumberOfCells();
  int extent[6] = { 0, -1, 0, -1, 0, -1 };
  if (auto* image = vtkImageData::SafeDownCast(data))
  {
    node.Kind = TreeKind::ImageData;
    image->GetExtent(extent);
    image->GetOrigin(node.Origin.data());
    image->GetSpacing(node.Spacing.data());
    std::copy(image->GetDirectionMatrix()->GetData(), image->GetDirectionMatrix()->GetData() + 9, node.Direction.begin());
  }
  else if (auto* rectilinear = vtkRectilinearGrid::SafeDownCast(data))
  {
    node.Kind = TreeKind::RectilinearGrid;
    rectilinear->GetExtent(extent);
    vtkDataArray* axes[3] = { rectilinear->GetXCoordinates(), rectilinear->GetYCoordinates(),
      rectilinear->GetZCoordinates() };
    node.CoordinateType = axes[0] && axes[0]->GetDataType() == VTK_FLOAT ? ScalarType::Float : ScalarType::Double;
    for (int axis = 0; axis < 3; ++axis)
    {
      for (vtkIdType i = 0; axes[axis] && i < axes[axis]->GetNumberOfTuples(); ++i)
      {
        node.Coordinates[axis].push_back(axes[axis]->GetComponent(i, 0));
      }
    }
  }
  else if (auto* structured = vtkStructuredGrid::SafeDownCast(data))
  {
    node.Kind = TreeKind::StructuredGrid;
    structured->GetExtent(extent);
  }
  else
  {
    node.Kind = vtkPolyData::SafeDownCast(data) ? TreeKind::PolyData : TreeKind::UnstructuredGrid;
  }
  std::copy(extent, extent + 6, node.Extent.begin());
}

/// The tree of o; its leaves (with data) are appended to leaves in depth-first order.
TreeNode Describe(vtkDataObject* o, std::vector<vtkDataSet*>& leaves)
{
  TreeNode node;
  if (!o)
  {
    return node; // Empty
  }
  const auto describeChildren = [&](auto* parent, unsigned int count, auto childAt)
  {
    for (unsigned int i = 0; i < count; ++i)
    {
      TreeNode child = Describe(childAt(i), leaves);
      NameChild(parent, i, child);
      node.Children.push_back(std::move(child));
    }
  };
  if (auto* collection = vtkPartitionedDataSetCollection::SafeDownCast(o))
  {
    node.Kind = TreeKind::PartitionedCollection;
    if (vtkDataAssembly* assembly = collection->GetDataAssembly())
    {
      node.Assembly = assembly->SerializeToXML(vtkIndent());
    }
    describeChildren(collection, collection->GetNumberOfPartitionedDataSets(),
      [&](unsigned int i) -> vtkDataObject* { return collection->GetPartitionedDataSet(i); });
  }
  else if (auto* partitioned = vtkPartitionedDataSet::SafeDownCast(o))
  {
    node.Kind = vtkMultiPieceDataSet::SafeDownCast(o) ? TreeKind::MultiPiece : TreeKind::Partitioned;
    describeChildren(partitioned, partitioned->GetNumberOfPartitions(),
      [&](unsigned int i) { return partitioned->GetPartitionAsDataObject(i); });
  }
  else if (auto* multiblock = vtkMultiBlockDataSet::SafeDownCast(o))
  {
    node.Kind = TreeKind::MultiBlock;
    describeChildren(multiblock, multiblock->GetNumberOfBlocks(), [&](unsigned int i) { return multiblock->GetBlock(i); });
  }
  else if (vtkPolyData::SafeDownCast(o) || vtkUnstructuredGrid::SafeDownCast(o) || vtkImageData::SafeDownCast(o) ||
    vtkRectilinearGrid::SafeDownCast(o) || vtkStructuredGrid::SafeDownCast(o))
  {
    auto* data = vtkDataSet::SafeDownCast(o);
    DescribeLeaf(data, node);
    leaves.push_back(data);
  }
  else
  {
    Unsupported(o);
  }
  for (const TreeNode& child : node.Children)
  {
    if (!MayHold(node.Kind, child.Kind))
    {
      throw InputError(std::string("a ") + o->GetClassName() + " holds a " + ClassName(child.Kind));
    }
  }
  return node;
}

vtkDataSetAttributes* AttributesOf(vtkDataSet* data, Association where)
{
  return where == Association::Point ? static_cast<vtkDataSetAttributes*>(data->GetPointData())
                                     : static_cast<vtkDataSetAttributes*>(data->GetCellData());
}

/// Arrays that some leaves lack: padded with the first leaf's first tuple
/// (a value of the array: its range stays), recorded in the leaf's Absent.
void PadMissingArrays(
  std::vector<vtkSmartPointer<vtkDataSet>>& copies, const std::vector<TreeNode*>& nodes, Association where)
{
  std::map<std::string, vtkAbstractArray*> prototypes;
  std::set<std::string> conflicting;
  for (const auto& copy : copies)
  {
    vtkDataSetAttributes* attributes = AttributesOf(copy, where);
    for (int a = 0; a < attributes->GetNumberOfArrays(); ++a)
    {
      vtkAbstractArray* array = attributes->GetAbstractArray(a);
      if (!array || !array->GetName())
      {
        continue;
      }
      const auto [it, inserted] = prototypes.emplace(array->GetName(), array);
      if (!inserted &&
        (it->second->GetDataType() != array->GetDataType() ||
          it->second->GetNumberOfComponents() != array->GetNumberOfComponents()))
      {
        conflicting.insert(array->GetName());
      }
    }
  }
  for (std::size_t k = 0; k < copies.size(); ++k)
  {
    vtkDataSetAttributes* attributes = AttributesOf(copies[k], where);
    for (const auto& [name, prototype] : prototypes)
    {
      if (conflicting.count(name) || attributes->GetAbstractArray(name.c_str()))
      {
        continue;
      }
      nodes[k]->Absent.push_back({ where, name });
      const vtkIdType tuples = where == Association::Point ? copies[k]->GetNumberOfPoints() : copies[k]->GetNumberOfCells();
      auto pad = vtkSmartPointer<vtkAbstractArray>::Take(prototype->NewInstance());
      pad->SetName(name.c_str());
      pad->SetNumberOfComponents(prototype->GetNumberOfComponents());
      pad->CopyComponentNames(prototype);
      pad->SetNumberOfTuples(tuples);
      if (prototype->GetNumberOfTuples() == 0)
      {
        if (auto* numbers = vtkDataArray::SafeDownCast(pad))
        {
          numbers->Fill(0.0);
        }
      }
      else
      {
        for (vtkIdType i = 0; i < tuples; ++i)
        {
          pad->SetTuple(i, 0, prototype);
        }
      }
      attributes->AddArray(pad);
    }
  }
}

/// Each leaf's field arrays into the flat mesh's, under LeafFieldArrayName.
void MoveLeafFieldData(
  const std::vector<vtkSmartPointer<vtkDataSet>>& copies, const std::vector<TreeNode*>& nodes, vtkFieldData* flat)
{
  vtkNew<vtkFieldData> joined;
  joined->ShallowCopy(flat);
  for (std::size_t k = 0; k < copies.size(); ++k)
  {
    vtkFieldData* own = copies[k]->GetFieldData();
    for (int a = 0; a < own->GetNumberOfArrays(); ++a)
    {
      vtkAbstractArray* array = own->GetAbstractArray(a);
      if (!array || !array->GetName())
      {
        continue;
      }
      auto renamed = vtkSmartPointer<vtkAbstractArray>::Take(array->NewInstance());
      renamed->DeepCopy(array);
      renamed->SetName(LeafFieldArrayName(k, array->GetName()).c_str());
      joined->AddArray(renamed);
      nodes[k]->FieldArrays.push_back(array->GetName());
    }
  }
  flat->ShallowCopy(joined);
}

void LabelBlocks(vtkDataSet* copy, int index)
{
  for (vtkDataSetAttributes* attributes : { AttributesOf(copy, Association::Point), AttributesOf(copy, Association::Cell) })
  {
    vtkNew<vtkIntArray> block;
    block->SetName("BlockIndex");
    block->SetNumberOfTuples(attributes == copy->GetPointData() ? copy->GetNumberOfPoints() : copy->GetNumberOfCells());
    block->FillValue(index);
    attributes->AddArray(block);
  }
}

/// The point and cell arrays some leaf has that the flat mesh lost.
void NameDropped(const std::vector<vtkSmartPointer<vtkDataSet>>& leaves, vtkPointSet* flat, std::vector<std::string>& dropped)
{
  std::set<std::string> names;
  for (const auto& leaf : leaves)
  {
    for (Association where : { Association::Point, Association::Cell })
    {
      vtkDataSetAttributes* attributes = AttributesOf(leaf, where);
      for (int a = 0; a < attributes->GetNumberOfArrays(); ++a)
      {
        const char* name = attributes->GetArrayName(a);
        if (name && !AttributesOf(flat, where)->HasArray(name))
        {
          names.insert(name);
        }
      }
    }
  }
  dropped.insert(dropped.end(), names.begin(), names.end());
}

/// The cells of one leaf cut from the flat grid, its point indices from 0.
template <typename Leaf>
vtkSmartPointer<Leaf> CutCells(vtkUnstructuredGrid* flat, std::int64_t firstPoint, std::int64_t points,
  std::int64_t firstCell, std::int64_t cells)
{
  auto leaf = vtkSmartPointer<Leaf>::New();
  leaf->AllocateEstimate(cells, 4);
  vtkNew<vtkIdList> ids;
  const auto local = [&](vtkIdType id)
  {
    if (id < firstPoint || id >= firstPoint + points)
    {
      throw FormatError("a cell of a block joins points of another block");
    }
    return id - firstPoint;
  };
  for (vtkIdType c = firstCell; c < firstCell + cells; ++c)
  {
    const int type = flat->GetCellType(c);
    if constexpr (std::is_same_v<Leaf, vtkUnstructuredGrid>)
    {
      if (type == VTK_POLYHEDRON)
      {
        vtkNew<vtkIdList> faces;
        flat->GetFaceStream(c, faces);
        // The face stream: its face count, then each face's size and points.
        std::vector<vtkIdType> stream;
        const vtkIdType faceCount = faces->GetId(0);
        for (vtkIdType i = 1, f = 0; f < faceCount; ++f)
        {
          const vtkIdType size = faces->GetId(i++);
          stream.push_back(size);
          for (vtkIdType p = 0; p < size; ++p)
          {
            stream.push_back(local(faces->GetId(i++)));
          }
        }
        flat->GetCellPoints(c, ids);
        for (vtkIdType p = 0; p < ids->GetNumberOfIds(); ++p)
        {
          ids->SetId(p, local(ids->GetId(p)));
        }
        leaf->InsertNextCell(type, ids->GetNumberOfIds(), ids->GetPointer(0), faceCount, stream.data());
        continue;
      }
    }
    flat->GetCellPoints(c, ids);
    for (vtkIdType p = 0; p < ids->GetNumberOfIds(); ++p)
    {
      ids->SetId(p, local(ids->GetId(p)));
    }
    if (leaf->InsertNextCell(type, ids) < 0)
    {
      throw FormatError("a cell of a polydata block has a type polydata cannot hold");
    }
  }
  return leaf;
}

vtkSmartPointer<vtkDataSet> StructuredTemplate(const TreeNode& node)
{
  int extent[6];
  std::copy(node.Extent.begin(), node.Extent.end(), extent);
  if (node.Kind == TreeKind::ImageData)
  {
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->SetExtent(extent);
    image->SetOrigin(node.Origin.data());
    image->SetSpacing(node.Spacing.data());
    image->SetDirectionMatrix(node.Direction.data());
    return image;
  }
  if (node.Kind == TreeKind::RectilinearGrid)
  {
    auto grid = vtkSmartPointer<vtkRectilinearGrid>::New();
    grid->SetExtent(extent);
    vtkSmartPointer<vtkDataArray> axes[3];
    for (int axis = 0; axis < 3; ++axis)
    {
      axes[axis].TakeReference(vtkDataArray::CreateDataArray(node.CoordinateType == ScalarType::Float ? VTK_FLOAT : VTK_DOUBLE));
      axes[axis]->SetNumberOfTuples(static_cast<vtkIdType>(node.Coordinates[axis].size()));
      for (std::size_t i = 0; i < node.Coordinates[axis].size(); ++i)
      {
        axes[axis]->SetComponent(static_cast<vtkIdType>(i), 0, node.Coordinates[axis][i]);
      }
    }
    grid->SetXCoordinates(axes[0]);
    grid->SetYCoordinates(axes[1]);
    grid->SetZCoordinates(axes[2]);
    return grid;
  }
  auto grid = vtkSmartPointer<vtkStructuredGrid>::New();
  grid->SetExtent(extent);
  return grid;
}

/// n tuples of array from first on; the array itself when that is all of it.
vtkSmartPointer<vtkAbstractArray> Slice(vtkAbstractArray* array, vtkIdType first, vtkIdType n)
{
  if (first == 0 && n == array->GetNumberOfTuples())
  {
    return array;
  }
  auto slice = vtkSmartPointer<vtkAbstractArray>::Take(array->NewInstance());
  slice->SetName(array->GetName());
  slice->SetNumberOfComponents(array->GetNumberOfComponents());
  slice->CopyComponentNames(array);
  slice->SetNumberOfTuples(n);
  if (n > 0)
  {
    slice->InsertTuples(0, n, first, array);
  }
  return slice;
}

void SliceAttributes(vtkDataSetAttributes* from, vtkDataSetAttributes* to, vtkIdType first, vtkIdType n,
  Association where, const std::vector<AbsentArray>& absent)
{
  for (int a = 0; a < from->GetNumberOfArrays(); ++a)
  {
    vtkAbstractArray* array = from->GetAbstractArray(a);
    const std::string name = array->GetName() ? array->GetName() : "";
    if (std::find(absent.begin(), absent.end(), AbsentArray{ where, name }) != absent.end())
    {
      continue;
    }
    vtkSmartPointer<vtkAbstractArray> slice = Slice(array, first, n);
    const int role = from->IsArrayAnAttribute(a);
    if (role >= 0 && vtkDataArray::SafeDownCast(slice))
    {
      to->SetAttribute(slice, role);
    }
    else
    {
      to->AddArray(slice);
    }
  }
}

template <typename Parent>
void SetChildName(Parent* parent, unsigned int i, const TreeNode& child)
{
  if (child.Named)
  {
    parent->GetMetaData(i)->Set(vtkCompositeDataSet::NAME(), child.Name.c_str());
  }
}

vtkSmartPointer<vtkDataObject> BuildTree(
  const TreeNode& node, const std::vector<vtkSmartPointer<vtkDataSet>>& leaves, std::size_t& next, bool withLeaves)
{
  if (node.Kind == TreeKind::Empty)
  {
    return nullptr;
  }
  if (!IsComposite(node.Kind))
  {
    vtkSmartPointer<vtkDataSet> leaf = leaves[next++];
    return withLeaves ? vtkSmartPointer<vtkDataObject>(leaf) : nullptr;
  }
  const auto count = static_cast<unsigned int>(node.Children.size());
  if (node.Kind == TreeKind::MultiBlock)
  {
    auto multiblock = vtkSmartPointer<vtkMultiBlockDataSet>::New();
    multiblock->SetNumberOfBlocks(count);
    for (unsigned int i = 0; i < count; ++i)
    {
      multiblock->SetBlock(i, BuildTree(node.Children[i], leaves, next, withLeaves));
      SetChildName(multiblock.Get(), i, node.Children[i]);
    }
    return multiblock;
  }
  if (node.Kind == TreeKind::PartitionedCollection)
  {
    auto collection = vtkSmartPointer<vtkPartitionedDataSetCollection>::New();
    collection->SetNumberOfPartitionedDataSets(count);
    for (unsigned int i = 0; i < count; ++i)
    {
      vtkSmartPointer<vtkDataObject> child = BuildTree(node.Children[i], leaves, next, withLeaves);
      collection->SetPartitionedDataSet(i, vtkPartitionedDataSet::SafeDownCast(child));
      SetChildName(collection.Get(), i, node.Children[i]);
    }
    if (!node.Assembly.empty())
    {
      vtkNew<vtkDataAssembly> assembly;
      if (!assembly->InitializeFromXML(node.Assembly.c_str()))
      {
        throw FormatError("the block tree's assembly is not a vtkDataAssembly");
      }
      collection->SetDataAssembly(assembly);
    }
    return collection;
  }
  vtkSmartPointer<vtkPartitionedDataSet> partitioned = node.Kind == TreeKind::MultiPiece
    ? vtkSmartPointer<vtkPartitionedDataSet>(vtkSmartPointer<vtkMultiPieceDataSet>::New())
    : vtkSmartPointer<vtkPartitionedDataSet>::New();
  partitioned->SetNumberOfPartitions(count);
  for (unsigned int i = 0; i < count; ++i)
  {
    partitioned->SetPartition(i, BuildTree(node.Children[i], leaves, next, withLeaves));
    SetChildName(partitioned.Get(), i, node.Children[i]);
  }
  return partitioned;
}

} // namespace

FlatInput FlattenInput(vtkDataObject* input, std::vector<std::string>& dropped, bool labelBlocks)
{
  if (!input)
  {
    throw InputError("AnimGC has no input to compress");
  }
  if (vtkPolyData::SafeDownCast(input) || vtkUnstructuredGrid::SafeDownCast(input))
  {
    return { vtkPointSet::SafeDownCast(input), nullptr };
  }
  std::vector<vtkDataSet*> data;
  auto tree = std::make_shared<TreeNode>(Describe(input, data));
  const std::vector<TreeNode*> nodes = LeavesOf(*tree);
  if (data.empty())
  {
    throw InputError(std::string("the ") + input->GetClassName() + " has no blocks");
  }
  std::vector<vtkSmartPointer<vtkDataSet>> copies;
  for (vtkDataSet* leaf : data)
  {
    auto copy = vtkSmartPointer<vtkDataSet>::Take(leaf->NewInstance());
    copy->ShallowCopy(leaf);
    // ShallowCopy shares the field data object: the copy's own, so that the input is never changed.
    auto own = vtkSmartPointer<vtkFieldData>::New();
    own->ShallowCopy(leaf->GetFieldData());
    copy->SetFieldData(own);
    copies.push_back(copy);
  }
  if (labelBlocks)
  {
    for (std::size_t k = 0; k < copies.size(); ++k)
    {
      LabelBlocks(copies[k], static_cast<int>(k));
    }
  }
  else
  {
    PadMissingArrays(copies, nodes, Association::Point);
    PadMissingArrays(copies, nodes, Association::Cell);
  }
  const bool allPolyData = std::all_of(
    copies.begin(), copies.end(), [](const vtkSmartPointer<vtkDataSet>& leaf) { return vtkPolyData::SafeDownCast(leaf) != nullptr; });
  // A tree of several leaves is cut back along its cells: one cell list
  // (vtkPolyData's four would interleave the leaves).
  const bool polyData = allPolyData && (labelBlocks || copies.size() == 1);
  vtkSmartPointer<vtkPointSet> flat;
  if (copies.size() == 1 && vtkPointSet::SafeDownCast(copies.front()) && (polyData || vtkUnstructuredGrid::SafeDownCast(copies.front())))
  {
    flat = vtkPointSet::SafeDownCast(copies.front());
  }
  else
  {
    vtkNew<vtkAppendDataSets> append;
    append->SetOutputDataSetType(polyData ? VTK_POLY_DATA : VTK_UNSTRUCTURED_GRID);
    append->SetMergePoints(false);
    for (const auto& copy : copies)
    {
      if (copy->GetNumberOfPoints() > 0 || copy->GetNumberOfCells() > 0)
      {
        append->AddInputData(copy);
      }
    }
    if (append->GetNumberOfInputConnections(0) > 0)
    {
      append->Update();
      flat = vtkPointSet::SafeDownCast(append->GetOutputDataObject(0));
    }
    else
    {
      flat = polyData ? vtkSmartPointer<vtkPointSet>(vtkSmartPointer<vtkPolyData>::New())
                      : vtkSmartPointer<vtkPointSet>(vtkSmartPointer<vtkUnstructuredGrid>::New());
    }
    NameDropped(copies, flat, dropped);
  }
  auto fieldData = vtkSmartPointer<vtkFieldData>::New();
  fieldData->ShallowCopy(input->GetFieldData());
  if (!labelBlocks && IsComposite(tree->Kind))
  {
    MoveLeafFieldData(copies, nodes, fieldData);
  }
  flat->SetFieldData(fieldData);
  return { flat, labelBlocks ? nullptr : std::shared_ptr<const TreeNode>(tree) };
}

LeafTemplates CutLeaves(vtkPointSet* flatTopology, const TreeNode& root)
{
  LeafTemplates templates;
  std::int64_t point = 0, cell = 0;
  const std::vector<const TreeNode*> leaves = LeavesOf(root);
  for (const TreeNode* leaf : leaves)
  {
    templates.FirstPoint.push_back(point);
    templates.FirstCell.push_back(cell);
    if (IsStructured(leaf->Kind))
    {
      templates.Leaves.push_back(StructuredTemplate(*leaf));
    }
    else if (leaves.size() == 1 && std::string(ClassName(leaf->Kind)) == flatTopology->GetClassName())
    {
      auto whole = vtkSmartPointer<vtkDataSet>::Take(flatTopology->NewInstance());
      whole->ShallowCopy(flatTopology);
      templates.Leaves.push_back(whole);
    }
    else if (auto* grid = vtkUnstructuredGrid::SafeDownCast(flatTopology))
    {
      if (leaf->Kind == TreeKind::PolyData)
      {
        templates.Leaves.push_back(CutCells<vtkPolyData>(grid, point, leaf->Points, cell, leaf->Cells));
      }
      else
      {
        templates.Leaves.push_back(CutCells<vtkUnstructuredGrid>(grid, point, leaf->Points, cell, leaf->Cells));
      }
    }
    else
    {
      throw FormatError("a block tree of several leaves over a polydata mesh");
    }
    point += leaf->Points;
    cell += leaf->Cells;
  }
  return templates;
}

vtkSmartPointer<vtkDataObject> AssembleFrame(
  const TreeNode& root, const LeafTemplates& templates, vtkPointSet* flatFrame, bool withLeaves)
{
  const std::vector<const TreeNode*> nodes = LeavesOf(root);
  std::vector<vtkSmartPointer<vtkDataSet>> leaves;
  for (std::size_t k = 0; k < nodes.size(); ++k)
  {
    const vtkSmartPointer<vtkDataSet>& cut = templates.Leaves[k];
    auto leaf = vtkSmartPointer<vtkDataSet>::Take(cut->NewInstance());
    leaf->ShallowCopy(cut);
    leaf->SetFieldData(vtkSmartPointer<vtkFieldData>::New()); // ShallowCopy shares the template's
    const vtkIdType firstPoint = templates.FirstPoint[k], firstCell = templates.FirstCell[k];
    const vtkIdType points = nodes[k]->Points, cells = nodes[k]->Cells;
    if (withLeaves)
    {
      if (HasExplicitPoints(nodes[k]->Kind) && flatFrame->GetPoints())
      {
        vtkNew<vtkPoints> slice;
        slice->SetData(vtkDataArray::SafeDownCast(Slice(flatFrame->GetPoints()->GetData(), firstPoint, points)));
        vtkPointSet::SafeDownCast(leaf)->SetPoints(slice);
      }
      SliceAttributes(flatFrame->GetPointData(), leaf->GetPointData(), firstPoint, points, Association::Point, nodes[k]->Absent);
      SliceAttributes(flatFrame->GetCellData(), leaf->GetCellData(), firstCell, cells, Association::Cell, nodes[k]->Absent);
      for (const std::string& name : nodes[k]->FieldArrays)
      {
        if (vtkAbstractArray* stored = flatFrame->GetFieldData()->GetAbstractArray(LeafFieldArrayName(k, name).c_str()))
        {
          auto renamed = vtkSmartPointer<vtkAbstractArray>::Take(stored->NewInstance());
          renamed->DeepCopy(stored);
          renamed->SetName(name.c_str());
          leaf->GetFieldData()->AddArray(renamed);
        }
      }
    }
    leaves.push_back(leaf);
  }
  std::size_t next = 0;
  vtkSmartPointer<vtkDataObject> tree = IsComposite(root.Kind) ? BuildTree(root, leaves, next, withLeaves)
                                                               : vtkSmartPointer<vtkDataObject>(leaves.front());
  // The root keeps the field arrays that are not a leaf's.
  vtkNew<vtkFieldData> own;
  for (int a = 0; a < flatFrame->GetFieldData()->GetNumberOfArrays(); ++a)
  {
    vtkAbstractArray* array = flatFrame->GetFieldData()->GetAbstractArray(a);
    const std::string name = array->GetName() ? array->GetName() : "";
    bool leafs = false;
    for (std::size_t k = 0; k < nodes.size() && !leafs; ++k)
    {
      for (const std::string& field : nodes[k]->FieldArrays)
      {
        leafs = leafs || name == LeafFieldArrayName(k, field);
      }
    }
    if (!leafs)
    {
      own->AddArray(array);
    }
  }
  if (IsComposite(root.Kind))
  {
    tree->GetFieldData()->ShallowCopy(own);
  }
  else
  {
    // A structured root is its only leaf: its own field arrays and the root's together.
    for (int a = 0; a < own->GetNumberOfArrays(); ++a)
    {
      tree->GetFieldData()->AddArray(own->GetAbstractArray(a));
    }
  }
  return tree;
}

} // namespace bridge
} // namespace animgc
