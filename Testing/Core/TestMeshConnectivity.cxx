// Triangle lists through Draco's Edgebreaker with both orders kept.
#include "TestSupport.h"

#include "animgc/format/Container.h"
#include "animgc/file/FileReader.h"
#include "animgc/file/SideChunks.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/Errors.h"
#include "animgc/coding/MeshConnectivity.h"

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <functional>
#include <optional>
#include <string>
#include <numeric>
#include <random>

using namespace animgc;

namespace
{

std::vector<std::int64_t> GridConnectivity(int nx, int ny)
{
  return test::GridTriangles(nx, ny).Lists[2].Connectivity;
}

/// The same surface with points renumbered, triangles shuffled and each
/// triangle's first corner rotated: every order a mesh file may have.
std::vector<std::int64_t> Scrambled(const std::vector<std::int64_t>& triangles, std::int64_t points, unsigned seed)
{
  std::mt19937 rng(seed);
  std::vector<std::int64_t> renumber(static_cast<std::size_t>(points));
  std::iota(renumber.begin(), renumber.end(), 0);
  std::shuffle(renumber.begin(), renumber.end(), rng);
  std::vector<std::size_t> order(triangles.size() / 3);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<std::int64_t> out;
  for (std::size_t t : order)
  {
    const std::size_t r = rng() % 3;
    for (std::size_t k = 0; k < 3; ++k)
    {
      out.push_back(renumber[static_cast<std::size_t>(triangles[3 * t + (k + r) % 3])]);
    }
  }
  return out;
}

std::vector<std::int64_t> RoundTrip(const Bytes& stream, std::int64_t points, std::int64_t triangles)
{
  ByteReader r(stream.data(), stream.size(), "test");
  std::vector<std::int64_t> out = DecodeTriangles(r, points, triangles);
  EXPECT_TRUE(r.AtEnd());
  return out;
}

std::uint64_t TopologyBytes(const Bytes& file)
{
  for (const ChunkSummary& c : CompressedSequence::FromBytes(file).Chunks)
  {
    if (c.Type == "TOPO")
    {
      return c.Size;
    }
  }
  return 0;
}

/// Through the whole file, whichever coder the list takes: decoded exactly.
void ExpectFileRoundTrip(const std::vector<std::int64_t>& triangles, std::int64_t points)
{
  Sequence s;
  s.Cells = test::GridTriangles(2, 2);
  s.Cells.Lists[2].Connectivity = triangles;
  s.Cells.Lists[2].Offsets.resize(triangles.size() / 3 + 1);
  for (std::size_t c = 0; c < s.Cells.Lists[2].Offsets.size(); ++c)
  {
    s.Cells.Lists[2].Offsets[c] = static_cast<std::int64_t>(3 * c);
  }
  s.NumberOfPoints = points;
  s.Times = { 0.0 };
  s.Trajectories = test::ExactRankTrajectories(points, 1, 1, 4);
  EXPECT_EQ(CompressedSequence::FromBytes(EncodeSequence(s, {}).File).Cells(), s.Cells);
}

/// A side x side grid closed into a torus, two triangles per square.
std::vector<std::int64_t> TorusConnectivity(std::int64_t side)
{
  std::vector<std::int64_t> out;
  for (std::int64_t j = 0; j < side; ++j)
  {
    for (std::int64_t i = 0; i < side; ++i)
    {
      const std::int64_t a = j * side + i, b = j * side + (i + 1) % side, c = (j + 1) % side * side + i,
                         d = (j + 1) % side * side + (i + 1) % side;
      out.insert(out.end(), { a, b, d, a, d, c });
    }
  }
  return out;
}

/// Draco's stream of the triangles with each point's index as its int32
/// attribute, written here with Draco's own API at one speed setting.
std::size_t DracoIndexedStreamSize(const std::vector<std::int64_t>& triangles, std::int64_t points, int speed)
{
  draco::Mesh mesh;
  mesh.set_num_points(static_cast<std::uint32_t>(points));
  draco::GeometryAttribute index;
  index.Init(draco::GeometryAttribute::POSITION, nullptr, 1, draco::DT_INT32, false, 4, 0);
  const int attribute = mesh.AddAttribute(index, true, static_cast<std::uint32_t>(points));
  for (std::int32_t p = 0; p < points; ++p)
  {
    mesh.attribute(attribute)->SetAttributeValue(draco::AttributeValueIndex(static_cast<std::uint32_t>(p)), &p);
  }
  for (std::size_t c = 0; c < triangles.size(); c += 3)
  {
    mesh.AddFace({ draco::PointIndex(static_cast<std::uint32_t>(triangles[c])),
      draco::PointIndex(static_cast<std::uint32_t>(triangles[c + 1])),
      draco::PointIndex(static_cast<std::uint32_t>(triangles[c + 2])) });
  }
  draco::Encoder encoder;
  encoder.SetSpeedOptions(speed, speed);
  encoder.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  draco::EncoderBuffer buffer;
  EXPECT_TRUE(encoder.EncodeMeshToBuffer(mesh, &buffer).ok());
  return buffer.size();
}

} // namespace

