// Writing .agc files: a block's header and side chunks, its geometry chunks
// as a method's coder made them, the vertex corrections and the encoder
// information, in the order docs/FORMAT.md gives; blocks joined into one file.
#pragma once

#include "animgc/Rate.h"
#include "animgc/Sequence.h"
#include "animgc/format/FileHeader.h"
#include "animgc/file/SideChunks.h"
#include "animgc/methods/GeometryMethod.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace animgc
{

struct VertexCorrections;

struct EncodedFile
{
  Bytes File;
  std::uint64_t GeometryBytes = 0;   // the geometry chunks with their framing
  std::uint64_t CorrectionBytes = 0; // the vertex-correction chunk, if any
  std::uint64_t BoundedArrayBytes = 0; // the BARY chunks with their framing
  std::int64_t CorrectedVertices = 0;
  Eigen::Index Components = 0;                  // in all clusters together
  std::vector<int> ComponentsPerCluster;         // CPCA and S-CPCA
  double RetainedEnergyPercent = 100.0;          // PCA
};

/// A single-block file: HEAD, TOPO and the array chunks (sideChunks: TOPO,
/// then one ARAY or BARY per array, SideChunksOf), the geometry, VCOR when there are
/// corrections, the encoder information, the last geometry chunks, AEND.
/// side gives the header's kind, sizes and times (its trajectories are not read).
EncodedFile WriteBlockFile(const Sequence& side, const std::vector<SideChunk>& sideChunks,
  const std::array<double, 6>& bounds, const Rate& rate, const BlockGeometry& geometry,
  const VertexCorrections* corrections);

/// One file of the blocks' single-block files, in time order (the HEAD of
/// every block after the first becomes BLCK).
Bytes JoinBlockFiles(const std::vector<Bytes>& files);

/// The chunks that add a single-block file's block to a file of blocks
/// written before it: its HEAD as BLCK, its other chunks, a new AEND; they
/// take the place of that file's AEND.
Bytes AppendedBlock(const Bytes& file);

/// A single-block file with its TOPO replaced by an empty TPRV: the block,
/// joined after one of the same points and cells, refers to those cells.
Bytes WithPreviousCells(const Bytes& file);

/// The TOPO payload of a single-block file (empty when it has none).
Bytes TopologyPayload(const Bytes& file);
/// The payload of a single-block file's chunk of this type (empty when it has none).
Bytes ChunkPayload(const Bytes& file, const char* type);
/// A single-block file with that chunk's payload replaced.
Bytes WithChunkPayload(const Bytes& file, const char* type, const Bytes& payload);

/// M-OPCA and G-PCA: the blocks' files (without geometry) joined, each
/// block's OMAP (maps[b]) after its TOPO, then the coded objects (OBJS).
Bytes JoinObjectBlockFiles(const std::vector<Bytes>& files, const std::vector<Bytes>& maps, const Bytes& objects);

} // namespace animgc
