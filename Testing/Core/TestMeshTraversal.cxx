// The traversal of a block's points and cells along its mesh, and the
// predictive array coder's predictions along it (MeshTraversal.h).
#include "TestSupport.h"

#include "animgc/Errors.h"
#include "animgc/encoder/RateControl.h"
#include "animgc/file/FileReader.h"
#include "animgc/format/Container.h"
#include "animgc/methods/ArrayCoder.h"
#include "animgc/methods/MeshTraversal.h"
#include "animgc/methods/PredictiveArrayCodec.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>

using namespace animgc;

namespace
{
constexpr std::uint8_t TetraType = 10;

Topology Tetrahedra(const std::vector<std::array<std::int64_t, 4>>& tets)
{
  Topology t;
  t.Kind = DatasetKind::UnstructuredGrid;
  t.Lists.resize(1);
  for (const auto& tet : tets)
  {
    t.Lists[0].Connectivity.insert(t.Lists[0].Connectivity.end(), tet.begin(), tet.end());
    t.Lists[0].Offsets.push_back(static_cast<std::int64_t>(t.Lists[0].Connectivity.size()));
    t.CellTypes.push_back(TetraType);
  }
  return t;
}

std::vector<std::int64_t> ParentsOf(const MeshTraversal& t, std::int64_t k)
{
  return { t.Parents.begin() + t.ParentOffsets[static_cast<std::size_t>(k)],
    t.Parents.begin() + t.ParentOffsets[static_cast<std::size_t>(k + 1)] };
}

/// An n^3 box of points, each cube cut into six tetrahedra, with its points
/// numbered by `number` (a permutation: the solver's renumbering).
struct Box
{
  std::vector<double> Points; // xyz in the new numbering
  Topology Cells;
};

Box TetrahedralBox(int n, const std::vector<std::int64_t>& number)
{
  const auto at = [n, &number](int i, int j, int k) { return number[static_cast<std::size_t>((k * n + j) * n + i)]; };
  Box box;
  box.Points.resize(static_cast<std::size_t>(3 * n * n * n));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const std::int64_t p = at(i, j, k);
        // A little off the lattice, as a solver's mesh is.
        box.Points[static_cast<std::size_t>(3 * p)] = i + 0.1 * std::sin(1.7 * j + 0.3 * k);
        box.Points[static_cast<std::size_t>(3 * p + 1)] = j + 0.1 * std::cos(0.9 * i + 1.1 * k);
        box.Points[static_cast<std::size_t>(3 * p + 2)] = k + 0.1 * std::sin(0.5 * i * j);
      }
  std::vector<std::array<std::int64_t, 4>> tets;
  for (int k = 0; k + 1 < n; ++k)
    for (int j = 0; j + 1 < n; ++j)
      for (int i = 0; i + 1 < n; ++i)
      {
        const std::int64_t c[8] = { at(i, j, k), at(i + 1, j, k), at(i + 1, j + 1, k), at(i, j + 1, k),
          at(i, j, k + 1), at(i + 1, j, k + 1), at(i + 1, j + 1, k + 1), at(i, j + 1, k + 1) };
        // The six tetrahedra around the diagonal 0-6.
        const int cut[6][4] = { { 0, 1, 2, 6 }, { 0, 2, 3, 6 }, { 0, 3, 7, 6 }, { 0, 7, 4, 6 }, { 0, 4, 5, 6 }, { 0, 5, 1, 6 } };
        for (const auto& t : cut)
        {
          tets.push_back({ c[t[0]], c[t[1]], c[t[2]], c[t[3]] });
        }
      }
  box.Cells = Tetrahedra(tets);
  return box;
}

std::vector<std::int64_t> Shuffled(std::int64_t n, unsigned seed)
{
  std::vector<std::int64_t> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  if (seed != 0)
  {
    std::mt19937 rng(seed);
    std::shuffle(order.begin(), order.end(), rng);
  }
  return order;
}