TEST(MeshConnectivity, KeptOrderStoresTheSmallerOfDracosTwoStreams)
{
  // FORMAT.md's coding 1 begins with the Draco stream: the smaller of
  // Draco's speed 0 and speed 2 encodes (speed 2 decodes faster). Measured
  // here: speed 2 is smaller on the grids, speed 0 on the 80 x 80 torus.
  int fasterKept = 0, smallestKept = 0;
  const std::vector<std::int64_t> grid = GridConnectivity(40, 40);
  const std::vector<std::pair<std::vector<std::int64_t>, std::int64_t>> meshes = { { grid, 1600 },
    { Scrambled(grid, 1600, 3), 1600 }, { TorusConnectivity(80), 6400 } };
  for (const auto& [input, points] : meshes)
  {
    const std::optional<Bytes> coded = EncodeTriangles(input, points);
    ASSERT_TRUE(coded.has_value());
    ByteReader r(coded->data(), coded->size(), "test");
    const std::size_t stored = r.Blob().size();
    const std::size_t smallest = DracoIndexedStreamSize(input, points, 0);
    const std::size_t faster = DracoIndexedStreamSize(input, points, 2);
    EXPECT_EQ(stored, std::min(smallest, faster)) << points << " points";
    fasterKept += faster <= smallest;
    smallestKept += smallest < faster;
    EXPECT_EQ(RoundTrip(*coded, points, static_cast<std::int64_t>(input.size() / 3)), input);
  }
  // The meshes exercise both choices.
  EXPECT_GT(fasterKept, 0);
  EXPECT_GT(smallestKept, 0);
}

TEST(MeshConnectivity, GridRoundTripsWithEveryOrderKept)
{
  const std::vector<std::int64_t> grid = GridConnectivity(30, 20);
  for (unsigned seed : { 0u, 1u, 2u })
  {
    const std::vector<std::int64_t> input = seed == 0 ? grid : Scrambled(grid, 600, seed);
    const std::optional<Bytes> coded = EncodeTriangles(input, 600);
    ASSERT_TRUE(coded.has_value()) << "seed " << seed;
    EXPECT_EQ(RoundTrip(*coded, 600, static_cast<std::int64_t>(input.size() / 3)), input) << "seed " << seed;
  }
}

TEST(MeshConnectivity, OrderedGridCostsFarLessThanAScrambledOne)
{
  // A scrambled order carries about log2(T!) bits of order information that
  // no coder can remove; a file's natural order carries little.
  const std::vector<std::int64_t> grid = GridConnectivity(40, 40);
  const std::size_t ordered = EncodeTriangles(grid, 1600)->size();
  const std::size_t scrambled = EncodeTriangles(Scrambled(grid, 1600, 7), 1600)->size();
  const double triangles = static_cast<double>(grid.size() / 3);
  const double orderBits = std::lgamma(triangles + 1) / std::log(2.0);
  EXPECT_LT(8.0 * ordered, 0.25 * orderBits);
  EXPECT_GT(8.0 * scrambled, orderBits);
}

