#include "vtkAnimGCConversion.h"

#include "animgc/DataTree.h"
#include "animgc/Errors.h"

#include <vtkAlgorithm.h>
#include <vtkArrayDispatch.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataArrayRange.h>
#include <vtkDataSetAttributes.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkInformation.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <set>
#include <tuple>
#include <type_traits>

namespace animgc
{
namespace bridge
{

int ToVTKType(ScalarType type)
{
  switch (type)
  {
    case ScalarType::Char: return VTK_CHAR;
    case ScalarType::SignedChar: return VTK_SIGNED_CHAR;
    case ScalarType::UnsignedChar: return VTK_UNSIGNED_CHAR;
    case ScalarType::Short: return VTK_SHORT;
    case ScalarType::UnsignedShort: return VTK_UNSIGNED_SHORT;
    case ScalarType::Int: return VTK_INT;
    case ScalarType::UnsignedInt: return VTK_UNSIGNED_INT;
    case ScalarType::Long: return VTK_LONG;
    case ScalarType::UnsignedLong: return VTK_UNSIGNED_LONG;
    case ScalarType::LongLong: return VTK_LONG_LONG;
    case ScalarType::UnsignedLongLong: return VTK_UNSIGNED_LONG_LONG;
    case ScalarType::Float: return VTK_FLOAT;
    case ScalarType::Double: return VTK_DOUBLE;
    case ScalarType::IdType: return VTK_ID_TYPE;
    case ScalarType::String: return VTK_STRING;
  }
  return VTK_VOID;
}

namespace
{
bool ToScalarType(int vtkType, ScalarType& type)
{
  switch (vtkType)
  {
    case VTK_CHAR: type = ScalarType::Char; return true;
    case VTK_SIGNED_CHAR: type = ScalarType::SignedChar; return true;
    case VTK_UNSIGNED_CHAR: type = ScalarType::UnsignedChar; return true;
    case VTK_SHORT: type = ScalarType::Short; return true;
    case VTK_UNSIGNED_SHORT: type = ScalarType::UnsignedShort; return true;
    case VTK_INT: type = ScalarType::Int; return true;
    case VTK_UNSIGNED_INT: type = ScalarType::UnsignedInt; return true;
    case VTK_LONG: type = ScalarType::Long; return true;
    case VTK_UNSIGNED_LONG: type = ScalarType::UnsignedLong; return true;
    case VTK_LONG_LONG: type = ScalarType::LongLong; return true;
    case VTK_UNSIGNED_LONG_LONG: type = ScalarType::UnsignedLongLong; return true;
    case VTK_FLOAT: type = ScalarType::Float; return true;
    case VTK_DOUBLE: type = ScalarType::Double; return true;
    case VTK_ID_TYPE: type = ScalarType::IdType; return true;
    case VTK_STRING: type = ScalarType::String; return true;
    default: return false;
  }
}


// Copies the values of an array into a vector, converted: one typed loop
// for the array types VTK's readers make (cell arrays are 32- or 64-bit
// integers, points float or double), the virtual per-value access for others.
template <typename Value, typename TypeList>
void CopyValues(vtkDataArray* array, Value* out)
{
  const auto copy = [out](auto* typed)
  {
    const auto values = vtk::DataArrayValueRange(typed);
    std::transform(values.begin(), values.end(), out, [](auto v) { return static_cast<Value>(v); });
  };
  if (!vtkArrayDispatch::DispatchByValueType<TypeList>::Execute(array, copy))
  {
    copy(array);
  }
}

std::vector<std::int64_t> ToIds(vtkDataArray* array)
{
  std::vector<std::int64_t> ids;
  if (array)
  {
    ids.resize(static_cast<std::size_t>(array->GetNumberOfValues()));
    CopyValues<std::int64_t, vtkArrayDispatch::Integrals>(array, ids.data());
  }
  return ids;
}

/// Whether ToIds(array) == ids.
bool SameIds(vtkDataArray* array, const std::vector<std::int64_t>& ids)
{
  if ((array ? array->GetNumberOfValues() : 0) != static_cast<vtkIdType>(ids.size()))
  {
    return false;
  }
  if (ids.empty())
  {
    return true;
  }
  bool same = false;
  const auto compare = [&](auto* typed)
  {
    const auto values = vtk::DataArrayValueRange(typed);
    same = std::equal(values.begin(), values.end(), ids.begin(),
      [](auto v, std::int64_t id) { return static_cast<std::int64_t>(v) == id; });
  };
  if (!vtkArrayDispatch::DispatchByValueType<vtkArrayDispatch::Integrals>::Execute(array, compare))
  {
    compare(array);
  }
  return same;
}

CellList ToCellList(vtkCellArray* cells)
{
  CellList list;
  if (cells)
  {
    list.Offsets = ToIds(cells->GetOffsetsArray());
    list.Connectivity = ToIds(cells->GetConnectivityArray());
    if (list.Offsets.empty())
    {
      list.Offsets.push_back(0);
    }
  }
  return list;
}

/// Whether ToCellList(cells) == list.
bool SameCellList(vtkCellArray* cells, const CellList& list)
{
  vtkDataArray* offsets = cells ? cells->GetOffsetsArray() : nullptr;
  const bool sameOffsets = !offsets || offsets->GetNumberOfValues() == 0
    ? list.Offsets == std::vector<std::int64_t>{ 0 }
    : SameIds(offsets, list.Offsets);
  return sameOffsets && SameIds(cells ? cells->GetConnectivityArray() : nullptr, list.Connectivity);
}

vtkSmartPointer<vtkCellArray> ToVTKCells(const CellList& list)
{
  auto offsets = vtkSmartPointer<vtkTypeInt64Array>::New();
  offsets->SetNumberOfValues(static_cast<vtkIdType>(list.Offsets.size()));
  std::copy(list.Offsets.begin(), list.Offsets.end(), offsets->GetPointer(0));
  auto connectivity = vtkSmartPointer<vtkTypeInt64Array>::New();
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(list.Connectivity.size()));
  std::copy(list.Connectivity.begin(), list.Connectivity.end(), connectivity->GetPointer(0));
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(offsets, connectivity);
  return cells;
}

vtkSmartPointer<vtkIdTypeArray> ToIdTypeArray(const std::vector<std::int64_t>& ids)
{
  auto array = vtkSmartPointer<vtkIdTypeArray>::New();
  array->SetNumberOfValues(static_cast<vtkIdType>(ids.size()));
  std::copy(ids.begin(), ids.end(), array->GetPointer(0));
  return array;
}

std::uint8_t RoleOf(vtkDataSetAttributes* attributes, vtkAbstractArray* array)
{
  if (!attributes)
  {
    return ArrayInfo::NoRole;
  }
  for (int role = 0; role < vtkDataSetAttributes::NUM_ATTRIBUTES; ++role)
  {
    if (attributes->GetAbstractAttribute(role) == array)
    {
      return static_cast<std::uint8_t>(role);
    }
  }
  return ArrayInfo::NoRole;
}

void CollectArrays(vtkFieldData* data, Association where, const std::set<std::string>& excluded,
  std::vector<std::pair<ArrayInfo, ArrayValues>>& arrays, std::vector<std::string>& skipped)
{
  if (!data)
  {
    return;
  }
  auto* attributes = vtkDataSetAttributes::SafeDownCast(data);
  for (int a = 0; a < data->GetNumberOfArrays(); ++a)
  {
    vtkAbstractArray* array = data->GetAbstractArray(a);
    const std::string name = array->GetName() ? array->GetName() : "";
    if (excluded.count(name))
    {
      continue;
    }
    ArrayInfo info;
    info.Name = name;
    info.Where = where;
    info.Components = array->GetNumberOfComponents();
    info.Role = RoleOf(attributes, array);
    if (!ToScalarType(array->GetDataType(), info.Type) ||
      (info.Type != ScalarType::String && !vtkDataArray::SafeDownCast(array)))
    {
      skipped.push_back(name + " (" + array->GetClassName() + ")");
      continue;
    }
    if (array->HasAComponentName())
    {
      for (int c = 0; c < info.Components; ++c)
      {
        const char* n = array->GetComponentName(c);
        info.ComponentNames.emplace_back(n ? n : "");
      }
    }
    ArrayValues values;
    values.Tuples = array->GetNumberOfTuples();
    const vtkIdType count = array->GetNumberOfValues();
    if (auto* strings = vtkStringArray::SafeDownCast(array))
    {
      values.Strings.reserve(static_cast<std::size_t>(count));
      for (vtkIdType i = 0; i < count; ++i)
      {
        values.Strings.push_back(strings->GetValue(i));
      }
    }
    else
    {
      values = ValuesOf(info, vtkDataArray::SafeDownCast(array));
    }
    arrays.emplace_back(std::move(info), std::move(values));
  }
}
}

std::vector<std::pair<ArrayInfo, ArrayValues>> PointAndCellArrays(vtkPointSet* data)
{
  std::vector<std::pair<ArrayInfo, ArrayValues>> arrays;
  std::vector<std::string> skipped;
  CollectArrays(data->GetPointData(), Association::Point, {}, arrays, skipped);
  CollectArrays(data->GetCellData(), Association::Cell, {}, arrays, skipped);
  return arrays;
}

ArrayValues ValuesOf(const ArrayInfo& info, vtkDataArray* array)
{
  ArrayValues values;
  values.Tuples = array->GetNumberOfTuples();
  const std::size_t bytes = static_cast<std::size_t>(array->GetNumberOfValues()) * ScalarSize(info.Type);
  values.Values.resize(bytes);
  if (bytes > 0)
  {
    // GetVoidPointer gives the array-of-structures layout for any storage.
    std::memcpy(values.Values.data(), array->GetVoidPointer(0), bytes);
  }
  return values;
}

Topology ToTopology(vtkPointSet* data)
{
  Topology t;
  if (auto* poly = vtkPolyData::SafeDownCast(data))
  {
    t.Kind = DatasetKind::PolyData;
    t.Lists = { ToCellList(poly->GetVerts()), ToCellList(poly->GetLines()), ToCellList(poly->GetPolys()),
      ToCellList(poly->GetStrips()) };
  }
  else if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data))
  {
    t.Kind = DatasetKind::UnstructuredGrid;
    t.Lists = { ToCellList(grid->GetCells()) };
    if (vtkUnsignedCharArray* types = grid->GetCellTypesArray())
    {
      t.CellTypes.assign(types->GetPointer(0), types->GetPointer(0) + types->GetNumberOfValues());
    }
    t.Faces = ToIds(grid->GetFaces());
    t.FaceLocations = ToIds(grid->GetFaceLocations());
  }
  else
  {
    throw InputError(std::string("AnimGC compresses vtkPolyData and vtkUnstructuredGrid, not ") +
      (data ? data->GetClassName() : "an empty input"));
  }
  return t;
}

