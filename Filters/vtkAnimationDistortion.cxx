#include "vtkAnimationDistortion.h"

#include "vtkAnimGCConversion.h"
#include "vtkAnimGCParallel.h"
#include "vtkAnimGCPipeline.h"
#include "vtkAnimGCStructure.h"

#include "animgc/metrics/ArrayErrors.h"
#include "animgc/metrics/Distortion.h"
#include "animgc/Errors.h"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMultiProcessController.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkTable.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <type_traits>

vtkStandardNewMacro(vtkAnimationDistortion);

namespace
{
/// A process's piece in a parallel run.
struct SharedPiece : animgc::DistortionPiece
{
  std::vector<std::uint8_t> Shared; // points of ghost cells: another piece may own them too
};
}

struct vtkAnimationDistortion::Internals
{
  animgc::bridge::TimeStepSweep Sweep;
  std::optional<animgc::SequenceBuilder> Original;
  std::optional<animgc::SequenceBuilder> Reconstructed;
  std::unique_ptr<animgc::DistortionReport> Report;
  std::optional<animgc::ArrayComparison> Arrays; // serial runs: the arrays both inputs carry
  std::vector<double> Times;
  // A parallel run: the piece's vertices, and the first error met (agreed
  // on after the sweep, which every process must finish).
  vtkMultiProcessController* Controller = nullptr;
  SharedPiece Piece;
  std::string PieceError;

  void Reset()
  {
    Original.reset();
    Reconstructed.reset();
    Report.reset();
    Arrays.reset();
    PieceError.clear();
  }
  bool Parallel() const { return Controller != nullptr; }
};

namespace
{
vtkInformation* RequestedOutput(vtkInformationVector* outputVector)
{
  for (int port = 0; port < outputVector->GetNumberOfInformationObjects(); ++port)
  {
    vtkInformation* info = outputVector->GetInformationObject(port);
    if (info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
    {
      return info;
    }
  }
  return outputVector->GetInformationObject(0);
}

/// A process's piece of the inputs: the original's global ids (the
/// reconstruction's must be the same) and the points it may own.
SharedPiece ParallelPiece(vtkPointSet* original, vtkPointSet* reconstructed)
{
  SharedPiece piece;
  piece.GlobalIds = animgc::bridge::GlobalPointIds(original);
  if (piece.GlobalIds.empty() && original->GetNumberOfPoints() > 0)
  {
    throw animgc::InputError(animgc::bridge::MissingGlobalIds);
  }
  const std::vector<std::int64_t> other = animgc::bridge::GlobalPointIds(reconstructed);
  if (!other.empty() && other != piece.GlobalIds)
  {
    throw animgc::InputError("Original and Reconstructed are partitioned differently (their pieces' global point "
                             "ids differ)");
  }
  // A point is this piece's if its own cells use it (VTK's ghost points are
  // only the outer layers'); of those, the ones a ghost cell uses too are on
  // the boundary, where the pieces decide (OwnOnce).
  const std::vector<std::uint8_t> ghostCells = animgc::bridge::GhostCells(original);
  piece.Owned.assign(piece.GlobalIds.size(), ghostCells.empty() ? 1 : 0);
  piece.Shared.assign(piece.GlobalIds.size(), 0);
  vtkNew<vtkIdList> cellPoints;
  for (std::size_t c = 0; c < ghostCells.size(); ++c)
  {
    original->GetCellPoints(static_cast<vtkIdType>(c), cellPoints);
    for (vtkIdType k = 0; k < cellPoints->GetNumberOfIds(); ++k)
    {
      (ghostCells[c] ? piece.Shared : piece.Owned)[static_cast<std::size_t>(cellPoints->GetId(k))] = 1;
    }
  }
  return piece;
}

template <typename Column>
void AddColumn(vtkTable* table, const char* name, const Column& values)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfTuples(values.size());
  for (Eigen::Index i = 0; i < values.size(); ++i)
  {
    a->SetValue(i, values[i]);
  }
  table->AddColumn(a);
}

using ComparedArrays = std::vector<const animgc::ArrayComparison::Compared*>;

/// Frame f of the per-vertex metric fields and of the arrays' errors.
void AddErrorFields(vtkPointSet* output, const animgc::DistortionReport& r, const ComparedArrays& arrays, std::size_t f)
{
  for (const auto& [name, matrix] : animgc::VertexFields(r))
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(matrix->rows());
    for (Eigen::Index i = 0; i < matrix->rows(); ++i)
    {
      a->SetValue(i, (*matrix)(i, static_cast<Eigen::Index>(f)));
    }
    output->GetPointData()->AddArray(a);
  }
  for (const animgc::ArrayComparison::Compared* compared : arrays)
  {
    const std::vector<double>& errors = compared->TupleErrorsPerFrame[f];
    vtkNew<vtkDoubleArray> a;
    a->SetName((compared->Info.Name + "Error").c_str());
    a->SetNumberOfTuples(static_cast<vtkIdType>(errors.size()));
    std::copy(errors.begin(), errors.end(), a->GetPointer(0));
    (compared->Info.Where == animgc::Association::Point ? static_cast<vtkDataSetAttributes*>(output->GetPointData())
                                                        : output->GetCellData())
      ->AddArray(a);
  }
}