double SmoothField(double x, double y, double z)
{
  return std::sin(0.2 * x) * std::cos(0.15 * y) + 0.01 * z * z;
}

/// A one-frame point array of the smooth field over the box's points.
ArrayTrack PointField(const Box& box)
{
  ArrayTrack track;
  track.Info.Name = "Temperature";
  track.Info.Type = ScalarType::Double;
  track.Info.Components = 1;
  track.Info.Where = Association::Point;
  track.Constant = false;
  ArrayValues v;
  v.Tuples = static_cast<std::int64_t>(box.Points.size() / 3);
  v.Values.resize(static_cast<std::size_t>(v.Tuples) * 8);
  for (std::int64_t p = 0; p < v.Tuples; ++p)
  {
    const double value = SmoothField(box.Points[3 * p], box.Points[3 * p + 1], box.Points[3 * p + 2]);
    std::memcpy(v.Values.data() + 8 * p, &value, 8);
  }
  track.Frames = { std::move(v) };
  return track;
}

/// The largest error of a decoded one-frame double array.
double LargestError(const ArrayValues& decoded, const ArrayValues& original)
{
  double largest = 0.0;
  for (std::int64_t k = 0; k < original.Tuples; ++k)
  {
    double a, b;
    std::memcpy(&a, decoded.Values.data() + 8 * k, 8);
    std::memcpy(&b, original.Values.data() + 8 * k, 8);
    largest = std::max(largest, std::abs(a - b));
  }
  return largest;
}
} // namespace

TEST(MeshTraversal, APathIsVisitedInOrderEachPointAfterItsNeighbour)
{
  // Lines 2-0, 0-3, 3-1 and the lone point 4: breadth first from point 0.
  Topology lines;
  lines.Kind = DatasetKind::PolyData;
  lines.Lists.resize(4);
  lines.Lists[1].Connectivity = { 2, 0, 0, 3, 3, 1 };
  lines.Lists[1].Offsets = { 0, 2, 4, 6 };
  const std::shared_ptr<const MeshTraversal> t = TraversalOf(lines, 5, Association::Point);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->Order, (std::vector<std::int64_t>{ 0, 2, 3, 1, 4 }));
  EXPECT_EQ(ParentsOf(*t, 0), std::vector<std::int64_t>{});
  EXPECT_EQ(ParentsOf(*t, 1), std::vector<std::int64_t>{ 0 });
  EXPECT_EQ(ParentsOf(*t, 2), std::vector<std::int64_t>{ 0 });
  EXPECT_EQ(ParentsOf(*t, 3), std::vector<std::int64_t>{ 3 });
  EXPECT_EQ(ParentsOf(*t, 4), std::vector<std::int64_t>{}) << "a point of no cell starts a part of its own";
  // The three lines as cells: neighbours through a shared point.
  const std::shared_ptr<const MeshTraversal> cells = TraversalOf(lines, 5, Association::Cell);
  ASSERT_TRUE(cells);
  EXPECT_EQ(cells->Order, (std::vector<std::int64_t>{ 0, 1, 2 }));
  EXPECT_EQ(ParentsOf(*cells, 2), std::vector<std::int64_t>{ 1 });
}

TEST(MeshTraversal, TetrahedraAreNeighboursThroughAFaceNotAnEdge)
{
  // 0 and 1 share the face (1, 2, 3); 2 shares only the edge (0, 1) with 0.
  const Topology tets = Tetrahedra({ { 0, 1, 2, 3 }, { 1, 2, 3, 4 }, { 0, 1, 5, 6 } });
  const std::shared_ptr<const MeshTraversal> t = TraversalOf(tets, 7, Association::Cell);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->Order, (std::vector<std::int64_t>{ 0, 1, 2 }));
  EXPECT_EQ(ParentsOf(*t, 1), std::vector<std::int64_t>{ 0 });
  EXPECT_EQ(ParentsOf(*t, 2), std::vector<std::int64_t>{});
  // Points: each tetrahedron's six edges; 4 is reached through 1.
  const std::shared_ptr<const MeshTraversal> points = TraversalOf(tets, 7, Association::Point);
  ASSERT_TRUE(points);
  EXPECT_EQ(points->Order, (std::vector<std::int64_t>{ 0, 1, 2, 3, 5, 6, 4 }));
  EXPECT_EQ(ParentsOf(*points, 6), (std::vector<std::int64_t>{ 1, 2, 3 }));
  EXPECT_THROW(TraversalOf(tets, 6, Association::Point), InputError) << "a cell's point beyond the points";
}

