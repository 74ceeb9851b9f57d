// Block and object segmentation against sequences built with known blocks,
// objects, motion and static parts.
#include "TestSupport.h"

#include "animgc/format/Container.h"
#include "animgc/Errors.h"
#include "animgc/file/FileReader.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/metrics/KGError.h"
#include "animgc/encoder/RateControl.h"
#include "animgc/analysis/Segmentation.h"

#include <gtest/gtest.h>

#include <queue>
#include <random>

using namespace animgc;

namespace
{

/// One frame made of objects: each a grid of nx x ny points at an offset,
/// its points and triangles appended in the order given.
struct Scene
{
  struct Object
  {
    int Nx, Ny;
    double X, Y, Z;
  };
  std::vector<Object> Objects;

  void Build(std::int64_t& points, std::vector<double>& xyz, Topology& cells) const
  {
    cells = Topology();
    cells.Lists.resize(4);
    xyz.clear();
    points = 0;
    for (const Object& o : Objects)
    {
      Topology grid = test::GridTriangles(o.Nx, o.Ny);
      for (std::int64_t v : grid.Lists[2].Connectivity)
      {
        cells.Lists[2].Connectivity.push_back(points + v);
      }
      for (std::size_t c = 1; c < grid.Lists[2].Offsets.size(); ++c)
      {
        cells.Lists[2].Offsets.push_back(static_cast<std::int64_t>(cells.Lists[2].Connectivity.size()) -
          static_cast<std::int64_t>(grid.Lists[2].Connectivity.size()) + grid.Lists[2].Offsets[c]);
      }
      for (int j = 0; j < o.Ny; ++j)
      {
        for (int i = 0; i < o.Nx; ++i)
        {
          xyz.insert(xyz.end(), { o.X + i, o.Y + j, o.Z });
        }
      }
      points += o.Nx * o.Ny;
    }
  }
};

void Add(Segmenter& s, const Scene& scene)
{
  std::int64_t points = 0;
  std::vector<double> xyz;
  Topology cells;
  scene.Build(points, xyz, cells);
  s.AddFrame(points, xyz.data(), cells);
}

std::vector<std::int32_t> BreadthFirstComponents(std::int64_t n, const Topology& t)
{
  std::vector<std::vector<std::int64_t>> neighbours(static_cast<std::size_t>(n));
  for (const CellList& list : t.Lists)
  {
    for (std::int64_t c = 0; c < list.NumberOfCells(); ++c)
    {
      for (std::int64_t a = list.Offsets[c]; a < list.Offsets[c + 1]; ++a)
      {
        for (std::int64_t b = list.Offsets[c]; b < list.Offsets[c + 1]; ++b)
        {
          neighbours[static_cast<std::size_t>(list.Connectivity[a])].push_back(list.Connectivity[b]);
        }
      }
    }
  }
  std::vector<std::int32_t> label(static_cast<std::size_t>(n), -1);
  std::int32_t next = 0;
  for (std::int64_t start = 0; start < n; ++start)
  {
    if (label[static_cast<std::size_t>(start)] >= 0)
    {
      continue;
    }
    std::queue<std::int64_t> queue;
    queue.push(start);
    label[static_cast<std::size_t>(start)] = next;
    while (!queue.empty())
    {
      const std::int64_t p = queue.front();
      queue.pop();
      for (std::int64_t q : neighbours[static_cast<std::size_t>(p)])
      {
        if (label[static_cast<std::size_t>(q)] < 0)
        {
          label[static_cast<std::size_t>(q)] = next;
          queue.push(q);
        }
      }
    }
    ++next;
  }
  return label;
}

} // namespace

TEST(Segmentation, ComponentsEqualABreadthFirstSearch)
{
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial)
  {
    const std::int64_t n = 200;
    Topology t;
    t.Lists.resize(4);
    std::uniform_int_distribution<std::int64_t> point(0, n - 1);
    for (int c = 0; c < 120; ++c)
    {
      const int size = 1 + static_cast<int>(rng() % 3);
      CellList& list = t.Lists[static_cast<std::size_t>(size - 1 == 2 ? 2 : size - 1)];
      for (int k = 0; k < size; ++k)
      {
        list.Connectivity.push_back(point(rng));
      }
      list.Offsets.push_back(static_cast<std::int64_t>(list.Connectivity.size()));
    }
    EXPECT_EQ(ConnectedComponents(n, t), BreadthFirstComponents(n, t)) << "trial " << trial;
  }
}