TEST(MeshConnectivity, UnusedPointsNonManifoldEdgesAndVerticesRoundTrip)
{
  std::vector<std::int64_t> grid = GridConnectivity(6, 6);
  // Three triangles on one edge (0, 1), and a fan touching the grid at
  // vertex 35 only; points 36-39 unused, point 45 beyond the fan.
  for (std::int64_t v : { 0, 1, 40, 1, 0, 41, 35, 42, 43, 35, 43, 44 })
  {
    grid.push_back(v);
  }
  const std::optional<Bytes> coded = EncodeTriangles(grid, 46);
  ASSERT_TRUE(coded.has_value()); // Draco splits the non-manifold parts; the index attribute undoes it
  EXPECT_EQ(RoundTrip(*coded, 46, static_cast<std::int64_t>(grid.size() / 3)), grid);
  ExpectFileRoundTrip(grid, 46);
}

TEST(MeshConnectivity, DegenerateTrianglesFallBackRepeatedOnesRoundTrip)
{
  std::vector<std::int64_t> degenerate = GridConnectivity(5, 5);
  degenerate.insert(degenerate.end(), { 3, 3, 7 });
  EXPECT_FALSE(EncodeTriangles(degenerate, 25).has_value());
  ExpectFileRoundTrip(degenerate, 25);

  std::vector<std::int64_t> repeated = GridConnectivity(5, 5);
  repeated.insert(repeated.end(), repeated.begin(), repeated.begin() + 3);
  const std::optional<Bytes> coded = EncodeTriangles(repeated, 25);
  ASSERT_TRUE(coded.has_value()); // Draco keeps a repeated triangle
  EXPECT_EQ(RoundTrip(*coded, 25, static_cast<std::int64_t>(repeated.size() / 3)), repeated);
}

TEST(MeshConnectivity, CorruptStreamsAreFormatErrors)
{
  const std::vector<std::int64_t> grid = GridConnectivity(12, 12);
  const Bytes coded = *EncodeTriangles(grid, 144);
  const std::int64_t triangles = static_cast<std::int64_t>(grid.size() / 3);
  EXPECT_THROW(RoundTrip(coded, 144, triangles + 1), FormatError);
  EXPECT_THROW(RoundTrip(coded, 100, triangles), FormatError); // point indices out of range
  for (std::size_t cut = 0; cut < coded.size(); cut += 7)
  {
    const Bytes truncated(coded.begin(), coded.begin() + static_cast<std::ptrdiff_t>(cut));
    EXPECT_THROW(RoundTrip(truncated, 144, triangles), FormatError) << "cut at " << cut;
  }
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial)
  {
    Bytes flipped = coded;
    flipped[rng() % flipped.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    try
    {
      const std::vector<std::int64_t> out = RoundTrip(flipped, 144, triangles);
      // Without the chunk CRC a flip may decode to another valid list; it
      // must still be a list of in-range points.
      EXPECT_EQ(out.size(), grid.size());
      EXPECT_TRUE(std::all_of(out.begin(), out.end(), [](std::int64_t v) { return v >= 0 && v < 144; }));
    }
    catch (const FormatError&)
    {
    }
  }
}

TEST(MeshConnectivity, FileConnectivityShrinksAndRoundTrips)
{
  // A polydata grid with a few lines and vertices beside the triangles:
  // the triangles take the Edgebreaker path, the rest the general one.
  Sequence s;
  s.Cells = test::GridTriangles(40, 30);
  s.Cells.Lists[0].Connectivity = { 5 };
  s.Cells.Lists[0].Offsets = { 0, 1 };
  s.Cells.Lists[1].Connectivity = { 0, 1, 2 };
  s.Cells.Lists[1].Offsets = { 0, 3 };
  s.NumberOfPoints = 1200;
  s.Times = { 0.0, 1.0 };
  s.Trajectories = test::ExactRankTrajectories(1200, 2, 1, 4);
  const EncodedFile file = EncodeSequence(s, {});
  const CompressedSequence back = CompressedSequence::FromBytes(file.File);
  EXPECT_EQ(back.Cells(), s.Cells);
  // 2262 triangles: a general delta coder needs well over a byte each.
  EXPECT_LT(TopologyBytes(file.File), 2262u / 2);
}