TEST(PredictiveArrayCodec, AlongTheMeshThePointNumberingHardlyMatters)
{
  const int n = 14;
  const double bound = 2e-3;
  const ArrayCoder& coder = *ArrayCoderOfChunk(chunk::PredictedArray);
  std::size_t inOrder = 0;
  for (unsigned seed : { 0u, 7u })
  {
    const Box box = TetrahedralBox(n, Shuffled(n * n * n, seed));
    const ArrayTrack track = PointField(box);
    const BlockMesh mesh(box.Cells, n * n * n);
    const std::optional<Bytes> along = coder.Encode(track, bound, &mesh);
    const std::optional<Bytes> alone = coder.Encode(track, bound, nullptr);
    ASSERT_TRUE(along && alone);
    ByteReader r(along->data(), along->size(), "test");
    const std::shared_ptr<const DecodedArray> decoded = coder.Decode(r, track.Info, n * n * n, 1, &mesh);
    EXPECT_TRUE(r.AtEnd());
    EXPECT_LE(LargestError(decoded->Frame(0), track.Frames[0]), bound);
    if (seed == 0)
    {
      inOrder = along->size();
      // The file's order is among the predictions: the mesh's are taken only
      // when their estimated cost is lower.
      EXPECT_LE(static_cast<double>(along->size()), 1.01 * static_cast<double>(alone->size()));
    }
    else
    {
      // Shuffled, the predictions in the file's order have no neighbour to
      // go by; along the mesh the payload stays near the ordered one.
      EXPECT_LT(static_cast<double>(along->size()), 2.0 / 3.0 * static_cast<double>(alone->size()));
      EXPECT_LT(static_cast<double>(along->size()), 1.25 * static_cast<double>(inOrder));
    }
    ByteReader without(along->data(), along->size(), "test");
    if (seed != 0)
    {
      EXPECT_THROW(coder.Decode(without, track.Info, n * n * n, 1, nullptr), FormatError)
        << "a payload predicted along the mesh needs the block's cells";
    }
  }
}