TEST(Segmentation, FindsTheBlocksObjectsTracksAndStaticFlagsItWasBuiltWith)
{
  // Frames 0-2: A moving; 3-5: A and a static B; 6-7: B alone; 8-9: A back.
  SegmentationOptions options;
  options.StaticTolerance = 1e-9;
  Segmenter s(options);
  for (int f = 0; f < 10; ++f)
  {
    const Scene::Object a{ 4, 4, 0.1 * f, 0.0, 0.0 }, b{ 3, 5, 20.0, 0.0, 1.0 };
    Scene scene;
    if (f < 6 || f >= 8)
    {
      scene.Objects.push_back(a);
    }
    if (f >= 3 && f < 8)
    {
      scene.Objects.push_back(b);
    }
    Add(s, scene);
  }
  const SegmentationResult r = s.Finish();
  ASSERT_EQ(r.Blocks.size(), 4u);
  const std::vector<std::pair<std::int64_t, std::int64_t>> frames{ { 0, 2 }, { 3, 5 }, { 6, 7 }, { 8, 9 } };
  const std::vector<std::vector<std::int32_t>> uniques{ { 0 }, { 0, 1 }, { 1 }, { 0 } };
  const std::vector<std::vector<bool>> statics{ { false }, { false, true }, { true }, { false } };
  for (std::size_t b = 0; b < 4; ++b)
  {
    EXPECT_EQ(r.Blocks[b].FirstFrame, frames[b].first);
    EXPECT_EQ(r.Blocks[b].LastFrame, frames[b].second);
    EXPECT_EQ(r.Blocks[b].UniqueObject, uniques[b]) << "block " << b;
    EXPECT_EQ(r.Blocks[b].Static, statics[b]) << "block " << b;
  }
  EXPECT_EQ(r.NumberOfUniqueObjects, 2);
  EXPECT_EQ(r.Blocks[1].NumberOfPoints, 31);
  EXPECT_EQ(r.Blocks[1].NumberOfCells, 18 + 16);
  for (std::int64_t p = 0; p < 31; ++p)
  {
    EXPECT_EQ(r.Blocks[1].PointObject[static_cast<std::size_t>(p)], p < 16 ? 0 : 1);
  }
  for (std::int64_t c = 0; c < 34; ++c)
  {
    EXPECT_EQ(r.Blocks[1].CellObject[static_cast<std::size_t>(c)], c < 18 ? 0 : 1);
  }
  EXPECT_EQ(r.FrameBlock, (std::vector<std::int32_t>{ 0, 0, 0, 1, 1, 1, 2, 2, 3, 3 }));
}

TEST(Segmentation, ObjectsKeepTheirIdentityWithinABlock)
{
  // Two objects of the same shape swap places in the point list between
  // blocks (same counts, different connectivity: a new block).
  Segmenter s;
  const Scene::Object left{ 3, 3, 0.0, 0.0, 0.0 }, right{ 3, 3, 10.0, 0.0, 0.0 };
  Add(s, Scene{ { left, right } });
  Add(s, Scene{ { left, right } });
  Scene swapped{ { right, left } };
  swapped.Objects[0].X += 0.2; // right moved a little
  Add(s, swapped);
  const SegmentationResult r = s.Finish();
  ASSERT_EQ(r.Blocks.size(), 1u) << "the swap renumbers points but keeps the connectivity";
  EXPECT_EQ(r.Blocks[0].UniqueObject, (std::vector<std::int32_t>{ 0, 1 }));
}

