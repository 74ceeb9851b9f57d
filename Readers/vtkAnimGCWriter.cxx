#include "vtkAnimGCWriter.h"

#include "vtkAnimGCConversion.h"
#include "vtkAnimGCEncoding.h"
#include "vtkAnimGCParallel.h"
#include "vtkAnimGCPipeline.h"
#include "vtkAnimGCCompressionSettings.h"

#include "animgc/format/Container.h"
#include "animgc/Figures.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/Errors.h"
#include "animgc/metrics/KGError.h"

#include <vtkErrorCode.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMultiProcessController.h>
#include <vtkObjectFactory.h>
#include <vtkPointSet.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <algorithm>
#include <limits>
#include <optional>
#include <set>

vtkStandardNewMacro(vtkAnimGCWriter);

struct vtkAnimGCWriter::Internals
{
  animgc::bridge::ArrayExclusions Excluded;
  animgc::bridge::TimeStepSweep Sweep;
  animgc::bridge::FrameCollector Frames; // serial: the blocks; parallel: this process's piece
  std::vector<std::string> Dropped; // arrays not on every block of a composite input
  std::vector<bool> EmptySteps;     // per step visited: the input had no point and no cell
  std::vector<std::size_t> Reread;  // steps the input gave only when asked again
  animgc::FileFigures Figures;      // of the last file written
  animgc::ErrorSummary Errors;      // of the last file written against its input
  std::string AppendError;          // appending stopped: every further write fails with it
  std::int64_t StepsAppended = 0;
  std::size_t WindowsAppended = 0;
  std::string AppendingTo; // the file the steps go to
  std::optional<animgc::bridge::ControllerCommunicator> Comm; // parallel: the windows' collectives during the sweep
  bool Sketching = false;   // the first of two sweeps (ShareCoefficients)
  bool SecondSweep = false; // the sweep after it, which encodes
};

namespace
{
/// With two sweeps, the share of the progress bar the first takes (it
/// reads the steps and sketches them, about a third of the work).
constexpr double SketchProgressShare = 0.3;
}

vtkAnimGCWriter::vtkAnimGCWriter()
  : Settings(vtkAnimGCCompressionSettings::New())
  , Internal(new Internals)
{
}

vtkAnimGCWriter::~vtkAnimGCWriter()
{
  this->FinishAppending();
  this->SetFileName(nullptr);
  this->Settings->Delete();
}

ANIMGC_DEFINE_FIGURE_GETTERS(vtkAnimGCWriter)
ANIMGC_DEFINE_ERROR_GETTERS(vtkAnimGCWriter)

void vtkAnimGCWriter::SetSettings(vtkAnimGCCompressionSettings* settings)
{
  if (settings && settings != this->Settings)
  {
    vtkSetObjectBodyMacro(Settings, vtkAnimGCCompressionSettings, settings);
  }
}

vtkMTimeType vtkAnimGCWriter::GetMTime()
{
  return std::max(this->Superclass::GetMTime(), this->Settings->GetMTime());
}

void vtkAnimGCWriter::AddExcludedPointArray(const char* name)
{
  this->Internal->Excluded.Point.insert(name ? name : "");
  this->Modified();
}

void vtkAnimGCWriter::ClearExcludedPointArrays()
{
  this->Internal->Excluded.Point.clear();
  this->Modified();
}

void vtkAnimGCWriter::AddExcludedCellArray(const char* name)
{
  this->Internal->Excluded.Cell.insert(name ? name : "");
  this->Modified();
}

void vtkAnimGCWriter::ClearExcludedCellArrays()
{
  this->Internal->Excluded.Cell.clear();
  this->Modified();
}

void vtkAnimGCWriter::AddExcludedFieldArray(const char* name)
{
  this->Internal->Excluded.Field.insert(name ? name : "");
  this->Modified();
}

void vtkAnimGCWriter::ClearExcludedFieldArrays()
{
  this->Internal->Excluded.Field.clear();
  this->Modified();
}

int vtkAnimGCWriter::FillInputPortInformation(int, vtkInformation* info)
{
  animgc::bridge::RequireMeshOrComposite(info);
  return 1;
}

vtkTypeBool vtkAnimGCWriter::ProcessRequest(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_INFORMATION()))
  {
    return this->RequestInformation(request, inputVector, outputVector);
  }
  if (request->Has(vtkStreamingDemandDrivenPipeline::REQUEST_UPDATE_EXTENT()))
  {
    return this->RequestUpdateExtent(request, inputVector, outputVector);
  }
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_DATA()))
  {
    return this->RequestData(request, inputVector, outputVector);
  }
  return this->Superclass::ProcessRequest(request, inputVector, outputVector);
}