TEST(PredictiveArrayCodec, AOneFrameBlockInAnyNumberingKeepsItsBoundsThroughAFile)
{
  const int n = 9;
  const Box box = TetrahedralBox(n, Shuffled(n * n * n, 3));
  const std::int64_t cells = box.Cells.NumberOfCells();
  ArrayTrack pressure;
  pressure.Info.Name = "Pressure";
  pressure.Info.Type = ScalarType::Double;
  pressure.Info.Components = 1;
  pressure.Info.Where = Association::Cell;
  ArrayValues values;
  values.Tuples = cells;
  values.Values.resize(static_cast<std::size_t>(8 * cells));
  for (std::int64_t c = 0; c < cells; ++c)
  {
    double centre[3] = { 0, 0, 0 };
    for (int k = 0; k < 4; ++k)
    {
      for (int d = 0; d < 3; ++d)
      {
        centre[d] += 0.25 * box.Points[static_cast<std::size_t>(3 * box.Cells.Lists[0].Connectivity[4 * c + k] + d)];
      }
    }
    const double value = SmoothField(centre[0], centre[1], centre[2]);
    std::memcpy(values.Values.data() + 8 * c, &value, 8);
  }
  const ArrayTrack temperature = PointField(box);
  BlockSequenceBuilder builder(1);
  Topology topology = box.Cells;
  builder.AddFrame(0.0, box.Points.data(), n * n * n, ScalarType::Double, std::move(topology),
    { { temperature.Info, temperature.Frames[0] }, { pressure.Info, values } });
  std::vector<Sequence> blocks = builder.Finish();
  EncoderOptions options;
  options.Codec = Method::SCPCA;
  options.ArrayErrors.Relative = 1e-4;
  RateTarget target;
  target.MaxVertexError = 1e-3;
  const RateOutcome outcome = EncodeBlocksToTarget(blocks, options, target);
  const CompressedSequence d = CompressedSequence::FromBytes(outcome.File.File);
  ASSERT_EQ(d.Arrays.size(), 2u);
  EXPECT_TRUE(test::HasChunk(d, chunk::PredictedArray));
  EXPECT_TRUE(test::HasChunk(d, chunk::BoundedPoints));
  EXPECT_LE(LargestError(d.ArrayAt(0, 0), temperature.Frames[0]), d.ArrayBound(0));
  EXPECT_LE(LargestError(d.ArrayAt(1, 0), values), d.ArrayBound(1));
  const Eigen::MatrixXd points = d.Trajectories();
  for (std::int64_t p = 0; p < n * n * n; ++p)
  {
    const Eigen::Vector3d original(box.Points[3 * p], box.Points[3 * p + 1], box.Points[3 * p + 2]);
    EXPECT_LE((points.row(p).leftCols(3).transpose() - original).norm(), 1e-3);
  }
}

namespace
{
/// The P1-DG layout of a tetrahedral box (every cell's 4 points apart), a
/// smooth field over two frames with a jump of 0.1 % of its range per cell,
/// as a DG solution has; apart: every copy of a point moved by 1e-9 per copy,
/// so that none coincides.
std::vector<Sequence> DiscontinuousBlock(int n, bool apart)
{
  const Box box = TetrahedralBox(n, Shuffled(n * n * n, 0));
  const std::vector<std::int64_t>& corners = box.Cells.Lists[0].Connectivity;
  const std::int64_t points = static_cast<std::int64_t>(corners.size());
  std::vector<double> xyz(static_cast<std::size_t>(3 * points));
  std::vector<std::array<std::int64_t, 4>> tets;
  for (std::int64_t p = 0; p < points; ++p)
  {
    for (int d = 0; d < 3; ++d)
    {
      xyz[static_cast<std::size_t>(3 * p + d)] = box.Points[static_cast<std::size_t>(3 * corners[p] + d)] + (apart ? 1e-9 * p : 0.0);
    }
  }
  for (std::int64_t c = 0; c < points / 4; ++c)
  {
    tets.push_back({ 4 * c, 4 * c + 1, 4 * c + 2, 4 * c + 3 });
  }
  ArrayInfo info;
  info.Name = "Temperature";
  info.Type = ScalarType::Double;
  info.Components = 1;
  info.Where = Association::Point;
  BlockSequenceBuilder builder(2);
  for (int f = 0; f < 2; ++f)
  {
    ArrayValues v;
    v.Tuples = points;
    v.Values.resize(static_cast<std::size_t>(8 * points));
    for (std::int64_t p = 0; p < points; ++p)
    {
      const double* at = box.Points.data() + 3 * corners[p];
      double centre[3] = { 0, 0, 0 };
      for (std::int64_t k = p / 4 * 4; k < p / 4 * 4 + 4; ++k)
      {
        for (int d = 0; d < 3; ++d)
        {
          centre[d] += 0.25 * box.Points[static_cast<std::size_t>(3 * corners[k] + d)];
        }
      }
      // The field's range is about 2.4; the jump changes smoothly from cell to cell.
      const double jump = 2.4e-3 * std::sin(0.7 * centre[0] + 0.4 * centre[1]) * std::cos(0.5 * centre[2]);
      const double value = (1.0 + 0.1 * f) * SmoothField(at[0], at[1], at[2]) + jump;
      std::memcpy(v.Values.data() + 8 * p, &value, 8);
    }
    builder.AddFrame(f, xyz.data(), points, ScalarType::Double, Tetrahedra(tets), { { info, std::move(v) } });
  }
  return builder.Finish();
}
} // namespace

