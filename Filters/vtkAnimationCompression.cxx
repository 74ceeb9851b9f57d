#include "vtkAnimationCompression.h"

#include "vtkAnimGCConversion.h"
#include "vtkAnimGCStructure.h"
#include "vtkAnimGCEncoding.h"
#include "vtkAnimGCParallel.h"
#include "vtkAnimGCPipeline.h"
#include "vtkAnimGCCompressionSettings.h"

#include "animgc/Figures.h"
#include "animgc/file/FileReader.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/metrics/ArrayErrors.h"
#include "animgc/metrics/KGError.h"

#include <vtkDoubleArray.h>
#include <vtkCellData.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMultiProcessController.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <algorithm>
#include <optional>

vtkStandardNewMacro(vtkAnimationCompression);

struct vtkAnimationCompression::Internals
{
  animgc::bridge::TemporalCache Cache; // the sweep over the input's steps, the controller
  animgc::bridge::FrameCollector Frames; // serial: the blocks; parallel: this process's piece
  std::unique_ptr<animgc::CompressedFile> Decoded;
  std::vector<std::vector<std::int64_t>> PointFromFile; // per block; empty when it keeps the input's order
  // A parallel run: its points' rows of the decoded file.
  std::optional<animgc::DecodedPiece> PieceDecoded;
  // Of the last file made, kept when the input changes.
  animgc::FileFigures Figures;
  animgc::ErrorSummary Errors;

  void Reset()
  {
    Frames.Reset();
    PieceDecoded.reset();
    Decoded.reset();
    PointFromFile.clear();
  }
};

vtkAnimationCompression::vtkAnimationCompression()
  : Settings(vtkAnimGCCompressionSettings::New())
  , Internal(new Internals)
{
}

vtkAnimationCompression::~vtkAnimationCompression()
{
  this->Settings->Delete();
}

ANIMGC_DEFINE_FIGURE_GETTERS(vtkAnimationCompression)
ANIMGC_DEFINE_ERROR_GETTERS(vtkAnimationCompression)

void vtkAnimationCompression::SetSettings(vtkAnimGCCompressionSettings* settings)
{
  if (settings && settings != this->Settings)
  {
    vtkSetObjectBodyMacro(Settings, vtkAnimGCCompressionSettings, settings);
  }
}

vtkMTimeType vtkAnimationCompression::GetMTime()
{
  return std::max(this->Superclass::GetMTime(), this->Settings->GetMTime());
}

int vtkAnimationCompression::FillInputPortInformation(int, vtkInformation* info)
{
  animgc::bridge::RequireMeshOrComposite(info);
  return 1;
}

int vtkAnimationCompression::RequestDataObject(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  return animgc::bridge::CreateDataSetAndTableOutputs(inputVector, outputVector) ? 1 : 0;
}

int vtkAnimationCompression::ExecuteInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // Called again whenever the input or a property changed: start over.
  this->Internal->Reset();
  this->Internal->Cache.Restart(inputVector);
  return 1;
}

int vtkAnimationCompression::ComputeInputUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  const Internals& in = *this->Internal;
  in.Cache.RequestUpdate(in.Decoded != nullptr, inputVector, outputVector);
  return 1;
}

bool vtkAnimationCompression::CompressCollected()
{
  Internals& in = *this->Internal;
  try
  {
    const animgc::RateOutcome outcome = in.Frames.Compress(
      this->Settings, [this](double p) { this->UpdateProgress(0.4 + 0.5 * p); }, in.PointFromFile);
    if (!outcome.Note.empty())
    {
      vtkWarningMacro("Rate control: " << outcome.Note);
    }
    // The figures were measured on the decoded file (EncodeToTarget).
    in.Decoded = std::make_unique<animgc::CompressedFile>(animgc::CompressedFile::FromBytes(outcome.File.File));
    in.Figures = animgc::FiguresOf(outcome);
    in.Errors = outcome.Errors;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot compress the input: " << e.what());
    in.Reset();
    return false;
  }
  this->UpdateProgress(1.0);
  return true;
}

