// The spatio-temporally scalable SVD (thesis chapter 3) as a geometry
// method: chunks SVDB, then SVDS, SVDT and SVDQ last in the block, so that
// a file cut short keeps its lower layers.
#include "animgc/methods/GeometryMethod.h"

#include "animgc/Errors.h"
#include "animgc/coding/RangeCoder.h"

#include <algorithm>

namespace animgc
{

namespace
{
BlockGeometry SvdBlockGeometry(SvdEncoding layered)
{
  BlockGeometry g;
  g.Codec = Method::SVD;
  g.LastChunks.push_back({ chunk::SvdBase, std::move(layered.Base) });
  for (Bytes& layer : layered.Spatial)
  {
    g.LastChunks.push_back({ chunk::SvdSpatial, std::move(layer) });
  }
  for (Bytes& layer : layered.Temporal)
  {
    g.LastChunks.push_back({ chunk::SvdTemporal, std::move(layer) });
  }
  for (Bytes& layer : layered.Quality)
  {
    g.LastChunks.push_back({ chunk::SvdQuality, std::move(layer) });
  }
  g.Components = layered.Components;
  g.RetainedEnergyPercent = layered.RetainedEnergyPercent;
  return g;
}

class SerialSvd final : public BlockAnalysis
{
public:
  SerialSvd(const Sequence& sequence, const EncoderOptions& options)
    : Allocation(options.Allocation)
    , Input(&sequence.Trajectories.AsDouble(Widened)) // SVD reads B in double
  {
    Svd = AnalyzeSvd(*Input, sequence.Cells, options.Svd);
  }
  std::vector<std::int64_t> ComponentsAt(const Rate&) const override { return {}; }
  Coded Encode(const Rate& rate, const GeometryPrediction&, ClusterTrials*) const override
  {
    Coded out;
    out.Geometry = SvdBlockGeometry(EncodeSvdGeometry(*Input, Svd, rate, Allocation));
    return out;
  }

private:
  BitAllocation Allocation;
  Eigen::MatrixXd Widened;           // a float32 B's values as doubles
  const Eigen::MatrixXd* Input;      // B's doubles, or Widened
  SvdModel Svd;
};

class PiecesSvd final : public BlockAnalysis
{
public:
  explicit PiecesSvd(const PieceInput& input)
    : Allocation(input.Options.Allocation)
    , Stored(GatherOwnedRows(input))
  {
    // The spectrum over all rows; rank 0 decomposes the file's cells into spatial layers.
    Svd = AnalyzeSvd(Stored.Rows, {}, input.Options.Svd, &Stored.Share);
    OnRoot(input.Comm,
      [&] { Svd.Spatial = DecomposeSpatialLayers(input.Side.Cells, input.NumberOfPoints, input.Options.Svd.SpatialLayers); });
    ReportProgress(input.Progress, 1.0);
  }
  std::vector<std::int64_t> ComponentsAt(const Rate&) const override { return {}; }
  Coded Encode(const Rate& rate, const GeometryPrediction&, ClusterTrials*) const override
  {
    Coded out;
    out.Geometry = SvdBlockGeometry(EncodeSvdGeometry(Stored.Rows, Svd, rate, Allocation, &Stored.Share));
    return out;
  }

private:
  BitAllocation Allocation;
  OwnedRows Stored;
  SvdModel Svd;
};

class SvdDecoder final : public BlockDecoder
{
public:
  bool Read(const Chunk& c, std::uint64_t bytesToEnd, const FileHeader& header, const Topology* cells,
    DecodedGeometry& out) override
  {
    if (c.Type == chunk::SvdBase)
    {
      if (out.Scalable || header.NumberOfPoints == 0 || !cells)
      {
        throw FormatError("unexpected SVDB chunk at offset " + std::to_string(c.Offset));
      }
      ByteReader r = c.Reader();
      const int layers = r.U8();
      // Every point's row of U is coded in the block's SVD chunks, at least
      // 5 bits per symbol: the points must fit those bytes before the
      // decomposition allocates per point.
      if (static_cast<std::uint64_t>(header.NumberOfPoints) / MaxSymbolsPerByte(5) > bytesToEnd + (1u << 10))
      {
        r.Fail(std::to_string(header.NumberOfPoints) + " points cannot be coded in " + std::to_string(bytesToEnd) +
          " bytes of SVD layers");
      }
      ByteReader base = c.Reader();
      out.Scalable = std::make_shared<ScalableGeometry>(base,
        DecomposeSpatialLayers(*cells, header.NumberOfPoints, std::max(layers, 1)), header.NumberOfFrames());
      out.Bytes += c.Size + ChunkOverhead;
      return true;
    }
    const bool layer = c.Type == chunk::SvdSpatial || c.Type == chunk::SvdTemporal || c.Type == chunk::SvdQuality;
    if (!layer || !out.Scalable)
    {
      return false;
    }
    ByteReader r = c.Reader();
    if (c.Type == chunk::SvdSpatial)
    {
      out.Scalable->AddSpatialLayer(r);
    }
    else if (c.Type == chunk::SvdTemporal)
    {
      out.Scalable->AddTemporalLayer(r);
    }
    else
    {
      out.Scalable->AddQualityLayer(r);
    }
    out.Bytes += c.Size + ChunkOverhead;
    return true;
  }
  void Finish(bool truncated, const std::string& where, DecodedGeometry& out) override
  {
    if (!out.Scalable)
    {
      return;
    }
    if (out.Scalable->Complete())
    {
      out.Geometry = ClusteredGeometry::FromPca(out.Scalable->Full());
    }
    else if (!truncated)
    {
      throw FormatError("SVD layers missing" + where);
    }
    out.Present = true;
  }
};

class SvdMethod final : public GeometryMethod
{
public:
  Method Id() const override { return Method::SVD; }
  const char* Name() const override { return "SVD"; }
  MethodTraits Traits() const override
  {
    MethodTraits t;
    t.RunsInPieces = true;
    return t;
  }
  std::vector<std::string> ChunkTypes() const override
  {
    return { chunk::SvdBase, chunk::SvdSpatial, chunk::SvdTemporal, chunk::SvdQuality };
  }
  std::unique_ptr<BlockAnalysis> Analyse(
    const Sequence& sequence, const EncoderOptions& options, const ProgressCallback&) const override
  {
    return std::make_unique<SerialSvd>(sequence, options);
  }
  std::unique_ptr<BlockAnalysis> AnalysePieces(const PieceInput& input) const override
  {
    return std::make_unique<PiecesSvd>(input);
  }
  std::unique_ptr<BlockDecoder> Decoder() const override { return std::make_unique<SvdDecoder>(); }
};
}

std::unique_ptr<GeometryMethod> MakeSvdMethod()
{
  return std::make_unique<SvdMethod>();
}

} // namespace animgc