namespace
{
/// The tetrahedra of an n^3 hexahedral grid, six per hexahedron, listed
/// either hexahedron by hexahedron or in rows (every hexahedron's first
/// tetrahedron, then every second one, ..., as mesh generators that
/// subdivide a structured grid list them).
Topology GridTetrahedra(int n, bool inRows)
{
  const auto point = [n](int i, int j, int k) { return static_cast<std::int64_t>(i + (n + 1) * (j + (n + 1) * k)); };
  // The six tetrahedra around the diagonal from corner 0 to corner 6.
  const int split[6][4] = { { 0, 1, 2, 6 }, { 0, 2, 3, 6 }, { 0, 3, 7, 6 }, { 0, 7, 4, 6 }, { 0, 4, 5, 6 }, { 0, 5, 1, 6 } };
  Topology t;
  t.Kind = DatasetKind::UnstructuredGrid;
  t.Lists.resize(1);
  CellList& list = t.Lists[0];
  const auto add = [&](int i, int j, int k, int tet) {
    const std::int64_t corners[8] = { point(i, j, k), point(i + 1, j, k), point(i + 1, j + 1, k), point(i, j + 1, k),
      point(i, j, k + 1), point(i + 1, j, k + 1), point(i + 1, j + 1, k + 1), point(i, j + 1, k + 1) };
    for (int c : split[tet])
    {
      list.Connectivity.push_back(corners[c]);
    }
    list.Offsets.push_back(static_cast<std::int64_t>(list.Connectivity.size()));
    t.CellTypes.push_back(10);
  };
  for (int outer = 0; outer < (inRows ? 6 : n * n * n); ++outer)
  {
    for (int inner = 0; inner < (inRows ? n * n * n : 6); ++inner)
    {
      const int hex = inRows ? inner : outer, tet = inRows ? outer : inner;
      add(hex % n, hex / n % n, hex / (n * n), tet);
    }
  }
  return t;
}

/// TOPO of t alone, the coding byte of its list `list`, and the parsed topology.
struct CodedTopology
{
  Bytes Chunk;
  std::uint8_t Coding = 0;
  std::size_t ListOffset = 0; // where the list's cell count (u64) is
  Topology Decoded;
};

CodedTopology CodeTopology(const Topology& t, std::int64_t points, std::size_t list = 0)
{
  CodedTopology coded;
  coded.Chunk = SerializeTopology(t, points, {});
  // kind (u8), lists (u32), then per list its cells and indices (u64 each),
  // its coding (u8) and, for the lists before, a general coding's u64 + bytes.
  std::size_t at = 1 + 4;
  for (std::size_t l = 0;; ++l)
  {
    coded.ListOffset = at;
    at += 8 + 8;
    coded.Coding = coded.Chunk.at(at);
    if (l == list)
    {
      break;
    }
    EXPECT_TRUE(coded.Coding == 0 || coded.Coding >= 3) << "list " << l;
    std::uint64_t size = 0;
    std::memcpy(&size, coded.Chunk.data() + at + 1, sizeof size);
    at += 1 + 8 + size;
  }
  FileHeader header;
  header.Kind = t.Kind;
  header.NumberOfPoints = points;
  header.NumberOfCells = t.NumberOfCells();
  coded.Decoded = ParseTopology(ByteReader(coded.Chunk.data(), coded.Chunk.size(), "TOPO"), header);
  return coded;
}
} // namespace