TEST(Segmentation, TracksAcrossBlocksByNearestLastFrame)
{
  Segmenter s;
  const Scene::Object small{ 2, 2, 0.0, 0.0, 0.0 };
  Scene first{ { Scene::Object{ 3, 3, 0.0, 0.0, 0.0 }, Scene::Object{ 3, 3, 10.0, 0.0, 0.0 } } };
  Add(s, first);
  // A third object enters first in the list: the two 3x3 grids are found
  // again at their positions, the right one listed first.
  Scene second{ { small, Scene::Object{ 3, 3, 10.5, 0.0, 0.0 }, Scene::Object{ 3, 3, 0.5, 0.0, 0.0 } } };
  Add(s, second);
  const SegmentationResult r = s.Finish();
  ASSERT_EQ(r.Blocks.size(), 2u);
  EXPECT_EQ(r.Blocks[0].UniqueObject, (std::vector<std::int32_t>{ 0, 1 }));
  EXPECT_EQ(r.Blocks[1].UniqueObject, (std::vector<std::int32_t>{ 2, 1, 0 }));
}

TEST(Segmentation, EqualCountsWithOtherConnectivityStartABlock)
{
  Segmenter s;
  std::vector<double> xyz{ 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0 };
  Topology a;
  a.Lists.resize(4);
  a.Lists[2].Connectivity = { 0, 1, 2, 1, 3, 2 };
  a.Lists[2].Offsets = { 0, 3, 6 };
  Topology b = a;
  b.Lists[2].Connectivity = { 0, 1, 3, 0, 3, 2 }; // same counts, same index sum per cell order
  s.AddFrame(4, xyz.data(), a);
  s.AddFrame(4, xyz.data(), b);
  s.AddFrame(4, xyz.data(), b);
  // A frame with no points, then a block of one frame.
  s.AddFrame(0, nullptr, Topology{ DatasetKind::PolyData, std::vector<CellList>(4), {}, {}, {} });
  s.AddFrame(4, xyz.data(), a);
  const SegmentationResult r = s.Finish();
  ASSERT_EQ(r.Blocks.size(), 4u);
  EXPECT_EQ(r.Blocks[1].FirstFrame, 1);
  EXPECT_EQ(r.Blocks[1].LastFrame, 2);
  EXPECT_EQ(r.Blocks[2].NumberOfPoints, 0);
  EXPECT_EQ(r.Blocks[2].NumberOfObjects(), 0);
  EXPECT_EQ(r.Blocks[3].FirstFrame, 4);
  EXPECT_EQ(r.Blocks[3].LastFrame, 4);
  // Same shape, same place: the object of block 0 is found again in 1 and 3.
  EXPECT_EQ(r.Blocks[3].UniqueObject, r.Blocks[0].UniqueObject);
}

TEST(Segmentation, SmallObjectsJoinTheNearestLargeOne)
{
  SegmentationOptions options;
  options.MinimumObjectPoints = 5;
  Segmenter s(options);
  // Big grids centred at x = 1.5 and x = 21.5, a triangle at x = 18.
  Scene scene{ { Scene::Object{ 4, 4, 0.0, 0.0, 0.0 }, Scene::Object{ 2, 2, 18.0, 0.0, 0.0 },
    Scene::Object{ 4, 4, 20.0, 0.0, 0.0 } } };
  Add(s, scene);
  const SegmentationResult r = s.Finish();
  ASSERT_EQ(r.Blocks.size(), 1u);
  const SegmentedBlock& b = r.Blocks[0];
  EXPECT_EQ(b.NumberOfComponents, 3);
  EXPECT_EQ(b.NumberOfObjects(), 2);
  for (std::int64_t p = 0; p < 36; ++p)
  {
    EXPECT_EQ(b.PointObject[static_cast<std::size_t>(p)], p < 16 ? 0 : 1) << "point " << p;
  }
  EXPECT_EQ(b.UniqueObject, (std::vector<std::int32_t>{ 0, 2 }));
}

TEST(Segmentation, RejectsBadFrames)
{
  Segmenter s;
  std::vector<double> xyz{ 0, 0, 0, 1, 0, 0, 0, std::nan(""), 0 };
  Topology t;
  t.Lists.resize(4);
  EXPECT_THROW(s.AddFrame(3, xyz.data(), t), InputError);
  xyz[7] = 1.0;
  t.Lists[2].Connectivity = { 0, 1, 5 };
  t.Lists[2].Offsets = { 0, 3 };
  EXPECT_THROW(s.AddFrame(3, xyz.data(), t), InputError);
}

