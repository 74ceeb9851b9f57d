// VTK-level tests of the reader, the writer and the compression filter,
// fed by a small temporal source defined here.
#include "Check.h"

#include "vtkAnimGCCompressionSettings.h"
#include "vtkAnimGCConversion.h"
#include "vtkAnimGCReader.h"
#include "vtkAnimGCSeriesReader.h"
#include "vtkAnimGCWriter.h"
#include "vtkAnimationCompression.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellTypes.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkInformation.h>
#include <vtkMath.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkDataObjectAlgorithm.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace
{

/// Records the text of error events of the objects it watches.
class ErrorRecorder : public vtkCommand
{
public:
  static ErrorRecorder* New() { return new ErrorRecorder; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    Text += static_cast<const char*>(data);
    Text += "\n";
  }
  std::string Text;
};
}

/// A temporal source: a waving grid of nx x ny points over Frames steps at
/// t = 0.5 f, with a per-frame point array and a constant cell array. As
/// an unstructured grid it carries tetrahedra, hexahedra, triangles and
/// lines. It can be told to change its size or emit a NaN at one step.
class vtkWavingGridSource : public vtkDataObjectAlgorithm
{
public:
  static vtkWavingGridSource* New();
  vtkTypeMacro(vtkWavingGridSource, vtkDataObjectAlgorithm);
  int Frames = 8;
  int ChangeSizeAtStep = -1;
  int NanAtStep = -1;
  bool AsPolyData = true;
  // As ParaView 5.11's AVS UCD series reader: executed again on the step it
  // gave last, without new information, it gives an empty output.
  bool EmptyWhenRepeated = false;
  int EmptyAtStep = -1;
  int LastStep = -1;
  int EmptyOutputs = 0;

protected:
  vtkWavingGridSource() { this->SetNumberOfInputPorts(0); }
  int FillOutputPortInformation(int, vtkInformation* info) override
  {
    info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkPointSet");
    return 1;
  }
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    vtkSmartPointer<vtkDataObject> o;
    if (this->AsPolyData)
    {
      o = vtkSmartPointer<vtkPolyData>::New();
    }
    else
    {
      o = vtkSmartPointer<vtkUnstructuredGrid>::New();
    }
    out->GetInformationObject(0)->Set(vtkDataObject::DATA_OBJECT(), o);
    return 1;
  }
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    this->LastStep = -1;
    std::vector<double> times;
    for (int f = 0; f < this->Frames; ++f)
    {
      times.push_back(0.5 * f);
    }
    vtkInformation* info = out->GetInformationObject(0);
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), times.data(), this->Frames);
    const double range[2] = { times.front(), times.back() };
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
    return 1;
  }
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    vtkInformation* info = out->GetInformationObject(0);
    const double t = info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
      ? info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
      : 0.0;
    const int step = static_cast<int>(std::lround(t / 0.5));
    const bool repeated = step == this->LastStep;
    this->LastStep = step;
    if ((this->EmptyWhenRepeated && repeated) || step == this->EmptyAtStep)
    {
      vtkDataObject::GetData(info)->Initialize();
      vtkDataObject::GetData(info)->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), t);
      ++this->EmptyOutputs;
      return 1;
    }
    const int nx = step >= this->ChangeSizeAtStep && this->ChangeSizeAtStep >= 0 ? 9 : 8;
    const int ny = 6;
    vtkNew<vtkPoints> points;
    vtkNew<vtkFloatArray> height;
    height->SetName("Height");
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i)
      {
        const double x = i / 7.0, y = j / 5.0;
        const double z = 0.3 * std::sin(4.0 * x + t) * std::cos(3.0 * y - 0.5 * t);
        points->InsertNextPoint(x, y, step == this->NanAtStep && i == 2 && j == 1 ? std::nan("") : z);
        height->InsertNextValue(static_cast<float>(z));
      }
    }
    vtkNew<vtkCellArray> cells;
    std::vector<unsigned char> types;
    for (int j = 0; j + 1 < ny; ++j)
    {
      for (int i = 0; i + 1 < nx; ++i)
      {
        const vtkIdType a = j * nx + i, b = a + 1, c = a + nx, d = c + 1;
        if (!this->AsPolyData && (i + j) % 3 == 0)
        {
          const vtkIdType tet[4] = { a, b, c, d };
          cells->InsertNextCell(4, tet);
          types.push_back(VTK_TETRA);
        }
        else if (!this->AsPolyData && (i + j) % 3 == 1)
        {
          const vtkIdType hex[8] = { a, b, d, c, a, b, d, c };
          cells->InsertNextCell(8, hex);
          types.push_back(VTK_HEXAHEDRON);
        }
        else
        {
          const vtkIdType t1[3] = { a, b, d };
          const vtkIdType t2[3] = { a, d, c };
          cells->InsertNextCell(3, t1);
          cells->InsertNextCell(3, t2);
          types.push_back(VTK_TRIANGLE);
          types.push_back(VTK_TRIANGLE);
        }
      }
    }
    vtkNew<vtkIntArray> label;
    label->SetName("Label");
    for (vtkIdType c = 0; c < cells->GetNumberOfCells(); ++c)
    {
      label->InsertNextValue(static_cast<int>(c % 5));
    }
    vtkDataObject* output = info->Get(vtkDataObject::DATA_OBJECT());
    if (auto* poly = vtkPolyData::SafeDownCast(output))
    {
      poly->SetPoints(points);
      poly->SetPolys(cells);
      poly->GetPointData()->SetScalars(height);
      poly->GetCellData()->AddArray(label);
    }
    else
    {
      auto* grid = vtkUnstructuredGrid::SafeDownCast(output);
      vtkNew<vtkUnsignedCharArray> typeArray;
      for (unsigned char type : types)
      {
        typeArray->InsertNextValue(type);
      }
      grid->SetPoints(points);
      grid->SetCells(typeArray, cells);
      grid->GetPointData()->SetScalars(height);
      grid->GetCellData()->AddArray(label);
    }
    output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), t);
    return 1;
  }
};
vtkStandardNewMacro(vtkWavingGridSource);

