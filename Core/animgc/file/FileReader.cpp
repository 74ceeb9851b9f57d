#include "animgc/file/FileReader.h"

#include "animgc/DataTree.h"
#include "animgc/Errors.h"
#include "animgc/analysis/Segmentation.h"
#include "animgc/format/Container.h"
#include "animgc/file/SideChunks.h"
#include "animgc/methods/GeometryMethod.h"
#include "animgc/methods/MeshTraversal.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <numeric>
#include <optional>
#include <stdexcept>

namespace animgc
{

namespace
{
/// The trajectory matrix of points x frames from a function that writes a
/// frame's positions (3 per point).
template <typename Frame>
Eigen::MatrixXd FramesAsTrajectories(std::int64_t points, std::int64_t frames, const Frame& frame)
{
  Eigen::MatrixXd b(points, 3 * frames);
  std::vector<double> xyz(static_cast<std::size_t>(3 * points));
  for (std::int64_t f = 0; f < frames; ++f)
  {
    frame(f, xyz.data());
    for (std::int64_t i = 0; i < points; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        b(i, 3 * f + k) = xyz[static_cast<std::size_t>(3 * i + k)];
      }
    }
  }
  return b;
}

/// Whether type is one of method's geometry chunks.
bool IsGeometryChunkOf(Method method, const std::string& type)
{
  const std::vector<std::string> types = MethodOf(method).ChunkTypes();
  return std::find(types.begin(), types.end(), type) != types.end();
}

/// Whether type is a chunk of some method's geometry.
bool IsGeometryChunk(const std::string& type)
{
  const std::vector<const GeometryMethod*> methods = Methods();
  return std::any_of(methods.begin(), methods.end(),
    [&](const GeometryMethod* m) { return IsGeometryChunkOf(m->Id(), type); });
}

/// The side chunks of a block (TOPO or TPRV, ARAY, PREF, the array coders' BARY) into s; false for
/// another chunk. The caller refuses a second TOPO. mesh: the block's
/// cells once its TOPO is read, else null; previous: the block before, if any.
bool ReadSideChunk(const Chunk& c, const MethodTraits& method, CompressedSequence& s, const BlockMesh* mesh,
  const CompressedSequence* previous)
{
  if (c.Type == chunk::Topology)
  {
    s.SharedCells = std::make_shared<const Topology>(ParseTopology(c.Reader(), s.Header));
  }
  else if (c.Type == chunk::PreviousTopology)
  {
    if (!previous || c.Size != 0 || previous->Header.NumberOfPoints != s.Header.NumberOfPoints ||
      previous->Header.Kind != s.Header.Kind || previous->Cells().NumberOfCells() != s.Header.NumberOfCells)
    {
      throw FormatError("a TPRV chunk at offset " + std::to_string(c.Offset) +
        " without a previous block of as many points and cells");
    }
    s.SharedCells = previous->SharedCells;
    s.CellsOfPreviousBlock = true;
  }
  else if (c.Type == chunk::Tree)
  {
    if (s.Structure)
    {
      throw FormatError("second TREE chunk in a block at offset " + std::to_string(c.Offset));
    }
    s.Structure = std::make_shared<const TreeNode>(ParseTree(c.Reader()));
  }
  else if (c.Type == chunk::Array)
  {
    s.Arrays.push_back(ParseArray(c.Reader(), s.Header));
    s.Bounded.push_back(nullptr);
    s.ArrayBytes.push_back(c.Size + ChunkOverhead);
  }
  else if (c.Type == chunk::TreePoints)
  {
    if (s.Structure)
    {
      ValidateTree(*s.Structure, s.Header.NumberOfPoints, s.Header.NumberOfCells); // before its points are made
    }
    const std::optional<std::vector<double>> implied = s.Structure ? ImpliedPoints(*s.Structure) : std::nullopt;
    if (s.Reference || !StoresStaticPoints(s.Header.Codec) || c.Size != 0 || !implied ||
      implied->size() != static_cast<std::size_t>(3 * s.Header.NumberOfPoints) || s.Header.NumberOfPoints == 0)
    {
      throw FormatError("a PGRD chunk without the image or rectilinear grids of its points at offset " +
        std::to_string(c.Offset));
    }
    auto reference = std::make_shared<PointReference>();
    reference->Points = *implied;
    reference->Implied = true;
    if (s.Header.PointType == ScalarType::Float)
    {
      for (double& x : reference->Points)
      {
        x = static_cast<float>(x);
      }
    }
    s.Reference = std::move(reference);
    s.GeometryBytes += ChunkOverhead;
  }
  else if (c.Type == chunk::PointReference || c.Type == chunk::BoundedPoints)
  {
    if (s.Reference || s.Header.NumberOfPoints == 0 || !StoresStaticPoints(s.Header.Codec) ||
      (c.Type == chunk::BoundedPoints && s.Header.NumberOfFrames() != 1))
    {
      throw FormatError("unexpected " + c.Type + " chunk at offset " + std::to_string(c.Offset));
    }
    s.Reference = std::make_shared<PointReference>(c.Type == chunk::PointReference
        ? ParsePointReference(c.Reader(), s.Header)
        : ParseBoundedPoints(c.Reader(), s.Header, mesh));
    if (!s.Reference->Static() && !method.PredictsCoefficients)
    {
      throw FormatError("a displacement PREF chunk in a block of " + std::string(MethodName(s.Header.Codec)) +
        " at offset " + std::to_string(c.Offset));
    }
    s.GeometryBytes += c.Size + ChunkOverhead;
  }
  else if (const ArrayCoder* coder = ArrayCoderOfChunk(c.Type))
  {
    std::shared_ptr<const DecodedArray> bounded = ParseBoundedArray(c.Reader(), *coder, s.Header, mesh);
    ArrayTrack track;
    track.Info = bounded->Info;
    track.Constant = bounded->Constant;
    s.Arrays.push_back(std::move(track));
    s.Bounded.push_back(std::move(bounded));
    s.ArrayBytes.push_back(c.Size + ChunkOverhead);
  }
  else
  {
    return false;
  }
  return true;
}

/// One block's chunks: chunks[begin] is its HEAD or BLCK, the block ends
/// before end.
/// deferFrom: the file the chunks point into, to keep a coefficient
/// method's geometry chunks for DecodeGeometry instead of decoding them.
/// earlier: the decoded blocks before it, for a chunk that takes a key block's coefficients.
CompressedSequence ParseBlock(const std::vector<Chunk>& chunks, std::size_t begin, std::size_t end, bool truncated,
  const CompressedSequence* previous, KeptPredictionMesh& kept, const BlockDecoder::EarlierGeometry& earlier,
  std::shared_ptr<const Bytes> deferFrom = nullptr)
{
  CompressedSequence s;
  s.Header = ParseHeader(chunks[begin].Reader(), IsRegisteredMethod);
  s.Chunks.push_back({ chunks[begin].Type, chunks[begin].Offset, chunks[begin].Size });
  const GeometryMethod& method = MethodOf(s.Header.Codec);
  const MethodTraits traits = method.Traits();
  const std::unique_ptr<BlockDecoder> decoder = method.Decoder();
  decoder->TakeCoefficientsFrom(earlier);
  // A block decoded now follows blocks decoded before it (FromBytes; Open's first has none).
  decoder->TakeLabelsFrom(previous && !previous->GeometryDeferred() && previous->Header.Codec == s.Header.Codec
      ? &previous->Geometry.Labels : nullptr);
  DecodedGeometry decoded;
  std::shared_ptr<CompressedSequence::DeferredGeometry> deferred;
  const std::vector<std::string> geometryTypes = method.ChunkTypes();
  if (deferFrom && traits.PredictsCoefficients && !traits.SpansBlocks)
  {
    deferred = std::make_shared<CompressedSequence::DeferredGeometry>();
    deferred->Source = std::move(deferFrom);
  }
  bool deferredGeometry = false; // a geometry chunk (not PRED alone) was kept
  // The block's bytes from each chunk on, framing included.
  std::vector<std::uint64_t> bytesToEnd(end - begin + 1, 0);
  for (std::size_t i = end; i-- > begin;)
  {
    bytesToEnd[i - begin] = bytesToEnd[i - begin + 1] + chunks[i].Size + ChunkOverhead;
  }
  bool haveTopology = false;
  std::optional<BlockMesh> mesh; // once TOPO is read; it refers to the shared cells
  for (std::size_t i = begin + 1; i < end; ++i)
  {
    const Chunk& c = chunks[i];
    s.Chunks.push_back({ c.Type, c.Offset, c.Size });
    const bool topology = c.Type == chunk::Topology || c.Type == chunk::PreviousTopology;
    if (topology && haveTopology)
    {
      throw FormatError("second TOPO chunk in a block at offset " + std::to_string(c.Offset));
    }
    if (ReadSideChunk(c, traits, s, mesh ? &*mesh : nullptr, previous))
    {
      haveTopology = haveTopology || topology;
      if (topology && kept.Mesh && kept.Cells == s.SharedCells)
      {
        decoder->ReuseMesh(kept.Mesh);
      }
      // The arrays after a PREF may be predicted from the points at their
      // coordinates (the encoder puts it first; older files, after them).
      if (haveTopology && (topology || c.Type == chunk::PointReference))
      {
        const bool exact = s.Reference && s.Reference->Bound == 0.0 && !s.Reference->Implied;
        mesh.emplace(s.Cells(), s.Header.NumberOfPoints,
          ExactPoints{ exact ? &s.Reference->Points : nullptr, s.Header.PointType });
      }
    }
    else if (deferred && std::find(geometryTypes.begin(), geometryTypes.end(), c.Type) != geometryTypes.end())
    {
      deferred->Chunks.push_back(c);
      deferred->BytesToEnd.push_back(bytesToEnd[i - begin]);
      deferred->WithCells.push_back(haveTopology);
      s.GeometryBytes += c.Size + ChunkOverhead;
      deferredGeometry = deferredGeometry || c.Type != chunk::Prediction;
    }
    else if (decoder->Read(c, bytesToEnd[i - begin], s.Header, haveTopology ? &s.Cells() : nullptr, decoded))
    {
    }
    else if (c.Type == chunk::Corrections)
    {
      ByteReader r = c.Reader();
      s.Corrections = VertexCorrections::Parse(r, s.Header.NumberOfPoints, s.Header.NumberOfFrames());
    }
    else if (c.Type == chunk::EncoderInfo)
    {
      ByteReader r = c.Reader();
      s.EncoderVersion = r.String();
    }
    else if (c.Type == chunk::ObjectMap && traits.SpansBlocks && s.ObjectMap.empty())
    {
      s.ObjectMap.assign(c.Payload, c.Payload + c.Size);
    }
    else if (IsGeometryChunk(c.Type))
    {
      throw FormatError("unexpected " + c.Type + " chunk at offset " + std::to_string(c.Offset));
    }
    else if (c.Type[0] >= 'A' && c.Type[0] <= 'Z')
    {
      throw FormatError("unexpected or unknown critical chunk " + c.Type + " at offset " + std::to_string(c.Offset) +
        " (written by a newer AnimGC?)");
    }
  }
  const std::string where = " in the block at offset " + std::to_string(chunks[begin].Offset);
  if (traits.SpansBlocks && s.ObjectMap.empty())
  {
    throw FormatError("no OMAP chunk" + where);
  }
  if (!haveTopology)
  {
    throw FormatError("no TOPO chunk" + where);
  }
  if (s.Structure)
  {
    ValidateTree(*s.Structure, s.Header.NumberOfPoints, s.Header.NumberOfCells);
  }
  bool haveGeometry = false;
  if (deferred && !deferred->Chunks.empty())
  {
    deferred->Where = where;
    s.Deferred = std::move(deferred);
    haveGeometry = deferredGeometry; // its chunks' own checks wait for DecodeGeometry
  }
  else
  {
    decoder->Finish(truncated, where, decoded);
    s.Geometry = std::move(decoded.Geometry);
    s.Scalable = std::move(decoded.Scalable);
    s.GeometryBytes += decoded.Bytes;
    haveGeometry = decoded.Present;
    if (std::shared_ptr<const PredictionMesh> used = decoder->MeshUsed())
    {
      kept = { s.SharedCells, std::move(used) };
    }
  }
  if (s.Reference && s.Reference->Static())
  {
    if (haveGeometry)
    {
      throw FormatError("static points beside a geometry chunk" + where);
    }
    haveGeometry = true;
  }
  else if (s.Reference)
  {
    const auto named = std::find_if(s.Arrays.begin(), s.Arrays.end(), [&](const ArrayTrack& t) {
      return t.Info.Where == Association::Point && t.Info.Name == s.Reference->Array && t.Info.Components == 3 &&
        (t.Info.Type == ScalarType::Float || t.Info.Type == ScalarType::Double) && !t.Constant;
    });
    if (haveGeometry || named == s.Arrays.end())
    {
      throw FormatError("the point reference's displacement array '" + s.Reference->Array + "' is missing" + where);
    }
    s.ReferenceArray = static_cast<std::size_t>(named - s.Arrays.begin());
    haveGeometry = true;
  }
  if (!haveGeometry && s.Header.NumberOfPoints > 0 && !traits.SpansBlocks)
  {
    throw FormatError("no geometry chunk" + where);
  }
  return s;
}

/// The block whose coefficients a chunk of the block after blocks[0 ..
/// index) takes (TakesEarlierCoefficients), blocksBack before it; previous:
/// the block before blocks[0], if any. It must code its own coefficients.
const CompressedSequence& KeyBlockOf(const std::vector<CompressedSequence>& blocks, std::size_t index,
  std::uint32_t blocksBack, const CompressedSequence* previous)
{
  const CompressedSequence* key = blocksBack <= index ? &blocks[index - blocksBack]
    : blocksBack == index + 1                         ? previous
                                                      : nullptr;
  const bool codesOwn = key && std::any_of(key->Chunks.begin(), key->Chunks.end(), [](const ChunkSummary& c)
    { return c.Type != chunk::Prediction && IsGeometryChunk(c.Type) && !TakesEarlierCoefficients(c.Type); });
  if (!codesOwn)
  {
    throw FormatError("block " + std::to_string(index + 1) + " takes the coefficients of the block " +
      std::to_string(blocksBack) + " before it, which codes none of its own");
  }
  return *key;
}

ObjectGeometry ParseObjects(const Chunk& c, const CompressedFile& f)
{
  ByteReader r = c.Reader();
  ObjectGeometry g;
  const std::uint64_t count = r.Count(9);
  for (std::uint64_t o = 0; o < count; ++o)
  {
    CodedObject object;
    object.Static = r.U8() != 0;
    const std::uint64_t blocks = r.Count(4);
    for (std::uint64_t k = 0; k < blocks; ++k)
    {
      const std::uint32_t b = r.U32();
      if (b >= f.Blocks.size() || (k > 0 && !(b > static_cast<std::uint32_t>(f.Locate(object.Frames.back()).first))))
      {
        r.Fail("object " + std::to_string(o) + " lists block " + std::to_string(b) + " out of order or range");
      }
      for (std::int64_t t = 0; t < f.Blocks[b].NumberOfFrames(); ++t)
      {
        object.Frames.push_back(f.FirstFrame[b] + t);
      }
    }
    const Bytes nested = r.Blob();
    try
    {
      object.Geometry = CompressedSequence::FromBytes(nested);
    }
    catch (const FormatError& e)
    {
      r.Fail("object " + std::to_string(o) + ": " + e.what());
    }
    const std::int64_t frames = object.Static ? 1 : static_cast<std::int64_t>(object.Frames.size());
    if (UsesObjects(object.Geometry.Header.Codec) || object.Geometry.NumberOfFrames() != frames ||
      object.Frames.empty())
    {
      r.Fail("object " + std::to_string(o) + " does not match its frames");
    }
    g.Objects.push_back(std::move(object));
  }
  if (!r.AtEnd())
  {
    r.Fail("unexpected bytes after the objects");
  }
  return g;
}

/// Resolves a block's OMAP: each connected component's object and rows.
void PlaceBlock(CompressedSequence& block, const std::shared_ptr<const ObjectGeometry>& objects)
{
  ByteReader r(block.ObjectMap.data(), block.ObjectMap.size(), "chunk OMAP of the block at frame " +
    std::to_string(block.FirstFrame));
  const std::uint8_t mode = r.U8();
  if (mode == 1)
  {
    // G-PCA: point p is row p of the one object.
    if (objects->Objects.size() != 1 || block.Header.NumberOfPoints > objects->Objects[0].Geometry.Header.NumberOfPoints ||
      !r.AtEnd())
    {
      r.Fail("an identity placement needs one object with rows for every point");
    }
    block.PointObject.assign(static_cast<std::size_t>(block.Header.NumberOfPoints), 0);
    block.PointRow.resize(static_cast<std::size_t>(block.Header.NumberOfPoints));
    std::iota(block.PointRow.begin(), block.PointRow.end(), 0);
    block.Objects = objects;
    return;
  }
  if (mode != 0)
  {
    r.Fail("unknown placement mode " + std::to_string(mode));
  }
  const std::vector<std::int32_t> components = ConnectedComponents(block.Header.NumberOfPoints, block.Cells());
  const std::uint64_t count = r.Count(12);
  const std::int32_t expected = components.empty() ? 0 : *std::max_element(components.begin(), components.end()) + 1;
  if (count != static_cast<std::uint64_t>(expected))
  {
    r.Fail("places " + std::to_string(count) + " components, the block has " + std::to_string(expected));
  }
  std::vector<ObjectPlacement> placement(count);
  for (ObjectPlacement& p : placement)
  {
    p.Object = static_cast<std::int32_t>(r.U32());
    const std::uint64_t firstRow = r.U64();
    if (p.Object < 0 || static_cast<std::size_t>(p.Object) >= objects->Objects.size())
    {
      r.Fail("a component refers to a missing object");
    }
    if (firstRow >= static_cast<std::uint64_t>(objects->Objects[static_cast<std::size_t>(p.Object)].Geometry.Header.NumberOfPoints))
    {
      r.Fail("a component starts past its object's rows");
    }
    p.FirstRow = static_cast<std::int64_t>(firstRow);
    const CodedObject& o = objects->Objects[static_cast<std::size_t>(p.Object)];
    for (std::int64_t f : { block.FirstFrame, block.FirstFrame + block.NumberOfFrames() - 1 })
    {
      if (!std::binary_search(o.Frames.begin(), o.Frames.end(), f))
      {
        r.Fail("a component's object is not present in the block's frames");
      }
    }
  }
  if (!r.AtEnd())
  {
    r.Fail("unexpected bytes after the placements");
  }
  block.PointObject.resize(components.size());
  block.PointRow.resize(components.size());
  std::vector<std::int64_t> next(placement.size());
  for (std::size_t c = 0; c < placement.size(); ++c)
  {
    next[c] = placement[c].FirstRow;
  }
  for (std::size_t p = 0; p < components.size(); ++p)
  {
    const std::size_t c = static_cast<std::size_t>(components[p]);
    block.PointObject[p] = placement[c].Object;
    block.PointRow[p] = next[c]++;
    if (block.PointRow[p] >= objects->Objects[static_cast<std::size_t>(placement[c].Object)].Geometry.Header.NumberOfPoints)
    {
      r.Fail("a component has more points than its object's rows");
    }
  }
  block.Objects = objects;
}
}