bool SameCells(vtkPointSet* data, const Topology& cells)
{
  if (auto* poly = vtkPolyData::SafeDownCast(data))
  {
    return cells.Kind == DatasetKind::PolyData && cells.Lists.size() == 4 && cells.CellTypes.empty() &&
      cells.Faces.empty() && cells.FaceLocations.empty() && SameCellList(poly->GetVerts(), cells.Lists[0]) &&
      SameCellList(poly->GetLines(), cells.Lists[1]) && SameCellList(poly->GetPolys(), cells.Lists[2]) &&
      SameCellList(poly->GetStrips(), cells.Lists[3]);
  }
  if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data))
  {
    vtkUnsignedCharArray* types = grid->GetCellTypesArray();
    const bool sameTypes = types
      ? static_cast<vtkIdType>(cells.CellTypes.size()) == types->GetNumberOfValues() &&
        std::equal(cells.CellTypes.begin(), cells.CellTypes.end(), types->GetPointer(0))
      : cells.CellTypes.empty();
    return cells.Kind == DatasetKind::UnstructuredGrid && cells.Lists.size() == 1 && sameTypes &&
      SameCellList(grid->GetCells(), cells.Lists[0]) && SameIds(grid->GetFaces(), cells.Faces) &&
      SameIds(grid->GetFaceLocations(), cells.FaceLocations);
  }
  return false;
}

