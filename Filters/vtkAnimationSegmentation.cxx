#include "vtkAnimationSegmentation.h"

#include "vtkAnimGCConversion.h"
#include "vtkAnimGCParallel.h"
#include "vtkAnimGCPipeline.h"

#include "animgc/encoder/DistributedEncoder.h"
#include "animgc/Errors.h"
#include "animgc/analysis/Segmentation.h"

#include <vtkCellData.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMultiProcessController.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkTable.h>
#include <vtkUnsignedCharArray.h>

#include <iterator>
#include <optional>

vtkStandardNewMacro(vtkAnimationSegmentation);

struct vtkAnimationSegmentation::Internals
{
  animgc::bridge::TemporalCache Cache; // the sweep over the input's steps, the controller
  std::optional<animgc::Segmenter> Segmenter;
  std::optional<animgc::SegmentationResult> Result;
  // A parallel run: the piece's segmenter and ids, and the first error met
  // (agreed on after the sweep, which every process must finish).
  std::optional<animgc::PieceSegmenter> Piece;
  std::vector<std::int64_t> GlobalIds;
  std::vector<std::uint8_t> GhostCells;
  std::string PieceError;

  void Reset()
  {
    Segmenter.reset();
    Result.reset();
    Piece.reset();
    PieceError.clear();
  }
};

namespace
{
vtkSmartPointer<vtkIntArray> IntArray(const char* name, vtkIdType size)
{
  auto a = vtkSmartPointer<vtkIntArray>::New();
  a->SetName(name);
  a->SetNumberOfTuples(size);
  return a;
}
}

vtkAnimationSegmentation::vtkAnimationSegmentation()
  : Internal(new Internals)
{
  this->SetNumberOfOutputPorts(2);
}

vtkAnimationSegmentation::~vtkAnimationSegmentation() = default;

int vtkAnimationSegmentation::FillInputPortInformation(int, vtkInformation* info)
{
  animgc::bridge::RequirePolyDataOrUnstructuredGrid(info);
  return 1;
}

int vtkAnimationSegmentation::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 0 ? "vtkPointSet" : "vtkTable");
  return 1;
}

int vtkAnimationSegmentation::RequestDataObject(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return animgc::bridge::CreateDataSetAndTableOutputs(inputVector, outputVector) ? 1 : 0;
}

int vtkAnimationSegmentation::ExecuteInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // Called again whenever the input or a property changed: start over.
  this->Internal->Reset();
  this->Internal->Cache.Restart(inputVector);
  return 1;
}

int vtkAnimationSegmentation::ComputeInputUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  const Internals& in = *this->Internal;
  in.Cache.RequestUpdate(in.Result.has_value(), inputVector, outputVector);
  return 1;
}

int vtkAnimationSegmentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  Internals& in = *this->Internal;
  vtkPointSet* input = vtkPointSet::GetData(inputVector[0]);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  auto stop = [&](bool ok)
  {
    in.Cache.Sweep.Stop(request);
    if (!ok)
    {
      in.Reset();
    }
    return ok ? 1 : 0;
  };

  if (!in.Result && in.Cache.Controller)
  {
    if (!this->SegmentPiece(input, request))
    {
      return stop(false);
    }
    if (!in.Result)
    {
      return 1; // more steps to visit
    }
    if (in.Cache.Sweep.ContinueForRequestedTime(request, outInfo))
    {
      return 1;
    }
  }
  if (!in.Result)
  {
    const std::size_t steps = in.Cache.Sweep.NumberOfSteps();
    try
    {
      if (in.Cache.Sweep.Index() == 0)
      {
        animgc::SegmentationOptions options;
        options.StaticTolerance = this->StaticTolerance;
        options.MinimumObjectPoints = static_cast<std::int64_t>(this->MinimumObjectPoints);
        in.Segmenter.emplace(options);
      }
      const std::vector<double> xyz = animgc::bridge::PointCoordinates(input);
      in.Segmenter->AddFrame(input->GetNumberOfPoints(), xyz.data(), animgc::bridge::ToTopology(input));
      this->UpdateProgress(static_cast<double>(in.Cache.Sweep.Index() + 1) / steps);
      if (in.Cache.Sweep.Advance(request))
      {
        return 1;
      }
      in.Result = in.Segmenter->Finish();
      in.Segmenter.reset();
    }
    catch (const std::exception& e)
    {
      vtkErrorMacro("Cannot segment time step " << in.Cache.Sweep.Index() << ": " << e.what());
      return stop(false);
    }
    if (in.Cache.Sweep.ContinueForRequestedTime(request, outInfo))
    {
      return 1;
    }
  }

  const animgc::SegmentationResult& r = *in.Result;
  const std::size_t frame = animgc::bridge::DataTimeIndex(input, in.Cache.Sweep.Times());
  if (frame >= r.FrameBlock.size())
  {
    vtkErrorMacro("Time step " << frame << " was not segmented.");
    return stop(false);
  }
  const std::int32_t blockId = r.FrameBlock[frame];
  const animgc::SegmentedBlock& block = r.Blocks[static_cast<std::size_t>(blockId)];
  if (static_cast<std::size_t>(input->GetNumberOfPoints()) != block.PointObject.size() ||
    static_cast<std::size_t>(input->GetNumberOfCells()) != block.CellObject.size())
  {
    vtkErrorMacro("The input changed after it was segmented; update again.");
    return stop(false);
  }
  vtkPointSet* output = vtkPointSet::GetData(outInfo);
  output->ShallowCopy(input);
  const vtkIdType points = input->GetNumberOfPoints();
  auto object = IntArray("ObjectId", points), unique = IntArray("UniqueObjectId", points);
  vtkNew<vtkUnsignedCharArray> stationary;
  stationary->SetName("StaticObject");
  stationary->SetNumberOfTuples(points);
  for (vtkIdType p = 0; p < points; ++p)
  {
    const std::int32_t o = block.PointObject[static_cast<std::size_t>(p)];
    object->SetValue(p, o);
    unique->SetValue(p, block.UniqueObject[static_cast<std::size_t>(o)]);
    stationary->SetValue(p, block.Static[static_cast<std::size_t>(o)] ? 1 : 0);
  }
  output->GetPointData()->AddArray(object);
  output->GetPointData()->AddArray(unique);
  output->GetPointData()->AddArray(stationary);
  auto cellObject = IntArray("ObjectId", input->GetNumberOfCells());
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    cellObject->SetValue(c, block.CellObject[static_cast<std::size_t>(c)]);
  }
  output->GetCellData()->AddArray(cellObject);
  vtkNew<vtkFieldData> field;
  field->ShallowCopy(input->GetFieldData());
  auto blockArray = IntArray("BlockId", 1);
  blockArray->SetValue(0, blockId);
  field->AddArray(blockArray);
  output->SetFieldData(field);

  vtkTable* table = vtkTable::GetData(outputVector, 1);
  table->Initialize();
  if (in.Cache.Controller && in.Cache.Controller->GetLocalProcessId() != 0)
  {
    return stop(true); // the table once, on the first process
  }
  const vtkIdType blocks = static_cast<vtkIdType>(r.Blocks.size());
  const char* names[] = { "BlockId", "FirstTimeIndex", "LastTimeIndex", "NumberOfPoints", "NumberOfCells",
    "NumberOfObjects" };
  for (std::size_t k = 0; k < std::size(names); ++k)
  {
    vtkNew<vtkIdTypeArray> column;
    column->SetName(names[k]);
    column->SetNumberOfTuples(blocks);
    for (vtkIdType b = 0; b < blocks; ++b)
    {
      const animgc::SegmentedBlock& s = r.Blocks[static_cast<std::size_t>(b)];
      const vtkIdType values[] = { b, s.FirstFrame, s.LastFrame, s.NumberOfPoints, s.NumberOfCells,
        s.NumberOfObjects() };
      column->SetValue(b, values[k]);
    }
    table->AddColumn(column);
  }
  return stop(true);
}

bool vtkAnimationSegmentation::SegmentPiece(vtkPointSet* input, vtkInformation* request)
{
  Internals& in = *this->Internal;
  const std::size_t steps = in.Cache.Sweep.NumberOfSteps();
  try
  {
    if (in.Cache.Sweep.Index() == 0)
    {
      in.PieceError.clear();
      in.Piece.emplace(this->StaticTolerance);
      in.GlobalIds = animgc::bridge::GlobalPointIds(input);
      in.GhostCells = animgc::bridge::GhostCells(input);
      if (in.GlobalIds.empty() && input->GetNumberOfPoints() > 0)
      {
        throw animgc::InputError(animgc::bridge::MissingGlobalIds);
      }
      if (this->MinimumObjectPoints > 0)
      {
        throw animgc::InputError("a parallel run keeps every connected component (MinimumObjectPoints 0)");
      }
    }
    if (in.PieceError.empty())
    {
      const std::vector<double> xyz = animgc::bridge::PointCoordinates(input);
      in.Piece->AddFrame(input->GetNumberOfPoints(), xyz.data(), animgc::bridge::ToTopology(input));
    }
  }
  catch (const std::exception& e)
  {
    // Every process must visit every step; the error is agreed on after.
    if (in.PieceError.empty())
    {
      in.PieceError = e.what();
    }
  }
  this->UpdateProgress(static_cast<double>(in.Cache.Sweep.Index() + 1) / steps);
  if (in.Cache.Sweep.Advance(request))
  {
    return true;
  }
  animgc::bridge::ControllerCommunicator comm(in.Cache.Controller);
  try
  {
    animgc::AgreeOnErrors(comm, in.PieceError);
    in.Result = in.Piece->Finish(in.GlobalIds, in.GhostCells, comm);
    in.Piece.reset();
  }
  catch (const std::exception& e)
  {
    if (in.Cache.Controller->GetLocalProcessId() == 0)
    {
      vtkErrorMacro("Cannot segment the pieces of " << in.Cache.Controller->GetNumberOfProcesses()
                                                    << " processes: " << e.what());
    }
    return false;
  }
  return true;
}

void vtkAnimationSegmentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "StaticTolerance: " << this->StaticTolerance << "\n";
  os << indent << "MinimumObjectPoints: " << this->MinimumObjectPoints << "\n";
}