int vtkAnimGCWriter::RequestInformation(vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  if (this->AppendSteps)
  {
    return 1; // the collection goes on from write to write
  }
  this->FinishAppending();
  this->Internal->Sweep.Reset(animgc::bridge::InputTimeSteps(inputVector[0]->GetInformationObject(0)));
  this->Internal->Frames.Reset();
  return 1;
}

int vtkAnimGCWriter::RequestUpdateExtent(vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  vtkInformation* inputInfo = inputVector[0]->GetInformationObject(0);
  if (this->AppendSteps)
  {
    return 1; // the step the pipeline asks for
  }
  this->Internal->Sweep.RequestCurrent(inputInfo);
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (controller && controller->GetNumberOfProcesses() > 1)
  {
    // Each process its own piece (ParaView asks a writer for the whole data).
    inputInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), controller->GetLocalProcessId());
    inputInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), controller->GetNumberOfProcesses());
  }
  return 1;
}

int vtkAnimGCWriter::RequestData(vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector*)
{
  if (this->AppendSteps)
  {
    const bool appended = this->AppendCurrentStep(inputVector);
    this->SetErrorCode(appended ? vtkErrorCode::NoError : vtkErrorCode::UserError);
    return appended ? 1 : 0;
  }
  Internals& in = *this->Internal;
  auto stop = [&](bool ok)
  {
    this->SetErrorCode(ok ? vtkErrorCode::NoError : vtkErrorCode::UserError);
    in.Sweep.Stop(request);
    in.Frames.Reset();
    in.Sketching = in.SecondSweep = false;
    return ok ? 1 : 0;
  };
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName set.");
    return stop(false);
  }
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const bool parallel = controller && controller->GetNumberOfProcesses() > 1;
  const std::size_t steps = in.Sweep.NumberOfSteps();
  if (in.Sweep.OnDetour())
  {
    in.Sweep.EndDetour(request); // the neighbouring step of a retry: not this sweep's frame
    return 1;
  }
  // A sequence coded window by window is encoded during the sweep.
  const double first = in.SecondSweep ? SketchProgressShare : 0.0;
  const auto progress = [this, first](double share) { this->UpdateProgress(first + (0.95 - first) * share); };
  if (in.Sweep.Index() == 0 && !in.Sweep.Retried())
  {
    if (parallel)
    {
      in.Comm.emplace(controller);
      in.Frames.StartPieceWindows(static_cast<std::int64_t>(steps), this->Settings, *in.Comm, progress);
    }
    else if (!in.SecondSweep &&
      animgc::bridge::FrameCollector::SketchesFirst(this->Settings, static_cast<std::int64_t>(steps)))
    {
      in.Frames.StartSketch(static_cast<std::int64_t>(steps), this->Settings);
      in.Sketching = true;
    }
    else
    {
      in.Frames.Start(static_cast<std::int64_t>(steps), this->Settings, false, progress);
    }
    in.Dropped.clear();
    in.EmptySteps.clear();
    in.Reread.clear();
  }
  try
  {
    animgc::bridge::FlatInput frame = animgc::bridge::FlattenInput(vtkDataObject::GetData(inputVector[0]), in.Dropped);
    const bool empty = frame.Mesh->GetNumberOfPoints() == 0 && frame.Mesh->GetNumberOfCells() == 0;
    // Serial only: every process of a parallel run must visit the same steps.
    if (empty && !parallel && in.Sweep.Retry(request))
    {
      return 1;
    }
    if (!empty && in.Sweep.Retried())
    {
      in.Reread.push_back(in.Sweep.Index());
    }
    in.EmptySteps.push_back(empty);
    in.Frames.Add(frame, in.Sweep.Time(), in.Excluded);
    if (in.Sketching && !in.Frames.Streaming())
    {
      // The first step's window holds every step: no window to share with, one sweep.
      in.Sketching = false;
      in.Frames.Start(static_cast<std::int64_t>(steps), this->Settings, false, progress);
      in.Frames.Add(frame, in.Sweep.Time(), in.Excluded);
    }
  }
  catch (const std::exception& e)
  {
    if (!parallel)
    {
      vtkErrorMacro("Cannot compress '" << this->FileName << "': " << e.what());
      return stop(false);
    }
    in.Frames.KeepError(e.what());
  }
  if (parallel)
  {
    try
    {
      in.Frames.PieceStepDone(); // every process, every step: a full window is encoded together
    }
    catch (const std::exception& e)
    {
      in.Frames.KeepError(e.what());
    }
  }
  if (in.Sketching)
  {
    this->UpdateProgress(SketchProgressShare * (in.Sweep.Index() + 1) / steps);
  }
  else if (!in.Frames.Streaming())
  {
    this->UpdateProgress(0.5 * (in.Sweep.Index() + 1) / steps);
  }
  if (in.Sweep.Advance(request))
  {
    return 1;
  }
  if (in.Sketching)
  {
    try
    {
      in.Frames.FinishSketch();
    }
    catch (const std::exception& e)
    {
      vtkErrorMacro("Cannot compress '" << this->FileName << "': " << e.what());
      return stop(false);
    }
    in.Sketching = false;
    in.SecondSweep = true;
    in.Sweep.Rewind(request); // the same steps again, encoded this time
    return 1;
  }
  if (!parallel && !this->CheckNoStepLost())
  {
    return stop(false);
  }
  const bool written = parallel ? this->WritePieces(controller) : this->WriteCollected();
  if (written)
  {
    this->UpdateProgress(1.0);
  }
  return stop(written);
}