std::vector<double> PointCoordinates(vtkPointSet* data)
{
  const vtkIdType n = data->GetNumberOfPoints();
  std::vector<double> xyz(static_cast<std::size_t>(3 * n));
  vtkPoints* points = data->GetPoints();
  if (points && points->GetData() && points->GetData()->GetNumberOfValues() == 3 * n)
  {
    CopyValues<double, vtkArrayDispatch::Reals>(points->GetData(), xyz.data());
  }
  else if (points)
  {
    for (vtkIdType i = 0; i < n; ++i)
    {
      points->GetPoint(i, &xyz[3 * i]);
    }
  }
  return xyz;
}

namespace
{
template <typename Builder>
void AddFrameWith(Builder& builder, vtkPointSet* data, double time, const ArrayExclusions* excluded,
  std::vector<std::string>* skipped, std::shared_ptr<const TreeNode> structure = nullptr)
{
  const vtkIdType n = data->GetNumberOfPoints();
  const Topology* previous = builder.CurrentCells();
  const bool sameCells = previous && n == builder.CurrentPoints() && builder.ContinuesStructure(structure.get()) &&
    SameCells(data, *previous);
  Topology topology = sameCells ? Topology() : ToTopology(data);
  const std::vector<double> xyz = PointCoordinates(data);
  vtkPoints* points = data->GetPoints();
  const ScalarType pointType = points && points->GetDataType() == VTK_DOUBLE ? ScalarType::Double : ScalarType::Float;
  std::vector<std::pair<ArrayInfo, ArrayValues>> arrays;
  if (excluded && skipped)
  {
    CollectArrays(data->GetPointData(), Association::Point, excluded->Point, arrays, *skipped);
    CollectArrays(data->GetCellData(), Association::Cell, excluded->Cell, arrays, *skipped);
    CollectArrays(data->GetFieldData(), Association::Field, excluded->Field, arrays, *skipped);
  }
  if (sameCells)
  {
    builder.AddFrameOnSameCells(time, xyz.data(), n, pointType, std::move(arrays));
  }
  else if constexpr (std::is_same_v<Builder, BlockSequenceBuilder>)
  {
    builder.AddFrame(time, xyz.data(), n, pointType, std::move(topology), std::move(arrays), std::move(structure));
  }
  else
  {
    builder.AddFrame(time, xyz.data(), n, pointType, std::move(topology), std::move(arrays));
  }
}
}