/// The global figures as the output's field data (after the original's)
/// and, when metrics is given, as its columns (metrics is empty).
void AddGlobalFigures(vtkPointSet* output, vtkTable* metrics, vtkPointSet* original,
  const animgc::DistortionReport& r, bool withAHD, const ComparedArrays& arrays)
{
  vtkNew<vtkFieldData> field;
  field->ShallowCopy(original->GetFieldData());
  std::vector<animgc::NamedFigure> global = animgc::GlobalFigures(r, withAHD);
  for (const animgc::ArrayComparison::Compared* compared : arrays)
  {
    for (animgc::NamedFigure& figure : animgc::ArrayFigures(compared->Info.Name, compared->Whole.Summary()))
    {
      global.push_back(std::move(figure));
    }
  }
  for (const animgc::NamedFigure& figure : global)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(figure.Name.c_str());
    a->InsertNextValue(figure.Value);
    field->AddArray(a);
    if (metrics)
    {
      metrics->AddColumn(a);
    }
  }
  output->SetFieldData(field);
}

/// The PerFrame table: Time, the per-frame metrics, the arrays' figures per frame.
void AddFrameColumns(vtkTable* perFrame, const std::vector<double>& frameTimes, const animgc::DistortionReport& r,
  bool withAHD, const ComparedArrays& arrays)
{
  const std::vector<double> times = frameTimes.empty() ? std::vector<double>{ 0.0 } : frameTimes;
  AddColumn(perFrame, "Time", Eigen::Map<const Eigen::VectorXd>(times.data(), times.size()));
  for (const auto& [name, column] : animgc::FrameColumns(r, withAHD))
  {
    AddColumn(perFrame, name, *column);
  }
  for (const animgc::ArrayComparison::Compared* compared : arrays)
  {
    std::vector<std::vector<animgc::NamedFigure>> rows;
    for (std::size_t frame = 0; frame < compared->Frames.size(); ++frame)
    {
      rows.push_back(animgc::ArrayFigures(compared->Info.Name, compared->FrameSummary(frame)));
    }
    for (std::size_t column = 0; !rows.empty() && column < rows.front().size(); ++column)
    {
      Eigen::VectorXd values(static_cast<Eigen::Index>(rows.size()));
      for (std::size_t frame = 0; frame < rows.size(); ++frame)
      {
        values[static_cast<Eigen::Index>(frame)] = rows[frame][column].Value;
      }
      AddColumn(perFrame, rows.front()[column].Name.c_str(), values);
    }
  }
}
}

template <typename Visit>
void vtkAnimationDistortion::ForEachOption(Visit&& visit, animgc::DistortionOptions& o)
{
  visit(this->TopologicalDistance, o.TopologicalDistance);
  visit(this->TemporalWindow, o.TemporalWindow);
  visit(this->TemporalEdgeOffset, o.TemporalEdgeOffset);
  visit(this->TemporalWeight, o.TemporalWeight);
  visit(this->AISTEDWeight, o.AistedWeight);
  visit(this->RoughnessConstant, o.RoughnessConstant);
  visit(this->SpeedConstant, o.SpeedConstant);
  visit(this->AngleConstant, o.AngleConstant);
  visit(this->SpeedThreshold1, o.SpeedThreshold1);
  visit(this->SpeedThreshold2, o.SpeedThreshold2);
  visit(this->SlowSpeedWeight, o.SlowSpeedWeight);
  visit(this->FastSpeedWeight, o.FastSpeedWeight);
  visit(this->FramePoolingExponent, o.FramePoolingExponent);
  visit(this->RoughnessWeight, o.RoughnessWeight);
  visit(this->SpeedWeight, o.SpeedWeight);
  visit(this->AngleWeight, o.AngleWeight);
  visit(this->ComputeAHD, o.ComputeAHD);
}

animgc::DistortionOptions vtkAnimationDistortion::Options()
{
  animgc::DistortionOptions o;
  this->ForEachOption([](const auto& mine, auto& core) { core = static_cast<std::decay_t<decltype(core)>>(mine); }, o);
  return o;
}

