#include "vtkAnimGCEncoding.h"

#include "vtkAnimGCCompressionSettings.h"

#include "animgc/coding/MeshConnectivity.h"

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
  target.BitsPerVertexFrame = p->GetTargetBitsPerVertexFrame();
  target.KGError = p->GetTargetKGError();
  target.MaxVertexError = p->GetMaxVertexError();
  return target;
}

EncoderOptions OptionsOf(vtkAnimGCCompressionSettings* p)
{
  EncoderOptions options;
  options.Codec = static_cast<Method>(p->GetMethod());
  options.Rate.EnergyThreshold = p->GetEnergyThreshold();
  options.Rate.Components = p->GetComponents();
  options.Rate.QuantizationBits = p->GetQuantizationBits();
  options.Clustered.Clusters = p->GetNumberOfClusters();
  options.Clustered.RandomSeed = static_cast<std::uint64_t>(p->GetRandomSeed());
  options.Clustered.Subtractive.RadiusA = p->GetSubtractiveRadius();
  options.Allocation = p->GetBitAllocation() ? BitAllocation::NonUniform : BitAllocation::Uniform;
  options.Prediction = static_cast<CoefficientPrediction>(p->GetCoefficientPrediction());
  options.MinimumObjectPoints = static_cast<std::int64_t>(p->GetMinimumObjectPoints());
  options.StaticTolerance = p->GetStaticTolerance();
  options.Svd.SpatialLayers = p->GetSpatialLayers();
  options.Svd.TemporalLayers = p->GetTemporalLayers();
  options.Svd.QualityLayers = p->GetQualityLayers();
  options.ArrayErrors.Relative = p->GetArrayErrorBound();
  options.ArrayErrors.Lossless = p->GetLosslessArrays();
  options.ArrayErrors.Absolute = p->GetArrayAbsoluteErrors();
  options.Threads = p->GetThreads();
  return options;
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
  AgreeOnErrors(comm, error);
  DistributedEncoding encoded = EncodeDistributedToTarget(
    piece, OptionsOf(settings), TargetOf(settings), !settings->GetPreservePointOrder(), comm, progress);
  if (finished)
  {
    *finished = std::move(piece);
  }
  return encoded;
}

} // namespace bridge
} // namespace animgc
