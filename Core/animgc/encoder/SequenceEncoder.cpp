#include "animgc/encoder/SequenceEncoder.h"

#include "animgc/Errors.h"
#include "animgc/analysis/Segmentation.h"
#include "animgc/format/Container.h"
#include "animgc/format/SideChunks.h"
#include "animgc/parallel/Threads.h"

#include <numeric>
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

EncoderOptions AnalysedForOneRate(const EncoderOptions& options)
{
  EncoderOptions analysed = options;
  analysed.Clustered.KeptEnergy = options.Rate.EnergyThreshold;
  analysed.Clustered.KeptComponents = options.Rate.Components;
  return analysed;
}

ClusteredSettings ClusteringOf(const EncoderOptions& options, std::vector<int> objectLabels)
{
  ClusteredSettings settings = options.Clustered;
  settings.Method = options.Codec == Method::SCPCA ? Clusterer::Subtractive : Clusterer::ReconstructionError;
  if (options.Codec == Method::OPCA)
  {
    settings.Method = Clusterer::Fixed;
    settings.Labels = std::move(objectLabels);
  }
  return settings;
}

bool AnyCellJoinsPoints(const Topology& cells)
{
  for (const CellList& list : cells.Lists)
  {
    for (std::size_t c = 1; c < list.Offsets.size(); ++c)
    {
      if (list.Offsets[c] - list.Offsets[c - 1] >= 2)
      {
        return true;
      }
    }
  }
  return false;
}

BlockPrediction PredictionFor(Method codec, bool pointsHaveNeighbours, std::int64_t numberOfPoints, const EncoderOptions& options)
{
  BlockPrediction p;
  if (numberOfPoints == 0 ||
    !(codec == Method::PCA || codec == Method::CPCA || codec == Method::SCPCA || codec == Method::OPCA))
  {
    return p;
  }
  p.Coefficients = pointsHaveNeighbours ? options.Prediction : CoefficientPrediction::None;
  p.Temporal = options.TemporalPrediction;
  if (p.NeedsMesh() || p.Temporal)
  {
    p.Payload = SerializePrediction(p.Coefficients, p.Temporal);
  }
  return p;
}

namespace
{
/// PRED before the geometry payload when the block predicts.
void AddPredictionChunk(BlockGeometry& g, const BlockPrediction& prediction)
{
  if (!prediction.Payload.empty())
  {
    g.Chunks.push_back({ chunk::Prediction, &prediction.Payload });
  }
}
}

BlockGeometry GeometryOf(const PcaEncoding& pca, const BlockPrediction& prediction)
{
  BlockGeometry g;
  g.Codec = Method::PCA;
  AddPredictionChunk(g, prediction);
  g.Chunks.push_back({ chunk::PcaGeometry, &pca.Payload });
  g.Components = pca.Components;
  g.RetainedEnergyPercent = pca.RetainedEnergyPercent;
  return g;
}

BlockGeometry GeometryOf(Method codec, const ClusteredEncoding& clustered, const BlockPrediction& prediction)
{
  BlockGeometry g;
  g.Codec = codec;
  AddPredictionChunk(g, prediction);
  g.Chunks.push_back({ chunk::ClusteredGeometry, &clustered.Payload });
  g.ComponentsPerCluster = clustered.ComponentsPerCluster;
  for (int c : clustered.ComponentsPerCluster)
  {
    g.Components += c;
  }
  return g;
}

