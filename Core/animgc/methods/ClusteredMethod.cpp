// The clustered methods as geometry methods, chunk CPCA: CPCA (Sattler et
// al., clusters by reconstruction error), S-CPCA (thesis 2.4, subtractive
// clustering) and OPCA (thesis 4.4, the objects as fixed clusters).
#include "animgc/methods/GeometryMethod.h"

#include "animgc/Errors.h"
#include "animgc/analysis/Segmentation.h"

namespace animgc
{

namespace
{
/// The clustering of a clustered method (OPCA with the given object labels of the rows).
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

BlockGeometry ClusteredBlockGeometry(Method codec, ClusteredEncoding clustered)
{
  BlockGeometry g;
  g.Codec = codec;
  g.Chunks.push_back({ chunk::ClusteredGeometry, std::move(clustered.Payload) });
  g.ComponentsPerCluster = clustered.ComponentsPerCluster;
  for (int c : clustered.ComponentsPerCluster)
  {
    g.Components += c;
  }
  return g;
}

class ClusterAnalysis : public BlockAnalysis
{
public:
  std::vector<std::int64_t> ComponentsAt(const Rate& rate) const override
  {
    std::vector<std::int64_t> kept;
    for (const ClusterModel::Cluster& cluster : Clusters.Clusters)
    {
      kept.push_back(ComponentsAtRate(cluster.Pca, rate));
    }
    return kept;
  }
  std::vector<int> PointClusters(int& clusters) const override
  {
    clusters = static_cast<int>(Clusters.Clusters.size());
    return Clusters.Labels;
  }

protected:
  explicit ClusterAnalysis(const EncoderOptions& options)
    : Codec(options.Codec)
    , Allocation(options.Allocation)
  {
  }
  Method Codec;
  BitAllocation Allocation;
  ClusterModel Clusters;
};

class SerialClusters final : public ClusterAnalysis
{
public:
  SerialClusters(const Sequence& sequence, const EncoderOptions& options, const ProgressCallback& progress)
    : ClusterAnalysis(options)
    , Source(sequence)
  {
    std::vector<int> objects;
    if (options.Codec == Method::OPCA)
    {
      objects = ObjectLabels(sequence, options.MinimumObjectPoints);
    }
    const ClusteredSettings clustering = ClusteringOf(options, std::move(objects));
    Clusters = sequence.Trajectories.Visit([&](const auto& b) { return AnalyzeClusters(b, clustering, progress); });
  }
  Coded Encode(const Rate& rate, const GeometryPrediction& prediction, ClusterTrials* trials) const override
  {
    ClusteredEncoding clustered = Source.Trajectories.Visit([&](const auto& b)
      { return EncodeClusteredGeometry(b, Clusters, rate, Allocation, nullptr, prediction, trials); });
    Coded out;
    if (trials)
    {
      out.Errors = clustered.Errors;
    }
    out.Geometry = ClusteredBlockGeometry(Codec, std::move(clustered));
    return out;
  }

private:
  const Sequence& Source;
};

class PiecesClusters final : public ClusterAnalysis
{
public:
  explicit PiecesClusters(const PieceInput& input)
    : ClusterAnalysis(input.Options)
    , Stored(GatherOwnedRows(input))
  {
    std::vector<int> objectLabels;
    if (input.Options.Codec == Method::OPCA)
    {
      // The objects are the connected components of the file's cells, found on rank 0.
      Eigen::MatrixXd objects(0, 1);
      OnRoot(input.Comm,
        [&]
        {
          const std::vector<std::int32_t> components = ConnectedComponents(input.NumberOfPoints, input.Side.Cells);
          objects = Eigen::Map<const Eigen::Matrix<std::int32_t, Eigen::Dynamic, 1>>(
            components.data(), static_cast<Eigen::Index>(components.size()))
                      .cast<double>();
        });
      const Eigen::MatrixXd mine = RowsFromRoot(objects, Stored.Share);
      for (Eigen::Index i = 0; i < mine.rows(); ++i)
      {
        objectLabels.push_back(static_cast<int>(mine(i, 0)));
      }
    }
    Clusters = AnalyzeClusters(
      Stored.Rows, ClusteringOf(input.Options, std::move(objectLabels)), input.Progress, &Stored.Share);
  }
  Coded Encode(const Rate& rate, const GeometryPrediction& prediction, ClusterTrials*) const override
  {
    Coded out;
    out.Geometry = ClusteredBlockGeometry(
      Codec, EncodeClusteredGeometry(Stored.Rows, Clusters, rate, Allocation, &Stored.Share, prediction));
    return out;
  }

private:
  OwnedRows Stored;
};

ClusteredGeometry DecodeClusteredBlock(ByteReader& reader, Eigen::Index numberOfPoints, Eigen::Index numberOfFrames,
  const GeometryPrediction& prediction, const std::vector<int>* previousLabels)
{
  return DecodeClusteredGeometry(reader, numberOfPoints, numberOfFrames, prediction, previousLabels);
}

class ClusteredMethod final : public GeometryMethod
{
public:
  explicit ClusteredMethod(Method id)
    : Number(id)
  {
  }
  Method Id() const override { return Number; }
  const char* Name() const override
  {
    return Number == Method::CPCA ? "CPCA" : Number == Method::SCPCA ? "S-CPCA" : "OPCA";
  }
  MethodTraits Traits() const override { return CoefficientMethodTraits(); }
  std::vector<std::string> ChunkTypes() const override { return { chunk::Prediction, chunk::ClusteredGeometry }; }
  std::unique_ptr<BlockAnalysis> Analyse(
    const Sequence& sequence, const EncoderOptions& options, const ProgressCallback& progress) const override
  {
    return std::make_unique<SerialClusters>(sequence, options, progress);
  }
  std::string RefusesPieces(const EncoderOptions& options) const override
  {
    return Number == Method::OPCA && options.MinimumObjectPoints > 0
      ? "a parallel run keeps every connected component as an object: MinimumObjectPoints must be 0"
      : "";
  }
  std::unique_ptr<BlockAnalysis> AnalysePieces(const PieceInput& input) const override
  {
    return std::make_unique<PiecesClusters>(input);
  }
  std::unique_ptr<BlockDecoder> Decoder() const override
  {
    return CoefficientDecoder(chunk::ClusteredGeometry, DecodeClusteredBlock);
  }

private:
  Method Number;
};
}

std::unique_ptr<GeometryMethod> MakeClusteredMethod(Method id)
{
  return std::make_unique<ClusteredMethod>(id);
}

} // namespace animgc