TEST(MeshConnectivity, CellsListedInRowsAreCodedByThePreviousCellsShape)
{
  const int n = 12;
  const std::int64_t points = (n + 1) * (n + 1) * (n + 1);
  const std::int64_t cells = 6 * n * n * n;
  // In rows, each tetrahedron is its predecessor shifted by one point except
  // where a row of the grid ends: a predicted coding (3: the previous cell's
  // shape; 4: a lagged cell's shape and step; 5: 4 with runs of exact cells)
  // is chosen and spends far less than the general coding's byte or more
  // per tetrahedron.
  const Topology rows = GridTetrahedra(n, true);
  const CodedTopology inRows = CodeTopology(rows, points);
  EXPECT_EQ(inRows.Decoded, rows);
  EXPECT_TRUE(inRows.Coding == 3 || inRows.Coding == 4 || inRows.Coding == 5) << int(inRows.Coding);
  EXPECT_LT(inRows.Chunk.size(), static_cast<std::size_t>(cells / 8));
  // Hexahedron by hexahedron, each cut alike: a cell is the one six before
  // shifted by one point, so the lagged coding predicts it exactly, where
  // the previous cell's shape differs; only the first cells and the first
  // tetrahedron after each break of the grid's rows and planes (n^2 of
  // them) are coded in full, the rest as runs (coding 5).
  const Topology byHex = GridTetrahedra(n, false);
  const CodedTopology perHex = CodeTopology(byHex, points);
  EXPECT_EQ(perHex.Decoded, byHex);
  EXPECT_EQ(perHex.Coding, 5);
  EXPECT_LT(perHex.Chunk.size(), static_cast<std::size_t>(64 + 4 * n * n));
  // Rows whose hexahedra come in a random order: the previous cell's shape
  // still predicts, but the steps from cell to cell are random, and a lagged
  // step's prediction only adds noise: coding 3 is kept, and round trips.
  Topology shuffled;
  shuffled.Kind = rows.Kind;
  shuffled.Lists.resize(1);
  shuffled.Lists[0].Offsets = { 0 };
  std::vector<std::int64_t> order(static_cast<std::size_t>(n * n * n));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(3));
  for (int tet = 0; tet < 6; ++tet)
  {
    for (std::int64_t hex : order)
    {
      const std::int64_t c = tet * n * n * n + hex;
      const auto& from = rows.Lists[0];
      shuffled.Lists[0].Connectivity.insert(shuffled.Lists[0].Connectivity.end(), from.Connectivity.begin() + from.Offsets[c],
        from.Connectivity.begin() + from.Offsets[c + 1]);
      shuffled.Lists[0].Offsets.push_back(static_cast<std::int64_t>(shuffled.Lists[0].Connectivity.size()));
      shuffled.CellTypes.push_back(10);
    }
  }
  const CodedTopology shuffledCoded = CodeTopology(shuffled, points);
  EXPECT_EQ(shuffledCoded.Decoded, shuffled);
  EXPECT_EQ(shuffledCoded.Coding, 3);
  // With random corners, a predecessor's shape only adds noise: the
  // general coding (0) is kept there, and it round trips.
  Topology scattered = rows;
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::int64_t> anyPoint(0, points - 1);
  for (std::int64_t& index : scattered.Lists[0].Connectivity)
  {
    index = anyPoint(rng);
  }
  const CodedTopology random = CodeTopology(scattered, points);
  EXPECT_EQ(random.Decoded, scattered);
  EXPECT_EQ(random.Coding, 0);
  // Cells of mixed sizes predict only from a predecessor of their own size.
  Topology mixed = rows;
  mixed.Lists[0].Connectivity.insert(mixed.Lists[0].Connectivity.begin() + 8, { 0, 1, 2, 3, 4, 5, 6, 7 });
  mixed.Lists[0].Offsets.insert(mixed.Lists[0].Offsets.begin() + 3, 16);
  for (std::size_t c = 4; c < mixed.Lists[0].Offsets.size(); ++c)
  {
    mixed.Lists[0].Offsets[c] += 8;
  }
  mixed.CellTypes.insert(mixed.CellTypes.begin() + 2, 12);
  const CodedTopology mixedCoded = CodeTopology(mixed, points);
  EXPECT_EQ(mixedCoded.Decoded, mixed);
}

