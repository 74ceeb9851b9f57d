// The seam for the coders of a point or cell array under an error bound.
// Each coder owns a chunk type (BARY: the trajectory PCA of ArrayCodec.h);
// the side chunks code a bounded array with every registered coder and
// keep the smallest payload, and the reader decodes a chunk with the coder
// that owns its type. docs/ARCHITECTURE.md, "How to add an array coder".
#pragma once

#include "animgc/Bytes.h"
#include "animgc/Sequence.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace animgc
{

class BlockMesh; // MeshTraversal.h

/// An array decoded from its chunk; frames are reconstructed on demand.
class DecodedArray
{
public:
  virtual ~DecodedArray() = default;
  ArrayInfo Info;
  double Bound = 0.0; // the largest error any value may have
  bool Constant = false; // one frame coded, the same in every frame
  /// The values of frame f, in the array's type. Throws FormatError when
  /// the frame's data is corrupt.
  virtual ArrayValues Frame(std::int64_t f) const = 0;
  /// The basis vectors of a trajectory coder (0 for others), for inspection.
  virtual int BasisVectors() const { return 0; }
};

class ArrayCoder
{
public:
  virtual ~ArrayCoder() = default;
  virtual const char* Name() const = 0;
  /// The chunk it writes and reads (after the array's info).
  virtual const char* ChunkType() const = 0;
  /// The payload of track (MayBeBounded) with no value farther than bound
  /// (> 0) from its original, or nothing when it is better stored exactly.
  /// mesh: the block's cells, which the decoder has too (null: none).
  virtual std::optional<Bytes> Encode(const ArrayTrack& track, double bound, const BlockMesh* mesh) const = 0;
  /// tuples: the block's points or cells for the array's association.
  /// Throws FormatError on any inconsistency.
  virtual std::shared_ptr<const DecodedArray> Decode(ByteReader& reader, const ArrayInfo& info, std::int64_t tuples,
    std::int64_t frames, const BlockMesh* mesh) const = 0;
};

/// The registered coders, in the order of registration (the first of
/// equally small payloads wins).
std::vector<const ArrayCoder*> ArrayCoders();
/// The coder that owns a chunk type, or null.
const ArrayCoder* ArrayCoderOfChunk(const std::string& type);
/// Adds a coder; throws InputError when its chunk type or name is taken.
void RegisterArrayCoder(std::unique_ptr<ArrayCoder> coder);

} // namespace animgc
