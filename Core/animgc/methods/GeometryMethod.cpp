#include "animgc/methods/GeometryMethod.h"

#include "animgc/Errors.h"
#include "animgc/coding/RangeCoder.h"
#include "animgc/methods/MethodTable.h"
#include "animgc/parallel/Threads.h"

#include <algorithm>

namespace animgc
{

namespace
{
std::vector<std::unique_ptr<GeometryMethod>>& Registry()
{
  static std::vector<std::unique_ptr<GeometryMethod>> methods = BuiltInMethods();
  return methods;
}
}

std::vector<int> BlockAnalysis::PointClusters(int& clusters) const
{
  clusters = 0;
  return {};
}

void BlockDecoder::Finish(bool, const std::string&, DecodedGeometry&) {}

std::string GeometryMethod::RefusesPieces(const EncoderOptions&) const
{
  if (Traits().RunsInPieces)
  {
    return "";
  }
  std::vector<const char*> parallel;
  for (const GeometryMethod* m : Methods())
  {
    if (m->Traits().RunsInPieces)
    {
      parallel.push_back(m->Name());
    }
  }
  std::string list;
  for (std::size_t i = 0; i < parallel.size(); ++i)
  {
    list += (i == 0 ? "" : (i + 1 == parallel.size() ? " or " : ", ")) + std::string(parallel[i]);
  }
  return "a parallel run compresses with " + list + ", not " + Name() + " (choose one of them, or compress in a serial run)";
}

std::unique_ptr<BlockAnalysis> GeometryMethod::AnalysePieces(const PieceInput&) const
{
  throw InputError(RefusesPieces({}));
}

std::vector<const GeometryMethod*> Methods()
{
  std::vector<const GeometryMethod*> methods;
  for (const auto& m : Registry())
  {
    methods.push_back(m.get());
  }
  std::sort(methods.begin(), methods.end(),
    [](const GeometryMethod* a, const GeometryMethod* b) { return a->Id() < b->Id(); });
  return methods;
}

const GeometryMethod* FindMethod(Method id)
{
  for (const auto& m : Registry())
  {
    if (m->Id() == id)
    {
      return m.get();
    }
  }
  return nullptr;
}

const GeometryMethod& MethodOf(Method id)
{
  if (const GeometryMethod* m = FindMethod(id))
  {
    return *m;
  }
  throw InputError("unknown geometry method " + std::to_string(static_cast<int>(id)));
}

void RegisterMethod(std::unique_ptr<GeometryMethod> method)
{
  for (const auto& m : Registry())
  {
    if (m->Id() == method->Id() || std::string(m->Name()) == method->Name())
    {
      throw InputError(std::string("a geometry method with the number or name of ") + method->Name() + " exists");
    }
  }
  Registry().push_back(std::move(method));
}

bool IsRegisteredMethod(Method id)
{
  return FindMethod(id) != nullptr;
}

const char* MethodName(Method method)
{
  const GeometryMethod* m = FindMethod(method);
  return m ? m->Name() : "unknown";
}

bool UsesObjects(Method m)
{
  return MethodOf(m).Traits().SpansBlocks;
}

bool ReadsSinglePrecision(Method m)
{
  return MethodOf(m).Traits().ReadsSinglePrecision;
}

bool StoresStaticPoints(Method m)
{
  return !MethodOf(m).Traits().SpansBlocks;
}

BlockPrediction PredictionFor(
  Method codec, bool pointsHaveNeighbours, std::int64_t numberOfPoints, const EncoderOptions& options)
{
  BlockPrediction p;
  if (numberOfPoints == 0 || !MethodOf(codec).Traits().PredictsCoefficients)
  {
    return p;
  }
  p.Coefficients = pointsHaveNeighbours ? options.Prediction : CoefficientPrediction::None;
  p.Temporal = options.TemporalPrediction;
  p.CountedFromLog2 = options.CountedResidualsFromLog2;
  if (p.NeedsMesh() || p.Temporal)
  {
    p.Payload = p.SerializedPayload();
  }
  return p;
}

namespace
{
class CoefficientBlockDecoder final : public BlockDecoder
{
public:
  CoefficientBlockDecoder(
    const char* geometryChunk, CoefficientDecode decode, const char* sharedChunk, SharedCoefficientDecode sharedDecode)
    : GeometryChunk(geometryChunk)
    , SharedChunk(sharedChunk)
    , Decode(decode)
    , SharedDecode(sharedDecode)
  {
  }
  bool Read(const Chunk& c, std::uint64_t, const FileHeader& header, const Topology* cells, DecodedGeometry& out) override
  {
    if (c.Type == chunk::Prediction)
    {
      if (Prediction || out.Present || !cells || header.NumberOfPoints == 0)
      {
        throw FormatError("unexpected PRED chunk at offset " + std::to_string(c.Offset));
      }
      const PredictionChunk parsed = ParsePrediction(c.Reader());
      AlongMesh = parsed.Coefficients != CoefficientPrediction::None;
      Prediction = GeometryPrediction{ nullptr, parsed.Coefficients == CoefficientPrediction::LeastSquares,
        parsed.InTime, nullptr, parsed.CountedFromLog2 };
      out.Bytes += c.Size + ChunkOverhead;
      return true;
    }
    const bool shared = SharedChunk && c.Type == SharedChunk;
    if (c.Type != GeometryChunk && !shared)
    {
      return false;
    }
    if (out.Present || header.NumberOfPoints == 0 || (shared && AlongMesh))
    {
      throw FormatError("unexpected geometry chunk " + c.Type + " at offset " + std::to_string(c.Offset));
    }
    if (shared)
    {
      ByteReader r = c.Reader();
      const std::uint32_t back = SharedCoefficientsBlocksBack(r);
      if (!Earlier)
      {
        r.Fail("a block that takes an earlier block's coefficients, read without the blocks before it");
      }
      const ClusteredGeometry& key = Earlier(back);
      out.Geometry = SharedDecode(r, header.NumberOfPoints, header.NumberOfFrames(), Prediction.value_or(GeometryPrediction{}), key);
      out.Bytes += c.Size + ChunkOverhead;
      out.Present = true;
      return true;
    }
    // A prediction along the mesh reads a coefficient or a cluster label of
    // every point from this chunk, at least one binary decision each: a
    // block that claims more points than the chunk can hold gets no mesh
    // (whose tables its claim would size), and its decode fails on its counts.
    if (AlongMesh && cells && static_cast<std::uint64_t>(header.NumberOfPoints) <= MaxSymbolsPerByte(1) * c.Size)
    {
      if (!Mesh || Mesh->NumberOfPoints() != header.NumberOfPoints)
      {
        const ScopedThreads threads(DecoderThreads());
        Mesh = std::make_shared<const PredictionMesh>(*cells, header.NumberOfPoints);
      }
      Prediction->Mesh = Mesh.get();
    }
    else
    {
      Mesh.reset();
    }
    ByteReader r = c.Reader();
    out.Geometry =
      Decode(r, header.NumberOfPoints, header.NumberOfFrames(), Prediction.value_or(GeometryPrediction{}), PreviousLabels);
    out.Bytes += c.Size + ChunkOverhead;
    out.Present = true;
    return true;
  }