bool vtkAnimGCWriter::AppendCurrentStep(vtkInformationVector** inputVector)
{
  Internals& in = *this->Internal;
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (controller && controller->GetNumberOfProcesses() > 1)
  {
    vtkErrorMacro("AppendSteps writes from one process; this run has " << controller->GetNumberOfProcesses());
    return false;
  }
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName set.");
    return false;
  }
  if (!in.AppendError.empty())
  {
    vtkErrorMacro(<< in.AppendError);
    return false;
  }
  vtkInformation* inputInfo = inputVector[0]->GetInformationObject(0);
  vtkDataObject* data = vtkDataObject::GetData(inputVector[0]);
  double time = static_cast<double>(in.StepsAppended);
  if (data && data->GetInformation()->Has(vtkDataObject::DATA_TIME_STEP()))
  {
    time = data->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP());
  }
  else if (inputInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
  {
    time = inputInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
  }
  if (in.Frames.Appending() && in.AppendingTo != this->FileName)
  {
    this->FinishAppending(); // a new file: the old one ends
  }
  try
  {
    if (!in.Frames.Appending())
    {
      in.Frames.StartAppending(this->Settings, this->FileName);
      in.AppendingTo = this->FileName;
      in.Dropped.clear();
      in.StepsAppended = 0;
    }
    in.Frames.Add(animgc::bridge::FlattenInput(data, in.Dropped), time, in.Excluded);
    ++in.StepsAppended;
    in.WindowsAppended = in.Frames.WindowsAppended();
  }
  catch (const std::exception& e)
  {
    in.AppendError = "Appending to '" + std::string(this->FileName) + "' stopped at step " +
      std::to_string(in.StepsAppended) + " (t = " + std::to_string(time) + "): " + e.what() + "; the file keeps the " +
      std::to_string(in.Frames.WindowsAppended()) + " windows written before";
    vtkErrorMacro(<< in.AppendError);
    return false;
  }
  return true;
}

void vtkAnimGCWriter::FinishAppending()
{
  Internals& in = *this->Internal;
  const bool collecting = in.Frames.Appending() && in.AppendError.empty();
  in.AppendError.clear();
  if (!collecting)
  {
    in.Frames.Reset();
    return;
  }
  this->WarnAboutLeftOutArrays();
  try
  {
    std::vector<std::vector<std::int64_t>> pointFromFile;
    const animgc::RateOutcome outcome = in.Frames.Compress(this->Settings, {}, pointFromFile);
    in.WindowsAppended = in.Frames.WindowsAppended();
    in.Figures = animgc::FiguresOf(outcome);
    in.Errors = outcome.Errors;
    if (!outcome.Note.empty())
    {
      vtkWarningMacro("Rate control: " << outcome.Note);
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot finish '" << in.AppendingTo << "': " << e.what()
      << "; the file keeps the windows appended before");
  }
  in.Frames.Reset();
}

int vtkAnimGCWriter::GetNumberOfWindowsAppended()
{
  return static_cast<int>(this->Internal->WindowsAppended);
}