std::int64_t CodedObject::LocalFrame(std::int64_t f) const
{
  if (Static)
  {
    return 0;
  }
  return static_cast<std::int64_t>(std::lower_bound(Frames.begin(), Frames.end(), f) - Frames.begin());
}

CompressedFile CompressedFile::FromBytes(const Bytes& file, const CompressedSequence* previous)
{
  return Parse(file, previous, nullptr);
}

CompressedFile CompressedFile::Open(std::shared_ptr<const Bytes> file)
{
  const Bytes& bytes = *file;
  return Parse(bytes, nullptr, std::move(file));
}

void CompressedFile::DecodeBlock(std::size_t b)
{
  if (!Blocks[b].GeometryDeferred())
  {
    return;
  }
  const ClusteredGeometry* key = nullptr;
  if (Blocks[b].CoefficientsBlock >= 0)
  {
    const std::size_t k = static_cast<std::size_t>(Blocks[b].CoefficientsBlock);
    DecodeBlock(k); // a key codes its own coefficients: no further back
    key = &Blocks[k].Geometry;
  }
  const std::vector<int>* labels = nullptr;
  std::vector<int> decodedAlone; // the labels of a block that waits
  if (Blocks[b].LabelsBlock >= 0)
  {
    const CompressedSequence& coding = Blocks[static_cast<std::size_t>(Blocks[b].LabelsBlock)];
    labels = coding.GeometryDeferred() ? &(decodedAlone = coding.WaitingClusterLabels()) : &coding.Geometry.Labels;
  }
  Blocks[b].DecodeGeometry(&KeptMesh, key, labels);
  ReleaseMeshIfDone();
}

