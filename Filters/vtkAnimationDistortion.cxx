#include "vtkAnimationDistortion.h"

#include "vtkAnimGCConversion.h"
#include "vtkAnimGCParallel.h"
#include "vtkAnimGCPipeline.h"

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
/// The global metrics by name, in the order of the outputs.
std::vector<std::pair<const char*, double>> GlobalMetrics(const animgc::DistortionReport& r, bool withAHD)
{
  std::vector<std::pair<const char*, double>> metrics{ { "KGError", r.KGError }, { "KGErrorTemporalMean", r.KGErrorTemporalMean }, { "ARMS", r.ARMS },
    { "RMS", r.RMS }, { "MaxError", r.MaxError }, { "MSE", r.MSE }, { "SNR", r.SNR }, { "STED", r.STED },
    { "STEDSpatial", r.STEDSpatial }, { "STEDTemporal", r.STEDTemporal }, { "AISTED", r.AISTED },
    { "MEESpatial", r.MEESpatial }, { "MEETemporal", r.MEETemporal }, { "AISTEDWeight", r.AistedWeight },
    { "DMPD", r.DMPD }, { "SWSPD", r.SWSPD }, { "SPPD", r.SPPD }, { "APD", r.APD } };
  if (withAHD)
  {
    metrics.emplace_back("AHD", r.AHD);
  }
  return metrics;
}

/// An array's figures by name (<Name>MaxError, ...), in the order of the tables.
std::vector<std::pair<std::string, double>> ArrayMetrics(const std::string& array, const animgc::ArrayErrorSummary& s)
{
  return { { array + "MaxError", s.MaxAbsolute }, { array + "MaxRelativeError", s.MaxRelative },
    { array + "RMS", s.RMS }, { array + "PSNR", s.PSNR } };
}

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

/// Every point of the whole mesh owned by exactly one process: the owned
/// counts add up to the number of distinct global ids.
void CheckOwnership(const animgc::DistortionPiece& piece, animgc::Communicator& comm)
{
  double counts[2] = { 0.0, -1.0 }; // owned points, largest global id
  for (std::size_t i = 0; i < piece.Owned.size(); ++i)
  {
    counts[0] += piece.Owned[i] ? 1.0 : 0.0;
    counts[1] = std::max(counts[1], static_cast<double>(piece.GlobalIds[i]));
  }
  comm.Sum(counts, 1);
  comm.Maximum(counts + 1, 1);
  if (counts[0] != counts[1] + 1.0)
  {
    throw animgc::InputError("the pieces own " + std::to_string(static_cast<long long>(counts[0])) +
      " points of a mesh of " + std::to_string(static_cast<long long>(counts[1] + 1.0)) +
      ": points on piece boundaries must be marked as ghosts on all but one piece (pieces with ghost cells, as "
      "the AnimGC reader gives)");
  }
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
}

vtkAnimationDistortion::vtkAnimationDistortion()
  : Internal(new Internals)
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(3);
}

vtkAnimationDistortion::~vtkAnimationDistortion() = default;