BlockGeometry GeometryOf(const SvdEncoding& layered)
{
  BlockGeometry g;
  g.Codec = Method::SVD;
  g.LastChunks.push_back({ chunk::SvdBase, &layered.Base });
  for (const Bytes& layer : layered.Spatial)
  {
    g.LastChunks.push_back({ chunk::SvdSpatial, &layer });
  }
  for (const Bytes& layer : layered.Temporal)
  {
    g.LastChunks.push_back({ chunk::SvdTemporal, &layer });
  }
  for (const Bytes& layer : layered.Quality)
  {
    g.LastChunks.push_back({ chunk::SvdQuality, &layer });
  }
  g.Components = layered.Components;
  g.RetainedEnergyPercent = layered.RetainedEnergyPercent;
  return g;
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

SequenceEncoder::SequenceEncoder(const Sequence& sequence, const EncoderOptions& options, const ProgressCallback& progress)
  : Source(sequence)
  , Settings(options)
{
  const ScopedThreads threads(options.Threads);
  if (sequence.NumberOfPoints < 0 || sequence.NumberOfFrames() < 1)
  {
    throw InputError("the sequence is empty");
  }
  const ArrayBounds arrays = ArrayBoundsOf(sequence, options);
  SideChunks = SideChunksOf(sequence, arrays);
  const bool mayDerive = options.PointsFromDisplacement && !options.OmitGeometry && !UsesObjects(options.Codec) &&
    options.Codec != Method::SVD;
  if (mayDerive)
  {
    if (const std::optional<PointReference> reference = FindPointReference(sequence, arrays))
    {
      SideChunks.push_back({ chunk::PointReference, SerializePointReference(*reference, sequence.PointType) });
      FromArray = true;
    }
  }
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
  if (UsesObjects(options.Codec) && !options.OmitGeometry)
  {
    throw InputError(std::string(MethodName(options.Codec)) + " codes a whole sequence of blocks (EncodeBlocksToTarget)");
  }
  if (sequence.NumberOfPoints == 0 || options.OmitGeometry || FromArray)
  {
    // An empty block, an M-OPCA block whose geometry is in OBJS, or points
    // that are a reference plus a displacement array.
  }
  else if (options.Codec == Method::PCA)
  {
    Spectrum = sequence.Trajectories.Visit(
      [&](const auto& b) { return PcaSpectrum(b, SelectableSpectrum(options.Clustered)); });
  }
  else if (options.Codec == Method::SVD)
  {
    SvdInput = &sequence.Trajectories.AsDouble(WidenedForSvd);
    Svd = AnalyzeSvd(*SvdInput, sequence.Cells, options.Svd);
  }
  else
  {
    std::vector<int> objects;
    if (options.Codec == Method::OPCA)
    {
      objects = ObjectLabels(sequence, options.MinimumObjectPoints);
    }
    const ClusteredSettings clustering = ClusteringOf(options, std::move(objects));
    Clusters = sequence.Trajectories.Visit([&](const auto& b) { return AnalyzeClusters(b, clustering, stage); });
  }
  if (!options.OmitGeometry && !FromArray)
  {
    Prediction = PredictionFor(options.Codec, AnyCellJoinsPoints(sequence.Cells), sequence.NumberOfPoints, options);
  }
  ReleaseFreedMemory(); // the analysis's
  if (Prediction.NeedsMesh())
  {
    // The plan depends on the mesh and the clusters only: once for every
    // rate. The coders read the plan alone, so the mesh (a tenth or more of
    // a large sequence's memory) is freed once it is made.
    Plan.emplace(options.Codec == Method::PCA
        ? PlanOverMesh(sequence, std::vector<int>(static_cast<std::size_t>(sequence.NumberOfPoints), 0), 1)
        : PlanOverMesh(sequence, Clusters.Labels, static_cast<int>(Clusters.Clusters.size())));
    ReleaseFreedMemory(); // the mesh's, before the coders' (other threads') blocks
  }
  stage(1.0);
}

std::vector<std::int64_t> ComponentsAt(
  Method codec, const PrincipalTrajectories& spectrum, const ClusterModel& clusters, const Rate& rate)
{
  std::vector<std::int64_t> kept;
  if (codec == Method::PCA)
  {
    kept.push_back(ComponentsAtRate(spectrum, rate));
  }
  else if (codec != Method::SVD)
  {
    for (const ClusterModel::Cluster& cluster : clusters.Clusters)
    {
      kept.push_back(ComponentsAtRate(cluster.Pca, rate));
    }
  }
  return kept;
}

std::vector<std::int64_t> SequenceEncoder::ComponentsAt(const Rate& rate) const
{
  if (Source.NumberOfPoints == 0 || Settings.OmitGeometry || FromArray)
  {
    return {};
  }
  return animgc::ComponentsAt(Settings.Codec, Spectrum, Clusters, rate);
}

EncodedFile SequenceEncoder::Encode(const Rate& rate, const VertexCorrections* corrections) const
{
  return Encoded(rate, corrections, nullptr).File;
}

SequenceEncoder::Measured SequenceEncoder::EncodeMeasured(const Rate& rate, ClusterTrials& trials) const
{
  return Encoded(rate, nullptr, &trials);
}

SequenceEncoder::Measured SequenceEncoder::Encoded(
  const Rate& rate, const VertexCorrections* corrections, ClusterTrials* trials) const
{
  const ScopedThreads threads(Settings.Threads);
  Measured out;
  if (Source.NumberOfPoints == 0 || Settings.OmitGeometry || FromArray)
  {
    BlockGeometry none;
    none.Codec = Settings.Codec;
    out.File = WriteBlockFile(Source, SideChunks, Bounds, rate, none, corrections);
    return out;
  }
  if (Settings.Codec == Method::PCA)
  {
    PcaGeometry geometry;
    const PcaEncoding pca = Source.Trajectories.Visit(
      [&](const auto& b)
      { return EncodePcaGeometry(b, rate, {}, &Spectrum, Prediction.With(std::nullopt, Plan), trials ? &geometry : nullptr); });
    if (trials)
    {
      std::vector<std::int64_t> everyRow(static_cast<std::size_t>(Source.NumberOfPoints));
      std::iota(everyRow.begin(), everyRow.end(), std::int64_t(0));
      out.Errors = trials->MeasureOf(geometry, everyRow);
    }
    out.File = WriteBlockFile(Source, SideChunks, Bounds, rate, GeometryOf(pca, Prediction), corrections);
    return out;
  }
  if (Settings.Codec == Method::SVD)
  {
    const SvdEncoding layered = EncodeSvdGeometry(*SvdInput, Svd, rate, Settings.Allocation);
    out.File = WriteBlockFile(Source, SideChunks, Bounds, rate, GeometryOf(layered), corrections);
    return out;
  }
  const ClusteredEncoding clustered = Source.Trajectories.Visit(
    [&](const auto& b)
    {
      return EncodeClusteredGeometry(
        b, Clusters, rate, Settings.Allocation, nullptr, Prediction.With(std::nullopt, Plan), trials);
    });
  if (trials)
  {
    out.Errors = clustered.Errors;
  }
  out.File = WriteBlockFile(
    Source, SideChunks, Bounds, rate, GeometryOf(Settings.Codec, clustered, Prediction), corrections);
  return out;
}

} // namespace animgc