vtkAnimationDistortion::vtkAnimationDistortion()
  : Internal(new Internals)
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(3);
  // The defaults are the Core's.
  animgc::DistortionOptions defaults;
  this->ForEachOption([](auto& mine, const auto& core) { mine = static_cast<std::decay_t<decltype(mine)>>(core); }, defaults);
}

vtkAnimationDistortion::~vtkAnimationDistortion() = default;

int vtkAnimationDistortion::FillInputPortInformation(int, vtkInformation* info)
{
  animgc::bridge::RequireMeshOrComposite(info);
  return 1;
}

int vtkAnimationDistortion::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 0 ? "vtkPointSet" : "vtkTable");
  return 1;
}

int vtkAnimationDistortion::RequestDataObject(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return animgc::bridge::CreateDataSetAndTableOutputs(inputVector, outputVector) ? 1 : 0;
}

int vtkAnimationDistortion::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // Called again whenever an input or a property changed: start over.
  this->Internal->Reset();
  const std::vector<double> original = animgc::bridge::InputTimeSteps(inputVector[0]->GetInformationObject(0));
  const std::vector<double> reconstructed = animgc::bridge::InputTimeSteps(inputVector[1]->GetInformationObject(0));
  bool same = original.size() == reconstructed.size();
  for (std::size_t f = 0; same && f < original.size(); ++f)
  {
    const double tolerance = 1e-9 * std::max(1.0, std::abs(original[f]));
    same = std::abs(original[f] - reconstructed[f]) <= tolerance;
  }
  if (!same)
  {
    vtkErrorMacro("Original and Reconstructed have different time steps (" << original.size() << " and "
                                                                             << reconstructed.size() << " steps).");
    return 0;
  }
  this->Internal->Times = original;
  this->Internal->Sweep.Reset(original);
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  this->Internal->Controller = controller && controller->GetNumberOfProcesses() > 1 ? controller : nullptr;
  return 1;
}

int vtkAnimationDistortion::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  const Internals& in = *this->Internal;
  for (int port = 0; port < 2; ++port)
  {
    vtkInformation* inInfo = inputVector[port]->GetInformationObject(0);
    if (in.Parallel())
    {
      // Owned vertices need their neighbourhoods: d rings for STED, two for
      // DMPD's roughness (the curvature of the neighbours).
      const int needed = std::max(2, this->TopologicalDistance);
      const int asked = inInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS())
        ? inInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS())
        : 0;
      inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), std::max(asked, needed));
    }
    if (!in.Report)
    {
      in.Sweep.RequestCurrent(inInfo);
    }
    else
    {
      animgc::bridge::ForwardRequestedTime(RequestedOutput(outputVector), inInfo);
    }
  }
  return 1;
}

bool vtkAnimationDistortion::Measure()
{
  Internals& in = *this->Internal;
  try
  {
    std::optional<animgc::bridge::ControllerCommunicator> comm;
    if (in.Parallel())
    {
      comm.emplace(in.Controller);
      in.Piece.Comm = &*comm;
      animgc::AgreeOnErrors(*comm, in.PieceError);
    }
    const animgc::Sequence original = in.Original->Finish();
    const animgc::Sequence reconstructed = in.Reconstructed->Finish();
    in.Original.reset();
    in.Reconstructed.reset();
    std::string error;
    if (!(original.Cells == reconstructed.Cells))
    {
      error = "Original and Reconstructed have different connectivity";
    }
    if (comm)
    {
      animgc::AgreeOnErrors(*comm, error);
      in.Piece.Owned = animgc::OwnOnce(in.Piece.GlobalIds, in.Piece.Owned, in.Piece.Shared, *comm);
      animgc::CheckOwnedOnce(in.Piece.GlobalIds, in.Piece.Owned, *comm);
    }
    else if (!error.empty())
    {
      throw animgc::InputError(error);
    }
    const animgc::DistortionOptions o = this->Options();
    const animgc::MeshGraph graph = animgc::BuildMeshGraph(original.Cells, original.NumberOfPoints);
    in.Report = std::make_unique<animgc::DistortionReport>(animgc::ComputeDistortion(original.Trajectories.Double(),
      reconstructed.Trajectories.Double(), graph, o, [this](double p) { this->UpdateProgress(0.5 + 0.5 * p); },
      in.Parallel() ? &in.Piece : nullptr));
  }
  catch (const std::exception& e)
  {
    if (!in.Parallel() || in.Controller->GetLocalProcessId() == 0)
    {
      vtkErrorMacro("Cannot measure the distortion: " << e.what());
    }
    in.Reset();
    return false;
  }
  return true;
}

