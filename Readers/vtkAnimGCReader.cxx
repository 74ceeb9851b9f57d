#include "vtkAnimGCReader.h"

#include "vtkAnimGCConversion.h"
#include "vtkAnimGCParallel.h"
#include "vtkAnimGCPipeline.h"
#include "vtkAnimGCStructure.h"

#include "animgc/Figures.h"
#include "animgc/format/Container.h"
#include "animgc/file/FileReader.h"

#include <vtkCellData.h>
#include <vtkDataObjectTypes.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkAlgorithm.h>

#include <algorithm>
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
  // A block flattened from a tree: its leaves cut once (empty otherwise).
  std::vector<animgc::bridge::LeafTemplates> Leaves;
  // A coarser spatial layer, built on demand per block: its points and cells.
  struct Layer
  {
    int Shown = -1;
    std::vector<std::int64_t> Points;
    vtkSmartPointer<vtkPointSet> Topology;
  };
  std::vector<Layer> Layers;
  // This process's piece of a block (parallel runs), built on demand.
  struct PieceCache
  {
    int Piece = -1, Pieces = 0, GhostLevels = -1;
    animgc::bridge::Piece Cells;
    animgc::CompressedSequence::GatheredPoints Rows; // the piece's rows of the geometry
  };
  std::vector<PieceCache> Pieces;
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
  in.Leaves.clear();
  in.Layers.clear();
  in.Pieces.clear();
  try
  {
    this->UpdateProgress(0.0);
    // Only the first block's geometry now; the others' when a frame of theirs is asked for.
    in.File = std::make_unique<animgc::CompressedFile>(animgc::CompressedFile::OpenFile(this->FileName));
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
  if (!in.File->Truncation.empty())
  {
    vtkWarningMacro("AnimGC file '" << this->FileName << "' is incomplete: " << in.File->Truncation);
  }
  in.Layers.resize(in.File->Blocks.size());
  in.Pieces.resize(in.File->Blocks.size());
  try
  {
    for (const animgc::CompressedSequence& block : in.File->Blocks)
    {
      // Windows of one mesh share its dataset (the output shallow-copies it).
      in.Topology.push_back(block.CellsOfPreviousBlock && !in.Topology.empty()
          ? in.Topology.back()
          : animgc::bridge::NewDataSetWithTopology(block));
      in.Leaves.push_back(block.Structure ? animgc::bridge::CutLeaves(in.Topology.back(), *block.Structure)
                                          : animgc::bridge::LeafTemplates{});
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot read AnimGC file '" << this->FileName << "': " << e.what());
    in.File.reset();
    in.FailedName = this->FileName;
    in.FailedTime = time;
    in.FailedSize = size;
    return false;
  }
  for (const animgc::CompressedSequence& block : in.File->Blocks)
  {
    in.ConstantArrays.emplace_back();
    for (std::size_t a = 0; a < block.Arrays.size(); ++a)
    {
      // Decoded once: a bounded array constant in time holds no frames of its own.
      const animgc::ArrayTrack& track = block.Arrays[a];
      in.ConstantArrays.back().push_back(track.Constant ? animgc::bridge::ToVTKArray(track.Info, block.ArrayAt(a, 0)) : nullptr);
    }
  }
  this->UpdateProgress(1.0);
  return true;
}

int vtkAnimGCReader::FillOutputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkDataObject");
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
  const animgc::CompressedSequence& first = this->Internal->File->Blocks.front();
  // A file flattened from a tree or a structured dataset reads as that type.
  const char* type = first.Structure ? animgc::ClassName(first.Structure->Kind)
                                     : this->Internal->Topology.front()->GetClassName();
  if (!output || std::string(output->GetClassName()) != type)
  {
    outInfo->Set(vtkDataObject::DATA_OBJECT(), vtkSmartPointer<vtkDataObject>::Take(vtkDataObjectTypes::NewDataObject(type)));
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
  std::vector<double> times;
  for (std::int64_t f : this->VisibleFrames())
  {
    times.push_back(this->Internal->File->Times[static_cast<std::size_t>(f)]);
  }
  // Set, not appended: a second RequestInformation must not duplicate steps.
  outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), times.data(), static_cast<int>(times.size()));
  const double range[2] = { times.front(), times.back() };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
  // Each process of a parallel run decodes only the points of its piece.
  outInfo->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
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
  vtkDataObject* target = vtkDataObject::GetData(outInfo);
  Internals& in = *this->Internal;
  // The time steps published, as file frame indices.
  const std::vector<std::int64_t> frames = this->VisibleFrames();
  std::vector<double> times;
  for (std::int64_t frame : frames)
  {
    times.push_back(file.Times[static_cast<std::size_t>(frame)]);
  }
  std::size_t visible = 0;
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
  {
    visible = animgc::bridge::TimeIndex(times, outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()));
  }
  const std::size_t f = static_cast<std::size_t>(frames[visible]);
  const auto [blockIndex, local] = file.Locate(static_cast<std::int64_t>(f));
  try
  {
    in.File->DecodeBlock(blockIndex);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot read block " << blockIndex << " (frames from " << file.FirstFrame[blockIndex] << ") of '"
                                       << this->FileName << "': " << e.what());
    return 0;
  }
  const animgc::CompressedSequence& sequence = file.Blocks[blockIndex];
  // A block of a tree is decoded whole (its leaves cut from the flat mesh),
  // by the first process of a parallel run; the others give the tree's shape.
  vtkSmartPointer<vtkPointSet> flat;
  if (sequence.Structure)
  {
    flat.TakeReference(in.Topology[blockIndex]->NewInstance());
  }
  vtkPointSet* output = flat ? flat.Get() : vtkPointSet::SafeDownCast(target);
  if (!output || (sequence.Structure && std::string(target->GetClassName()) != animgc::ClassName(sequence.Structure->Kind)))
  {
    vtkErrorMacro("The output is a " << (target ? target->GetClassName() : "null") << ", not the file's data type.");
    return 0;
  }
  if (sequence.Structure && !sequence.HasFullGeometry())
  {
    vtkErrorMacro("The blocks of '" << this->FileName << "' need the full-resolution geometry, which the file lacks.");
    return 0;
  }

  const int layer = sequence.Structure ? 0 : this->ShownSpatialLayer(blockIndex);
  Internals::Layer& coarse = in.Layers[blockIndex];
  if (layer > 0 && coarse.Shown != layer)
  {
    const animgc::SpatialLayers& decomposition = sequence.Scalable->Decomposition();
    coarse.Points = decomposition.PointsUpTo(layer);
    coarse.Topology = animgc::bridge::NewDataSetWithTopology(
      animgc::LayerTopology(sequence.Cells(), decomposition, layer, coarse.Points));
    coarse.Shown = layer;
  }
  const int piece = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    : 0;
  const int pieces = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
    : 1;
  const int ghostLevels = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS())
    : 0;
  if (pieces > 1 && layer > 0 && piece > 0)
  {
    // A coarse spatial layer is small: the first process shows it whole.
    output->Initialize();
    output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), times[visible]);
    return 1;
  }
  const animgc::bridge::Piece* part = nullptr;
  const animgc::CompressedSequence::GatheredPoints* partRows = nullptr;
  if (pieces > 1 && sequence.Structure)
  {
    if (piece > 0)
    {
      target->ShallowCopy(animgc::bridge::AssembleFrame(*sequence.Structure, in.Leaves[blockIndex], output, false));
      target->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), times[visible]);
      return 1;
    }
  }
  else if (pieces > 1 && layer == 0)
  {
    Internals::PieceCache& cache = in.Pieces[blockIndex];
    if (cache.Piece != piece || cache.Pieces != pieces || cache.GhostLevels != ghostLevels)
    {
      cache.Cells = animgc::bridge::ExtractPiece(
        in.Topology[blockIndex], sequence.Header.NumberOfPoints, piece, pieces, ghostLevels);
      cache.Rows = sequence.Gather(cache.Cells.Ascending);
      cache.Piece = piece;
      cache.Pieces = pieces;
      cache.GhostLevels = ghostLevels;
    }
    part = &cache.Cells;
    partRows = &cache.Rows;
  }
  try
  {
    if (part)
    {
      output->ShallowCopy(part->Cells);
      output->SetPoints(animgc::bridge::PiecePoints(sequence, *partRows, *part, local));
      auto ids = vtkSmartPointer<vtkIdTypeArray>::New();
      ids->SetName("OriginalPointId");
      ids->SetNumberOfValues(static_cast<vtkIdType>(part->Points.size()));
      std::copy(part->Points.begin(), part->Points.end(), ids->GetPointer(0));
      output->GetPointData()->AddArray(ids);
    }
    else if (layer > 0)
    {
      output->ShallowCopy(coarse.Topology);
      output->SetPoints(animgc::bridge::LayerPoints(sequence, coarse.Points, local));
      auto ids = vtkSmartPointer<vtkIdTypeArray>::New();
      ids->SetName("OriginalPointId");
      ids->SetNumberOfValues(static_cast<vtkIdType>(coarse.Points.size()));
      std::copy(coarse.Points.begin(), coarse.Points.end(), ids->GetPointer(0));
      output->GetPointData()->AddArray(ids);
    }
    else
    {
      output->ShallowCopy(in.Topology[blockIndex]);
      output->SetPoints(animgc::bridge::FramePoints(sequence, local));
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot reconstruct frame " << f << " of '" << this->FileName << "': " << e.what());
    return 0;
  }
  // ShallowCopy shares the cached topology's field data: this frame's field arrays get their own.
  output->SetFieldData(vtkSmartPointer<vtkFieldData>::New());

  for (std::size_t a = 0; a < sequence.Arrays.size(); ++a)
  {
    const animgc::ArrayTrack& track = sequence.Arrays[a];
    if (layer > 0 && track.Info.Where == animgc::Association::Cell)
    {
      continue; // the layer's triangles are not the file's cells
    }
    vtkSmartPointer<vtkAbstractArray> array;
    if (part && track.Info.Where != animgc::Association::Field)
    {
      array = animgc::bridge::ToVTKArray(track.Info,
        animgc::SelectTuples(track.Info, sequence.ArrayAt(a, local),
          track.Info.Where == animgc::Association::Point ? part->Points : part->CellIds));
    }
    else if (layer > 0 && track.Info.Where == animgc::Association::Point)
    {
      array = animgc::bridge::ToVTKArray(track.Info, animgc::SelectTuples(track.Info, sequence.ArrayAt(a, local), coarse.Points));
    }
    else
    {
      array = in.ConstantArrays[blockIndex][a];
    }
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
  if (sequence.Structure)
  {
    try
    {
      target->ShallowCopy(animgc::bridge::AssembleFrame(*sequence.Structure, in.Leaves[blockIndex], output));
    }
    catch (const std::exception& e)
    {
      vtkErrorMacro("Cannot reconstruct the blocks of frame " << f << " of '" << this->FileName << "': " << e.what());
      return 0;
    }
  }
  target->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), times[visible]);
  return 1;
}