TEST(Segmentation, OpcaCodesEachObjectAsACluster)
{
  // Two grids moving differently: OPCA's clusters are exactly the objects.
  Sequence s;
  Scene scene{ { Scene::Object{ 5, 4, 0.0, 0.0, 0.0 }, Scene::Object{ 3, 3, 10.0, 0.0, 0.0 } } };
  std::vector<double> xyz;
  std::int64_t points = 0;
  scene.Build(points, xyz, s.Cells);
  s.NumberOfPoints = points;
  const std::int64_t frames = 6;
  Eigen::MatrixXd trajectories(points, 3 * frames);
  for (std::int64_t f = 0; f < frames; ++f)
  {
    s.Times.push_back(static_cast<double>(f));
    for (std::int64_t i = 0; i < points; ++i)
    {
      const bool first = i < 20;
      const double wave = first ? std::sin(0.7 * f + 0.3 * xyz[3 * i]) : 0.2 * f * xyz[3 * i + 1];
      trajectories(i, 3 * f) = xyz[3 * i] + (first ? 0.0 : 0.1 * f);
      trajectories(i, 3 * f + 1) = xyz[3 * i + 1];
      trajectories(i, 3 * f + 2) = wave;
    }
  }
  s.Trajectories = std::move(trajectories);
  EncoderOptions opca;
  opca.Codec = Method::OPCA;
  const CompressedSequence decoded = CompressedSequence::FromBytes(EncodeSequence(s, opca).File);
  EXPECT_EQ(decoded.Header.Codec, Method::OPCA);
  const std::vector<std::int32_t> components = ConnectedComponents(points, s.Cells);
  EXPECT_EQ(decoded.Geometry.Labels, std::vector<int>(components.begin(), components.end()));
  EXPECT_LT(KGError(s.Trajectories.Double(), decoded.Trajectories()), 1.0);

  // One object: OPCA's geometry is CPCA's with a single cluster.
  Sequence one = s;
  one.Cells.Lists[2].Connectivity.push_back(0);
  one.Cells.Lists[2].Connectivity.push_back(20);
  one.Cells.Lists[2].Connectivity.push_back(21);
  one.Cells.Lists[2].Offsets.push_back(static_cast<std::int64_t>(one.Cells.Lists[2].Connectivity.size()));
  EncoderOptions cpca;
  cpca.Codec = Method::CPCA;
  cpca.Clustered.Clusters = 1;
  const auto geometry = [](const Bytes& file)
  {
    for (const Chunk& c : ParseContainer(file))
    {
      if (c.Type == chunk::ClusteredGeometry)
      {
        return Bytes(c.Payload, c.Payload + c.Size);
      }
    }
    return Bytes();
  };
  EXPECT_EQ(geometry(EncodeSequence(one, opca).File), geometry(EncodeSequence(one, cpca).File));
}

