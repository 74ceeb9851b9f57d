#include "vtkAnimGCParallel.h"

#include "animgc/Errors.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataSetAttributes.h>
#include <vtkExtractPolyDataPiece.h>
#include <vtkExtractUnstructuredGridPiece.h>
#include <vtkIdTypeArray.h>
#include <vtkMultiProcessController.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cstring>
#include <numeric>

namespace animgc
{
namespace bridge
{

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
  Held = Held || data->GetNumberOfPoints() > 0;
  if (points.empty() && data->GetNumberOfPoints() > 0)
  {
    points.resize(static_cast<std::size_t>(data->GetNumberOfPoints()));
    std::iota(points.begin(), points.end(), std::int64_t(0));
    Implied = true;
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

} // namespace bridge
} // namespace animgc
