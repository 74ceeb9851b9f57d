// Triangle connectivity coded with Draco's Edgebreaker, keeping the original
// point order and triangle order (docs/FORMAT.md, "Triangle lists").
#pragma once

#include "animgc/Bytes.h"
#include "animgc/Sequence.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace animgc
{

/// A vertex in more triangles than this makes a list fall back to the
/// general coder: the order coder scans a vertex's triangles, and the bound
/// keeps that linear in the triangle count (for encoder and decoder alike).
constexpr std::size_t MaxTrianglesPerVertex = 4096;

/// A ceiling on how many triangles a byte of Draco's stream holds. Draco
/// sizes its tables from the face count its stream announces; the decoder
/// refuses a count other than the list's, or above this per byte, before
/// Draco allocates. A regular grid without point indices, Draco's best case,
/// levels off near 1,300 per byte (TestMeshConnectivity); a list above the
/// bound would take the general coder.
constexpr std::uint64_t MaxDracoTrianglesPerByte = 2048;

/// Codes 3 point indices per triangle so that DecodeTriangles returns them
/// exactly: same points, same triangle order, same first corner. Draco codes
/// the triangle set with each point's original index as an integer
/// attribute (the point permutation); an adaptive range-coded stream then
/// gives the original order. Returns nothing when Draco cannot represent the
/// list exactly (degenerate or repeated triangles, non-manifold vertices it
/// would split, high valence): the encoder verifies by decoding.
std::optional<Bytes> EncodeTriangles(const std::vector<std::int64_t>& connectivity, std::int64_t numberOfPoints);

/// Inverse of EncodeTriangles; failures go through r.Fail.
std::vector<std::int64_t> DecodeTriangles(ByteReader& r, std::int64_t numberOfPoints, std::int64_t triangles);

/// Triangles in the order Draco's decoder yields them (PreservePointOrder
/// off): the stream holds no permutation, so it is several times smaller.
struct CoderOrder
{
  Bytes Stream;                                 // for DecodeTrianglesInCoderOrder
  std::vector<std::int64_t> Connectivity;       // the triangles renumbered and reordered
  std::vector<std::int64_t> PointFromCoder;     // new point index -> original; points in no triangle last
  std::vector<std::int64_t> TriangleFromCoder;  // new triangle index -> original
};

/// Returns nothing when the decoder would not yield every triangle of the
/// input once with the point count unchanged (Draco splits non-manifold
/// vertices and drops degenerate triangles).
std::optional<CoderOrder> EncodeTrianglesInCoderOrder(
  const std::vector<std::int64_t>& connectivity, std::int64_t numberOfPoints);

std::vector<std::int64_t> DecodeTrianglesInCoderOrder(ByteReader& r, std::int64_t numberOfPoints, std::int64_t triangles);

/// Renumbers the points and reorders the triangles of s (with their point
/// and cell arrays, and the other cell lists' indices) into the order of its
/// triangle list's coder, and keeps the stream in s.TrianglesInCoderOrder.
/// Returns the original index of every new point, or nothing (s unchanged)
/// when s has no triangle list the coder takes.
std::optional<std::vector<std::int64_t>> ReorderToCoderOrder(Sequence& s);

/// ReorderToCoderOrder for each block (a file written without
/// PreservePointOrder): per block, the original index of each point the
/// file stores, or an empty list where the block keeps its order.
std::vector<std::vector<std::int64_t>> ReorderBlocksToCoderOrder(std::vector<Sequence>& blocks);

/// Polygons of polydata, or the cells of an unstructured grid, that are all triangles.
bool IsTriangleList(const Topology& t, std::size_t list);

} // namespace animgc
