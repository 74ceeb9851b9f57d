#include "vtkAnimGCBridge.h"

#include "vtkAnimGCCompressionSettings.h"

#include "animgc/format/FileReader.h"
#include "animgc/Figures.h"
#include "animgc/Errors.h"
#include "animgc/coding/MeshConnectivity.h"

#include <vtkAlgorithm.h>
#include <vtkAppendDataSets.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataObjectTree.h>
#include <vtkDataObjectTreeIterator.h>
#include <vtkDataSetAttributes.h>
#include <vtkExtractPolyDataPiece.h>
#include <vtkExtractUnstructuredGridPiece.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkMultiProcessController.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <set>
#include <tuple>

namespace animgc
{
namespace bridge
{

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

std::vector<std::int64_t> ToIds(vtkDataArray* array)
{
  std::vector<std::int64_t> ids;
  if (!array)
  {
    return ids;
  }
  const vtkIdType n = array->GetNumberOfValues();
  ids.resize(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    ids[i] = static_cast<std::int64_t>(array->GetComponent(i / array->GetNumberOfComponents(),
      static_cast<int>(i % array->GetNumberOfComponents())));
  }
  return ids;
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
      const std::size_t bytes = static_cast<std::size_t>(count) * ScalarSize(info.Type);
      values.Values.resize(bytes);
      if (bytes > 0)
      {
        // GetVoidPointer gives the array-of-structures layout for any storage.
        std::memcpy(values.Values.data(), array->GetVoidPointer(0), bytes);
      }
    }
    arrays.emplace_back(std::move(info), std::move(values));
  }
}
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

std::vector<double> PointCoordinates(vtkPointSet* data)
{
  const vtkIdType n = data->GetNumberOfPoints();
  std::vector<double> xyz(static_cast<std::size_t>(3 * n));
  if (vtkPoints* points = data->GetPoints())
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
  std::vector<std::string>* skipped)
{
  Topology topology = ToTopology(data);
  const vtkIdType n = data->GetNumberOfPoints();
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
  builder.AddFrame(time, xyz.data(), n, pointType, std::move(topology), std::move(arrays));
}
}

void AddFrame(SequenceBuilder& builder, vtkPointSet* data, double time, const ArrayExclusions& excluded,
  std::vector<std::string>& skipped)
{
  AddFrameWith(builder, data, time, &excluded, &skipped);
}

void AddFrame(BlockSequenceBuilder& builder, vtkPointSet* data, double time, const ArrayExclusions& excluded,
  std::vector<std::string>& skipped)
{
  AddFrameWith(builder, data, time, &excluded, &skipped);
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
  return NewDataSetWithTopology(sequence.Cells);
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

std::size_t DataTimeIndex(vtkDataObject* data, const std::vector<double>& times)
{
  if (times.empty() || !data->GetInformation()->Has(vtkDataObject::DATA_TIME_STEP()))
  {
    return 0;
  }
  return TimeIndex(times, data->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP()));
}

bool CreateDataSetAndTableOutputs(vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  if (!input)
  {
    return false;
  }
  // A composite input gives what FlattenInput makes of it.
  const char* type = input->GetClassName();
  if (auto* tree = vtkDataObjectTree::SafeDownCast(input))
  {
    type = "vtkPolyData";
    vtkSmartPointer<vtkDataObjectTreeIterator> it;
    it.TakeReference(tree->NewTreeIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      if (!vtkPolyData::SafeDownCast(it->GetCurrentDataObject()))
      {
        type = "vtkUnstructuredGrid";
      }
    }
  }
  vtkInformation* info = outputVector->GetInformationObject(0);
  vtkDataObject* output = vtkDataObject::GetData(info);
  if (!output || !output->IsA(type))
  {
    vtkSmartPointer<vtkDataObject> created;
    if (std::string(type) == "vtkPolyData")
    {
      created = vtkSmartPointer<vtkPolyData>::New();
    }
    else if (std::string(type) == "vtkUnstructuredGrid")
    {
      created = vtkSmartPointer<vtkUnstructuredGrid>::New();
    }
    else
    {
      created.TakeReference(input->NewInstance());
    }
    info->Set(vtkDataObject::DATA_OBJECT(), created);
  }
  for (int port = 1; port < outputVector->GetNumberOfInformationObjects(); ++port)
  {
    vtkInformation* tableInfo = outputVector->GetInformationObject(port);
    if (!vtkTable::GetData(tableInfo))
    {
      tableInfo->Set(vtkDataObject::DATA_OBJECT(), vtkSmartPointer<vtkTable>::New());
    }
  }
  return true;
}