bool vtkAnimGCWriter::CheckNoStepLost()
{
  Internals& in = *this->Internal;
  const std::vector<bool>& empty = in.EmptySteps;
  const auto first = std::find(empty.begin(), empty.end(), false);
  const auto last = std::find(empty.rbegin(), empty.rend(), false).base();
  const auto hole = std::find(first, last, true);
  if (hole != last)
  {
    const std::size_t step = static_cast<std::size_t>(hole - empty.begin());
    const std::vector<double>& times = in.Sweep.Times();
    vtkErrorMacro("Cannot compress '" << this->FileName << "': time step " << step << " (t = "
      << (times.empty() ? 0.0 : times[step]) << ") of the input has no points and no cells, twice asked, "
      << "while steps before and after it have; the reader lost it (a file it cannot read?), and AnimGC "
      << "does not write a file without it.");
    return false;
  }
  if (!in.Reread.empty())
  {
    vtkWarningMacro("The input gave time step " << in.Reread.front() << (in.Reread.size() > 1 ? " (and others)" : "")
      << " empty at first and its data when asked again (a file series reader that does not read the same file "
      << "twice, as ParaView 5.11's AVS UCD series reader); '" << this->FileName << "' holds the data.");
  }
  return true;
}

bool vtkAnimGCWriter::WriteCollected()
{
  Internals& in = *this->Internal;
  this->WarnAboutLeftOutArrays();
  try
  {
    std::vector<std::vector<std::int64_t>> pointFromFile;
    const animgc::RateOutcome outcome = in.Frames.Compress(
      this->Settings, [this](double p) { this->UpdateProgress(0.5 + 0.45 * p); }, pointFromFile);
    animgc::WriteFileAtomically(this->FileName, outcome.File.File);
    in.Figures = animgc::FiguresOf(outcome);
    in.Errors = outcome.Errors;
    if (!outcome.Note.empty())
    {
      vtkWarningMacro("Rate control: " << outcome.Note);
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot write '" << this->FileName << "': " << e.what());
    return false;
  }
  return true;
}

bool vtkAnimGCWriter::WritePieces(vtkMultiProcessController* controller)
{
  Internals& in = *this->Internal;
  const bool root = controller->GetLocalProcessId() == 0;
  animgc::bridge::ControllerCommunicator comm(controller);
  try
  {
    const animgc::DistributedEncoding encoded =
      in.Frames.CompressPieces(this->Settings, comm, [this](double p) { this->UpdateProgress(0.5 + 0.45 * p); });
    std::string writeError;
    if (root)
    {
      try
      {
        animgc::WriteFileAtomically(this->FileName, encoded.File.File);
      }
      catch (const std::exception& e)
      {
        writeError = e.what();
      }
    }
    animgc::AgreeOnErrors(comm, writeError);
    in.Figures = animgc::FiguresOf(encoded);
    const double unmeasured = std::numeric_limits<double>::quiet_NaN();
    in.Errors.KGError = in.Errors.KGErrorTemporalMean = unmeasured;
    in.Errors.MaxError = in.Errors.RMS = unmeasured;
    if (root && !encoded.Rate.Note.empty())
    {
      vtkWarningMacro("Rate control: " << encoded.Rate.Note);
    }
  }
  catch (const std::exception& e)
  {
    if (root)
    {
      vtkErrorMacro("Cannot write '" << this->FileName << "' from " << controller->GetNumberOfProcesses()
                                     << " processes: " << e.what());
    }
    return false;
  }
  if (root)
  {
    this->WarnAboutLeftOutArrays();
  }
  if (root && in.Frames.StructureFlattened)
  {
    vtkWarningMacro("A parallel write keeps the blocks of a composite or structured input as one mesh: '"
      << this->FileName << "' reads back as one vtkUnstructuredGrid or vtkPolyData (write from one process to keep the tree)");
  }
  return true;
}

void vtkAnimGCWriter::WarnAboutLeftOutArrays()
{
  const auto listed = [](const std::vector<std::string>& names)
  {
    std::string list;
    for (const std::string& name : std::set<std::string>(names.begin(), names.end()))
    {
      list += (list.empty() ? "" : ", ") + name;
    }
    return list;
  };
  Internals& in = *this->Internal;
  if (!in.Dropped.empty())
  {
    vtkWarningMacro("Arrays whose type differs between blocks of the composite input were left out of '"
      << this->FileName << "': " << listed(in.Dropped));
  }
  if (!in.Frames.Skipped.empty())
  {
    vtkWarningMacro(
      "Arrays of a type AnimGC cannot store were left out of '" << this->FileName << "': " << listed(in.Frames.Skipped));
  }
}

void vtkAnimGCWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  this->Settings->PrintSelf(os, indent.GetNextIndent());
}