TEST(MeshConnectivity, TrianglesCutFromAGridAreRunsOfTheCellsTwoBefore)
{
  // Two triangles per square, row by row: each triangle is the one two
  // before shifted by one point, except the first of each row (its first
  // point steps 2, not 1) and the first two, so ny cells are coded in full
  // and the rest as runs; far smaller than Draco's stream.
  const int nx = 40, ny = 30;
  const Topology grid = test::GridTriangles(nx, ny);
  const CodedTopology coded = CodeTopology(grid, nx * ny, 2);
  EXPECT_EQ(coded.Decoded, grid);
  EXPECT_EQ(coded.Coding, 5);
  // kind, lists, three empty lists' counts and codings, the cell-type block.
  EXPECT_LT(coded.Chunk.size(), static_cast<std::size_t>(128 + 8 * ny));
  EXPECT_LT(coded.Chunk.size(), EncodeTriangles(grid.Lists[2].Connectivity, nx * ny)->size());
  // The same triangles in a mesh file's other orders: no lag predicts
  // them, Draco's stream (coding 1) is kept.
  Topology scrambled = grid;
  scrambled.Lists[2].Connectivity = Scrambled(grid.Lists[2].Connectivity, nx * ny, 5);
  const CodedTopology dracoCoded = CodeTopology(scrambled, nx * ny, 2);
  EXPECT_EQ(dracoCoded.Decoded, scrambled);
  EXPECT_EQ(dracoCoded.Coding, 1);
  // Corrupt runs: a run past the list's end, bits flipped anywhere; each a
  // format error or cells of in-range points.
  FileHeader header;
  header.Kind = grid.Kind;
  header.NumberOfPoints = nx * ny;
  header.NumberOfCells = grid.NumberOfCells();
  // A ladder of 2,000,000 quads, each the quad before shifted by two
  // points: as runs about 10^5 cells a byte, above the reader's bound, so
  // the writer keeps another coding and the list round trips.
  const std::int64_t rungs = 2000000;
  Topology row;
  row.Kind = DatasetKind::PolyData;
  row.Lists.resize(4);
  for (std::int64_t q = 0; q < rungs; ++q)
  {
    row.Lists[2].Connectivity.insert(row.Lists[2].Connectivity.end(), { 2 * q, 2 * q + 1, 2 * q + 3, 2 * q + 2 });
    row.Lists[2].Offsets.push_back(4 * (q + 1));
  }
  const CodedTopology longRow = CodeTopology(row, 2 * rungs + 2, 2);
  EXPECT_EQ(longRow.Decoded, row);
  EXPECT_NE(longRow.Coding, 5);
  // A list claiming far more cells than its bytes can hold as runs is
  // refused before anything is decoded (the header allows them).
  {
    Bytes inflated = coded.Chunk;
    const std::uint64_t claimed = std::uint64_t(1) << 34;
    std::memcpy(inflated.data() + coded.ListOffset, &claimed, sizeof claimed);
    const std::uint64_t indices = 3 * claimed;
    std::memcpy(inflated.data() + coded.ListOffset + 8, &indices, sizeof indices);
    FileHeader large = header;
    large.NumberOfCells = static_cast<std::int64_t>(claimed);
    EXPECT_THROW(ParseTopology(ByteReader(inflated.data(), inflated.size(), "TOPO"), large), FormatError);
  }
  std::mt19937 rng(11);
  for (int trial = 0; trial < 300; ++trial)
  {
    Bytes flipped = coded.Chunk;
    flipped[rng() % flipped.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    try
    {
      const Topology out = ParseTopology(ByteReader(flipped.data(), flipped.size(), "TOPO"), header);
      EXPECT_EQ(out.NumberOfCells(), grid.NumberOfCells());
    }
    catch (const FormatError&)
    {
    }
  }
}

TEST(MeshConnectivity, CoderOrderRenumbersEverythingConsistently)
{
  // Point arrays, cell arrays and the geometry follow the new numbering:
  // the point array holds each point's original index, the cell array each
  // cell's, so the reordered sequence is checked against the original.
  Sequence s;
  s.Cells = test::GridTriangles(20, 15);
  s.Cells.Lists[2].Connectivity = Scrambled(s.Cells.Lists[2].Connectivity, 300, 9);
  s.Cells.Lists[1].Connectivity = { 0, 21, 42 };
  s.Cells.Lists[1].Offsets = { 0, 3 };
  const std::int64_t points = 300, polygons = s.Cells.Lists[2].NumberOfCells();
  s.NumberOfPoints = points;
  s.Times = { 0.0, 1.0 };
  s.Trajectories = test::ExactRankTrajectories(points, 2, 1, 5);
  const auto indexArray = [](Association where, std::int64_t n)
  {
    ArrayTrack track;
    track.Info.Name = where == Association::Point ? "PointIndex" : "CellIndex";
    track.Info.Where = where;
    track.Info.Type = ScalarType::LongLong;
    ArrayValues v;
    v.Tuples = n;
    v.Values.resize(static_cast<std::size_t>(8 * n));
    for (std::int64_t i = 0; i < n; ++i)
    {
      std::memcpy(v.Values.data() + 8 * i, &i, 8);
    }
    track.Frames.push_back(v);
    return track;
  };
  s.Arrays.push_back(indexArray(Association::Point, points));
  s.Arrays.push_back(indexArray(Association::Cell, 1 + polygons));
  const Sequence original = s;
  const std::optional<std::vector<std::int64_t>> from = ReorderToCoderOrder(s);
  ASSERT_TRUE(from.has_value());
  ASSERT_EQ(from->size(), static_cast<std::size_t>(points));
  const auto value = [](const ArrayTrack& t, std::int64_t i)
  {
    std::int64_t v = 0;
    std::memcpy(&v, t.Frames[0].Values.data() + 8 * i, 8);
    return v;
  };
  for (std::int64_t j = 0; j < points; ++j)
  {
    EXPECT_EQ(value(s.Arrays[0], j), (*from)[static_cast<std::size_t>(j)]);
    EXPECT_EQ(s.Trajectories.ToDouble().row(j), original.Trajectories.ToDouble().row((*from)[static_cast<std::size_t>(j)]));
  }
  // The line keeps its cell index 0 and its points, renumbered.
  EXPECT_EQ(value(s.Arrays[1], 0), 0);
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_EQ((*from)[static_cast<std::size_t>(s.Cells.Lists[1].Connectivity[k])], original.Cells.Lists[1].Connectivity[k]);
  }
  // Every new triangle is its original cell's triangle, up to rotation.
  const CellList& before = original.Cells.Lists[2];
  const CellList& after = s.Cells.Lists[2];
  for (std::int64_t c = 0; c < polygons; ++c)
  {
    const std::int64_t old = value(s.Arrays[1], 1 + c) - 1;
    std::array<std::int64_t, 3> mapped{}, expected{};
    for (int k = 0; k < 3; ++k)
    {
      mapped[k] = (*from)[static_cast<std::size_t>(after.Connectivity[3 * c + k])];
      expected[k] = before.Connectivity[3 * old + k];
    }
    std::rotate(mapped.begin(), std::min_element(mapped.begin(), mapped.end()), mapped.end());
    std::rotate(expected.begin(), std::min_element(expected.begin(), expected.end()), expected.end());
    EXPECT_EQ(mapped, expected) << "cell " << c;
  }
  // The file stores the coder's order, without the orders' information.
  const EncodedFile reordered = EncodeSequence(s, {});
  const CompressedSequence back = CompressedSequence::FromBytes(reordered.File);
  EXPECT_EQ(back.Cells(), s.Cells);
  EXPECT_LT(2 * TopologyBytes(reordered.File), TopologyBytes(EncodeSequence(original, {}).File));
}