std::vector<int> CompressedSequence::WaitingClusterLabels() const
{
  if (!Deferred)
  {
    throw std::logic_error("the cluster labels of a decoded block are its geometry's");
  }
  for (const Chunk& c : Deferred->Chunks)
  {
    if (c.Type == chunk::ClusteredGeometry)
    {
      return DecodeClusterLabels(c.Reader(), Header.NumberOfPoints);
    }
  }
  throw FormatError("a block takes the cluster indices of a block without them" + Deferred->Where);
}

void CompressedFile::ReleaseMeshIfDone()
{
  if (KeptMesh.Mesh && std::none_of(Blocks.begin(), Blocks.end(), [this](const CompressedSequence& block)
                         { return block.GeometryDeferred() && block.SharedCells == KeptMesh.Cells; }))
  {
    KeptMesh = {};
  }
}

CompressedFile CompressedFile::OpenFile(const std::string& path)
{
  return Open(std::make_shared<const Bytes>(ReadWholeFile(path)));
}

CompressedFile CompressedFile::Parse(
  const Bytes& file, const CompressedSequence* previous, std::shared_ptr<const Bytes> deferFrom)
{
  std::uint64_t truncatedAt = 0;
  const std::vector<Chunk> chunks = ParseContainer(file, &truncatedAt);
  if (chunks.empty() || chunks.front().Type != chunk::Header)
  {
    throw FormatError("the first chunk at offset " + std::to_string(FilePreambleSize) + " is not HEAD");
  }
  // A file may end early in two places only: in an SVD file's enhancement
  // layers (the last block keeps the layers before the cut), or inside a
  // block after the first (its writer stopped while it appended a window:
  // the blocks before it are read). A cut anywhere else is an error.
  // The chunk the file ends in (at truncatedAt): a block's header tells
  // that the blocks before it are complete; else the last block is not.
  const bool cutInBlockHeader = truncatedAt > 0 && file.size() - truncatedAt >= 4 &&
    std::memcmp(file.data() + truncatedAt, chunk::Block, 4) == 0;
  const std::string& lastType = chunks.back().Type;
  const bool layersCut = truncatedAt > 0 && !cutInBlockHeader && (lastType == chunk::SvdBase ||
    lastType == chunk::SvdSpatial || lastType == chunk::SvdTemporal || lastType == chunk::SvdQuality);
  std::size_t completeChunks = chunks.size();
  if (truncatedAt > 0 && !layersCut && !cutInBlockHeader)
  {
    while (completeChunks > 1 && chunks[completeChunks - 1].Type != chunk::Block)
    {
      --completeChunks;
    }
    if (--completeChunks == 0)
    {
      throw FormatError("truncated file: it ends at offset " + std::to_string(file.size()) + " before its end chunk");
    }
  }
  CompressedFile f;
  f.FileBytes = file.size();
  // M-OPCA's objects come last, after every block (of those complete).
  const bool withObjects = chunks[completeChunks - 1].Type == chunk::Objects;
  const std::size_t blockChunks = completeChunks - (withObjects ? 1 : 0);
  std::size_t begin = 0;
  for (std::size_t i = 1; i <= blockChunks; ++i)
  {
    if (i < blockChunks && chunks[i].Type == chunk::Header)
    {
      throw FormatError("second HEAD chunk at offset " + std::to_string(chunks[i].Offset));
    }
    if (i < blockChunks && chunks[i].Type != chunk::Block)
    {
      continue;
    }
    const std::size_t index = f.Blocks.size();
    const auto earlier = [&f, index, previous](std::uint32_t back) -> const ClusteredGeometry&
    { return KeyBlockOf(f.Blocks, index, back, previous).Geometry; };
    // The first block is what the first frame needs: decoded at once.
    CompressedSequence block = ParseBlock(chunks, begin, i, layersCut && i == blockChunks,
      f.Blocks.empty() ? previous : &f.Blocks.back(), f.KeptMesh, earlier,
      f.Blocks.empty() ? nullptr : deferFrom);
    for (std::size_t k = begin + 1; k < i; ++k)
    {
      if (TakesEarlierCoefficients(chunks[k].Type) && IsGeometryChunkOf(block.Header.Codec, chunks[k].Type))
      {
        ByteReader r = chunks[k].Reader();
        const std::uint32_t back = SharedCoefficientsBlocksBack(r);
        const CompressedSequence& key = KeyBlockOf(f.Blocks, index, back, previous);
        if (key.Header.Codec != block.Header.Codec || key.Header.NumberOfPoints != block.Header.NumberOfPoints ||
          key.CoefficientsBlock >= 0)
        {
          // A key that took coefficients itself (a corrupt block of both chunks) would chain the decodes.
          r.Fail("the key block " + std::to_string(back) + " before is of another method or other points, or takes "
                 "another block's coefficients");
        }
        block.CoefficientsBlock = back <= index ? static_cast<std::int64_t>(index - back) : -1;
      }
      if (chunks[k].Type == chunk::ClusteredGeometry && IsGeometryChunkOf(block.Header.Codec, chunks[k].Type) &&
        block.Header.NumberOfPoints > 0 && TakesPreviousClusterLabels(chunks[k].Reader()))
      {
        // previous (FromBytes's, before the first block) is decoded: ParseBlock took its labels.
        const CompressedSequence* before = f.Blocks.empty() ? previous : &f.Blocks.back();
        if (!before || before->Header.Codec != block.Header.Codec ||
          before->Header.NumberOfPoints != block.Header.NumberOfPoints)
        {
          throw FormatError("the CPCA chunk at offset " + std::to_string(chunks[k].Offset) +
            " takes the cluster indices of the block before, which is of another method or other points, or none");
        }
        if (!f.Blocks.empty())
        {
          block.LabelsBlock = before->LabelsBlock >= 0 ? before->LabelsBlock : static_cast<std::int64_t>(index - 1);
        }
      }
    }
    if (!f.Blocks.empty() && block.Header.Codec != f.Blocks.front().Header.Codec && (UsesObjects(block.Header.Codec) || UsesObjects(f.Blocks.front().Header.Codec)))
    {
      throw FormatError("the block at offset " + std::to_string(chunks[begin].Offset) + " mixes M-OPCA with other methods");
    }
    block.FirstFrame = f.NumberOfFrames();
    if (!f.Blocks.empty())
    {
      const CompressedSequence& previous = f.Blocks.back();
      const bool sameRoot = !block.Structure == !previous.Structure &&
        (!block.Structure || block.Structure->Kind == previous.Structure->Kind);
      if (block.Header.Kind != previous.Header.Kind || !sameRoot || !(block.Header.Times.front() > f.Times.back()))
      {
        throw FormatError("the block at offset " + std::to_string(chunks[begin].Offset) +
          " does not continue the previous one (dataset kind or time values)");
      }
    }
    f.FirstFrame.push_back(f.NumberOfFrames());
    f.Times.insert(f.Times.end(), block.Header.Times.begin(), block.Header.Times.end());
    f.GeometryBytes += block.GeometryBytes;
    f.VertexFrames += block.Header.NumberOfPoints * block.NumberOfFrames();
    f.Chunks.insert(f.Chunks.end(), block.Chunks.begin(), block.Chunks.end());
    block.FileBytes = file.size();
    f.Blocks.push_back(std::move(block));
    begin = i;
  }
  f.ReleaseMeshIfDone();
  if (f.NumberOfFrames() > MaxFrames)
  {
    throw FormatError("the file holds more than " + std::to_string(MaxFrames) + " frames");
  }
  if (truncatedAt > 0 && !layersCut)
  {
    f.Truncation = "the file ends at offset " + std::to_string(file.size()) + ", inside block " +
      std::to_string(f.Blocks.size() + 1) + " (its writer stopped while it appended that block): the " +
      std::to_string(f.Blocks.size()) + " blocks before it, " + std::to_string(f.NumberOfFrames()) + " frames, are read";
  }
  if (layersCut)
  {
    const ScalableGeometry& g = *f.Blocks.back().Scalable;
    f.Truncation = "the file ends at offset " + std::to_string(truncatedAt) + ", before its end chunk: the last block holds spatial layers 1.." +
      std::to_string(g.DecodedSpatialLayers()) + " of " + std::to_string(g.SpatialLayerCount()) + " and temporal layers 1.." +
      std::to_string(g.DecodedTemporalLayers()) + " of " + std::to_string(g.TemporalLayerCount());
    if (g.QualityLayerCount() > 0)
    {
      f.Truncation += ", refinement planes " + std::to_string(g.DecodedQualityLayers()) + " of " +
        std::to_string(g.QualityLayerCount());
    }
  }
  const bool mopca = UsesObjects(f.Blocks.front().Header.Codec);
  if (mopca != withObjects)
  {
    throw FormatError(mopca ? "an M-OPCA or G-PCA file without its OBJS chunk" : "an OBJS chunk in a file that is neither M-OPCA nor G-PCA");
  }
  if (mopca)
  {
    const Chunk& objects = chunks.back();
    f.Chunks.push_back({ objects.Type, objects.Offset, objects.Size });
    f.GeometryBytes += objects.Size + ChunkOverhead;
    const auto geometry = std::make_shared<const ObjectGeometry>(ParseObjects(objects, f));
    for (CompressedSequence& block : f.Blocks)
    {
      PlaceBlock(block, geometry);
      f.GeometryBytes += block.ObjectMap.size() + ChunkOverhead;
    }
  }
  return f;
}