namespace
{
std::vector<double> TimeSteps(vtkAlgorithm* algorithm)
{
  algorithm->UpdateInformation();
  vtkInformation* info = algorithm->GetOutputInformation(0);
  std::vector<double> times;
  if (info->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()))
  {
    const double* t = info->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    times.assign(t, t + info->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
  }
  return times;
}

vtkSmartPointer<vtkPointSet> OutputAt(vtkAlgorithm* algorithm, double time)
{
  algorithm->UpdateTimeStep(time);
  vtkSmartPointer<vtkPointSet> copy;
  copy.TakeReference(vtkPointSet::SafeDownCast(algorithm->GetOutputDataObject(0))->NewInstance());
  copy->ShallowCopy(algorithm->GetOutputDataObject(0));
  return copy;
}

std::vector<vtkIdType> Connectivity(vtkPointSet* data)
{
  std::vector<vtkIdType> ids;
  vtkNew<vtkIdList> cell;
  for (vtkIdType c = 0; c < data->GetNumberOfCells(); ++c)
  {
    ids.push_back(data->GetCellType(c));
    data->GetCellPoints(c, cell);
    for (vtkIdType k = 0; k < cell->GetNumberOfIds(); ++k)
    {
      ids.push_back(cell->GetId(k));
    }
    ids.push_back(-1);
  }
  return ids;
}

bool SameValues(vtkDataArray* a, vtkDataArray* b)
{
  if (!a || !b || a->GetDataType() != b->GetDataType() || a->GetNumberOfValues() != b->GetNumberOfValues() ||
    a->GetNumberOfComponents() != b->GetNumberOfComponents())
  {
    return false;
  }
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
    {
      if (a->GetComponent(i, c) != b->GetComponent(i, c))
      {
        return false;
      }
    }
  }
  return true;
}