vtkSmartPointer<vtkPointSet> FlattenInput(vtkDataObject* input, std::vector<std::string>& dropped)
{
  if (auto* mesh = vtkPointSet::SafeDownCast(input))
  {
    return mesh;
  }
  auto* tree = vtkDataObjectTree::SafeDownCast(input);
  if (!tree)
  {
    throw InputError(std::string("AnimGC compresses vtkPolyData, vtkUnstructuredGrid and vtkMultiBlockDataSet, not ") +
      (input ? input->GetClassName() : "an empty input"));
  }
  std::vector<vtkSmartPointer<vtkPointSet>> leaves;
  vtkSmartPointer<vtkDataObjectTreeIterator> it;
  it.TakeReference(tree->NewTreeIterator());
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    vtkDataObject* leaf = it->GetCurrentDataObject();
    if (!vtkPolyData::SafeDownCast(leaf) && !vtkUnstructuredGrid::SafeDownCast(leaf))
    {
      throw InputError(std::string("a block of the composite input is a ") + leaf->GetClassName() +
        "; AnimGC compresses vtkPolyData and vtkUnstructuredGrid blocks");
    }
    auto copy = vtkSmartPointer<vtkPointSet>::Take(vtkPointSet::SafeDownCast(leaf)->NewInstance());
    copy->ShallowCopy(leaf);
    const int index = static_cast<int>(leaves.size());
    for (vtkDataSetAttributes* attributes : { static_cast<vtkDataSetAttributes*>(copy->GetPointData()),
           static_cast<vtkDataSetAttributes*>(copy->GetCellData()) })
    {
      vtkNew<vtkIntArray> block;
      block->SetName("BlockIndex");
      block->SetNumberOfTuples(attributes == copy->GetPointData() ? copy->GetNumberOfPoints() : copy->GetNumberOfCells());
      block->FillValue(index);
      attributes->AddArray(block);
    }
    leaves.push_back(copy);
  }
  if (leaves.empty())
  {
    throw InputError("the composite input has no blocks");
  }
  const bool allPolyData = std::all_of(leaves.begin(), leaves.end(),
    [](const vtkSmartPointer<vtkPointSet>& leaf) { return vtkPolyData::SafeDownCast(leaf) != nullptr; });
  vtkNew<vtkAppendDataSets> append;
  append->SetOutputDataSetType(allPolyData ? VTK_POLY_DATA : VTK_UNSTRUCTURED_GRID);
  append->SetMergePoints(false);
  for (const auto& leaf : leaves)
  {
    append->AddInputData(leaf);
  }
  append->Update();
  vtkSmartPointer<vtkPointSet> flat = vtkPointSet::SafeDownCast(append->GetOutputDataObject(0));
  // vtkAppendDataSets keeps only the arrays every leaf has: name the others.
  std::set<std::string> names;
  for (const auto& leaf : leaves)
  {
    for (vtkFieldData* data : { static_cast<vtkFieldData*>(leaf->GetPointData()),
           static_cast<vtkFieldData*>(leaf->GetCellData()) })
    {
      for (int a = 0; a < data->GetNumberOfArrays(); ++a)
      {
        const char* name = data->GetArrayName(a);
        vtkFieldData* kept = data == leaf->GetPointData() ? static_cast<vtkFieldData*>(flat->GetPointData())
                                                          : static_cast<vtkFieldData*>(flat->GetCellData());
        if (name && !kept->HasArray(name))
        {
          names.insert(name);
        }
      }
    }
  }
  dropped.insert(dropped.end(), names.begin(), names.end());
  flat->GetFieldData()->ShallowCopy(input->GetFieldData());
  return flat;
}