int vtkAnimationDistortion::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  Internals& in = *this->Internal;
  auto stop = [&](bool ok)
  {
    in.Sweep.Stop(request);
    if (!ok)
    {
      in.Reset();
    }
    return ok ? 1 : 0;
  };
  vtkDataObject* originalInput = vtkDataObject::GetData(inputVector[0]);
  vtkDataObject* reconstructedInput = vtkDataObject::GetData(inputVector[1]);
  if (!originalInput || !reconstructedInput)
  {
    vtkErrorMacro("Both Original and Reconstructed inputs are needed.");
    return stop(false);
  }
  // A composite or structured input is measured as one mesh of its blocks (BlockIndex).
  vtkSmartPointer<vtkPointSet> original, reconstructed;
  try
  {
    std::vector<std::string> dropped;
    original = animgc::bridge::FlattenInput(originalInput, dropped, true).Mesh;
    reconstructed = animgc::bridge::FlattenInput(reconstructedInput, dropped, true).Mesh;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot measure the distortion: " << e.what());
    return stop(false);
  }

  if (!in.Report)
  {
    const std::size_t steps = in.Sweep.NumberOfSteps();
    try
    {
      if (original->GetNumberOfPoints() != reconstructed->GetNumberOfPoints())
      {
        throw animgc::InputError("Original has " + std::to_string(original->GetNumberOfPoints()) +
          " points but Reconstructed has " + std::to_string(reconstructed->GetNumberOfPoints()) + " at time step " +
          std::to_string(in.Sweep.Index()));
      }
      if (in.Sweep.Index() == 0)
      {
        // The metrics read B in double.
        in.Original.emplace(static_cast<std::int64_t>(steps), false, false);
        in.Reconstructed.emplace(static_cast<std::int64_t>(steps), false, false);
        if (!in.Parallel())
        {
          in.Arrays.emplace();
        }
      }
      if (in.Parallel() && in.Sweep.Index() == 0)
      {
        in.Piece = ParallelPiece(original, reconstructed);
      }
      if (in.PieceError.empty())
      {
        animgc::bridge::AddGeometryFrame(*in.Original, original, in.Sweep.Time());
        animgc::bridge::AddGeometryFrame(*in.Reconstructed, reconstructed, in.Sweep.Time());
        if (in.Arrays)
        {
          in.Arrays->AddFrame(
            animgc::bridge::PointAndCellArrays(original), animgc::bridge::PointAndCellArrays(reconstructed));
        }
      }
    }
    catch (const std::exception& e)
    {
      if (!in.Parallel())
      {
        vtkErrorMacro("Cannot measure the distortion: " << e.what());
        return stop(false);
      }
      // Every process must visit every step; the error is agreed on in Measure.
      if (in.PieceError.empty())
      {
        in.PieceError = e.what();
      }
    }
    this->UpdateProgress(0.5 * (in.Sweep.Index() + 1) / steps);
    if (in.Sweep.Advance(request))
    {
      return 1;
    }
    if (!this->Measure())
    {
      return stop(false);
    }
    if (in.Sweep.ContinueForRequestedTime(request, RequestedOutput(outputVector)))
    {
      return 1;
    }
  }

  const std::size_t f = animgc::bridge::DataTimeIndex(originalInput, in.Times);
  vtkPointSet* output = vtkPointSet::GetData(outputVector, 0);
  output->ShallowCopy(original);
  const std::vector<const animgc::ArrayComparison::Compared*> arrays =
    in.Arrays ? in.Arrays->Results() : std::vector<const animgc::ArrayComparison::Compared*>{};
  AddErrorFields(output, *in.Report, arrays, f);
  // The tables once, on the first process: the others' would repeat its rows.
  const bool tables = !in.Parallel() || in.Controller->GetLocalProcessId() == 0;
  vtkTable* metrics = vtkTable::GetData(outputVector, 1);
  metrics->Initialize();
  AddGlobalFigures(output, tables ? metrics : nullptr, original, *in.Report, this->ComputeAHD != 0, arrays);
  vtkTable* perFrame = vtkTable::GetData(outputVector, 2);
  perFrame->Initialize();
  if (tables)
  {
    AddFrameColumns(perFrame, in.Times, *in.Report, this->ComputeAHD != 0, arrays);
  }
  return stop(true);
}

void vtkAnimationDistortion::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "TopologicalDistance: " << this->TopologicalDistance << "\n"
     << indent << "TemporalWindow: " << this->TemporalWindow << "\n"
     << indent << "TemporalEdgeOffset: " << this->TemporalEdgeOffset << "\n"
     << indent << "TemporalWeight: " << this->TemporalWeight << "\n"
     << indent << "AISTEDWeight: " << this->AISTEDWeight << "\n";
}