/// The largest |a - b| over all values of two arrays of the same layout (infinity otherwise).
double LargestDifference(vtkDataArray* a, vtkDataArray* b)
{
  if (!a || !b || a->GetDataType() != b->GetDataType() || a->GetNumberOfValues() != b->GetNumberOfValues() ||
    a->GetNumberOfComponents() != b->GetNumberOfComponents())
  {
    return std::numeric_limits<double>::infinity();
  }
  double largest = 0.0;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
    {
      largest = std::max(largest, std::abs(a->GetComponent(i, c) - b->GetComponent(i, c)));
    }
  }
  return largest;
}

double MaxPointDistance(vtkPointSet* a, vtkPointSet* b)
{
  double worst = 0.0;
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
  {
    double p[3], q[3];
    a->GetPoint(i, p);
    b->GetPoint(i, q);
    worst = std::max(worst, std::sqrt(vtkMath::Distance2BetweenPoints(p, q)));
  }
  return worst;
}

bool WriteWith(vtkAlgorithm* source, const std::string& file, ErrorRecorder* errors, int bits = 12,
  int method = vtkAnimGCCompressionSettings::SCPCA)
{
  vtkNew<vtkAnimGCWriter> writer;
  writer->GetSettings()->SetMethod(method);
  writer->SetInputConnection(source->GetOutputPort());
  writer->SetFileName(file.c_str());
  writer->GetSettings()->SetQuantizationBits(bits);
  writer->GetSettings()->SetEnergyThreshold(99.99);
  if (errors)
  {
    writer->AddObserver(vtkCommand::ErrorEvent, errors);
  }
  return writer->Write() == 1;
}

/// Writes the source to a file with each method and checks the reader's playback of it.
void RoundTrip(vtkWavingGridSource* source, const std::string& dir, double tolerance = 1e-2)
{
  for (int method : { vtkAnimGCCompressionSettings::PCA, vtkAnimGCCompressionSettings::CPCA,
         vtkAnimGCCompressionSettings::SCPCA })
  {
  const std::string file = dir + "/out" + std::to_string(method) + ".agc";
  CHECK(WriteWith(source, file, nullptr, 12, method), "write failed");
  vtkNew<vtkAnimGCReader> reader;
  reader->SetFileName(file.c_str());
  const std::vector<double> times = TimeSteps(reader);
  CHECK(times == TimeSteps(source), "time steps differ");
  CHECK(reader->GetNumberOfTimeSteps() == source->Frames, "frame count");
  CHECK(reader->GetFileSize() == std::filesystem::file_size(file), "file size");
  // Height, a per-frame float array, is coded under the default bound: 1e-4
  // of its range over the sequence.
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
  for (double t : times)
  {
    double range[2];
    OutputAt(source, t)->GetPointData()->GetArray("Height")->GetRange(range, 0);
    lowest = std::min(lowest, range[0]);
    highest = std::max(highest, range[1]);
  }
  const double heightBound = 1e-4 * (highest - lowest);
  for (double t : times)
  {
    vtkSmartPointer<vtkPointSet> original = OutputAt(source, t);
    vtkSmartPointer<vtkPointSet> decoded = OutputAt(reader, t);
    CHECK(std::string(decoded->GetClassName()) == original->GetClassName(), "data type");
    CHECK(decoded->GetNumberOfPoints() == original->GetNumberOfPoints(), "points at " << t);
    CHECK(Connectivity(decoded) == Connectivity(original), "connectivity at " << t);
    CHECK(LargestDifference(decoded->GetPointData()->GetArray("Height"), original->GetPointData()->GetArray("Height")) <=
        heightBound,
      "Height at " << t);
    CHECK(decoded->GetPointData()->GetScalars() == decoded->GetPointData()->GetArray("Height"),
      "active scalars kept");
    CHECK(SameValues(decoded->GetCellData()->GetArray("Label"), original->GetCellData()->GetArray("Label")),
      "Label at " << t);
    CHECK(decoded->GetPoints()->GetDataType() == original->GetPoints()->GetDataType(), "point type");
    // 99.99 % energy and 12-bit levels on a unit-size grid: errors under a percent.
    CHECK(MaxPointDistance(decoded, original) < tolerance,
      "geometry error " << MaxPointDistance(decoded, original) << " with method " << method);
  }
  }
}
}