CompressedFile CompressedFile::FromFile(const std::string& path)
{
  return FromBytes(ReadWholeFile(path));
}

std::pair<std::size_t, std::int64_t> CompressedFile::Locate(std::int64_t f) const
{
  const auto next = std::upper_bound(FirstFrame.begin(), FirstFrame.end(), f);
  const std::size_t block = static_cast<std::size_t>(next - FirstFrame.begin()) - 1;
  return { block, f - FirstFrame[block] };
}

CompressedSequence CompressedSequence::FromBytes(const Bytes& file, const CompressedSequence* previous)
{
  CompressedFile f = CompressedFile::FromBytes(file, previous);
  if (f.Blocks.size() != 1)
  {
    throw FormatError("the file holds a block-isomorphic sequence of " + std::to_string(f.Blocks.size()) +
      " blocks; read it as a CompressedFile");
  }
  return std::move(f.Blocks.front());
}


ArrayValues CompressedSequence::ArrayAt(std::size_t a, std::int64_t f) const
{
  if (Bounded[a])
  {
    return Bounded[a]->Frame(f);
  }
  const ArrayTrack& t = Arrays[a];
  return t.Constant ? t.Frames.front() : t.Frames[static_cast<std::size_t>(f)];
}

void CompressedSequence::DecodeGeometry(KeptPredictionMesh* kept, const ClusteredGeometry* key, const std::vector<int>* labels)
{
  if (!Deferred)
  {
    return;
  }
  const DeferredGeometry& d = *Deferred;
  const std::unique_ptr<BlockDecoder> decoder = MethodOf(Header.Codec).Decoder();
  decoder->TakeLabelsFrom(labels);
  if (key)
  {
    // Its position was checked when the file was opened.
    decoder->TakeCoefficientsFrom([key](std::uint32_t) -> const ClusteredGeometry& { return *key; });
  }
  if (kept && kept->Mesh && kept->Cells == SharedCells)
  {
    decoder->ReuseMesh(kept->Mesh);
  }
  DecodedGeometry decoded;
  for (std::size_t k = 0; k < d.Chunks.size(); ++k)
  {
    if (!decoder->Read(d.Chunks[k], d.BytesToEnd[k], Header, d.WithCells[k] ? &Cells() : nullptr, decoded))
    {
      throw std::logic_error("a deferred chunk " + d.Chunks[k].Type + " its method does not read");
    }
  }
  decoder->Finish(false, d.Where, decoded);
  Geometry = std::move(decoded.Geometry);
  Scalable = std::move(decoded.Scalable);
  Deferred.reset();
  std::shared_ptr<const PredictionMesh> used = decoder->MeshUsed();
  if (kept && used)
  {
    *kept = { SharedCells, std::move(used) };
  }
}