std::vector<std::int64_t> vtkAnimGCReader::VisibleFrames() const
{
  const animgc::CompressedFile& file = *this->Internal->File;
  std::vector<std::int64_t> frames;
  for (std::size_t b = 0; b < file.Blocks.size(); ++b)
  {
    const animgc::CompressedSequence& block = file.Blocks[b];
    const std::int64_t first = file.FirstFrame[b];
    if (!block.Scalable)
    {
      for (std::int64_t f = 0; f < block.NumberOfFrames(); ++f)
      {
        frames.push_back(first + f);
      }
      continue;
    }
    const animgc::ScalableGeometry& g = *block.Scalable;
    const int held = g.DecodedTemporalLayers();
    const int shown = this->TemporalLayer > 0 ? std::min(this->TemporalLayer, held) : held;
    for (std::int64_t f : animgc::FramesUpTo(block.NumberOfFrames(), g.TemporalLayerCount(), shown))
    {
      frames.push_back(first + f);
    }
  }
  return frames;
}

int vtkAnimGCReader::ShownSpatialLayer(std::size_t b) const
{
  const animgc::CompressedSequence& block = this->Internal->File->Blocks[b];
  if (!block.Scalable)
  {
    return 0;
  }
  const animgc::ScalableGeometry& g = *block.Scalable;
  const int held = g.DecodedSpatialLayers();
  const int shown = this->SpatialLayer > 0 ? std::min(this->SpatialLayer, held) : held;
  return shown == g.SpatialLayerCount() && block.HasFullGeometry() ? 0 : shown;
}