void AddFrame(SequenceBuilder& builder, vtkPointSet* data, double time, const ArrayExclusions& excluded,
  std::vector<std::string>& skipped)
{
  AddFrameWith(builder, data, time, &excluded, &skipped);
}

void AddFrame(BlockSequenceBuilder& builder, vtkPointSet* data, double time, const ArrayExclusions& excluded,
  std::vector<std::string>& skipped, std::shared_ptr<const TreeNode> structure)
{
  AddFrameWith(builder, data, time, &excluded, &skipped, std::move(structure));
}

void AddGeometryFrame(SequenceBuilder& builder, vtkPointSet* data, double time)
{
  AddFrameWith(builder, data, time, nullptr, nullptr);
}

vtkSmartPointer<vtkAbstractArray> ToVTKArray(const ArrayInfo& info, const ArrayValues& values)
{
  vtkSmartPointer<vtkAbstractArray> array;
  array.TakeReference(vtkAbstractArray::CreateArray(ToVTKType(info.Type)));
  array->SetName(info.Name.c_str());
  array->SetNumberOfComponents(info.Components);
  array->SetNumberOfTuples(static_cast<vtkIdType>(values.Tuples));
  for (std::size_t c = 0; c < info.ComponentNames.size(); ++c)
  {
    array->SetComponentName(static_cast<vtkIdType>(c), info.ComponentNames[c].c_str());
  }
  if (auto* strings = vtkStringArray::SafeDownCast(array))
  {
    for (std::size_t i = 0; i < values.Strings.size(); ++i)
    {
      strings->SetValue(static_cast<vtkIdType>(i), values.Strings[i]);
    }
  }
  else if (!values.Values.empty())
  {
    std::memcpy(array->GetVoidPointer(0), values.Values.data(), values.Values.size());
  }
  return array;
}