namespace
{
void RequireGeometry(const CompressedSequence& s)
{
  if (s.GeometryDeferred())
  {
    throw std::logic_error("a block's geometry is used before CompressedFile::DecodeBlock decoded it");
  }
}

/// As RequireGeometry, and the geometry is complete (not SVD's lower layers alone).
void RequireFullGeometry(const CompressedSequence& s)
{
  RequireGeometry(s);
  if (!s.HasFullGeometry())
  {
    throw FormatError("the file holds only the lower SVD layers: no full-resolution frames");
  }
}
}

void CompressedSequence::FramePoints(std::int64_t f, double* xyz) const
{
  RequireFullGeometry(*this);
  if (Objects)
  {
    std::vector<std::int64_t> all(PointObject.size());
    std::iota(all.begin(), all.end(), 0);
    FramePoints(f, all, xyz);
    return;
  }
  // Without corrections to add first, the geometry's pieces round as they write.
  const bool roundedInPieces = !Reference && Corrections.Count() == 0 && Header.PointType == ScalarType::Float;
  if (Reference)
  {
    ReferencePoints(f, nullptr, xyz);
  }
  else
  {
    Geometry.FramePoints(f, xyz, roundedInPieces);
  }
  Corrections.Apply(f, xyz);
  if (!roundedInPieces)
  {
    RoundToPointType(Header.PointType, xyz, 3 * Header.NumberOfPoints);
  }
}