bool vtkAnimationCompression::CompressPiece()
{
  Internals& in = *this->Internal;
  const bool root = in.Cache.Controller->GetLocalProcessId() == 0;
  animgc::bridge::ControllerCommunicator comm(in.Cache.Controller);
  try
  {
    animgc::SequencePiece kept;
    animgc::DistributedEncoding encoded = in.Frames.CompressPieces(
      this->Settings, comm, [this](double p) { this->UpdateProgress(0.4 + 0.4 * p); }, &kept);
    const animgc::Sequence* local = &kept.Local;
    comm.Broadcast(encoded.File.File);
    in.Decoded = std::make_unique<animgc::CompressedFile>(animgc::CompressedFile::FromBytes(encoded.File.File));
    in.PieceDecoded.emplace(in.Decoded->Blocks.front(), encoded.FileRows);
    // The errors over the points this process stores, added over the processes.
    const animgc::ErrorSummary errors =
      animgc::SummarizeErrors(local->Trajectories, in.PieceDecoded->Trajectories(), encoded.Stored, comm);
    if (root && !encoded.Rate.Note.empty())
    {
      vtkWarningMacro("Rate control: " << encoded.Rate.Note);
    }
    in.Figures = animgc::FiguresOf(encoded);
    in.Errors = errors;
  }
  catch (const std::exception& e)
  {
    if (root)
    {
      vtkErrorMacro("Cannot compress the input from " << in.Cache.Controller->GetNumberOfProcesses()
                                                      << " processes: " << e.what());
    }
    in.Reset();
    return false;
  }
  this->UpdateProgress(1.0);
  return true;
}

int vtkAnimationCompression::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  Internals& in = *this->Internal;
  vtkDataObject* data = vtkDataObject::GetData(inputVector[0]);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPointSet* output = vtkPointSet::GetData(outInfo);
  const std::size_t steps = in.Cache.Sweep.NumberOfSteps();
  auto stop = [&](bool ok)
  {
    in.Cache.Sweep.Stop(request);
    if (!ok)
    {
      in.Reset();
    }
    return ok ? 1 : 0;
  };
  vtkSmartPointer<vtkPointSet> input;
  try
  {
    std::vector<std::string> dropped; // absent from the appended output, where the user sees it
    input = animgc::bridge::FlattenInput(data, dropped, true).Mesh;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot compress the input: " << e.what());
    return stop(false);
  }

  if (!in.Decoded)
  {
    try
    {
      if (in.Cache.Sweep.Index() == 0)
      {
        in.Frames.Start(static_cast<std::int64_t>(steps), this->Settings, in.Cache.Controller != nullptr,
          [this](double share) { this->UpdateProgress(0.9 * share); });
      }
      in.Frames.Add({ input, nullptr }, in.Cache.Sweep.Time(), {});
    }
    catch (const std::exception& e)
    {
      if (!in.Cache.Controller)
      {
        vtkErrorMacro("Cannot compress the input: " << e.what());
        return stop(false);
      }
      // Every process must visit every step; the error is agreed on after.
      in.Frames.KeepError(e.what());
    }
    if (!in.Frames.Streaming())
    {
      this->UpdateProgress(0.4 * (in.Cache.Sweep.Index() + 1) / steps);
    }
    if (in.Cache.Sweep.Advance(request))
    {
      return 1;
    }
    if (!(in.Cache.Controller ? this->CompressPiece() : this->CompressCollected()))
    {
      return stop(false);
    }
    // The input now holds the last step; one more pass fetches the requested one.
    if (in.Cache.Sweep.ContinueForRequestedTime(request, outInfo))
    {
      return 1;
    }
  }

  const std::size_t frame = animgc::bridge::DataTimeIndex(data, in.Cache.Sweep.Times());
  const auto [blockIndex, local] = in.Decoded->Locate(static_cast<std::int64_t>(frame));
  const animgc::CompressedSequence& decoded = in.Decoded->Blocks[blockIndex];
  const std::int64_t expected =
    in.Cache.Controller ? static_cast<std::int64_t>(in.PieceDecoded->NumberOfPoints()) : decoded.Header.NumberOfPoints;
  if (input->GetNumberOfPoints() != expected)
  {
    vtkErrorMacro("The input changed its number of points after compression.");
    return stop(false);
  }

  output->ShallowCopy(input);
  const vtkIdType n = input->GetNumberOfPoints();
  std::vector<double> xyz(static_cast<std::size_t>(3 * n));
  if (n > 0 && in.Cache.Controller)
  {
    in.PieceDecoded->FramePoints(local, xyz.data());
  }
  else if (n > 0)
  {
    decoded.FramePoints(local, xyz.data());
  }
  static const std::vector<std::int64_t> inputOrder;
  const std::vector<std::int64_t>& pointFromFile = in.Cache.Controller ? inputOrder : in.PointFromFile[blockIndex];
  if (!pointFromFile.empty())
  {
    xyz = animgc::ScatterPoints(xyz, pointFromFile); // the file holds the coder's order; the output keeps the input's
  }
  std::vector<double> original(xyz.size());
  for (vtkIdType i = 0; i < n; ++i)
  {
    input->GetPoint(i, &original[3 * static_cast<std::size_t>(i)]);
  }
  using FramePoints = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>;
  const Eigen::MatrixXd distances = animgc::VertexDistances(FramePoints(original.data(), n, 3), FramePoints(xyz.data(), n, 3));
  vtkNew<vtkPoints> points;
  points->SetDataType(input->GetPoints() ? input->GetPoints()->GetDataType() : VTK_FLOAT);
  points->SetNumberOfPoints(n);
  vtkNew<vtkDoubleArray> error;
  error->SetName("ReconstructionError");
  error->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    points->SetPoint(i, &xyz[3 * static_cast<std::size_t>(i)]);
    error->SetValue(i, distances(i, 0));
  }
  output->SetPoints(points);
  output->GetPointData()->AddArray(error);
  if (!in.Cache.Controller)
  {
    this->AddDecodedArrays(decoded, local, pointFromFile, input, output);
  }

  vtkNew<vtkFieldData> field;
  field->ShallowCopy(input->GetFieldData());
  auto addValue = [&](const char* name, double value)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->InsertNextValue(value);
    field->AddArray(a);
  };
  addValue("BitsPerVertexFrame", this->GetBitsPerVertexFrame());
  addValue("GeometryBitsPerVertexFrame", this->GetGeometryBitsPerVertexFrame());
  addValue("CompressedBytes", static_cast<double>(this->GetCompressedBytes()));
  addValue("CompressionRatio", this->GetCompressionRatio());
  addValue("KGError", this->GetKGError());
  addValue("KGErrorTemporalMean", this->GetKGErrorTemporalMean());
  addValue("MaxError", this->GetMaxError());
  addValue("RMSError", this->GetRMSError());
  addValue("NumberOfComponents", this->GetNumberOfComponentsUsed());
  addValue("SelectedEnergyThreshold", this->GetSelectedEnergyThreshold());
  addValue("SelectedQuantizationBits", this->GetSelectedQuantizationBits());
  addValue("CorrectedVertices", static_cast<double>(this->GetCorrectedVertices()));
  addValue("TargetMet", this->GetTargetMet());
  output->SetFieldData(field);
  return stop(true);
}

