#include "animgc/file/FileWriter.h"

#include "animgc/format/Container.h"
#include "animgc/methods/ArrayCoder.h"
#include "animgc/methods/Corrections.h"

#include <string>

namespace animgc
{

namespace
{
constexpr const char* EncoderName = "AnimGC 0.1.0";

std::uint64_t AddChunks(ContainerWriter& container, const std::vector<GeometryChunk>& chunks)
{
  std::uint64_t bytes = 0;
  for (const GeometryChunk& c : chunks)
  {
    container.Add(c.Type, c.Payload);
    bytes += c.Payload.size() + ChunkOverhead;
  }
  return bytes;
}
}

EncodedFile WriteBlockFile(const Sequence& side, const std::vector<SideChunk>& sideChunks,
  const std::array<double, 6>& bounds, const Rate& rate, const BlockGeometry& geometry,
  const VertexCorrections* corrections)
{
  FileHeader header;
  header.Codec = geometry.Codec;
  header.Kind = side.Cells.Kind;
  header.PointType = side.PointType;
  header.NumberOfPoints = side.NumberOfPoints;
  header.NumberOfCells = side.Cells.NumberOfCells();
  header.Times = side.Times;
  header.Bounds = bounds;
  header.Written = rate;
  ContainerWriter container;
  container.Add(chunk::Header, SerializeHeader(header));
  EncodedFile result;
  for (const SideChunk& c : sideChunks)
  {
    container.Add(c.Type, c.Payload);
    if (ArrayCoderOfChunk(c.Type))
    {
      result.BoundedArrayBytes += c.Payload.size() + ChunkOverhead;
    }
    else if (c.Type == std::string(chunk::PointReference) || c.Type == std::string(chunk::BoundedPoints))
    {
      result.GeometryBytes += c.Payload.size() + ChunkOverhead; // the points' own part; the rest is the array's
    }
  }
  result.Components = geometry.Components;
  result.ComponentsPerCluster = geometry.ComponentsPerCluster;
  result.RetainedEnergyPercent = geometry.RetainedEnergyPercent;
  result.GeometryBytes += AddChunks(container, geometry.Chunks);
  if (corrections)
  {
    const Bytes coded = corrections->Serialize();
    container.Add(chunk::Corrections, coded);
    result.CorrectionBytes = coded.size() + ChunkOverhead;
    result.CorrectedVertices = corrections->Count();
  }
  ByteWriter info;
  info.String(EncoderName);
  info.U32(static_cast<std::uint32_t>(result.Components));
  info.F64(result.RetainedEnergyPercent);
  container.Add(chunk::EncoderInfo, info.Data);
  result.GeometryBytes += AddChunks(container, geometry.LastChunks);
  result.File = container.Finish();
  return result;
}

namespace
{
/// A block file's chunks added to container: its header as a BLCK unless
/// it is the file's first block, map (an OMAP) after its TOPO when given.
void AddBlockChunks(ContainerWriter& container, const Bytes& file, bool firstBlock, const Bytes* map)
{
  for (const Chunk& c : ParseContainer(file))
  {
    const bool header = c.Type == chunk::Header;
    container.Add(header && !firstBlock ? chunk::Block : c.Type.c_str(), Bytes(c.Payload, c.Payload + c.Size));
    if (map && c.Type == chunk::Topology)
    {
      container.Add(chunk::ObjectMap, *map);
    }
  }
}

/// The blocks' chunks in one container; maps: an OMAP after each block's
/// TOPO (M-OPCA, G-PCA), or none.
ContainerWriter JoinChunks(const std::vector<Bytes>& files, const std::vector<Bytes>* maps)
{
  ContainerWriter container;
  for (std::size_t b = 0; b < files.size(); ++b)
  {
    AddBlockChunks(container, files[b], b == 0, maps ? &(*maps)[b] : nullptr);
  }
  return container;
}
}

Bytes JoinBlockFiles(const std::vector<Bytes>& files)
{
  if (files.size() == 1)
  {
    return files.front();
  }
  return JoinChunks(files, nullptr).Finish();
}

Bytes AppendedBlock(const Bytes& file)
{
  ContainerWriter container(false);
  AddBlockChunks(container, file, false, nullptr);
  return container.Finish();
}

Bytes WithPreviousCells(const Bytes& file)
{
  ContainerWriter container;
  for (const Chunk& c : ParseContainer(file))
  {
    if (c.Type == chunk::End)
    {
      continue;
    }
    const bool cells = c.Type == chunk::Topology;
    container.Add(cells ? chunk::PreviousTopology : c.Type.c_str(), cells ? Bytes{} : Bytes(c.Payload, c.Payload + c.Size));
  }
  return container.Finish();
}

Bytes TopologyPayload(const Bytes& file)
{
  return ChunkPayload(file, chunk::Topology);
}

Bytes ChunkPayload(const Bytes& file, const char* type)
{
  for (const Chunk& c : ParseContainer(file))
  {
    if (c.Type == type)
    {
      return Bytes(c.Payload, c.Payload + c.Size);
    }
  }
  return {};
}

Bytes WithChunkPayload(const Bytes& file, const char* type, const Bytes& payload)
{
  ContainerWriter container;
  for (const Chunk& c : ParseContainer(file))
  {
    if (c.Type != chunk::End)
    {
      container.Add(c.Type.c_str(), c.Type == type ? payload : Bytes(c.Payload, c.Payload + c.Size));
    }
  }
  return container.Finish();
}

Bytes JoinObjectBlockFiles(const std::vector<Bytes>& files, const std::vector<Bytes>& maps, const Bytes& objects)
{
  ContainerWriter container = JoinChunks(files, &maps);
  container.Add(chunk::Objects, objects);
  return container.Finish();
}

} // namespace animgc