void CompressedSequence::FramePoints(std::int64_t f, float* xyz) const
{
  if (Objects || Reference || Corrections.Count() != 0)
  {
    // Their sums are made in doubles first.
    std::vector<double> values(static_cast<std::size_t>(3 * Header.NumberOfPoints));
    FramePoints(f, values.data());
    std::copy(values.begin(), values.end(), xyz);
    return;
  }
  RequireFullGeometry(*this);
  Geometry.FramePoints(f, xyz);
}

void RoundToPointType(ScalarType type, double* xyz, std::int64_t count)
{
  if (type == ScalarType::Float)
  {
    for (std::int64_t i = 0; i < count; ++i)
    {
      xyz[i] = static_cast<float>(xyz[i]);
    }
  }
}

void CompressedSequence::FramePoints(std::int64_t f, const std::vector<std::int64_t>& points, double* xyz) const
{
  RequireGeometry(*this);
  FramePoints(f, Gather(points), xyz);
}

CompressedSequence::GatheredPoints CompressedSequence::Gather(std::vector<std::int64_t> ascending) const
{
  RequireGeometry(*this);
  GatheredPoints g;
  if (!Objects && !Reference && HasFullGeometry())
  {
    g.Geometry = Geometry.Restricted(ascending);
  }
  g.Points = std::move(ascending);
  return g;
}