  void ReuseMesh(std::shared_ptr<const PredictionMesh> mesh) override { Mesh = std::move(mesh); }
  void TakeCoefficientsFrom(EarlierGeometry earlier) override { Earlier = std::move(earlier); }
  void TakeLabelsFrom(const std::vector<int>* labels) override { PreviousLabels = labels; }
  std::shared_ptr<const PredictionMesh> MeshUsed() const override { return Prediction && Prediction->Mesh ? Mesh : nullptr; }

private:
  const char* GeometryChunk;
  const char* SharedChunk;
  CoefficientDecode Decode;
  SharedCoefficientDecode SharedDecode;
  EarlierGeometry Earlier;
  const std::vector<int>* PreviousLabels = nullptr;
  bool AlongMesh = false; // PRED predicts the coefficients along the mesh
  std::shared_ptr<const PredictionMesh> Mesh;
  std::optional<GeometryPrediction> Prediction;
};
}

std::unique_ptr<BlockDecoder> CoefficientDecoder(
  const char* geometryChunk, CoefficientDecode decode, const char* sharedChunk, SharedCoefficientDecode sharedDecode)
{
  return std::make_unique<CoefficientBlockDecoder>(geometryChunk, decode, sharedChunk, sharedDecode);
}

bool TakesEarlierCoefficients(const std::string& chunkType)
{
  return chunkType == chunk::SharedPcaGeometry;
}

OwnedRows GatherOwnedRows(const PieceInput& input)
{
  OwnedRows out;
  out.Share = RowShare{ &input.Comm, {}, input.NumberOfPoints };
  out.Rows.resize(static_cast<Eigen::Index>(input.Owned.size()), 3 * input.NumberOfFrames);
  input.Local.Trajectories.Visit([&](const auto& b) { GatherRowsInto(b, input.Owned.data(), out.Rows); });
  for (Eigen::Index i : input.Owned)
  {
    out.Share.Rows.push_back(input.FileRows[static_cast<std::size_t>(i)]);
  }
  return out;
}

} // namespace animgc