void RequireMeshOrComposite(vtkInformation* portInfo)
{
  RequirePolyDataOrUnstructuredGrid(portInfo);
  portInfo->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkMultiBlockDataSet");
}

void RequirePolyDataOrUnstructuredGrid(vtkInformation* portInfo)
{
  portInfo->Remove(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE());
  portInfo->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  portInfo->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
}

RateOutcome Compress(std::vector<Sequence>& blocks, vtkAnimGCCompressionSettings* p,
  const ProgressCallback& progress, std::vector<std::vector<std::int64_t>>& pointFromFile)
{
  pointFromFile.assign(blocks.size(), {});
  if (!p->GetPreservePointOrder())
  {
    for (std::size_t b = 0; b < blocks.size(); ++b)
    {
      if (auto order = ReorderToCoderOrder(blocks[b]))
      {
        pointFromFile[b] = std::move(*order);
      }
    }
  }
  return EncodeBlocksToTarget(blocks, OptionsOf(p), TargetOf(p), progress);
}

RateTarget TargetOf(vtkAnimGCCompressionSettings* p)
{
  RateTarget target;
  target.BitsPerVertexFrame = p->GetTargetBitsPerVertexFrame();
  target.KGError = p->GetTargetKGError();
  target.MaxVertexError = p->GetMaxVertexError();
  return target;
}

EncoderOptions OptionsOf(vtkAnimGCCompressionSettings* p)
{
  EncoderOptions options;
  options.Codec = static_cast<Method>(p->GetMethod());
  options.Rate.EnergyThreshold = p->GetEnergyThreshold();
  options.Rate.Components = p->GetComponents();
  options.Rate.QuantizationBits = p->GetQuantizationBits();
  options.Clustered.Clusters = p->GetNumberOfClusters();
  options.Clustered.RandomSeed = static_cast<std::uint64_t>(p->GetRandomSeed());
  options.Clustered.Subtractive.RadiusA = p->GetSubtractiveRadius();
  options.Allocation = p->GetBitAllocation() ? BitAllocation::NonUniform : BitAllocation::Uniform;
  options.MinimumObjectPoints = static_cast<std::int64_t>(p->GetMinimumObjectPoints());
  options.StaticTolerance = p->GetStaticTolerance();
  options.Svd.SpatialLayers = p->GetSpatialLayers();
  options.Svd.TemporalLayers = p->GetTemporalLayers();
  options.Svd.QualityLayers = p->GetQualityLayers();
  return options;
}

namespace
{
std::vector<vtkIdType> Lengths(vtkMultiProcessController* controller, vtkIdType mine, bool all)
{
  std::vector<vtkIdType> lengths(static_cast<std::size_t>(controller->GetNumberOfProcesses()));
  if (all)
  {
    controller->AllGather(&mine, lengths.data(), 1);
  }
  else
  {
    controller->Gather(&mine, lengths.data(), 1, 0);
  }
  return lengths;
}

std::vector<vtkIdType> Offsets(const std::vector<vtkIdType>& lengths)
{
  std::vector<vtkIdType> offsets(lengths.size(), 0);
  for (std::size_t r = 1; r < lengths.size(); ++r)
  {
    offsets[r] = offsets[r - 1] + lengths[r - 1];
  }
  return offsets;
}

std::vector<Bytes> Split(const std::vector<char>& joined, const std::vector<vtkIdType>& lengths)
{
  std::vector<Bytes> parts;
  vtkIdType at = 0;
  for (vtkIdType n : lengths)
  {
    parts.emplace_back(joined.begin() + at, joined.begin() + at + n);
    at += n;
  }
  return parts;
}

const char* Chars(const Bytes& b)
{
  return reinterpret_cast<const char*>(b.data());
}
}