int vtkAnimGCReader::GetNumberOfSpatialLayers()
{
  if (!this->Load())
  {
    return 0;
  }
  const auto& block = this->Internal->File->Blocks.front();
  return block.Scalable ? block.Scalable->SpatialLayerCount() : 1;
}

int vtkAnimGCReader::GetNumberOfTemporalLayers()
{
  if (!this->Load())
  {
    return 0;
  }
  const auto& block = this->Internal->File->Blocks.front();
  return block.Scalable ? block.Scalable->TemporalLayerCount() : 1;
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

double vtkAnimGCReader::GetBitsPerVertexFrame()
{
  return this->Load() ? animgc::BitsPerVertexFrame(this->Internal->File->FileBytes, this->Internal->File->VertexFrames) : 0.0;
}

double vtkAnimGCReader::GetGeometryBitsPerVertexFrame()
{
  return this->Load() ? animgc::BitsPerVertexFrame(this->Internal->File->GeometryBytes, this->Internal->File->VertexFrames) : 0.0;
}

vtkTypeUInt64 vtkAnimGCReader::GetFileSize()
{
  return this->Load() ? this->Internal->File->FileBytes : 0;
}

void vtkAnimGCReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n"
     << indent << "SpatialLayer: " << this->SpatialLayer << "\n"
     << indent << "TemporalLayer: " << this->TemporalLayer << "\n";
}