TEST(MeshTraversal, CoincidentPointsAreLinkedAndTheFirstVisitedIsTheirPartner)
{
  // Two triangles apart (a crack): 1 and 3 at the same place, 2 and 4 too.
  Topology cells = Tetrahedra({});
  cells.Kind = DatasetKind::PolyData;
  cells.CellTypes.clear();
  cells.Lists.assign(4, CellList{});
  cells.Lists[2].Connectivity = { 0, 1, 2, 3, 4, 5 };
  cells.Lists[2].Offsets = { 0, 3, 6 };
  const std::vector<double> xyz = { 0, 0, 0, 1, 0, 0, 0, 1, 0, /**/ 1, 0, 0, 0, 1, 0, 1, 1, 0 };
  const std::shared_ptr<const MeshTraversal> t = TraversalOf(cells, 6, Association::Point, { &xyz, ScalarType::Float });
  ASSERT_TRUE(t);
  EXPECT_EQ(t->Order, (std::vector<std::int64_t>{ 0, 1, 2, 3, 4, 5 })) << "one part through the coincident points";
  EXPECT_EQ(t->Partner, (std::vector<std::int64_t>{ -1, -1, -1, 1, 2, -1 }));
  EXPECT_EQ(ParentsOf(*t, 3), std::vector<std::int64_t>{ 1 }) << "the coincident point";
  EXPECT_EQ(ParentsOf(*t, 4), (std::vector<std::int64_t>{ 2, 3 })) << "the coincident point and an edge's";
  const std::shared_ptr<const MeshTraversal> alone = TraversalOf(cells, 6, Association::Point);
  ASSERT_TRUE(alone);
  EXPECT_TRUE(alone->Partner.empty());
  EXPECT_EQ(ParentsOf(*alone, 3), std::vector<std::int64_t>{}) << "without the points, two parts";
}

TEST(PredictiveArrayCodec, ADiscontinuousFieldIsPredictedFromTheCoincidentPoints)
{
  // The points are static (PREF, before the arrays): both sides know which
  // coincide, and a point's value is its partner's plus the cell's jump.
  const int n = 7;
  RateTarget none;
  EncoderOptions options;
  options.ArrayErrors.Relative = 1e-3;
  std::vector<std::uint64_t> arrayBytes;
  for (bool apart : { false, true })
  {
    const std::vector<Sequence> blocks = DiscontinuousBlock(n, apart);
    const EncodedFile file = EncodeBlocksToTarget(blocks, options, none).File;
    const CompressedSequence d = CompressedSequence::FromBytes(file.File);
    ASSERT_EQ(d.Arrays.size(), 1u);
    const auto position = [&](const char* type) {
      return std::find_if(d.Chunks.begin(), d.Chunks.end(), [&](const ChunkSummary& c) { return c.Type == type; }) -
        d.Chunks.begin();
    };
    EXPECT_LT(position(chunk::PointReference), position(chunk::PredictedArray)) << "the points before the arrays";
    for (std::int64_t f = 0; f < 2; ++f)
    {
      const ArrayValues original = blocks[0].Arrays[0].Frames[static_cast<std::size_t>(f)];
      EXPECT_LE(LargestError(d.ArrayAt(0, f), original), d.ArrayBound(0));
    }
    arrayBytes.push_back(d.ArrayBytes[0]);
  }
  // Apart, a point has only its own cell's three to go by (measured: 0.44;
  // 0.23 without the jumps, the cost of the points visited first).
  EXPECT_LT(static_cast<double>(arrayBytes[0]), 0.6 * static_cast<double>(arrayBytes[1]))
    << arrayBytes[0] << " against " << arrayBytes[1];
}