void AttachArray(vtkDataSetAttributes* attributes, vtkAbstractArray* array, std::uint8_t role)
{
  if (role < vtkDataSetAttributes::NUM_ATTRIBUTES && vtkDataArray::SafeDownCast(array))
  {
    attributes->SetAttribute(array, role);
  }
  else
  {
    attributes->AddArray(array);
  }
}

vtkSmartPointer<vtkPointSet> NewDataSetWithTopology(const CompressedSequence& sequence)
{
  return NewDataSetWithTopology(sequence.Cells());
}

vtkSmartPointer<vtkPointSet> NewDataSetWithTopology(const Topology& t)
{
  if (t.Kind == DatasetKind::PolyData)
  {
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetVerts(ToVTKCells(t.Lists[0]));
    poly->SetLines(ToVTKCells(t.Lists[1]));
    poly->SetPolys(ToVTKCells(t.Lists[2]));
    poly->SetStrips(ToVTKCells(t.Lists[3]));
    return poly;
  }
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  auto types = vtkSmartPointer<vtkUnsignedCharArray>::New();
  types->SetNumberOfValues(static_cast<vtkIdType>(t.CellTypes.size()));
  std::copy(t.CellTypes.begin(), t.CellTypes.end(), types->GetPointer(0));
  if (t.Faces.empty())
  {
    grid->SetCells(types, ToVTKCells(t.Lists[0]));
  }
  else
  {
    grid->SetCells(types, ToVTKCells(t.Lists[0]), ToIdTypeArray(t.FaceLocations), ToIdTypeArray(t.Faces));
  }
  return grid;
}

void RequireMeshOrComposite(vtkInformation* portInfo)
{
  // vtkPointSet covers vtkStructuredGrid; FlattenInput refuses, by name, what it cannot take.
  portInfo->Remove(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE());
  for (const char* type : { "vtkPointSet", "vtkImageData", "vtkRectilinearGrid", "vtkCompositeDataSet" })
  {
    portInfo->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), type);
  }
}

void RequirePolyDataOrUnstructuredGrid(vtkInformation* portInfo)
{
  portInfo->Remove(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE());
  portInfo->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  portInfo->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
}

namespace
{
/// n points in the block's point type; write(values) fills their array's
/// float or double values (3 per point) in place: a SetPoint per point was
/// an eighth of playing back a file of 10^6 points.
template <typename Write>
vtkSmartPointer<vtkPoints> PointsOfBlockType(const CompressedSequence& block, std::size_t n, const Write& write)
{
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataType(block.Header.PointType == ScalarType::Double ? VTK_DOUBLE : VTK_FLOAT);
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  if (n == 0)
  {
    return points;
  }
  if (auto* values = vtkArrayDownCast<vtkFloatArray>(points->GetData()))
  {
    write(values->GetPointer(0));
  }
  else
  {
    write(vtkArrayDownCast<vtkDoubleArray>(points->GetData())->GetPointer(0));
  }
  return points;
}
}

vtkSmartPointer<vtkPoints> DecodedPoints(
  const CompressedSequence& block, const std::vector<double>& xyz, const std::vector<std::size_t>* position)
{
  const std::size_t n = xyz.size() / 3;
  return PointsOfBlockType(block, n, [&](auto* values) {
    using Value = std::remove_pointer_t<decltype(values)>;
    for (std::size_t k = 0; k < n; ++k)
    {
      Value* out = values + 3 * (position ? (*position)[k] : k);
      out[0] = static_cast<Value>(xyz[3 * k]);
      out[1] = static_cast<Value>(xyz[3 * k + 1]);
      out[2] = static_cast<Value>(xyz[3 * k + 2]);
    }
  });
}

vtkSmartPointer<vtkPoints> FramePoints(const CompressedSequence& block, std::int64_t f)
{
  // Decoded into the points' own array, in their type.
  return PointsOfBlockType(block, static_cast<std::size_t>(block.Header.NumberOfPoints),
    [&](auto* values) { block.FramePoints(f, values); });
}

vtkSmartPointer<vtkPoints> LayerPoints(const CompressedSequence& block, const std::vector<std::int64_t>& points, std::int64_t f)
{
  std::vector<double> xyz(3 * points.size());
  block.Scalable->Points(points, f, xyz.data());
  return DecodedPoints(block, xyz);
}

} // namespace bridge
} // namespace animgc
