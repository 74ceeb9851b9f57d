#include "vtkAnimGCEncoding.h"

#include "vtkAnimGCCompressionSettings.h"

#include "animgc/Errors.h"
#include "animgc/coding/MeshConnectivity.h"

#include <vtkPointSet.h>

namespace animgc
{
namespace bridge
{

RateOutcome Compress(std::vector<Sequence>& blocks, vtkAnimGCCompressionSettings* p,
  const ProgressCallback& progress, std::vector<std::vector<std::int64_t>>& pointFromFile)
{
  pointFromFile = p->GetPreservePointOrder() ? std::vector<std::vector<std::int64_t>>(blocks.size())
                                             : ReorderBlocksToCoderOrder(blocks);
  return EncodeBlocksToTarget(blocks, OptionsOf(p), TargetOf(p), progress);
}

RateTarget TargetOf(vtkAnimGCCompressionSettings* p)
{
  RateTarget target;
  p->Options(&target);
  return target;
}

EncoderOptions OptionsOf(vtkAnimGCCompressionSettings* p)
{
  return p->Options();
}

DistributedEncoding CompressPieces(PieceCollector& collected, const std::string& collectionError,
  vtkAnimGCCompressionSettings* settings, Communicator& comm, const ProgressCallback& progress,
  SequencePiece* finished)
{
  std::string error = collectionError;
  SequencePiece piece;
  if (error.empty())
  {
    try
    {
      piece = collected.Finish();
    }
    catch (const std::exception& e)
    {
      error = e.what();
    }
  }
  // Pieces numbered from 0 are right only when one process holds every point.
  double held[2] = { collected.HasPoints() ? 1.0 : 0.0, collected.ImpliedIds() ? 1.0 : 0.0 };
  comm.Sum(held, 2);
  if (error.empty() && held[1] > 0.0 && held[0] > 1.0)
  {
    error = MissingGlobalIds;
  }
  AgreeOnErrors(comm, error);
  DistributedEncoding encoded = EncodeDistributedToTarget(
    piece, OptionsOf(settings), TargetOf(settings), !settings->GetPreservePointOrder(), comm, progress);
  if (finished)
  {
    *finished = std::move(piece);
  }
  return encoded;
}

namespace
{
/// block as a block of one, reordered to the connectivity coder's order
/// when asked; pointFromFile: the original index of each point it stores
/// (empty without reordering), as Compress's.
std::vector<Sequence> InCoderOrder(Sequence& block, bool reorder, std::vector<std::int64_t>& pointFromFile)
{
  std::vector<Sequence> one(1);
  std::swap(one.front(), block);
  pointFromFile = reorder ? std::move(ReorderBlocksToCoderOrder(one).front()) : std::vector<std::int64_t>{};
  return one;
}
}

bool FrameCollector::SketchesFirst(vtkAnimGCCompressionSettings* settings, std::int64_t steps)
{
  const EncoderOptions options = OptionsOf(settings);
  // A window as long as the sequence (or a budget it fits) leaves nothing to share.
  const std::int64_t frames = options.Windows.FramesPerWindow;
  return options.Windows.ShareCoefficients && CanShareCoefficients(options, TargetOf(settings)) && steps > 1 &&
    (frames == 0 || frames < steps);
}

void FrameCollector::StartSketch(std::int64_t steps, vtkAnimGCCompressionSettings* settings)
{
  this->Reset();
  Steps = steps;
  const EncoderOptions options = OptionsOf(settings);
  Sketch.emplace(CoefficientSketch::DefaultDirections, BudgetBytes(options.Windows));
  const bool reorder = !settings->GetPreservePointOrder();
  Builder.emplace(steps, ReadsSinglePrecision(options.Codec), options.Windows,
    [this, reorder](Sequence& block)
    {
      std::vector<std::int64_t> unused; // the second sweep keeps the point order
      Sketch->Add(InCoderOrder(block, reorder, unused).front());
    });
}

void FrameCollector::FinishSketch()
{
  Builder->Finish(); // a sequence of one window gives the sketch nothing: no sharing
  Builder.reset();
  SketchedDirections = Sketch->Directions();
  Sketch.reset();
}

void FrameCollector::Start(
  std::int64_t steps, vtkAnimGCCompressionSettings* settings, bool parallel, const ProgressCallback& progress)
{
  std::shared_ptr<const SequenceDirections> directions = std::move(SketchedDirections);
  this->Reset();
  Steps = steps;
  StreamProgress = progress;
  if (parallel)
  {
    Piece.emplace(steps);
    return;
  }
  const EncoderOptions options = OptionsOf(settings);
  const bool single = ReadsSinglePrecision(options.Codec);
  if (options.Codec == Method::MOPCA || options.Codec == Method::GlobalPCA)
  {
    Builder.emplace(steps, single);
    return;
  }
  StartStream(settings, steps);
  if (directions)
  {
    Stream->ShareCoefficients(std::move(directions));
  }
}

void FrameCollector::StartAppending(vtkAnimGCCompressionSettings* settings, const std::string& path)
{
  this->Reset();
  const EncoderOptions options = OptionsOf(settings);
  if (options.Codec == Method::MOPCA || options.Codec == Method::GlobalPCA)
  {
    throw InputError("M-OPCA and G-PCA code every block of the file together, so they cannot append windows; "
                     "choose another method");
  }
  if (options.Windows.FramesPerWindow < 1)
  {
    throw InputError("appending steps needs FramesPerWindow, the number of steps of each window the file receives");
  }
  Appender.emplace(path);
  StartStream(settings, BlockSequenceBuilder::OpenEnded);
}

void FrameCollector::StartStream(vtkAnimGCCompressionSettings* settings, std::int64_t steps)
{
  const EncoderOptions options = OptionsOf(settings);
  Stream.emplace(options, TargetOf(settings));
  const bool reorder = !settings->GetPreservePointOrder();
  std::int64_t done = 0;
  Builder.emplace(steps, ReadsSinglePrecision(options.Codec), options.Windows,
    [this, reorder, done](Sequence& block) mutable
    {
      StreamedPointOrder.emplace_back();
      std::vector<Sequence> one = InCoderOrder(block, reorder, StreamedPointOrder.back());
      const double frames = static_cast<double>(one.front().NumberOfFrames());
      Stream->Add(one.front(), [&](double p) {
        EncodedShare = (static_cast<double>(done) + p * frames) / static_cast<double>(Steps);
        ReportStreaming();
      });
      done += one.front().NumberOfFrames();
      if (Appender)
      {
        Appender->Append(Stream->LastBlockFile());
      }
    });
}

void FrameCollector::Add(const FlatInput& frame, double time, const ArrayExclusions& excluded)
{
  if (Piece)
  {
    StructureFlattened = StructureFlattened || frame.Structure;
    if (Error.empty())
    {
      Piece->AddFrame(frame.Mesh, time, excluded, Skipped);
    }
  }
  else
  {
    AddFrame(*Builder, frame.Mesh, time, excluded, Skipped, frame.Structure);
    ++StepsRead;
    ReportStreaming();
  }
}

void FrameCollector::ReportStreaming() const
{
  if (StreamProgress && Streaming())
  {
    StreamProgress(0.5 * (static_cast<double>(StepsRead) / static_cast<double>(Steps) + EncodedShare));
  }
}

void FrameCollector::KeepError(const std::string& error)
{
  if (Error.empty())
  {
    Error = error;
  }
}

RateOutcome FrameCollector::Compress(vtkAnimGCCompressionSettings* settings, const ProgressCallback& progress,
  std::vector<std::vector<std::int64_t>>& pointFromFile)
{
  const bool streaming = Builder->Streaming();
  std::vector<Sequence> blocks = Builder->Finish();
  Builder.reset();
  if (!streaming)
  {
    return bridge::Compress(blocks, settings, progress, pointFromFile);
  }
  pointFromFile = std::move(StreamedPointOrder);
  RateOutcome outcome = Stream->Finish();
  if (Appender && outcome.File.File != ReadWholeFile(Appender->Path()))
  {
    throw std::runtime_error("the file on disk is not the windows encoded (another program changed it?)");
  }
  return outcome;
}

DistributedEncoding FrameCollector::CompressPieces(
  vtkAnimGCCompressionSettings* settings, Communicator& comm, const ProgressCallback& progress, SequencePiece* finished)
{
  if (!Windows)
  {
    return bridge::CompressPieces(*Piece, Error, settings, comm, progress, finished);
  }
  if (!Windows->Failed.empty())
  {
    throw InputError(Windows->Failed); // every process has it
  }
  EncodePieceWindow(); // reports as the windows before it did, not by progress
  if (!Windows->Failed.empty())
  {
    throw InputError(Windows->Failed);
  }
  DistributedEncoding total = std::move(Windows->Total);
  double bytes = 0.0;
  if (comm.Rank() == 0)
  {
    total.File.File = JoinBlockFiles(Windows->Files);
    bytes = static_cast<double>(total.File.File.size());
  }
  comm.Sum(&bytes, 1);
  total.FileBytes = static_cast<std::uint64_t>(bytes);
  Windows.reset();
  return total;
}

void FrameCollector::StartPieceWindows(
  std::int64_t steps, vtkAnimGCCompressionSettings* settings, Communicator& comm, const ProgressCallback& progress)
{
  this->Start(steps, settings, true, progress);
  const std::int64_t frames = OptionsOf(settings).Windows.FramesPerWindow;
  if (frames > 0 && frames < steps)
  {
    Windows.emplace();
    Windows->Comm = &comm;
    Windows->Settings = settings;
    Windows->Frames = frames;
    Piece.emplace(frames);
  }
}

void FrameCollector::PieceStepDone()
{
  if (!Windows)
  {
    return;
  }
  ++StepsRead;
  ReportStreaming();
  if (StepsRead < Steps && StepsRead % Windows->Frames == 0)
  {
    EncodePieceWindow();
    Piece.emplace(std::min(Windows->Frames, Steps - StepsRead));
  }
}

void FrameCollector::EncodePieceWindow()
{
  PieceWindows& w = *Windows;
  if (!w.Failed.empty())
  {
    return; // every process skips it: the failure was agreed
  }
  const std::int64_t first = w.Total.NumberOfFrames;
  const std::int64_t frames = std::min(w.Frames, Steps - first);
  DistributedEncoding window;
  try
  {
    window = bridge::CompressPieces(*Piece, Error, w.Settings, *w.Comm,
      [&](double p)
      {
        EncodedShare = (static_cast<double>(first) + p * static_cast<double>(frames)) / static_cast<double>(Steps);
        ReportStreaming();
      });
  }
  catch (const InputError& e)
  {
    // CompressPieces agrees on its errors, so every process is here.
    w.Failed = "the window of steps " + std::to_string(first) + " on: " + e.what();
    return;
  }
  if (w.Comm->Rank() == 0)
  {
    Bytes topology = TopologyPayload(window.File.File);
    // Equal TOPO payloads are equal cells in the same point order.
    const bool sameCells = !w.Files.empty() && topology == w.PreviousTopology;
    w.Files.push_back(sameCells ? WithPreviousCells(window.File.File) : std::move(window.File.File));
    w.PreviousTopology = std::move(topology);
  }
  DistributedEncoding& total = w.Total;
  if (first == 0)
  {
    // The first window's rate: it is one of the largest (BlockStreamEncoder reports the largest block's).
    total.Rate.EnergyThreshold = window.Rate.EnergyThreshold;
    total.Rate.QuantizationBits = window.Rate.QuantizationBits;
    total.NumberOfPoints = window.NumberOfPoints;
  }
  AddPartOutcome(total.Rate, total.File, window.Rate, window.File, "block " + std::to_string(first / w.Frames));
  total.NumberOfFrames += window.NumberOfFrames;
  total.File.GeometryBytes += window.File.GeometryBytes;
  total.FileRows = std::move(window.FileRows);
  total.Stored = std::move(window.Stored);
}

void FrameCollector::Reset()
{
  Builder.reset();
  Stream.reset();
  Sketch.reset();
  SketchedDirections.reset();
  Appender.reset();
  StreamedPointOrder.clear();
  StreamProgress = {};
  Steps = StepsRead = 0;
  EncodedShare = 0.0;
  Piece.reset();
  Windows.reset();
  Error.clear();
  Skipped.clear();
  StructureFlattened = false;
}

} // namespace bridge
} // namespace animgc