int ControllerCommunicator::Rank() const
{
  return Controller->GetLocalProcessId();
}

int ControllerCommunicator::Size() const
{
  return Controller->GetNumberOfProcesses();
}

std::vector<Bytes> ControllerCommunicator::AllGather(const Bytes& mine)
{
  std::vector<vtkIdType> lengths = Lengths(Controller, static_cast<vtkIdType>(mine.size()), true);
  std::vector<vtkIdType> offsets = Offsets(lengths);
  std::vector<char> joined(static_cast<std::size_t>(offsets.back() + lengths.back()) + 1);
  Controller->AllGatherV(Chars(mine), joined.data(), static_cast<vtkIdType>(mine.size()), lengths.data(), offsets.data());
  return Split(joined, lengths);
}

void ControllerCommunicator::Sum(double* values, std::size_t count)
{
  std::vector<double> in(values, values + count);
  Controller->AllReduce(in.data(), values, static_cast<vtkIdType>(count), vtkCommunicator::SUM_OP);
}

void ControllerCommunicator::Minimum(double* values, std::size_t count)
{
  std::vector<double> in(values, values + count);
  Controller->AllReduce(in.data(), values, static_cast<vtkIdType>(count), vtkCommunicator::MIN_OP);
}

void ControllerCommunicator::Maximum(double* values, std::size_t count)
{
  std::vector<double> in(values, values + count);
  Controller->AllReduce(in.data(), values, static_cast<vtkIdType>(count), vtkCommunicator::MAX_OP);
}

void ControllerCommunicator::Broadcast(Bytes& bytes)
{
  vtkIdType length = static_cast<vtkIdType>(bytes.size());
  Controller->Broadcast(&length, 1, 0);
  bytes.resize(static_cast<std::size_t>(length));
  if (length > 0)
  {
    Controller->Broadcast(reinterpret_cast<char*>(bytes.data()), length, 0);
  }
}

std::vector<Bytes> ControllerCommunicator::Gather(const Bytes& mine)
{
  std::vector<vtkIdType> lengths = Lengths(Controller, static_cast<vtkIdType>(mine.size()), false);
  const bool root = Rank() == 0;
  std::vector<vtkIdType> offsets = root ? Offsets(lengths) : std::vector<vtkIdType>(lengths.size(), 0);
  std::vector<char> joined(root ? static_cast<std::size_t>(offsets.back() + lengths.back()) + 1 : 1);
  Controller->GatherV(Chars(mine), joined.data(), static_cast<vtkIdType>(mine.size()), lengths.data(), offsets.data(), 0);
  return root ? Split(joined, lengths) : std::vector<Bytes>{};
}

Bytes ControllerCommunicator::Scatter(const std::vector<Bytes>& parts)
{
  const bool root = Rank() == 0;
  std::vector<vtkIdType> lengths(static_cast<std::size_t>(Size()), 0);
  std::vector<char> joined(1);
  if (root)
  {
    for (std::size_t r = 0; r < parts.size(); ++r)
    {
      lengths[r] = static_cast<vtkIdType>(parts[r].size());
      joined.insert(joined.end() - 1, parts[r].begin(), parts[r].end());
    }
  }
  vtkIdType mine = 0;
  Controller->Scatter(lengths.data(), &mine, 1, 0);
  std::vector<vtkIdType> offsets = Offsets(lengths);
  Bytes out(static_cast<std::size_t>(mine) + 1);
  Controller->ScatterV(joined.data(), reinterpret_cast<char*>(out.data()), lengths.data(), offsets.data(), mine, 0);
  out.pop_back();
  return out;
}