namespace
{

/// A Draco stream whose face count (the second varint after the 12-byte
/// header and traversal byte) is replaced by faces.
Bytes WithAnnouncedFaces(const Bytes& stream, std::uint32_t faces)
{
  constexpr std::size_t header = 12;
  std::size_t at = header;
  while (stream[at] & 0x80)
  {
    ++at;
  }
  const std::size_t facesBegin = ++at;
  while (stream[at] & 0x80)
  {
    ++at;
  }
  Bytes out(stream.begin(), stream.begin() + static_cast<std::ptrdiff_t>(facesBegin));
  for (std::uint32_t v = faces; ; v >>= 7)
  {
    out.push_back(static_cast<std::uint8_t>((v & 0x7F) | (v >= 0x80 ? 0x80 : 0)));
    if (v < 0x80)
    {
      break;
    }
  }
  out.insert(out.end(), stream.begin() + static_cast<std::ptrdiff_t>(at + 1), stream.end());
  return out;
}

std::vector<std::int64_t> DecodeFramed(const Bytes& coderOrderStream, std::int64_t points, std::int64_t triangles)
{
  ByteWriter framed;
  framed.Blob(coderOrderStream);
  ByteReader r(framed.Data.data(), framed.Data.size(), "test");
  return DecodeTrianglesInCoderOrder(r, points, triangles);
}

std::string FormatErrorOf(const std::function<void()>& f)
{
  try
  {
    f();
  }
  catch (const FormatError& e)
  {
    return e.what();
  }
  return "";
}

} // namespace