void CompressedSequence::FramePoints(std::int64_t f, const GatheredPoints& gathered, double* xyz) const
{
  RequireFullGeometry(*this);
  const std::vector<std::int64_t>& points = gathered.Points;
  if (Objects)
  {
    // Each object present decoded once, its rows scattered to the points.
    std::map<std::int32_t, std::vector<double>> frames;
    for (std::size_t k = 0; k < points.size(); ++k)
    {
      const std::size_t p = static_cast<std::size_t>(points[k]);
      auto it = frames.find(PointObject[p]);
      if (it == frames.end())
      {
        const CodedObject& o = Objects->Objects[static_cast<std::size_t>(PointObject[p])];
        std::vector<double> rows(static_cast<std::size_t>(3 * o.Geometry.Header.NumberOfPoints));
        o.Geometry.FramePoints(o.LocalFrame(FirstFrame + f), rows.data());
        it = frames.emplace(PointObject[p], std::move(rows)).first;
      }
      std::copy_n(&it->second[static_cast<std::size_t>(3 * PointRow[p])], 3, xyz + 3 * k);
    }
    return;
  }
  if (Reference)
  {
    ReferencePoints(f, &points, xyz);
  }
  else
  {
    gathered.Geometry.FramePoints(f, xyz);
  }
  Corrections.Apply(f, points, xyz);
  RoundToPointType(Header.PointType, xyz, static_cast<std::int64_t>(3 * points.size()));
}