namespace
{
/// An attribute's GlobalIds, else the first array named in names.
vtkDataArray* IdArray(vtkDataSetAttributes* attributes, std::initializer_list<const char*> names)
{
  if (vtkDataArray* ids = attributes->GetGlobalIds())
  {
    return ids;
  }
  for (const char* name : names)
  {
    if (vtkDataArray* ids = attributes->GetArray(name))
    {
      return ids;
    }
  }
  return nullptr;
}

std::vector<std::int64_t> IdValues(vtkDataArray* ids, std::string* name)
{
  std::vector<std::int64_t> values(static_cast<std::size_t>(ids ? ids->GetNumberOfTuples() : 0));
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    values[i] = static_cast<std::int64_t>(ids->GetComponent(static_cast<vtkIdType>(i), 0));
  }
  if (name)
  {
    *name = ids && ids->GetName() ? ids->GetName() : "";
  }
  return values;
}

std::vector<std::uint8_t> GhostFlags(vtkDataSetAttributes* attributes, unsigned char bit)
{
  std::vector<std::uint8_t> flags;
  if (vtkUnsignedCharArray* ghost = attributes->GetGhostArray())
  {
    for (vtkIdType i = 0; i < ghost->GetNumberOfTuples(); ++i)
    {
      flags.push_back((ghost->GetValue(i) & bit) ? 1 : 0);
    }
  }
  return flags;
}
}

std::vector<std::int64_t> GlobalPointIds(vtkPointSet* data, std::string* name)
{
  return IdValues(IdArray(data->GetPointData(), { "vtkOriginalPointIds", "OriginalPointId" }), name);
}

std::vector<std::int64_t> GlobalCellIds(vtkPointSet* data, std::string* name)
{
  return IdValues(IdArray(data->GetCellData(), { "vtkOriginalCellIds", "OriginalCellId" }), name);
}

std::vector<std::uint8_t> GhostCells(vtkPointSet* data)
{
  return GhostFlags(data->GetCellData(), vtkDataSetAttributes::DUPLICATECELL);
}

PieceCollector::PieceCollector(std::int64_t numberOfFrames)
  : Builder(numberOfFrames, true)
{
}

void PieceCollector::AddFrame(vtkPointSet* data, double time, ArrayExclusions excluded, std::vector<std::string>& skipped)
{
  std::string pointIdsName, cellIdsName;
  std::vector<std::int64_t> points = GlobalPointIds(data, &pointIdsName);
  std::vector<std::int64_t> cells = GlobalCellIds(data, &cellIdsName);
  std::vector<std::uint8_t> ghosts = GhostCells(data);
  if (points.empty() && data->GetNumberOfPoints() > 0)
  {
    throw InputError(MissingGlobalIds);
  }
  if (Builder.FramesAdded() == 0)
  {
    Piece.GlobalPoints = std::move(points);
    Piece.GlobalCells = std::move(cells);
    Piece.GhostCells = std::move(ghosts);
  }
  else if (points != Piece.GlobalPoints || cells != Piece.GlobalCells || ghosts != Piece.GhostCells)
  {
    throw InputError("the piece's points or cells change at time " + std::to_string(time) +
      " (AnimGC needs each process to hold the same points at every time step)");
  }
  for (auto [names, name] : { std::make_pair(&excluded.Point, pointIdsName), std::make_pair(&excluded.Cell, cellIdsName) })
  {
    if (!name.empty())
    {
      names->insert(name);
    }
  }
  excluded.Point.insert(vtkDataSetAttributes::GhostArrayName());
  excluded.Cell.insert(vtkDataSetAttributes::GhostArrayName());
  bridge::AddFrame(Builder, data, time, excluded, skipped);
}

SequencePiece PieceCollector::Finish()
{
  Piece.Local = Builder.Finish();
  return std::move(Piece);
}