int vtkAnimationDistortion::FillInputPortInformation(int, vtkInformation* info)
{
  animgc::bridge::RequirePolyDataOrUnstructuredGrid(info);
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
      CheckOwnership(in.Piece, *comm);
    }
    else if (!error.empty())
    {
      throw animgc::InputError(error);
    }
    animgc::DistortionOptions o;
    o.TopologicalDistance = this->TopologicalDistance;
    o.TemporalWindow = this->TemporalWindow;
    o.TemporalEdgeOffset = this->TemporalEdgeOffset;
    o.TemporalWeight = this->TemporalWeight;
    o.AistedWeight = this->AISTEDWeight;
    o.ComputeAHD = this->ComputeAHD != 0;
    o.RoughnessConstant = this->RoughnessConstant;
    o.SpeedConstant = this->SpeedConstant;
    o.AngleConstant = this->AngleConstant;
    o.SpeedThreshold1 = this->SpeedThreshold1;
    o.SpeedThreshold2 = this->SpeedThreshold2;
    o.SlowSpeedWeight = this->SlowSpeedWeight;
    o.FastSpeedWeight = this->FastSpeedWeight;
    o.FramePoolingExponent = this->FramePoolingExponent;
    o.RoughnessWeight = this->RoughnessWeight;
    o.SpeedWeight = this->SpeedWeight;
    o.AngleWeight = this->AngleWeight;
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
  vtkPointSet* original = vtkPointSet::GetData(inputVector[0]);
  vtkPointSet* reconstructed = vtkPointSet::GetData(inputVector[1]);
  auto stop = [&](bool ok)
  {
    in.Sweep.Stop(request);
    if (!ok)
    {
      in.Reset();
    }
    return ok ? 1 : 0;
  };
  if (!original || !reconstructed)
  {
    vtkErrorMacro("Both Original and Reconstructed inputs are needed.");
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

  const animgc::DistortionReport& r = *in.Report;
  const std::size_t f = animgc::bridge::DataTimeIndex(original, in.Times);
  vtkPointSet* output = vtkPointSet::GetData(outputVector, 0);
  output->ShallowCopy(original);
  const std::pair<const char*, const Eigen::MatrixXd*> fields[] = { { "VertexError", &r.VertexError },
    { "STEDSpatial", &r.STEDSpatialField }, { "STEDTemporal", &r.STEDTemporalField },
    { "AISTEDSpatial", &r.AISTEDSpatialField }, { "AISTEDTemporal", &r.AISTEDTemporalField },
    { "DMPDRoughness", &r.DMPDRoughnessField }, { "DMPDSpeed", &r.DMPDSpeedField },
    { "DMPDAngle", &r.DMPDAngleField } };
  for (const auto& [name, matrix] : fields)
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
  const std::vector<const animgc::ArrayComparison::Compared*> arrays =
    in.Arrays ? in.Arrays->Results() : std::vector<const animgc::ArrayComparison::Compared*>{};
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
  vtkNew<vtkFieldData> field;
  field->ShallowCopy(original->GetFieldData());
  // The tables once, on the first process: the others' would repeat its rows.
  const bool tables = !in.Parallel() || in.Controller->GetLocalProcessId() == 0;
  vtkTable* metrics = vtkTable::GetData(outputVector, 1);
  metrics->Initialize();
  std::vector<std::pair<std::string, double>> global;
  for (const auto& [name, value] : GlobalMetrics(r, this->ComputeAHD != 0))
  {
    global.emplace_back(name, value);
  }
  for (const animgc::ArrayComparison::Compared* compared : arrays)
  {
    for (const auto& [name, value] : ArrayMetrics(compared->Info.Name, compared->Whole.Summary()))
    {
      global.emplace_back(name, value);
    }
  }
  for (const auto& [name, value] : global)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name.c_str());
    a->InsertNextValue(value);
    field->AddArray(a);
    if (tables)
    {
      metrics->AddColumn(a);
    }
  }
  output->SetFieldData(field);

  vtkTable* perFrame = vtkTable::GetData(outputVector, 2);
  perFrame->Initialize();
  if (!tables)
  {
    return stop(true);
  }
  std::vector<double> times = in.Times.empty() ? std::vector<double>{ 0.0 } : in.Times;
  AddColumn(perFrame, "Time", Eigen::Map<const Eigen::VectorXd>(times.data(), times.size()));
  AddColumn(perFrame, "RMS", r.FrameRMS);
  AddColumn(perFrame, "STEDSpatial", r.FrameSTEDSpatial);
  AddColumn(perFrame, "STEDTemporal", r.FrameSTEDTemporal);
  AddColumn(perFrame, "SpatialEdgeError", r.FrameSpatialEdgeError);
  AddColumn(perFrame, "TemporalEdgeError", r.FrameTemporalEdgeError);
  AddColumn(perFrame, "DMPDRoughness", r.FrameRoughness);
  AddColumn(perFrame, "DMPDSpeed", r.FrameSpeed);
  AddColumn(perFrame, "DMPDAngle", r.FrameAngle);
  if (this->ComputeAHD)
  {
    AddColumn(perFrame, "HausdorffDistance", r.FrameHausdorff);
  }
  for (const animgc::ArrayComparison::Compared* compared : arrays)
  {
    std::vector<std::vector<std::pair<std::string, double>>> rows;
    for (std::size_t frame = 0; frame < compared->Frames.size(); ++frame)
    {
      rows.push_back(ArrayMetrics(compared->Info.Name, compared->FrameSummary(frame)));
    }
    for (std::size_t column = 0; !rows.empty() && column < rows.front().size(); ++column)
    {
      Eigen::VectorXd values(static_cast<Eigen::Index>(rows.size()));
      for (std::size_t frame = 0; frame < rows.size(); ++frame)
      {
        values[static_cast<Eigen::Index>(frame)] = rows[frame][column].second;
      }
      AddColumn(perFrame, rows.front()[column].first.c_str(), values);
    }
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