void CompressedSequence::ReferencePoints(std::int64_t f, const std::vector<std::int64_t>* points, double* xyz) const
{
  const std::size_t n = points ? points->size() : static_cast<std::size_t>(Header.NumberOfPoints);
  if (Reference->Static())
  {
    for (std::size_t k = 0; k < n; ++k)
    {
      const std::size_t point = points ? static_cast<std::size_t>((*points)[k]) : k;
      std::copy_n(&Reference->Points[3 * point], 3, xyz + 3 * k);
    }
    return;
  }
  const ArrayValues displacement = ArrayAt(ReferenceArray, f);
  const ScalarType type = Arrays[ReferenceArray].Info.Type;
  for (std::size_t k = 0; k < n; ++k)
  {
    const std::size_t point = points ? static_cast<std::size_t>((*points)[k]) : k;
    for (std::size_t c = 0; c < 3; ++c)
    {
      xyz[3 * k + c] = Reference->Points[3 * point + c] + NumericValue(type, displacement.Values, 3 * point + c);
    }
  }
}

Eigen::MatrixXd CompressedSequence::UncorrectedTrajectories() const
{
  RequireGeometry(*this);
  if (!Reference)
  {
    return Geometry.Trajectories();
  }
  return FramesAsTrajectories(Header.NumberOfPoints, NumberOfFrames(),
    [this](std::int64_t f, double* xyz) { ReferencePoints(f, nullptr, xyz); });
}

Eigen::MatrixXd CompressedSequence::Trajectories() const
{
  RequireFullGeometry(*this);
  if (Objects || Reference)
  {
    return FramesAsTrajectories(Header.NumberOfPoints, NumberOfFrames(),
      [this](std::int64_t f, double* xyz) { FramePoints(f, xyz); });
  }
  Eigen::MatrixXd b = Geometry.Trajectories();
  std::vector<double> xyz(static_cast<std::size_t>(3 * Header.NumberOfPoints));
  for (std::int64_t f = 0; f + 1 < static_cast<std::int64_t>(Corrections.FrameOffsets.size()); ++f)
  {
    if (Corrections.FrameOffsets[f + 1] == Corrections.FrameOffsets[f])
    {
      continue;
    }
    for (std::int64_t i = 0; i < Header.NumberOfPoints; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        xyz[3 * i + k] = b(i, 3 * f + k);
      }
    }
    Corrections.Apply(f, xyz.data());
    for (std::int64_t i = 0; i < Header.NumberOfPoints; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        b(i, 3 * f + k) = xyz[3 * i + k];
      }
    }
  }
  if (Header.PointType == ScalarType::Float)
  {
    b = b.cast<float>().cast<double>();
  }
  return b;
}

CompressedSequence CompressedSequence::FromFile(const std::string& path)
{
  return FromBytes(ReadWholeFile(path));
}

DecodedPiece::DecodedPiece(const CompressedSequence& block, const std::vector<std::int64_t>& fileRows)
  : Block(&block)
{
  std::vector<std::int64_t> ascending = fileRows;
  std::sort(ascending.begin(), ascending.end());
  for (std::int64_t row : fileRows)
  {
    Position.push_back(
      static_cast<std::size_t>(std::lower_bound(ascending.begin(), ascending.end(), row) - ascending.begin()));
  }
  Gathered = block.Gather(std::move(ascending));
}

void DecodedPiece::FramePoints(std::int64_t f, double* xyz) const
{
  std::vector<double> ascending(3 * Position.size());
  Block->FramePoints(f, Gathered, ascending.data());
  for (std::size_t i = 0; i < Position.size(); ++i)
  {
    std::copy_n(&ascending[3 * Position[i]], 3, xyz + 3 * i);
  }
}

Eigen::MatrixXd DecodedPiece::Trajectories() const
{
  return FramesAsTrajectories(static_cast<std::int64_t>(Position.size()), Block->NumberOfFrames(),
    [this](std::int64_t f, double* xyz) { FramePoints(f, xyz); });
}


} // namespace animgc