DistributedEncoding CompressPieces(PieceCollector& collected, const std::string& collectionError,
  vtkAnimGCCompressionSettings* settings, Communicator& comm, const ProgressCallback& progress,
  SequencePiece* finished)
{
  std::string error = collectionError;
  SequencePiece piece;
  if (error.empty())
  {
    try
    {
      piece = collected.Finish();
    }
    catch (const std::exception& e)
    {
      error = e.what();
    }
  }
  AgreeOnErrors(comm, error);
  DistributedEncoding encoded = EncodeDistributedToTarget(
    piece, OptionsOf(settings), TargetOf(settings), !settings->GetPreservePointOrder(), comm, progress);
  if (finished)
  {
    *finished = std::move(piece);
  }
  return encoded;
}

double BitsPerVertexFrame(std::uint64_t bytes, const std::vector<Sequence>& blocks)
{
  double vertexFrames = 0.0;
  for (const Sequence& b : blocks)
  {
    vertexFrames += static_cast<double>(b.NumberOfPoints) * static_cast<double>(b.NumberOfFrames());
  }
  return vertexFrames > 0.0 ? 8.0 * static_cast<double>(bytes) / vertexFrames : 0.0;
}

namespace
{
/// The decoded positions xyz (3 per point) as the block's point type; point
/// k goes to index position[k], or k without positions.
vtkSmartPointer<vtkPoints> DecodedPoints(
  const CompressedSequence& block, const std::vector<double>& xyz, const std::vector<std::size_t>* position = nullptr)
{
  const std::size_t n = xyz.size() / 3;
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataType(block.Header.PointType == ScalarType::Double ? VTK_DOUBLE : VTK_FLOAT);
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  for (std::size_t k = 0; k < n; ++k)
  {
    points->SetPoint(static_cast<vtkIdType>(position ? (*position)[k] : k), &xyz[3 * k]);
  }
  return points;
}
}

vtkSmartPointer<vtkPoints> FramePoints(const CompressedSequence& block, std::int64_t f)
{
  std::vector<double> xyz(static_cast<std::size_t>(3 * block.Header.NumberOfPoints));
  if (!xyz.empty())
  {
    block.FramePoints(f, xyz.data());
  }
  return DecodedPoints(block, xyz);
}

vtkSmartPointer<vtkPoints> LayerPoints(const CompressedSequence& block, const std::vector<std::int64_t>& points, std::int64_t f)
{
  std::vector<double> xyz(3 * points.size());
  block.Scalable->Points(points, f, xyz.data());
  return DecodedPoints(block, xyz);
}

