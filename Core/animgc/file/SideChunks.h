// The lossless side chunks of a block (docs/FORMAT.md): TOPO, the cells of
// every type (triangles through Draco's Edgebreaker, other lists as sizes and
// index deltas), and one ARAY per point, cell or field array stored exactly,
// each frame predicted from the previous one, byte-shuffled and
// zstd-compressed, or one chunk per array coded under an error bound (the
// smallest of the ArrayCoders': BARY, methods/ArrayCodec; BPRD,
// methods/PredictiveArrayCodec); PREF or PBND, points stored once.
#pragma once

#include "animgc/Sequence.h"
#include "animgc/Bytes.h"
#include "animgc/format/FileHeader.h"
#include "animgc/methods/ArrayCodec.h"

#include <optional>
#include <vector>

namespace animgc
{

struct SideChunk
{
  const char* Type = nullptr;
  Bytes Payload;
};

/// TOPO, TREE when the sequence has a structure, the points' chunk when given (PREF, PBND or PGRD), then
/// one chunk per array of the sequence: the smallest of the array coders' chunks for the arrays bounds
/// names, ARAY for the others. mesh: the sequence's cells for the arrays' coders, with the points PREF
/// holds when it is the points' chunk (they may then predict a point from the points at its coordinates).
/// codedCells: the TOPO payload of sequence's cells when already coded, else null.
std::vector<SideChunk> SideChunksOf(const Sequence& sequence, const ArrayBounds& bounds,
  std::optional<SideChunk> points, const BlockMesh& mesh, const Bytes* codedCells = nullptr);

/// trianglesInCoderOrder: the Edgebreaker stream of the triangles in the
/// coder's order (Sequence::TrianglesInCoderOrder), used when it decodes to
/// the triangle list; may be empty.
Bytes SerializeTopology(const Topology& cells, std::int64_t numberOfPoints, const Bytes& trianglesInCoderOrder);
Topology ParseTopology(ByteReader r, const FileHeader& header);

Bytes SerializeArray(const ArrayTrack& track);
ArrayTrack ParseArray(ByteReader r, const FileHeader& header);
Bytes SerializeBoundedArray(const ArrayInfo& info, const Bytes& payload);
/// PREF: the array's name and the reference points in the point type, zstd-compressed.
Bytes SerializePointReference(const PointReference& reference, ScalarType pointType);
/// Throws FormatError unless it holds 3 values per point of the header.
PointReference ParsePointReference(ByteReader r, const FileHeader& header);
/// A one-frame block's points as a static reference with no point farther
/// than vertexBound from its original (chunk PBND: the BPRD payload of the
/// points, each coordinate within vertexBound / sqrt(3)), or nothing when
/// the predictive coder refuses them.
/// mesh: the sequence's cells, without exact points.
std::optional<Bytes> SerializeBoundedPoints(const Sequence& sequence, double vertexBound, const BlockMesh& mesh);
/// mesh: the block's cells as read from its TOPO (null before it).
PointReference ParseBoundedPoints(ByteReader r, const FileHeader& header, const BlockMesh* mesh);
/// A bounded array's chunk (BARY, or another coder's), decoded by the coder
/// that owns its type; mesh: the block's cells as read from its TOPO (null before it).
std::shared_ptr<const DecodedArray> ParseBoundedArray(
  ByteReader r, const ArrayCoder& coder, const FileHeader& header, const BlockMesh* mesh);

/// The general cell-list coder's stream (cell sizes and index deltas, the
/// smaller of coding 0 and 3), which TOPO uses for lists the triangle coder
/// does not take; for benchmarks.
Bytes GeneralCellListStream(const CellList& list);

} // namespace animgc