void vtkAnimationCompression::AddDecodedArrays(const animgc::CompressedSequence& decoded, std::int64_t frame,
  const std::vector<std::int64_t>& pointFromFile, vtkPointSet* input, vtkPointSet* output)
{
  for (std::size_t a = 0; a < decoded.Arrays.size(); ++a)
  {
    if (!decoded.Bounded[a])
    {
      continue; // stored exactly: the input's array is the decoded one
    }
    const animgc::ArrayInfo& info = decoded.Arrays[a].Info;
    const bool perPoint = info.Where == animgc::Association::Point;
    vtkDataSetAttributes* attributes =
      perPoint ? static_cast<vtkDataSetAttributes*>(output->GetPointData()) : output->GetCellData();
    vtkDataSetAttributes* originals =
      perPoint ? static_cast<vtkDataSetAttributes*>(input->GetPointData()) : input->GetCellData();
    if (!pointFromFile.empty() && !perPoint)
    {
      // The file's cells are in the coder's order, which the filter does not keep.
      vtkWarningMacro("Cell array '" << info.Name << "' shows its input values: with PreservePointOrder off the "
                                     << "file's cells are in the coder's order.");
      continue;
    }
    animgc::ArrayValues values = decoded.ArrayAt(a, frame);
    if (perPoint && !pointFromFile.empty())
    {
      values = animgc::ScatterTuples(info.Components, info.Type, values, pointFromFile);
    }
    vtkDataArray* original = originals->GetArray(info.Name.c_str());
    if (!original || original->GetDataType() != animgc::bridge::ToVTKType(info.Type))
    {
      continue;
    }
    vtkSmartPointer<vtkAbstractArray> restored = animgc::bridge::ToVTKArray(info, values);
    const std::vector<double> errors =
      animgc::TupleErrors(info, animgc::bridge::ValuesOf(info, original), values);
    vtkNew<vtkDoubleArray> error;
    error->SetName((info.Name + "Error").c_str());
    error->SetNumberOfTuples(static_cast<vtkIdType>(errors.size()));
    std::copy(errors.begin(), errors.end(), error->GetPointer(0));
    attributes->AddArray(restored); // replaces the input's array of that name, keeping its attribute role
    attributes->AddArray(error);
  }
}

void vtkAnimationCompression::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  this->Settings->PrintSelf(os, indent.GetNextIndent());
}