Piece ExtractPiece(vtkPointSet* topology, std::int64_t numberOfPoints, int piece, int pieces, int ghostLevels)
{
  // Dummy points and the whole dataset's point and cell indices as arrays:
  // what the extraction keeps of them says which rows to decode.
  auto input = vtkSmartPointer<vtkPointSet>::Take(topology->NewInstance());
  input->ShallowCopy(topology);
  const vtkIdType n = static_cast<vtkIdType>(numberOfPoints);
  auto zeros = vtkSmartPointer<vtkPoints>::New();
  zeros->SetNumberOfPoints(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    zeros->SetPoint(i, 0.0, 0.0, 0.0);
  }
  input->SetPoints(zeros);
  input->GetPointData()->Initialize();
  input->GetCellData()->Initialize();
  input->GetFieldData()->Initialize();
  const char* pointIds = "AnimGCPiecePointId";
  const char* cellIds = "AnimGCPieceCellId";
  for (const auto& [attributes, count, name] :
    { std::make_tuple(static_cast<vtkDataSetAttributes*>(input->GetPointData()), n, pointIds),
      std::make_tuple(static_cast<vtkDataSetAttributes*>(input->GetCellData()), input->GetNumberOfCells(), cellIds) })
  {
    auto ids = vtkSmartPointer<vtkIdTypeArray>::New();
    ids->SetName(name);
    ids->SetNumberOfValues(count);
    for (vtkIdType i = 0; i < count; ++i)
    {
      ids->SetValue(i, i);
    }
    attributes->AddArray(ids);
  }
  vtkSmartPointer<vtkAlgorithm> extract;
  if (vtkPolyData::SafeDownCast(input))
  {
    extract = vtkSmartPointer<vtkExtractPolyDataPiece>::New();
  }
  else
  {
    extract = vtkSmartPointer<vtkExtractUnstructuredGridPiece>::New();
  }
  extract->SetInputDataObject(input);
  extract->UpdatePiece(piece, pieces, ghostLevels);
  Piece out;
  out.Cells = vtkPointSet::SafeDownCast(extract->GetOutputDataObject(0));
  for (const auto& [attributes, name, target] :
    { std::make_tuple(static_cast<vtkDataSetAttributes*>(out.Cells->GetPointData()), pointIds, &out.Points),
      std::make_tuple(static_cast<vtkDataSetAttributes*>(out.Cells->GetCellData()), cellIds, &out.CellIds) })
  {
    vtkIdTypeArray* ids = vtkIdTypeArray::SafeDownCast(attributes->GetArray(name));
    target->assign(ids->GetPointer(0), ids->GetPointer(0) + ids->GetNumberOfValues());
    attributes->RemoveArray(name);
  }
  out.Cells->SetPoints(nullptr);
  // The Core decodes ascending points; the piece lists them in its own order.
  out.Position.resize(out.Points.size());
  std::iota(out.Position.begin(), out.Position.end(), 0);
  std::sort(out.Position.begin(), out.Position.end(),
    [&out](std::size_t a, std::size_t b) { return out.Points[a] < out.Points[b]; });
  out.Ascending.resize(out.Points.size());
  for (std::size_t k = 0; k < out.Position.size(); ++k)
  {
    out.Ascending[k] = out.Points[out.Position[k]];
  }
  return out;
}

vtkSmartPointer<vtkPoints> PiecePoints(
  const CompressedSequence& block, const CompressedSequence::GatheredPoints& gathered, const Piece& piece, std::int64_t f)
{
  std::vector<double> xyz(3 * piece.Ascending.size());
  block.FramePoints(f, gathered, xyz.data());
  return DecodedPoints(block, xyz, &piece.Position);
}

void TimeStepSweep::Reset(std::vector<double> times)
{
  StepTimes = std::move(times);
  Current = 0;
}

void TimeStepSweep::RequestCurrent(vtkInformation* inputInfo) const
{
  if (!StepTimes.empty())
  {
    inputInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP(), StepTimes[Current]);
  }
}

bool TimeStepSweep::Advance(vtkInformation* request)
{
  if (Current + 1 < NumberOfSteps())
  {
    ++Current;
    request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
    return true;
  }
  return false;
}

bool TimeStepSweep::ContinueForRequestedTime(vtkInformation* request, vtkInformation* outputInfo) const
{
  if (StepTimes.empty() || !outputInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
  {
    return false;
  }
  const double requested = outputInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
  if (TimeIndex(StepTimes, requested) == Current)
  {
    return false;
  }
  request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
  return true;
}

void TimeStepSweep::Stop(vtkInformation* request)
{
  request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
  Current = 0;
}

void ForwardRequestedTime(vtkInformation* outputInfo, vtkInformation* inputInfo)
{
  if (outputInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
  {
    inputInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP(),
      outputInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()));
  }
}

std::vector<double> InputTimeSteps(vtkInformation* inputInfo)
{
  std::vector<double> times;
  if (inputInfo && inputInfo->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()))
  {
    const int n = inputInfo->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    const double* values = inputInfo->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    times.assign(values, values + n);
  }
  return times;
}

std::size_t TimeIndex(const std::vector<double>& times, double requested)
{
  if (times.empty())
  {
    return 0;
  }
  const auto after = std::upper_bound(times.begin(), times.end(), requested);
  return after == times.begin() ? 0 : static_cast<std::size_t>(after - times.begin() - 1);
}

} // namespace bridge
} // namespace animgc
