#include "vtkAnimGCReader.h"

#include "vtkAnimGCBridge.h"

#include "animgc/Codec.h"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <cstring>
#include <filesystem>
#include <fstream>

vtkStandardNewMacro(vtkAnimGCReader);

struct vtkAnimGCReader::Internals
{
  std::unique_ptr<animgc::CompressedFile> File;
  std::string LoadedName;
  std::filesystem::file_time_type LoadedTime;
  std::uintmax_t LoadedSize = 0;
  // The file state that last failed to load: reported once, not on every pass.
  std::string FailedName;
  std::filesystem::file_time_type FailedTime;
  std::uintmax_t FailedSize = 0;
  // Decoded once, per block: the connectivity and the arrays that never change.
  std::vector<vtkSmartPointer<vtkPointSet>> Topology;
  std::vector<std::vector<vtkSmartPointer<vtkAbstractArray>>> ConstantArrays;
};

vtkAnimGCReader::vtkAnimGCReader()
  : Internal(new Internals)
{
  this->SetNumberOfInputPorts(0);
  this->SetNumberOfOutputPorts(1);
}

vtkAnimGCReader::~vtkAnimGCReader()
{
  this->SetFileName(nullptr);
}

int vtkAnimGCReader::CanReadFile(const char* fileName)
{
  if (!fileName)
  {
    return 0;
  }
  std::ifstream in(fileName, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in && std::memcmp(magic, animgc::FileMagic.data(), 8) == 0 ? 1 : 0;
}

bool vtkAnimGCReader::Load()
{
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName set.");
    return false;
  }
  Internals& in = *this->Internal;
  std::error_code ec;
  const auto time = std::filesystem::last_write_time(this->FileName, ec);
  const auto size = std::filesystem::file_size(this->FileName, ec);
  if (ec)
  {
    in.File.reset();
    vtkErrorMacro("Cannot open AnimGC file '" << this->FileName << "': " << ec.message());
    return false;
  }
  if (in.File && in.LoadedName == this->FileName && in.LoadedTime == time && in.LoadedSize == size)
  {
    return true;
  }
  if (in.FailedName == this->FileName && in.FailedTime == time && in.FailedSize == size)
  {
    return false;
  }
  in.File.reset();
  in.Topology.clear();
  in.ConstantArrays.clear();
  try
  {
    this->UpdateProgress(0.0);
    in.File = std::make_unique<animgc::CompressedFile>(animgc::CompressedFile::FromFile(this->FileName));
    this->UpdateProgress(0.8);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot read AnimGC file '" << this->FileName << "': " << e.what());
    in.FailedName = this->FileName;
    in.FailedTime = time;
    in.FailedSize = size;
    return false;
  }
  in.LoadedName = this->FileName;
  in.LoadedTime = time;
  in.LoadedSize = size;
  in.FailedName.clear();
  for (const animgc::CompressedSequence& block : in.File->Blocks)
  {
    in.Topology.push_back(animgc::bridge::NewDataSetWithTopology(block));
    in.ConstantArrays.emplace_back();
    for (const animgc::ArrayTrack& track : block.Arrays)
    {
      in.ConstantArrays.back().push_back(
        track.Constant ? animgc::bridge::ToVTKArray(track.Info, track.Frames.front()) : nullptr);
    }
  }
  this->UpdateProgress(1.0);
  return true;
}

int vtkAnimGCReader::FillOutputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkPointSet");
  return 1;
}

int vtkAnimGCReader::RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  if (!this->Load())
  {
    return 0;
  }
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkDataObject* output = outInfo->Get(vtkDataObject::DATA_OBJECT());
  vtkPointSet* prototype = this->Internal->Topology.front();
  if (!output || !output->IsA(prototype->GetClassName()))
  {
    vtkSmartPointer<vtkPointSet> created;
    created.TakeReference(prototype->NewInstance());
    outInfo->Set(vtkDataObject::DATA_OBJECT(), created);
  }
  return 1;
}

int vtkAnimGCReader::RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  if (!this->Load())
  {
    return 0;
  }
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const std::vector<double>& times = this->Internal->File->Times;
  // Set, not appended: a second RequestInformation must not duplicate steps.
  outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), times.data(), static_cast<int>(times.size()));
  const double range[2] = { times.front(), times.back() };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
  return 1;
}

int vtkAnimGCReader::RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  if (!this->Load())
  {
    return 0;
  }
  const animgc::CompressedFile& file = *this->Internal->File;
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPointSet* output = vtkPointSet::GetData(outInfo);
  if (!output)
  {
    vtkErrorMacro("Output is not a vtkPointSet.");
    return 0;
  }
  const std::vector<double>& times = file.Times;
  std::size_t f = 0;
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
  {
    f = animgc::bridge::TimeIndex(times, outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()));
  }
  const auto [blockIndex, local] = file.Locate(static_cast<std::int64_t>(f));
  const animgc::CompressedSequence& sequence = file.Blocks[blockIndex];

  output->ShallowCopy(this->Internal->Topology[blockIndex]);
  output->SetPoints(animgc::bridge::FramePoints(sequence, local));

  for (std::size_t a = 0; a < sequence.Arrays.size(); ++a)
  {
    const animgc::ArrayTrack& track = sequence.Arrays[a];
    vtkSmartPointer<vtkAbstractArray> array = this->Internal->ConstantArrays[blockIndex][a];
    if (!array)
    {
      array = animgc::bridge::ToVTKArray(track.Info, sequence.ArrayAt(a, local));
    }
    switch (track.Info.Where)
    {
      case animgc::Association::Point:
        animgc::bridge::AttachArray(output->GetPointData(), array, track.Info.Role);
        break;
      case animgc::Association::Cell:
        animgc::bridge::AttachArray(output->GetCellData(), array, track.Info.Role);
        break;
      case animgc::Association::Field:
        output->GetFieldData()->AddArray(array);
        break;
    }
  }
  output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), times[f]);
  return 1;
}

vtkIdType vtkAnimGCReader::GetNumberOfPoints()
{
  return this->Load() ? static_cast<vtkIdType>(this->Internal->File->Blocks.front().Header.NumberOfPoints) : 0;
}

vtkIdType vtkAnimGCReader::GetNumberOfCells()
{
  return this->Load() ? static_cast<vtkIdType>(this->Internal->File->Blocks.front().Header.NumberOfCells) : 0;
}

int vtkAnimGCReader::GetNumberOfTimeSteps()
{
  return this->Load() ? static_cast<int>(this->Internal->File->NumberOfFrames()) : 0;
}

int vtkAnimGCReader::GetNumberOfBlocks()
{
  return this->Load() ? static_cast<int>(this->Internal->File->Blocks.size()) : 0;
}

namespace
{
double FileBitsPerVertexFrame(std::uint64_t bytes, const animgc::CompressedFile& file)
{
  return file.VertexFrames > 0 ? 8.0 * static_cast<double>(bytes) / static_cast<double>(file.VertexFrames) : 0.0;
}
}

double vtkAnimGCReader::GetBitsPerVertexFrame()
{
  return this->Load() ? FileBitsPerVertexFrame(this->Internal->File->FileBytes, *this->Internal->File) : 0.0;
}

double vtkAnimGCReader::GetGeometryBitsPerVertexFrame()
{
  return this->Load() ? FileBitsPerVertexFrame(this->Internal->File->GeometryBytes, *this->Internal->File) : 0.0;
}

vtkTypeUInt64 vtkAnimGCReader::GetFileSize()
{
  return this->Load() ? this->Internal->File->FileBytes : 0;
}

void vtkAnimGCReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}
