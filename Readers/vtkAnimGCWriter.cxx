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
  std::optional<animgc::BlockSequenceBuilder> Builder;
  // A parallel run: this process's piece, and the first error it met (kept
  // until all processes have visited every step, then agreed on).
  std::optional<animgc::bridge::PieceCollector> Piece;
  std::string PieceError;
  std::vector<std::string> Skipped;
  std::vector<std::string> Dropped; // arrays not on every block of a composite input
  animgc::FileFigures Figures;      // of the last file written
  animgc::ErrorSummary Errors;      // of the last file written against its input
};

vtkAnimGCWriter::vtkAnimGCWriter()
  : Settings(vtkAnimGCCompressionSettings::New())
  , Internal(new Internals)
{
}

vtkAnimGCWriter::~vtkAnimGCWriter()
{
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
  this->Internal->Sweep.Reset(animgc::bridge::InputTimeSteps(inputVector[0]->GetInformationObject(0)));
  this->Internal->Builder.reset();
  return 1;
}

int vtkAnimGCWriter::RequestUpdateExtent(vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  vtkInformation* inputInfo = inputVector[0]->GetInformationObject(0);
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
  Internals& in = *this->Internal;
  auto stop = [&](bool ok)
  {
    this->SetErrorCode(ok ? vtkErrorCode::NoError : vtkErrorCode::UserError);
    in.Sweep.Stop(request);
    in.Builder.reset();
    in.Piece.reset();
    return ok ? 1 : 0;
  };
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName set.");
    return stop(false);
  }
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (controller && controller->GetNumberOfProcesses() > 1)
  {
    return this->WritePiece(request, inputVector, controller) ? 1 : stop(false);
  }
  const std::size_t steps = in.Sweep.NumberOfSteps();
  try
  {
    if (in.Sweep.Index() == 0)
    {
      // Float32 points held as float32 when the method reads them so.
      in.Builder.emplace(static_cast<std::int64_t>(steps),
        animgc::ReadsSinglePrecision(animgc::bridge::OptionsOf(this->Settings).Codec));
      in.Skipped.clear();
      in.Dropped.clear();
    }
    const vtkSmartPointer<vtkPointSet> input =
      animgc::bridge::FlattenInput(vtkDataObject::GetData(inputVector[0]), in.Dropped);
    animgc::bridge::AddFrame(*in.Builder, input, in.Sweep.Time(), in.Excluded, in.Skipped);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot compress '" << this->FileName << "': " << e.what());
    return stop(false);
  }
  this->UpdateProgress(0.5 * (in.Sweep.Index() + 1) / steps);
  if (in.Sweep.Advance(request))
  {
    return 1;
  }

  this->WarnAboutLeftOutArrays();
  try
  {
    std::vector<animgc::Sequence> blocks = in.Builder->Finish();
    std::vector<std::vector<std::int64_t>> pointFromFile;
    const animgc::RateOutcome outcome = animgc::bridge::Compress(
      blocks, this->Settings, [this](double p) { this->UpdateProgress(0.5 + 0.45 * p); }, pointFromFile);
    animgc::WriteFileAtomically(this->FileName, outcome.File.File);
    this->Internal->Figures = animgc::FiguresOf(outcome);
    this->Internal->Errors = outcome.Errors;
    if (!outcome.Note.empty())
    {
      vtkWarningMacro("Rate control: " << outcome.Note);
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot write '" << this->FileName << "': " << e.what());
    return stop(false);
  }
  this->UpdateProgress(1.0);
  return stop(true);
}

bool vtkAnimGCWriter::WritePiece(
  vtkInformation* request, vtkInformationVector** inputVector, vtkMultiProcessController* controller)
{
  Internals& in = *this->Internal;
  const std::size_t steps = in.Sweep.NumberOfSteps();
  if (in.Sweep.Index() == 0)
  {
    in.Piece.emplace(static_cast<std::int64_t>(steps));
    in.PieceError.clear();
    in.Skipped.clear();
    in.Dropped.clear();
  }
  // Errors wait for the end of the sweep: every process must visit every
  // step, or the others would wait for it in a collective operation.
  if (in.PieceError.empty())
  {
    try
    {
      const vtkSmartPointer<vtkPointSet> input =
        animgc::bridge::FlattenInput(vtkDataObject::GetData(inputVector[0]), in.Dropped);
      in.Piece->AddFrame(input, in.Sweep.Time(), in.Excluded, in.Skipped);
    }
    catch (const std::exception& e)
    {
      in.PieceError = e.what();
    }
  }
  this->UpdateProgress(0.5 * (in.Sweep.Index() + 1) / steps);
  if (in.Sweep.Advance(request))
  {
    return true;
  }

  const bool root = controller->GetLocalProcessId() == 0;
  animgc::bridge::ControllerCommunicator comm(controller);
  try
  {
    const animgc::DistributedEncoding encoded = animgc::bridge::CompressPieces(*in.Piece, in.PieceError,
      this->Settings, comm, [this](double p) { this->UpdateProgress(0.5 + 0.45 * p); });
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
    this->Internal->Figures = animgc::FiguresOf(encoded);
    const double unmeasured = std::numeric_limits<double>::quiet_NaN();
    this->Internal->Errors.KGError = this->Internal->Errors.KGErrorTemporalMean = unmeasured;
    this->Internal->Errors.MaxError = this->Internal->Errors.RMS = unmeasured;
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
  this->UpdateProgress(1.0);
  this->SetErrorCode(vtkErrorCode::NoError);
  in.Sweep.Stop(request);
  in.Piece.reset();
  return true;
}

void vtkAnimGCWriter::WarnAboutLeftOutArrays()
{
  Internals& in = *this->Internal;
  if (!in.Dropped.empty())
  {
    const std::set<std::string> unique(in.Dropped.begin(), in.Dropped.end());
    std::string names;
    for (const std::string& name : unique)
    {
      names += (names.empty() ? "" : ", ") + name;
    }
    vtkWarningMacro("Arrays not present on every block of the composite input were left out of '" << this->FileName
                                                                                                 << "': " << names);
  }
  if (!in.Skipped.empty())
  {
    const std::set<std::string> unique(in.Skipped.begin(), in.Skipped.end());
    std::string names;
    for (const std::string& name : unique)
    {
      names += (names.empty() ? "" : ", ") + name;
    }
    vtkWarningMacro("Arrays of a type AnimGC cannot store were left out of '" << this->FileName << "': " << names);
  }
}

void vtkAnimGCWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  this->Settings->PrintSelf(os, indent.GetNextIndent());
}
