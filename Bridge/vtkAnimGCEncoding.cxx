#include "vtkAnimGCEncoding.h"

#include "vtkAnimGCCompressionSettings.h"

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

void FrameCollector::Start(std::int64_t steps, vtkAnimGCCompressionSettings* settings, bool parallel)
{
  this->Reset();
  if (parallel)
  {
    Piece.emplace(steps);
  }
  else
  {
    Builder.emplace(steps, ReadsSinglePrecision(OptionsOf(settings).Codec));
  }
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
  std::vector<Sequence> blocks = Builder->Finish();
  Builder.reset();
  return bridge::Compress(blocks, settings, progress, pointFromFile);
}

DistributedEncoding FrameCollector::CompressPieces(
  vtkAnimGCCompressionSettings* settings, Communicator& comm, const ProgressCallback& progress, SequencePiece* finished)
{
  return bridge::CompressPieces(*Piece, Error, settings, comm, progress, finished);
}

void FrameCollector::Reset()
{
  Builder.reset();
  Piece.reset();
  Error.clear();
  Skipped.clear();
  StructureFlattened = false;
}

} // namespace bridge
} // namespace animgc