TEST(Segmentation, MergedObjectsAreCodedOnceAcrossBlocks)
{
  // A moves in every frame; B is still and present in frames 0-5; C joins
  // in frames 3-8. Blocks: 0-2 (A, B), 3-5 (A, B, C), 6-8 (A, C).
  BlockSequenceBuilder builder(9);
  std::vector<std::vector<double>> originals;
  for (int f = 0; f < 9; ++f)
  {
    Scene scene;
    scene.Objects.push_back({ 5, 4, 0.0, 0.1 * f, 0.0 });
    if (f < 6)
    {
      scene.Objects.push_back({ 3, 3, 20.0, 0.0, 0.0 });
    }
    if (f >= 3)
    {
      scene.Objects.push_back({ 4, 4, 40.0, 0.0, 0.05 * f });
    }
    std::int64_t points = 0;
    std::vector<double> xyz;
    Topology cells;
    scene.Build(points, xyz, cells);
    originals.push_back(xyz);
    builder.AddFrame(static_cast<double>(f), xyz.data(), points, ScalarType::Double, std::move(cells), {});
  }
  const std::vector<Sequence> blocks = builder.Finish();
  ASSERT_EQ(blocks.size(), 3u);
  EncoderOptions options;
  options.Codec = Method::MOPCA;
  options.Rate.QuantizationBits = 16;
  options.Rate.EnergyThreshold = 99.9999;
  const RateOutcome r = EncodeBlocksToTarget(blocks, options, {});
  const CompressedFile file = CompressedFile::FromBytes(r.File.File);
  ASSERT_EQ(file.Blocks.size(), 3u);
  ASSERT_TRUE(file.Blocks[0].Objects);
  const ObjectGeometry& objects = *file.Blocks[0].Objects;
  ASSERT_EQ(objects.Objects.size(), 3u);
  // A in every frame, B (static) one stored frame for frames 0-5, C in 3-8.
  EXPECT_EQ(objects.Objects[0].Frames.size(), 9u);
  EXPECT_FALSE(objects.Objects[0].Static);
  EXPECT_TRUE(objects.Objects[1].Static);
  EXPECT_EQ(objects.Objects[1].Frames, (std::vector<std::int64_t>{ 0, 1, 2, 3, 4, 5 }));
  EXPECT_EQ(objects.Objects[1].Geometry.NumberOfFrames(), 1);
  EXPECT_EQ(objects.Objects[2].Frames.front(), 3);
  double worst = 0.0;
  for (std::int64_t f = 0; f < 9; ++f)
  {
    const auto [b, local] = file.Locate(f);
    std::vector<double> xyz(static_cast<std::size_t>(3 * file.Blocks[b].Header.NumberOfPoints));
    file.Blocks[b].FramePoints(local, xyz.data());
    ASSERT_EQ(xyz.size(), originals[static_cast<std::size_t>(f)].size());
    for (std::size_t i = 0; i < xyz.size(); ++i)
    {
      worst = std::max(worst, std::abs(xyz[i] - originals[static_cast<std::size_t>(f)][i]));
    }
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_NEAR(r.Errors.MaxError, worst, 2.0 * worst + 1e-12);
  // An object map pointing at a missing object, with valid CRCs, is a format error.
  ContainerWriter rewritten;
  for (const Chunk& c : ParseContainer(r.File.File))
  {
    Bytes payload(c.Payload, c.Payload + c.Size);
    if (c.Type == chunk::ObjectMap && c.Offset == ParseContainer(r.File.File)[2].Offset)
    {
      payload[9] = 9; // the first component's object
    }
    rewritten.Add(c.Type.c_str(), payload);
  }
  ASSERT_EQ(ParseContainer(r.File.File)[2].Type, chunk::ObjectMap);
  EXPECT_THROW(CompressedFile::FromBytes(rewritten.Finish()), FormatError);

  // G-PCA: one object of the largest block's point count, zero-padded.
  options.Codec = Method::GlobalPCA;
  const RateOutcome g = EncodeBlocksToTarget(blocks, options, {});
  const CompressedFile global = CompressedFile::FromBytes(g.File.File);
  ASSERT_EQ(global.Blocks[1].Objects->Objects.size(), 1u);
  EXPECT_EQ(global.Blocks[1].Objects->Objects[0].Geometry.Header.NumberOfPoints, 20 + 9 + 16);
  EXPECT_EQ(global.Blocks[1].Objects->Objects[0].Frames.size(), 9u);
  double worstGlobal = 0.0;
  for (std::int64_t f = 0; f < 9; ++f)
  {
    const auto [b, local] = global.Locate(f);
    std::vector<double> xyz(static_cast<std::size_t>(3 * global.Blocks[b].Header.NumberOfPoints));
    global.Blocks[b].FramePoints(local, xyz.data());
    const std::vector<double>& original = originals[static_cast<std::size_t>(f)];
    for (std::size_t i = 0; i < xyz.size(); i += 3)
    {
      const double dx = xyz[i] - original[i], dy = xyz[i + 1] - original[i + 1], dz = xyz[i + 2] - original[i + 2];
      worstGlobal = std::max(worstGlobal, std::sqrt(dx * dx + dy * dy + dz * dz));
    }
  }
  // Padding puts C's points in other rows in each block: the baseline is
  // worse than M-OPCA, but every frame decodes in place.
  EXPECT_LT(worstGlobal, 0.1);
  EXPECT_GT(worstGlobal, worst);
  EXPECT_NEAR(g.Errors.MaxError, worstGlobal, 1e-9 + 1e-6 * worstGlobal);
}