int main(int argc, char* argv[])
{
  if (argc < 3)
  {
    std::cerr << "usage: TestAnimGCPipeline CASE WORKDIR\n";
    return EXIT_FAILURE;
  }
  const std::string test = argv[1];
  const std::string dir = argv[2];
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  vtkNew<vtkWavingGridSource> source;

  if (test == "WriterReaderRoundTrip")
  {
    RoundTrip(source, dir);
  }
  else if (test == "UnstructuredGridRoundTrip")
  {
    source->AsPolyData = false;
    RoundTrip(source, dir);
  }
  else if (test == "EmptyStepIsAskedAgain")
  {
    // The source gave step 0 once; asked for it again (another piece count)
    // it is empty. The writer's sweep, asking for step 0 once more, must
    // visit another step and come back, and write all of step 0.
    source->EmptyWhenRepeated = true;
    source->UpdateTimeStep(0.0);
    source->UpdateTimeStep(0.0, 0, 2, 0);
    CHECK(source->EmptyOutputs == 1, "the source repeats its bug");
    const std::string file = dir + "/out.agc";
    CHECK(WriteWith(source, file, nullptr), "write failed");
    CHECK(source->EmptyOutputs == 2, "the writer met the empty step: " << source->EmptyOutputs);
    vtkNew<vtkAnimGCReader> reader;
    reader->SetFileName(file.c_str());
    CHECK(reader->GetNumberOfTimeSteps() == source->Frames, "frame count");
    source->EmptyWhenRepeated = false;
    for (double t : TimeSteps(source))
    {
      CHECK(OutputAt(reader, t)->GetNumberOfPoints() == OutputAt(source, t)->GetNumberOfPoints(), "points at " << t);
    }
  }
  else if (test == "LostStepIsAnError")
  {
    // An empty step between steps with points, however often asked: no file.
    source->EmptyAtStep = 3;
    vtkNew<ErrorRecorder> errors;
    const std::string file = dir + "/out.agc";
    CHECK(!WriteWith(source, file, errors), "a file without step 3 was written");
    CHECK(!std::filesystem::exists(file), "the file exists");
    CHECK(errors->Text.find("time step 3 (t = 1.5) of the input has no points and no cells") != std::string::npos,
      errors->Text);
    // Empty at the start (a run that begins without a mesh) is a frame of its own.
    source->EmptyAtStep = 0;
    CHECK(WriteWith(source, file, nullptr), "an empty first step is refused");
  }
  else if (test == "SeriesReaderReadsAhead")
  {
    // The source's frames as .vtp files, read back by the series reader on
    // three threads: each step the source's, each file read once by a
    // writer's forward sweep. (Python.test_cli: the same bytes as ParaView's PVD reader.)
    vtkNew<vtkAnimGCSeriesReader> series;
    series->SetThreads(3);
    const std::vector<double> times = TimeSteps(source);
    for (std::size_t k = 0; k < times.size(); ++k)
    {
      const std::string frame = dir + "/frame_" + std::to_string(k) + ".vtp";
      vtkNew<vtkXMLPolyDataWriter> xml;
      xml->SetInputData(OutputAt(source, times[k]));
      xml->SetFileName(frame.c_str());
      xml->SetDataModeToBinary();
      CHECK(xml->Write() == 1, "cannot write " << frame);
      series->AddFileName(frame.c_str());
      series->AddTimeValue(times[k]);
    }
    CHECK(TimeSteps(series) == times, "time steps");
    const std::string fromSeries = dir + "/series.agc";
    CHECK(WriteWith(series, fromSeries, nullptr), "write failed");
    CHECK(series->GetNumberOfFilesRead() == static_cast<vtkIdType>(times.size()),
      "files read: " << series->GetNumberOfFilesRead());
    vtkNew<vtkAnimGCReader> decoded;
    decoded->SetFileName(fromSeries.c_str());
    CHECK(decoded->GetNumberOfTimeSteps() == source->Frames, "frames of the series' file");
    for (std::size_t k : { std::size_t(5), std::size_t(0), std::size_t(7) })
    {
      vtkSmartPointer<vtkPointSet> read = OutputAt(series, times[k]);
      CHECK(MaxPointDistance(read, OutputAt(source, times[k])) == 0.0, "points at step " << k);
      CHECK(SameValues(read->GetPointData()->GetArray("Height"), OutputAt(source, times[k])->GetPointData()->GetArray("Height")),
        "Height at step " << k);
    }
    // A file that is not one: an error that names it, no crash.
    {
      std::ofstream(dir + "/frame_3.vtp") << "not xml";
    }
    vtkNew<vtkAnimGCSeriesReader> broken;
    for (std::size_t k = 0; k < times.size(); ++k)
    {
      broken->AddFileName((dir + "/frame_" + std::to_string(k) + ".vtp").c_str());
    }
    vtkNew<ErrorRecorder> errors;
    broken->AddObserver(vtkCommand::ErrorEvent, errors);
    broken->UpdateTimeStep(3.0);
    CHECK(errors->Text.find("Cannot read '" + dir + "/frame_3.vtp'") != std::string::npos, errors->Text);
  }
  else if (test == "SingleStep")
  {
    source->Frames = 1;
    RoundTrip(source, dir);
  }
  else if (test == "FilterMatchesFile")
  {
    // Same settings, same input: the filter's reconstruction is the file's.
    const std::string file = dir + "/out.agc";
    CHECK(WriteWith(source, file, nullptr, 10, vtkAnimGCCompressionSettings::PCA), "write failed");
    vtkNew<vtkAnimGCReader> reader;
    reader->SetFileName(file.c_str());
    vtkNew<vtkAnimationCompression> filter;
    filter->SetInputConnection(source->GetOutputPort());
    filter->GetSettings()->SetQuantizationBits(10);
    filter->GetSettings()->SetMethod(vtkAnimGCCompressionSettings::PCA);
    filter->GetSettings()->SetEnergyThreshold(99.99);
    const std::vector<double> times = TimeSteps(filter);
    CHECK(times == TimeSteps(source), "the filter keeps the time steps");
    // Ask for a middle step first: the cache fill must still answer it.
    for (std::size_t k : { std::size_t(3), std::size_t(0), times.size() - 1, std::size_t(5) })
    {
      const double t = times[k];
      vtkSmartPointer<vtkPointSet> out = OutputAt(filter, t);
      vtkSmartPointer<vtkPointSet> fromFile = OutputAt(reader, t);
      vtkSmartPointer<vtkPointSet> original = OutputAt(source, t);
      CHECK(MaxPointDistance(out, fromFile) == 0.0, "filter and file differ at " << t);
      vtkDataArray* error = out->GetPointData()->GetArray("ReconstructionError");
      CHECK(error != nullptr, "ReconstructionError missing");
      double worst = 0.0;
      for (vtkIdType i = 0; error && i < out->GetNumberOfPoints(); ++i)
      {
        double p[3], q[3];
        out->GetPoint(i, p);
        original->GetPoint(i, q);
        worst = std::max(worst, std::abs(error->GetTuple1(i) - std::sqrt(vtkMath::Distance2BetweenPoints(p, q))));
      }
      CHECK(worst < 1e-6, "ReconstructionError is not the distance to the original at " << t);
      // A bounded array shows its decoded values, the file's, and its error.
      vtkDataArray* height = out->GetPointData()->GetArray("Height");
      CHECK(SameValues(height, fromFile->GetPointData()->GetArray("Height")), "Height is the file's at " << t);
      CHECK(out->GetPointData()->GetScalars() == height, "Height stays the active scalars");
      vtkDataArray* heightError = out->GetPointData()->GetArray("HeightError");
      CHECK(heightError != nullptr, "HeightError missing");
      double worstHeight = 0.0;
      for (vtkIdType i = 0; heightError && i < out->GetNumberOfPoints(); ++i)
      {
        const double e = std::abs(height->GetTuple1(i) - original->GetPointData()->GetArray("Height")->GetTuple1(i));
        worstHeight = std::max(worstHeight, std::abs(heightError->GetTuple1(i) - e));
      }
      CHECK(worstHeight == 0.0, "HeightError is |decoded - original| at " << t);
      CHECK(SameValues(out->GetCellData()->GetArray("Label"), original->GetCellData()->GetArray("Label")),
        "exact arrays pass through");
      vtkDataArray* bytes = out->GetFieldData()->GetArray("CompressedBytes");
      CHECK(bytes && bytes->GetTuple1(0) == static_cast<double>(std::filesystem::file_size(file)),
        "CompressedBytes equals the file size");
      vtkDataArray* bpvf = out->GetFieldData()->GetArray("BitsPerVertexFrame");
      CHECK(bpvf && std::abs(bpvf->GetTuple1(0) - reader->GetBitsPerVertexFrame()) < 1e-12, "bpvf");
    }
    CHECK(filter->GetMaxError() > 0.0 && filter->GetKGError() > 0.0, "errors measured");
  }
  else if (test == "ChangingTopologyMakesBlocks")
  {
    // Steps 0-2 a 8 x 6 grid, 3-7 a 9 x 6 grid: two isomorphic blocks.
    source->ChangeSizeAtStep = 3;
    // A 3-frame block has two components; 99.99 % energy may keep one.
    RoundTrip(source, dir, 3e-2);
    vtkNew<vtkAnimGCReader> reader;
    reader->SetFileName((dir + "/out3.agc").c_str());
    reader->UpdateInformation();
    CHECK(reader->GetNumberOfBlocks() == 2, "blocks: " << reader->GetNumberOfBlocks());
    vtkNew<vtkAnimationCompression> filter;
    filter->GetSettings()->SetEnergyThreshold(99.99);
    filter->SetInputConnection(source->GetOutputPort());
    for (double t : { 0.5, 2.5 })
    {
      filter->UpdateTimeStep(t);
      vtkPointSet* out = vtkPointSet::SafeDownCast(filter->GetOutputDataObject(0));
      CHECK(out->GetNumberOfPoints() == (t < 1.5 ? 48 : 54), "filter points at " << t);
      CHECK(MaxPointDistance(out, OutputAt(source, t)) < 3e-2, "filter geometry at " << t);
    }
  }
  else if (test == "SameCellsAgreesWithConversion")
  {
    // SameCells(data, cells) must say what ToTopology(data) == cells says.
    using animgc::bridge::SameCells;
    using animgc::bridge::ToTopology;
    int compared = 0;
    const auto agree = [&](vtkPointSet* data, vtkPointSet* other, bool expected, const char* what)
    {
      const animgc::Topology cells = ToTopology(other);
      CHECK((ToTopology(data) == cells) == expected, what << ": the conversion's own answer");
      CHECK(SameCells(data, cells) == expected, what);
      ++compared;
    };
    for (bool poly : { true, false })
    {
      source->AsPolyData = poly;
      source->Modified();
      vtkSmartPointer<vtkPointSet> frame = OutputAt(source, 0.0);
      vtkSmartPointer<vtkPointSet> later = OutputAt(source, 2.5);
      agree(later, frame, true, "fresh arrays, same cells");
      vtkCellArray* cells = poly ? vtkPolyData::SafeDownCast(later)->GetPolys()
                                 : vtkUnstructuredGrid::SafeDownCast(later)->GetCells();
      // The same ids stored in the other integer width.
      vtkNew<vtkTypeInt32Array> narrowOffsets, narrowIds;
      narrowOffsets->DeepCopy(cells->GetOffsetsArray());
      narrowIds->DeepCopy(cells->GetConnectivityArray());
      vtkNew<vtkCellArray> narrow;
      narrow->SetData(narrowOffsets, narrowIds);
      vtkSmartPointer<vtkPointSet> copy;
      copy.TakeReference(later->NewInstance());
      copy->DeepCopy(later);
      if (poly)
      {
        vtkPolyData::SafeDownCast(copy)->SetPolys(narrow);
      }
      else
      {
        vtkUnstructuredGrid::SafeDownCast(copy)->SetCells(
          vtkUnstructuredGrid::SafeDownCast(later)->GetCellTypesArray(), narrow);
      }
      agree(copy, frame, true, "32-bit ids");
      narrowIds->SetValue(4, narrowIds->GetValue(4) == 0 ? 1 : 0);
      narrowIds->Modified();
      agree(copy, frame, false, "one id changed");
      copy->DeepCopy(later);
      if (poly)
      {
        vtkIdType triangle[3] = { 0, 1, 2 };
        vtkPolyData::SafeDownCast(copy)->GetPolys()->InsertNextCell(3, triangle);
        agree(copy, frame, false, "one cell more");
        copy->DeepCopy(later);
        vtkNew<vtkCellArray> vertex;
        vtkIdType first = 0;
        vertex->InsertNextCell(1, &first);
        vtkPolyData::SafeDownCast(copy)->SetVerts(vertex);
        agree(copy, frame, false, "a vertex cell more");
      }
      else
      {
        vtkUnsignedCharArray* types = vtkUnstructuredGrid::SafeDownCast(copy)->GetCellTypesArray();
        types->SetValue(0, types->GetValue(0) == VTK_TETRA ? VTK_QUAD : VTK_TETRA);
        agree(copy, frame, false, "one cell type changed");
      }
    }
    source->AsPolyData = true;
    source->Modified();
    vtkSmartPointer<vtkPointSet> poly = OutputAt(source, 0.0);
    source->AsPolyData = false;
    source->Modified();
    agree(OutputAt(source, 0.0), poly, false, "a grid against a polydata");
    CHECK(compared == 10, compared << " comparisons");
  }
  else if (test == "NonFiniteIsAnError")
  {
    source->NanAtStep = 3;
    vtkNew<ErrorRecorder> errors;
    const std::string file = dir + "/bad.agc";
    CHECK(!WriteWith(source, file, errors), "the write must fail");
    CHECK(!std::filesystem::exists(file), "no file may be left behind");
    CHECK(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()) == 0,
      "no temporary file may be left behind");
    const std::string expected = "non-finite coordinate at time step 3";
    CHECK(errors->Text.find(expected) != std::string::npos, "error names the step: " << errors->Text);
    // The filter reports the same and produces no output.
    vtkNew<vtkAnimationCompression> filter;
    vtkNew<ErrorRecorder> filterErrors;
    filter->AddObserver(vtkCommand::ErrorEvent, filterErrors);
    filter->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, filterErrors);
    filter->SetInputConnection(source->GetOutputPort());
    filter->UpdateTimeStep(0.0);
    CHECK(filterErrors->Text.find(expected) != std::string::npos, "filter error: " << filterErrors->Text);
  }
  else if (test == "CorruptFilesAreErrors")
  {
    const std::string file = dir + "/good.agc";
    CHECK(WriteWith(source, file, nullptr), "write failed");
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string bad = dir + "/bad.agc";
    int reported = 0, cases = 0;
    for (std::size_t cut = 0; cut < bytes.size(); cut += std::max<std::size_t>(1, bytes.size() / 150))
    {
      for (int flip = 0; flip < 2; ++flip)
      {
        std::string corrupt = flip ? bytes : bytes.substr(0, cut);
        if (flip)
        {
          corrupt[cut] = static_cast<char>(corrupt[cut] ^ 0x5A);
        }
        std::ofstream(bad, std::ios::binary) << corrupt;
        vtkNew<vtkAnimGCReader> reader;
        vtkNew<ErrorRecorder> errors;
        reader->AddObserver(vtkCommand::ErrorEvent, errors);
        reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
        reader->SetFileName(bad.c_str());
        reader->Update();
        ++cases;
        if (errors->Text.find("Cannot read AnimGC file") != std::string::npos &&
          errors->Text.find("offset") != std::string::npos)
        {
          ++reported;
        }
      }
    }
    CHECK(reported == cases, reported << " of " << cases << " corrupt files reported with an offset");
  }
  else
  {
    std::cerr << "unknown case " << test << "\n";
    return EXIT_FAILURE;
  }
  std::cout << test << ": " << (Failures ? "FAILED" : "passed") << "\n";
  return Failures ? EXIT_FAILURE : EXIT_SUCCESS;
}
