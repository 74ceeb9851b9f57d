#include "animgc/encoder/SequenceEncoder.h"

#include "animgc/DataTree.h"
#include "animgc/Errors.h"
#include "animgc/format/Container.h"
#include "animgc/file/SideChunks.h"
#include "animgc/methods/MeshTraversal.h"
#include "animgc/parallel/Threads.h"

#include <string>

namespace animgc
{

EncodedFile EncodeSequence(const Sequence& sequence, const EncoderOptions& options, const ProgressCallback& progress)
{
  const SequenceEncoder encoder(sequence, AnalysedForOneRate(options), progress);
  return encoder.Encode(options.Rate);
}

ArrayBounds ArrayBoundsOf(const Sequence& sequence, const EncoderOptions& options)
{
  return options.Arrays ? *options.Arrays : ResolveArrayBounds({ &sequence }, options.ArrayErrors);
}

BlockGeometry WithPrediction(BlockGeometry geometry, const BlockPrediction& prediction)
{
  if (!prediction.Payload.empty())
  {
    geometry.Chunks.insert(geometry.Chunks.begin(), { chunk::Prediction, prediction.Payload });
  }
  return geometry;
}

namespace
{
/// The prediction plan of the given clusters over the sequence's mesh; the
/// mesh itself lives only while the plan is made.
PredictionPlan PlanOverMesh(const Sequence& sequence, const std::vector<int>& labels, int clusters)
{
  return PredictionPlan(PredictionMesh(sequence.Cells, sequence.NumberOfPoints), labels, clusters);
}
}

namespace
{
/// Whether implied points, rounded to the point type, are the held ones bit for bit.
bool SameInPointType(const std::vector<double>& implied, const std::vector<double>& held, ScalarType pointType)
{
  if (implied.size() != held.size())
  {
    return false;
  }
  for (std::size_t k = 0; k < held.size(); ++k)
  {
    const double rounded = pointType == ScalarType::Float ? static_cast<double>(static_cast<float>(implied[k])) : implied[k];
    if (!(rounded == held[k]))
    {
      return false;
    }
  }
  return true;
}
} // namespace

SequenceEncoder::SequenceEncoder(const Sequence& sequence, const EncoderOptions& options, const ProgressCallback& progress)
  : Source(sequence)
  , Settings(options)
{
  const ScopedThreads threads(options.Threads);
  if (sequence.NumberOfPoints < 0 || sequence.NumberOfFrames() < 1)
  {
    throw InputError("the sequence is empty");
  }
  const GeometryMethod& method = MethodOf(options.Codec);
  const ArrayBounds arrays = ArrayBoundsOf(sequence, options);
  // Points that never move are stored once, exactly; points that are a
  // reference plus a displacement array, as the reference (PREF).
  // A one-frame block's points (a remeshed or AMR step) are coded by
  // prediction under the vertex bound, or exactly when that takes less.
  std::optional<PointReference> reference;
  const bool staticPath = !options.OmitGeometry && StoresStaticPoints(options.Codec) && sequence.NumberOfPoints > 0;
  if (staticPath)
  {
    reference = StaticPoints(sequence, options.StaticWithin);
  }
  if (!reference && !options.OmitGeometry && method.Traits().PredictsCoefficients && options.PointsFromDisplacement)
  {
    reference = FindPointReference(sequence, arrays);
  }
  const std::optional<std::vector<double>> implied =
    reference && reference->Static() && sequence.Structure ? ImpliedPoints(*sequence.Structure) : std::nullopt;
  std::optional<SideChunk> points;
  const std::vector<double>* exactPoints = nullptr; // those of a PREF chunk
  // The cells' traversals, built for the first coder that asks: one without
  // exact points serves PBND and then the arrays.
  std::optional<BlockMesh> plainMesh, exactMesh;
  if (implied && SameInPointType(*implied, reference->Points, sequence.PointType))
  {
    points = SideChunk{ chunk::TreePoints, {} }; // image and rectilinear grids: the TREE holds their points
  }
  else if (!reference && staticPath && sequence.NumberOfFrames() == 1 && options.StaticWithin > 0.0)
  {
    reference = FirstFramePoints(sequence);
    Bytes exact = SerializePointReference(*reference, sequence.PointType);
    plainMesh.emplace(sequence.Cells, sequence.NumberOfPoints);
    std::optional<Bytes> bounded = SerializeBoundedPoints(sequence, options.StaticWithin, *plainMesh);
    const bool smaller = bounded && bounded->size() < exact.size();
    points = SideChunk{ smaller ? chunk::BoundedPoints : chunk::PointReference, smaller ? std::move(*bounded) : std::move(exact) };
    exactPoints = smaller ? nullptr : &reference->Points;
  }
  else if (reference)
  {
    points = SideChunk{ chunk::PointReference, SerializePointReference(*reference, sequence.PointType) };
    exactPoints = &reference->Points;
  }
  FromArray = points.has_value();
  if (exactPoints)
  {
    exactMesh.emplace(sequence.Cells, sequence.NumberOfPoints, ExactPoints{ exactPoints, sequence.PointType });
  }
  else if (!plainMesh)
  {
    plainMesh.emplace(sequence.Cells, sequence.NumberOfPoints);
  }
  SideChunks = SideChunksOf(
    sequence, arrays, std::move(points), exactPoints ? *exactMesh : *plainMesh, options.CodedCells.get());
  Bounds = BoundsOf(sequence.Trajectories);
  ReleaseFreedMemory(); // the connectivity coder's tables
  if (progress)
  {
    progress(0.05);
  }
  const auto stage = [&progress](double p)
  {
    if (progress)
    {
      progress(0.05 + 0.95 * p);
    }
  };
  if (method.Traits().SpansBlocks && !options.OmitGeometry)
  {
    throw InputError(std::string(method.Name()) + " codes a whole sequence of blocks (EncodeBlocksToTarget)");
  }
  // An empty block, an M-OPCA block whose geometry is in OBJS, or points
  // that are a reference plus a displacement array code no geometry.
  if (sequence.NumberOfPoints > 0 && !options.OmitGeometry && !FromArray)
  {
    Analysis = method.Analyse(sequence, options, stage);
    Prediction = PredictionFor(options.Codec, AnyCellJoinsPoints(sequence.Cells), sequence.NumberOfPoints, options);
  }
  ReleaseFreedMemory(); // the analysis's
  if (Prediction.NeedsMesh())
  {
    // The plan depends on the mesh and the clusters only: once for every
    // rate. The coders read the plan alone, so the mesh (a tenth or more of
    // a large sequence's memory) is freed once it is made.
    int clusters = 0;
    const std::vector<int> labels = Analysis->PointClusters(clusters);
    Plan.emplace(PlanOverMesh(sequence, labels, clusters));
    ReleaseFreedMemory(); // the mesh's, before the coders' (other threads') blocks
  }
  stage(1.0);
}

std::vector<int> SequenceEncoder::PointClusters() const
{
  int clusters = 0;
  return Analysis ? Analysis->PointClusters(clusters) : std::vector<int>{};
}

std::vector<std::int64_t> SequenceEncoder::ComponentsAt(const Rate& rate) const
{
  return Analysis ? Analysis->ComponentsAt(rate) : std::vector<std::int64_t>{};
}

EncodedFile SequenceEncoder::Encode(const Rate& rate, const VertexCorrections* corrections) const
{
  return Encoded(rate, corrections, nullptr, Prediction).File;
}

EncodedFile SequenceEncoder::EncodeWithPrediction(
  const Rate& rate, CoefficientPrediction coefficients, const VertexCorrections* corrections) const
{
  // The trials' cluster payloads are coded with the block's own prediction: none are reused.
  return Encoded(rate, corrections, nullptr, Prediction.Replaced(coefficients)).File;
}

SequenceEncoder::Measured SequenceEncoder::EncodeMeasured(const Rate& rate, ClusterTrials& trials) const
{
  return Encoded(rate, nullptr, &trials, Prediction);
}

SequenceEncoder::Measured SequenceEncoder::Encoded(const Rate& rate, const VertexCorrections* corrections,
  ClusterTrials* trials, const BlockPrediction& prediction) const
{
  const ScopedThreads threads(Settings.Threads);
  Measured out;
  if (!Analysis)
  {
    BlockGeometry none;
    none.Codec = Settings.Codec;
    out.File = WriteBlockFile(Source, SideChunks, Bounds, rate, none, corrections);
    return out;
  }
  BlockAnalysis::Coded coded = Analysis->Encode(rate, prediction.With(std::nullopt, Plan), trials);
  out.Errors = std::move(coded.Errors);
  out.File = WriteBlockFile(
    Source, SideChunks, Bounds, rate, WithPrediction(std::move(coded.Geometry), prediction), corrections);
  return out;
}

} // namespace animgc