TEST(MeshConnectivity, DracoBestCaseStaysFarBelowTheTrianglesPerByteBound)
{
  // A regular grid without point indices: the cheapest connectivity Draco
  // codes. Triangles per byte grow with the grid and level off (measured:
  // 119 at 100^2 vertices, 636 at 360^2, 993 at 720^2, 1216 at 1440^2), so
  // the decoder's bound must leave a margin here already.
  const int side = 360;
  const std::optional<CoderOrder> coded = EncodeTrianglesInCoderOrder(GridConnectivity(side, side), side * side);
  ASSERT_TRUE(coded.has_value());
  const std::uint64_t triangles = 2ull * (side - 1) * (side - 1);
  EXPECT_LT(triangles / coded->Stream.size(), MaxDracoTrianglesPerByte / 2);
}

TEST(MeshConnectivity, DracoCountsAreCheckedBeforeDracoAllocates)
{
  const std::vector<std::int64_t> grid = GridConnectivity(12, 12);
  const std::optional<CoderOrder> coded = EncodeTrianglesInCoderOrder(grid, 144);
  ASSERT_TRUE(coded.has_value());
  const std::int64_t triangles = static_cast<std::int64_t>(grid.size() / 3);
  // Rewriting the count with itself keeps a valid stream (the helper is right).
  EXPECT_EQ(DecodeFramed(WithAnnouncedFaces(coded->Stream, static_cast<std::uint32_t>(triangles)), 144, triangles),
    coded->Connectivity);
  // A count other than the list's.
  const Bytes other = WithAnnouncedFaces(coded->Stream, static_cast<std::uint32_t>(triangles + 1));
  EXPECT_NE(FormatErrorOf([&] { DecodeFramed(other, 144, triangles); }).find("announces"), std::string::npos);
  // The list's own count, but 700M triangles from a few hundred bytes: Draco
  // would allocate gigabytes of corner table for it.
  const std::uint32_t huge = 700000000;
  const Bytes crafted = WithAnnouncedFaces(coded->Stream, huge);
  EXPECT_NE(FormatErrorOf([&] { DecodeFramed(crafted, 144, huge); }).find("too short"), std::string::npos);
  // Not a stream of the version and method our encoder writes.
  Bytes version = coded->Stream;
  version[6] ^= 1;
  EXPECT_NE(FormatErrorOf([&] { DecodeFramed(version, 144, triangles); }).find("bitstream"), std::string::npos);
}
