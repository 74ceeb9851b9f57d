// Block-isomorphic sequences: built frame by frame, encoded block by block,
// decoded with every block's connectivity, arrays and geometry.
#include "TestSupport.h"

#include "animgc/file/FileAppender.h"
#include "animgc/file/FileReader.h"
#include "animgc/file/FileWriter.h"
#include "animgc/format/Container.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/Errors.h"
#include "animgc/metrics/KGError.h"
#include "animgc/encoder/RateControl.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <unistd.h>

using namespace animgc;

namespace
{

struct Frame
{
  std::int64_t Points = 0;
  std::vector<double> Xyz;
  Topology Cells;
};

/// A nx x ny grid waving in z at time t; flip swaps the diagonal of every
/// square (same counts, other connectivity).
Frame Grid(int nx, int ny, double t, bool flip = false)
{
  Frame f;
  f.Cells = test::GridTriangles(nx, ny);
  if (flip)
  {
    auto& c = f.Cells.Lists[2].Connectivity;
    for (std::size_t k = 0; k + 5 < c.size(); k += 6)
    {
      const std::int64_t a = c[k], b = c[k + 1], d = c[k + 2], e = c[k + 5];
      c[k] = a; c[k + 1] = b; c[k + 2] = e;
      c[k + 3] = b; c[k + 4] = d; c[k + 5] = e;
    }
  }
  f.Points = nx * ny;
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      f.Xyz.insert(f.Xyz.end(), { double(i), double(j), std::sin(0.5 * i + t) * std::cos(0.3 * j - t) });
    }
  }
  return f;
}

Frame Empty()
{
  Frame f;
  f.Cells.Lists.resize(4);
  return f;
}

std::vector<std::pair<ArrayInfo, ArrayValues>> PointIds(std::int64_t n)
{
  ArrayInfo info;
  info.Name = "Id";
  info.Type = ScalarType::Int;
  ArrayValues v;
  v.Tuples = n;
  v.Values.resize(static_cast<std::size_t>(4 * n));
  for (std::int32_t i = 0; i < n; ++i)
  {
    std::memcpy(v.Values.data() + 4 * i, &i, 4);
  }
  return { { info, v } };
}

/// Frames 0-3 a 6x5 grid, 4 an empty frame, 5-7 a 4x4 grid, 8 the 4x4 grid
/// with its diagonals flipped (a block of one frame).
std::vector<Frame> Frames()
{
  std::vector<Frame> frames;
  for (int f = 0; f < 4; ++f)
  {
    frames.push_back(Grid(6, 5, 0.2 * f));
  }
  frames.push_back(Empty());
  for (int f = 5; f < 8; ++f)
  {
    frames.push_back(Grid(4, 4, 0.2 * f));
  }
  frames.push_back(Grid(4, 4, 1.6, true));
  return frames;
}

std::vector<Sequence> Build(const std::vector<Frame>& frames)
{
  BlockSequenceBuilder builder(static_cast<std::int64_t>(frames.size()));
  for (std::size_t f = 0; f < frames.size(); ++f)
  {
    Topology cells = frames[f].Cells;
    builder.AddFrame(0.5 * static_cast<double>(f), frames[f].Xyz.data(), frames[f].Points, ScalarType::Double,
      std::move(cells), PointIds(frames[f].Points));
  }
  return builder.Finish();
}

} // namespace

TEST(Blocks, BuilderCutsWhereThePointsOrTheConnectivityChange)
{
  const std::vector<Sequence> blocks = Build(Frames());
  ASSERT_EQ(blocks.size(), 4u);
  const std::vector<std::int64_t> frames{ 4, 1, 3, 1 }, points{ 30, 0, 16, 16 };
  for (std::size_t b = 0; b < 4; ++b)
  {
    EXPECT_EQ(blocks[b].NumberOfFrames(), frames[b]) << "block " << b;
    EXPECT_EQ(blocks[b].NumberOfPoints, points[b]) << "block " << b;
    EXPECT_EQ(blocks[b].Trajectories.cols(), 3 * frames[b]);
  }
  EXPECT_EQ(blocks[2].Times.front(), 2.5);
  EXPECT_FALSE(blocks[2].Cells == blocks[3].Cells);
}

TEST(Blocks, FramesOnTheSameCellsBuildTheSameBlocks)
{
  // A caller that found a frame's cells equal to CurrentCells() passes none.
  const std::vector<Frame> frames = Frames();
  BlockSequenceBuilder builder(static_cast<std::int64_t>(frames.size()));
  EXPECT_EQ(builder.CurrentCells(), nullptr);
  EXPECT_THROW(builder.AddFrameOnSameCells(0.0, frames[0].Xyz.data(), frames[0].Points, ScalarType::Double,
                 PointIds(frames[0].Points)),
    std::logic_error);
  int vouched = 0;
  for (std::size_t f = 0; f < frames.size(); ++f)
  {
    const double time = 0.5 * static_cast<double>(f);
    const Topology* current = builder.CurrentCells();
    if (current && *current == frames[f].Cells && builder.CurrentPoints() == frames[f].Points)
    {
      builder.AddFrameOnSameCells(time, frames[f].Xyz.data(), frames[f].Points, ScalarType::Double,
        PointIds(frames[f].Points));
      ++vouched;
      continue;
    }
    if (current && f == 8)
    {
      // Another number of points cannot continue the block.
      EXPECT_THROW(builder.AddFrameOnSameCells(time, frames[f].Xyz.data(), frames[f].Points - 1, ScalarType::Double,
                     PointIds(frames[f].Points - 1)),
        std::logic_error);
    }
    Topology cells = frames[f].Cells;
    builder.AddFrame(time, frames[f].Xyz.data(), frames[f].Points, ScalarType::Double, std::move(cells),
      PointIds(frames[f].Points));
  }
  EXPECT_EQ(vouched, 5); // frames 1-3 and 6-7
  const std::vector<Sequence> blocks = builder.Finish(), expected = Build(frames);
  ASSERT_EQ(blocks.size(), expected.size());
  for (std::size_t b = 0; b < blocks.size(); ++b)
  {
    EXPECT_EQ(blocks[b].Times, expected[b].Times) << "block " << b;
    EXPECT_TRUE(blocks[b].Cells == expected[b].Cells) << "block " << b;
    EXPECT_EQ(blocks[b].Trajectories, expected[b].Trajectories) << "block " << b;
    ASSERT_EQ(blocks[b].Arrays.size(), expected[b].Arrays.size());
    for (std::size_t a = 0; a < blocks[b].Arrays.size(); ++a)
    {
      EXPECT_TRUE(blocks[b].Arrays[a].Frames == expected[b].Arrays[a].Frames) << "block " << b;
    }
  }
}

TEST(Blocks, FilesRoundTripEveryBlockAndCombineTheErrors)
{
  const std::vector<Frame> frames = Frames();
  const std::vector<Sequence> blocks = Build(frames);
  for (Method method : { Method::PCA, Method::SCPCA })
  {
    EncoderOptions options;
    options.Codec = method;
    options.Clustered.Clusters = 2;
    options.Rate.EnergyThreshold = 99.99;
    const RateOutcome r = EncodeBlocksToTarget(blocks, options, {});
    const CompressedFile file = CompressedFile::FromBytes(r.File.File);
    ASSERT_EQ(file.Blocks.size(), 4u);
    EXPECT_EQ(file.NumberOfFrames(), 9);
    EXPECT_EQ(file.VertexFrames, 4 * 30 + 3 * 16 + 16);
    double squared = 0.0, spread = 0.0;
    for (std::int64_t f = 0; f < 9; ++f)
    {
      EXPECT_EQ(file.Times[static_cast<std::size_t>(f)], 0.5 * static_cast<double>(f));
      const auto [b, local] = file.Locate(f);
      const CompressedSequence& block = file.Blocks[b];
      EXPECT_EQ(block.Cells(), frames[static_cast<std::size_t>(f)].Cells) << "frame " << f;
      ASSERT_EQ(block.Header.NumberOfPoints, frames[static_cast<std::size_t>(f)].Points);
      ASSERT_EQ(block.Arrays.size(), 1u);
      EXPECT_EQ(block.ArrayAt(0, local).Values, PointIds(block.Header.NumberOfPoints).front().second.Values);
      std::vector<double> xyz(static_cast<std::size_t>(3 * block.Header.NumberOfPoints));
      if (!xyz.empty())
      {
        block.FramePoints(local, xyz.data());
      }
      // KG's denominator, from this frame's own centroid.
      const std::vector<double>& original = frames[static_cast<std::size_t>(f)].Xyz;
      double centroid[3] = { 0, 0, 0 };
      for (std::size_t i = 0; i < original.size(); ++i)
      {
        centroid[i % 3] += original[i] / static_cast<double>(original.size() / 3);
      }
      for (std::size_t i = 0; i < original.size(); ++i)
      {
        squared += (xyz[i] - original[i]) * (xyz[i] - original[i]);
        spread += (original[i] - centroid[i % 3]) * (original[i] - centroid[i % 3]);
      }
    }
    EXPECT_NEAR(r.Errors.KGError, 100.0 * std::sqrt(squared / spread), 1e-9 * r.Errors.KGError + 1e-12);
    EXPECT_LT(r.Errors.KGError, 2.0);
    EXPECT_THROW(CompressedSequence::FromBytes(r.File.File), FormatError);
  }
}

TEST(Blocks, TargetsHoldForTheWholeFile)
{
  const std::vector<Sequence> blocks = Build(Frames());
  EncoderOptions options;
  RateTarget kg;
  kg.KGError = 1.0;
  const RateOutcome a = EncodeBlocksToTarget(blocks, options, kg);
  EXPECT_LE(a.Errors.KGError, 1.0);
  EXPECT_TRUE(a.Met) << a.Note;
  RateTarget bound;
  bound.MaxVertexError = 1e-3;
  const RateOutcome b = EncodeBlocksToTarget(blocks, options, bound);
  EXPECT_LE(b.Errors.MaxError, 1e-3);
}

TEST(Blocks, SingleBlockFilesAreUnchanged)
{
  std::vector<Frame> moving;
  for (int f = 0; f < 4; ++f)
  {
    moving.push_back(Grid(5, 5, 0.1 * f));
  }
  const std::vector<Sequence> blocks = Build(moving);
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_EQ(EncodeBlocksToTarget(blocks, {}, {}).File.File, EncodeToTarget(blocks[0], {}, {}).File.File);
}

TEST(Windows, FramesPerWindowOrTheBudgetSetTheWindow)
{
  WindowSettings explicitly;
  explicitly.FramesPerWindow = 5;
  EXPECT_EQ(WindowFrames(explicitly, 4096, 12), 5);
  EXPECT_EQ(WindowFrames(explicitly, 4096, 3), 3);
  WindowSettings budget;
  budget.MemoryBudget = 1.0; // MiB: 1048576 / (7 x 4096) = 36.57 frames
  EXPECT_EQ(WindowBytesPerFrameBytes, 7.0);
  EXPECT_EQ(WindowFrames(budget, 4096, 100), 36);
  EXPECT_EQ(WindowFrames(budget, 4096, 36), 36);
  EXPECT_EQ(WindowFrames(budget, 4096, 20), 20);
  EXPECT_EQ(WindowFrames(budget, 1 << 30, 20), 1); // one frame over the budget still makes a window
  WindowSettings machine; // half the machine's memory holds a small sequence whole
  EXPECT_EQ(WindowFrames(machine, 4096, 1000), 1000);
}

namespace
{
/// A 6 x 5 grid waving over frames frames, built with windows of w frames;
/// the frames after the first are added on the same cells when sameCells.
std::vector<Sequence> BuildWindowed(int frames, std::int64_t w, bool sameCells, bool* streamed = nullptr)
{
  std::vector<Sequence> sunk;
  WindowSettings windows;
  windows.FramesPerWindow = w;
  BlockSequenceBuilder builder(frames, true, windows, [&](Sequence& b) { sunk.push_back(std::move(b)); });
  for (int f = 0; f < frames; ++f)
  {
    Frame g = Grid(6, 5, 0.2 * f);
    if (sameCells && f > 0)
    {
      builder.AddFrameOnSameCells(0.5 * f, g.Xyz.data(), g.Points, ScalarType::Double, PointIds(g.Points));
    }
    else
    {
      builder.AddFrame(0.5 * f, g.Xyz.data(), g.Points, ScalarType::Double, std::move(g.Cells), PointIds(g.Points));
    }
  }
  if (streamed)
  {
    *streamed = builder.Streaming();
  }
  std::vector<Sequence> kept = builder.Finish();
  if (!sunk.empty())
  {
    EXPECT_TRUE(kept.empty());
    return sunk;
  }
  return kept;
}
}

TEST(Windows, BuilderCutsWindowsAndStreamsThem)
{
  std::vector<Frame> whole;
  for (int f = 0; f < 10; ++f)
  {
    whole.push_back(Grid(6, 5, 0.2 * f));
  }
  const Sequence one = Build(whole).front();
  for (bool sameCells : { false, true })
  {
    bool streamed = false;
    const std::vector<Sequence> windows = BuildWindowed(10, 4, sameCells, &streamed);
    EXPECT_TRUE(streamed);
    ASSERT_EQ(windows.size(), 3u);
    const std::vector<std::int64_t> lengths{ 4, 4, 2 };
    std::int64_t first = 0;
    for (std::size_t w = 0; w < 3; ++w)
    {
      const Sequence& s = windows[w];
      ASSERT_EQ(s.NumberOfFrames(), lengths[w]);
      EXPECT_TRUE(s.Cells == one.Cells);
      for (std::int64_t f = 0; f < s.NumberOfFrames(); ++f)
      {
        EXPECT_EQ(s.Times[f], one.Times[first + f]);
        for (int k = 0; k < 3; ++k)
        {
          for (std::int64_t i = 0; i < s.NumberOfPoints; ++i)
          {
            EXPECT_EQ(s.Trajectories(i, 3 * f + k), one.Trajectories(i, 3 * (first + f) + k));
          }
        }
      }
      ASSERT_EQ(s.Arrays.size(), 1u);
      EXPECT_TRUE(s.Arrays[0].Frames.front() == one.Arrays[0].Frames.front());
      first += lengths[w];
    }
    // A window as long as the sequence: no streaming, today's one block.
    const std::vector<Sequence> single = BuildWindowed(10, 10, sameCells, &streamed);
    EXPECT_FALSE(streamed);
    ASSERT_EQ(single.size(), 1u);
    EXPECT_EQ(single.front().Trajectories, one.Trajectories);
  }
}

TEST(Windows, WindowsAlsoCutWherePointsOrConnectivityChange)
{
  const std::vector<Frame> frames = Frames();
  // Announced, and open-ended as in situ: the same windows.
  for (const std::int64_t announced : { static_cast<std::int64_t>(frames.size()), BlockSequenceBuilder::OpenEnded })
  {
    std::vector<Sequence> sunk;
    WindowSettings windows;
    windows.FramesPerWindow = 2;
    BlockSequenceBuilder builder(announced, true, windows, [&](Sequence& b) { sunk.push_back(std::move(b)); });
    for (std::size_t f = 0; f < frames.size(); ++f)
    {
      Topology cells = frames[f].Cells;
      builder.AddFrame(0.5 * static_cast<double>(f), frames[f].Xyz.data(), frames[f].Points, ScalarType::Double,
        std::move(cells), PointIds(frames[f].Points));
    }
    EXPECT_TRUE(builder.Finish().empty());
    std::vector<std::int64_t> lengths;
    std::vector<bool> continues;
    for (const Sequence& s : sunk)
    {
      lengths.push_back(s.NumberOfFrames());
      continues.push_back(s.ContinuesPreviousCells);
    }
    EXPECT_EQ(lengths, (std::vector<std::int64_t>{ 2, 2, 1, 2, 1, 1 })) << announced;
    // Only a window cut from the same mesh continues the previous cells.
    EXPECT_EQ(continues, (std::vector<bool>{ false, true, false, false, true, false })) << announced;
  }
}

TEST(Windows, TargetsHoldForTheWholeWindowedFile)
{
  constexpr int frames = 20;
  const std::vector<Sequence> windows = BuildWindowed(frames, 6, true);
  ASSERT_EQ(windows.size(), 4u);
  std::vector<Frame> originals;
  for (int f = 0; f < frames; ++f)
  {
    originals.push_back(Grid(6, 5, 0.2 * f));
  }
  for (Method method : { Method::PCA, Method::SCPCA })
  {
    EncoderOptions options;
    options.Codec = method;
    options.Clustered.Clusters = 2;
    RateTarget kg;
    kg.KGError = 1.0;
    kg.MaxVertexError = 0.02;
    BlockStreamEncoder stream(options, kg);
    for (const Sequence& w : windows)
    {
      stream.Add(w);
    }
    const RateOutcome r = stream.Finish();
    const CompressedFile file = CompressedFile::FromBytes(r.File.File);
    ASSERT_EQ(file.Blocks.size(), 4u);
    ASSERT_EQ(file.NumberOfFrames(), frames);
    // The whole file's KG error and largest error, from the decoded frames.
    double squared = 0.0, spread = 0.0, largest = 0.0;
    for (std::int64_t f = 0; f < frames; ++f)
    {
      EXPECT_EQ(file.Times[static_cast<std::size_t>(f)], 0.5 * static_cast<double>(f));
      const auto [b, local] = file.Locate(f);
      const std::vector<double>& original = originals[static_cast<std::size_t>(f)].Xyz;
      std::vector<double> xyz(original.size());
      file.Blocks[b].FramePoints(local, xyz.data());
      double centroid[3] = { 0, 0, 0 };
      for (std::size_t i = 0; i < original.size(); ++i)
      {
        centroid[i % 3] += original[i] / static_cast<double>(original.size() / 3);
      }
      for (std::size_t i = 0; i < original.size(); i += 3)
      {
        double d = 0.0;
        for (std::size_t k = 0; k < 3; ++k)
        {
          d += (xyz[i + k] - original[i + k]) * (xyz[i + k] - original[i + k]);
          spread += (original[i + k] - centroid[k]) * (original[i + k] - centroid[k]);
        }
        squared += d;
        largest = std::max(largest, std::sqrt(d));
      }
    }
    const double wholeKG = 100.0 * std::sqrt(squared / spread);
    EXPECT_LE(wholeKG, 1.0) << MethodName(method);
    EXPECT_LE(largest, 0.02) << MethodName(method);
    EXPECT_NEAR(r.Errors.KGError, wholeKG, 1e-9 * wholeKG + 1e-12) << MethodName(method);
    EXPECT_TRUE(r.Met) << r.Note;
  }
  EncoderOptions together;
  together.Codec = Method::MOPCA;
  EXPECT_THROW(BlockStreamEncoder(together, {}), InputError);
}

TEST(Windows, WindowsOfOneMeshReferToTheFirstWindowsCells)
{
  const std::vector<Sequence> windows = BuildWindowed(10, 4, true);
  ASSERT_EQ(windows.size(), 3u);
  EXPECT_FALSE(windows[0].ContinuesPreviousCells);
  EXPECT_TRUE(windows[1].ContinuesPreviousCells && windows[2].ContinuesPreviousCells);
  BlockStreamEncoder stream({}, {});
  std::vector<Bytes> own; // each window's file, TOPO included
  EncoderOptions later;   // the later windows code with the first one's prediction
  later.SmallerPrediction = false;
  for (const Sequence& w : windows)
  {
    const RateOutcome alone = EncodeToTarget(w, own.empty() ? EncoderOptions{} : later, {});
    own.push_back(alone.File.File);
    if (own.size() == 1)
    {
      later.Prediction = alone.Prediction;
    }
    stream.Add(w);
  }
  const Bytes joined = stream.Finish().File.File;
  const CompressedFile file = CompressedFile::FromBytes(joined);
  ASSERT_EQ(file.Blocks.size(), 3u);
  std::size_t topologies = 0, references = 0;
  for (const ChunkSummary& c : file.Chunks)
  {
    topologies += c.Type == "TOPO";
    references += c.Type == "TPRV";
  }
  EXPECT_EQ(topologies, 1u);
  EXPECT_EQ(references, 2u);
  for (const CompressedSequence& b : file.Blocks)
  {
    EXPECT_TRUE(b.Cells() == windows[0].Cells);
  }
  // The same file as the windows' own files joined, less two TOPO payloads.
  std::uint64_t topologyBytes = 0;
  for (const ChunkSummary& c : CompressedFile::FromBytes(own[1]).Chunks)
  {
    topologyBytes += c.Type == "TOPO" ? c.Size : 0;
  }
  EXPECT_GT(topologyBytes, 0u);
  EXPECT_EQ(joined.size(), JoinBlockFiles(own).size() - 2 * topologyBytes);
  // Byte for byte (the stream encoder stores the first window's cells'
  // payload for the others instead of coding them again).
  EXPECT_EQ(joined, JoinBlockFiles({ own[0], WithPreviousCells(own[1]), WithPreviousCells(own[2]) }));
  EncoderOptions given = later;
  given.CodedCells = std::make_shared<const Bytes>(TopologyPayload(own[0]));
  EXPECT_EQ(EncodeToTarget(windows[1], given, {}).File.File, own[1]);
  // A TPRV needs a block of as many points and cells before it.
  EXPECT_THROW(CompressedSequence::FromBytes(WithPreviousCells(own[1])), FormatError);
  const CompressedSequence first = CompressedSequence::FromBytes(own[0]);
  EXPECT_TRUE(CompressedSequence::FromBytes(WithPreviousCells(own[1]), &first).Cells() == windows[0].Cells);
  std::vector<Frame> other;
  for (int f = 0; f < 3; ++f)
  {
    other.push_back(Grid(4, 4, 0.1 * f));
  }
  const CompressedSequence smaller = CompressedSequence::FromBytes(EncodeToTarget(Build(other).front(), {}, {}).File.File);
  EXPECT_THROW(CompressedSequence::FromBytes(WithPreviousCells(own[1]), &smaller), FormatError);
}

TEST(Windows, AnOpenEndedBuilderSinksEachWindowWhenItFills)
{
  WindowSettings windows;
  windows.FramesPerWindow = 4;
  std::vector<Sequence> sunk;
  BlockSequenceBuilder builder(BlockSequenceBuilder::OpenEnded, true, windows, [&](Sequence& b) { sunk.push_back(std::move(b)); });
  EXPECT_THROW(BlockSequenceBuilder(BlockSequenceBuilder::OpenEnded), std::logic_error);
  for (int f = 0; f < 10; ++f)
  {
    Frame g = Grid(6, 5, 0.2 * f);
    if (f > 0 && f % 3 == 0)
    {
      builder.AddFrame(0.5 * f, g.Xyz.data(), g.Points, ScalarType::Double, std::move(g.Cells), PointIds(g.Points));
    }
    else if (f > 0)
    {
      builder.AddFrameOnSameCells(0.5 * f, g.Xyz.data(), g.Points, ScalarType::Double, PointIds(g.Points));
    }
    else
    {
      builder.AddFrame(0.5 * f, g.Xyz.data(), g.Points, ScalarType::Double, std::move(g.Cells), PointIds(g.Points));
    }
    // A window reaches the sink with its last frame, not with the next one's.
    EXPECT_EQ(sunk.size(), static_cast<std::size_t>((f + 1) / 4)) << f;
  }
  EXPECT_TRUE(builder.Streaming());
  EXPECT_TRUE(builder.Finish().empty());
  const std::vector<Sequence> expected = BuildWindowed(10, 4, true);
  ASSERT_EQ(sunk.size(), expected.size());
  for (std::size_t w = 0; w < sunk.size(); ++w)
  {
    EXPECT_EQ(sunk[w].Times, expected[w].Times);
    EXPECT_EQ(sunk[w].Trajectories, expected[w].Trajectories);
    EXPECT_TRUE(sunk[w].Cells == expected[w].Cells);
    EXPECT_EQ(sunk[w].ContinuesPreviousCells, w > 0);
  }
  BlockSequenceBuilder none(BlockSequenceBuilder::OpenEnded, true, windows, [](Sequence&) {});
  EXPECT_THROW(none.Finish(), InputError);
}

TEST(Windows, AnAppendedFileIsCompleteAfterEachWindowAndACutKeepsTheWindowsBefore)
{
  const std::vector<Sequence> windows = BuildWindowed(10, 4, true);
  ASSERT_EQ(windows.size(), 3u);
  const auto dir = std::filesystem::temp_directory_path() / ("animgc-append-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "insitu.agc").string();
  BlockStreamEncoder stream({}, {});
  BlockFileAppender appender(path);
  std::vector<std::uint64_t> sizes;
  Bytes last;
  for (std::size_t w = 0; w < windows.size(); ++w)
  {
    stream.Add(windows[w]);
    last = stream.LastBlockFile();
    appender.Append(last);
    const Bytes onDisk = ReadWholeFile(path);
    ASSERT_EQ(onDisk.size(), appender.FileBytes());
    sizes.push_back(onDisk.size());
    const CompressedFile file = CompressedFile::FromBytes(onDisk);
    EXPECT_TRUE(file.Truncation.empty());
    EXPECT_EQ(file.Blocks.size(), w + 1);
    EXPECT_EQ(file.Times.back(), windows[w].Times.back());
  }
  const Bytes whole = ReadWholeFile(path);
  EXPECT_EQ(whole, stream.Finish().File.File); // what BlockStreamEncoder joins, byte for byte
  // A writer stopped while appending the last window: the file, cut anywhere
  // in that window's bytes (its header's type written over the old end
  // chunk, at least), reads the two windows before it and says so.
  for (std::uint64_t cut = sizes[1] - ChunkOverhead + 4; cut < whole.size(); cut += 7)
  {
    const CompressedFile file = CompressedFile::FromBytes(Bytes(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(cut)));
    ASSERT_EQ(file.Blocks.size(), 2u) << cut;
    EXPECT_EQ(file.NumberOfFrames(), 8);
    EXPECT_NE(file.Truncation.find("inside block 3"), std::string::npos) << file.Truncation;
  }
  // A cut in the first window leaves nothing to read.
  for (std::uint64_t cut = FilePreambleSize; cut < sizes[0] - ChunkOverhead + 4; cut += 11)
  {
    EXPECT_THROW(CompressedFile::FromBytes(Bytes(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(cut))), FormatError) << cut;
  }
  // A file changed by someone else is not appended to.
  WriteFileAtomically(path, Bytes(whole.begin(), whole.end() - 1));
  EXPECT_THROW(appender.Append(last), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(Windows, OpeningDecodesTheFirstBlockAndTheOthersWhenAsked)
{
  const std::vector<Sequence> windows = BuildWindowed(10, 4, true);
  for (Method method : { Method::PCA, Method::SCPCA, Method::SVD })
  {
    EncoderOptions options;
    options.Codec = method;
    options.Clustered.Clusters = 2;
    BlockStreamEncoder stream(options, {});
    for (const Sequence& w : windows)
    {
      stream.Add(w);
    }
    const auto bytes = std::make_shared<const Bytes>(stream.Finish().File.File);
    const CompressedFile eager = CompressedFile::FromBytes(*bytes);
    CompressedFile lazy = CompressedFile::Open(bytes);
    ASSERT_EQ(lazy.Blocks.size(), 3u);
    EXPECT_EQ(lazy.GeometryBytes, eager.GeometryBytes) << MethodName(method);
    EXPECT_EQ(lazy.Times, eager.Times);
    const bool defers = method != Method::SVD; // SVD's layers are read whole
    EXPECT_FALSE(lazy.Blocks[0].GeometryDeferred());
    for (std::size_t b = 0; b < 3; ++b)
    {
      EXPECT_EQ(lazy.Blocks[b].GeometryDeferred(), defers && b > 0) << MethodName(method) << " " << b;
      std::vector<double> xyz(static_cast<std::size_t>(3 * lazy.Blocks[b].Header.NumberOfPoints));
      if (lazy.Blocks[b].GeometryDeferred())
      {
        EXPECT_THROW(lazy.Blocks[b].FramePoints(0, xyz.data()), std::logic_error);
      }
      lazy.DecodeBlock(b);
      EXPECT_FALSE(lazy.Blocks[b].GeometryDeferred());
      EXPECT_EQ(lazy.Blocks[b].Trajectories(), eager.Blocks[b].Trajectories()) << MethodName(method) << " " << b;
    }
  }
  // A geometry chunk corrupt under a valid CRC in the last block: the file
  // opens, the block's decode names the chunk.
  BlockStreamEncoder stream({}, {});
  for (const Sequence& w : windows)
  {
    stream.Add(w);
  }
  const Bytes good = stream.Finish().File.File;
  const std::vector<Chunk> chunks = ParseContainer(good);
  std::size_t last = 0;
  for (std::size_t i = 0; i < chunks.size(); ++i)
  {
    last = chunks[i].Type == "GPCA" ? i : last;
  }
  ContainerWriter corrupt;
  for (std::size_t i = 0; i < chunks.size(); ++i)
  {
    corrupt.Add(chunks[i].Type.c_str(), Bytes(chunks[i].Payload, chunks[i].Payload + (i == last ? chunks[i].Size / 2 : chunks[i].Size)));
  }
  CompressedFile opened = CompressedFile::Open(std::make_shared<const Bytes>(corrupt.Finish()));
  opened.DecodeBlock(1);
  try
  {
    opened.DecodeBlock(2);
    ADD_FAILURE() << "a corrupt deferred block decoded";
  }
  catch (const FormatError& e)
  {
    EXPECT_NE(std::string(e.what()).find("GPCA"), std::string::npos) << e.what();
  }
}

TEST(Windows, BlocksOfTheSameCellsShareOnePredictionMesh)
{
  // Windows of 4 frames: frames 0-3 on one triangulation, 4-11 on its
  // flipped diagonals (a block with its own cells, then one that refers to
  // them, TPRV). Decoded whole, out of order or each block alone, every
  // block decodes alike: each finds the prediction mesh of its own cells.
  WindowSettings windows;
  windows.FramesPerWindow = 4;
  EncoderOptions options;
  options.Codec = Method::PCA;
  BlockStreamEncoder stream(options, {});
  BlockSequenceBuilder builder(12, true, windows, [&](Sequence& b) { stream.Add(b); });
  for (int f = 0; f < 12; ++f)
  {
    Frame g = Grid(6, 5, 0.2 * f, f >= 4);
    builder.AddFrame(0.5 * f, g.Xyz.data(), g.Points, ScalarType::Double, std::move(g.Cells), PointIds(g.Points));
  }
  ASSERT_TRUE(builder.Finish().empty());
  const auto bytes = std::make_shared<const Bytes>(stream.Finish().File.File);
  CompressedFile alone = CompressedFile::Open(bytes);
  ASSERT_EQ(alone.Blocks.size(), 3u);
  ASSERT_FALSE(alone.Blocks[1].CellsOfPreviousBlock);
  ASSERT_TRUE(alone.Blocks[2].CellsOfPreviousBlock);
  EXPECT_EQ(alone.KeptMesh.Mesh, nullptr); // no block after the first has its cells
  for (std::size_t b : { 1u, 2u })
  {
    alone.KeptMesh = {};
    alone.DecodeBlock(b);
  }
  const CompressedFile whole = CompressedFile::FromBytes(*bytes);
  CompressedFile lazy = CompressedFile::Open(bytes);
  lazy.DecodeBlock(2);
  ASSERT_NE(lazy.KeptMesh.Mesh, nullptr); // block 1, still to decode, has the same cells
  EXPECT_EQ(lazy.KeptMesh.Cells, lazy.Blocks[1].SharedCells);
  lazy.DecodeBlock(1);
  EXPECT_EQ(lazy.KeptMesh.Mesh, nullptr);
  for (std::size_t b = 0; b < 3; ++b)
  {
    EXPECT_EQ(whole.Blocks[b].Trajectories(), alone.Blocks[b].Trajectories()) << b;
    EXPECT_EQ(lazy.Blocks[b].Trajectories(), alone.Blocks[b].Trajectories()) << b;
  }
  // The mesh kept is the one used: block 0's cells' mesh for block 1's does not decode it.
  CompressedFile misled = CompressedFile::Open(bytes);
  misled.KeptMesh = { misled.Blocks[1].SharedCells,
    std::make_shared<const PredictionMesh>(misled.Blocks[0].Cells(), 30) };
  bool same = false;
  try
  {
    misled.DecodeBlock(1);
    same = misled.Blocks[1].Trajectories() == alone.Blocks[1].Trajectories();
  }
  catch (const FormatError&)
  {
  }
  EXPECT_FALSE(same);
}

namespace
{
/// Windows of w frames of a grid of three bands of 4 columns, each with
/// its own motion; the bands trade amplitudes from window to window, so
/// that subtractive clustering of a later window alone numbers them otherwise.
constexpr int BandColumns = 12, BandRows = 6;
int BandOf(int column) { return column / 4; }
std::vector<Sequence> BandWindows(int frames, int w)
{
  std::vector<Sequence> windows;
  WindowSettings settings;
  settings.FramesPerWindow = w;
  BlockSequenceBuilder builder(frames, true, settings, [&](Sequence& b) { windows.push_back(std::move(b)); });
  for (int f = 0; f < frames; ++f)
  {
    Frame g = Grid(BandColumns, BandRows, 0.0);
    const double amplitudes[3][3] = { { 3.0, 1.0, 0.3 }, { 0.3, 3.0, 1.0 }, { 1.0, 0.3, 3.0 } };
    for (int j = 0; j < BandRows; ++j)
    {
      for (int i = 0; i < BandColumns; ++i)
      {
        const int b = BandOf(i);
        g.Xyz[static_cast<std::size_t>(3 * (j * BandColumns + i) + 2)] =
          amplitudes[(f / w) % 3][b] * std::sin(0.7 * f + 2.0 * b) + 0.01 * j;
      }
    }
    if (f > 0)
    {
      builder.AddFrameOnSameCells(f, g.Xyz.data(), g.Points, ScalarType::Double, {});
    }
    else
    {
      builder.AddFrame(f, g.Xyz.data(), g.Points, ScalarType::Double, std::move(g.Cells), {});
    }
  }
  EXPECT_TRUE(builder.Finish().empty());
  return windows;
}
} // namespace

TEST(Windows, AnSCpcaWindowOfTheSameMeshStartsFromThePreviousWindowsClusters)
{
  const int nx = BandColumns, ny = BandRows;
  const auto band = BandOf;
  const std::vector<Sequence> windows = BandWindows(12, 6);
  ASSERT_EQ(windows.size(), 2u);
  EncoderOptions options;
  options.Codec = Method::SCPCA;
  options.Clustered.Clusters = 3;
  BlockStreamEncoder stream(options, {});
  stream.Add(windows[0]);
  stream.Add(windows[1]);
  const CompressedFile file = CompressedFile::FromBytes(stream.Finish().File.File);
  const std::vector<int> alone =
    CompressedSequence::FromBytes(EncodeToTarget(windows[1], options, {}).File.File).Geometry.Labels;
  // Each band's label, or -1 when a band's points are split.
  const auto numbering = [&](const std::vector<int>& labels)
  {
    std::vector<int> of(3, -2);
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i)
      {
        int& b = of[static_cast<std::size_t>(band(i))];
        const int label = labels[static_cast<std::size_t>(j * nx + i)];
        b = b == -2 || b == label ? label : -1;
      }
    }
    return of;
  };
  const std::vector<int> first = numbering(file.Blocks[0].Geometry.Labels);
  ASSERT_EQ(std::set<int>(first.begin(), first.end()), (std::set<int>{ 0, 1, 2 })) << "a cluster per band";
  const std::vector<int> own = numbering(alone);
  ASSERT_EQ(std::set<int>(own.begin(), own.end()), (std::set<int>{ 0, 1, 2 }));
  ASSERT_NE(own, first) << "the case does not tell a seeded clustering from a fresh one";
  EXPECT_EQ(numbering(file.Blocks[1].Geometry.Labels), first);
}

namespace
{
/// The file with the cluster labels that the given blocks' CPCA take from
/// the block before coded in them again (as before 1.10).
Bytes WithClusterLabelsCoded(const Bytes& file, const std::set<std::size_t>& blocks)
{
  ContainerWriter container;
  Bytes coded; // the last label stream coded: its u64 size and bytes
  std::size_t block = 0;
  for (const Chunk& c : ParseContainer(file))
  {
    block += c.Type == "BLCK";
    if (c.Type == "AEND")
    {
      continue;
    }
    Bytes payload(c.Payload, c.Payload + c.Size);
    if (c.Type == "CPCA")
    {
      std::uint64_t size = 0;
      std::memcpy(&size, payload.data() + 3, 8);
      if (size > 0)
      {
        coded.assign(payload.begin() + 3, payload.begin() + 11 + static_cast<std::ptrdiff_t>(size));
      }
      else if (blocks.count(block) > 0)
      {
        Bytes whole(payload.begin(), payload.begin() + 3);
        whole.insert(whole.end(), coded.begin(), coded.end());
        whole.insert(whole.end(), payload.begin() + 11, payload.end());
        payload = std::move(whole);
      }
    }
    container.Add(c.Type.c_str(), payload);
  }
  return container.Finish();
}
} // namespace

TEST(Windows, AWindowOfThePreviousWindowsClustersTakesItsLabels)
{
  const std::vector<Sequence> windows = BandWindows(18, 6);
  ASSERT_EQ(windows.size(), 3u);
  EncoderOptions options;
  options.Codec = Method::SCPCA;
  options.Clustered.Clusters = 3;
  BlockStreamEncoder stream(options, {});
  for (const Sequence& w : windows)
  {
    stream.Add(w);
  }
  const RateOutcome outcome = stream.Finish();
  const Bytes& file = outcome.File.File;
  const CompressedFile eager = CompressedFile::FromBytes(file);
  ASSERT_EQ(eager.Blocks.size(), 3u);
  ASSERT_EQ(eager.Blocks[1].Geometry.Labels, eager.Blocks[0].Geometry.Labels) << "the case keeps the clusters";
  ASSERT_EQ(eager.Blocks[2].Geometry.Labels, eager.Blocks[0].Geometry.Labels);
  std::vector<bool> takes;
  for (const Chunk& c : ParseContainer(file))
  {
    if (c.Type == "CPCA")
    {
      takes.push_back(TakesPreviousClusterLabels(c.Reader()));
    }
  }
  EXPECT_EQ(takes, (std::vector<bool>{ false, true, true }));
  // The reference: the labels coded in every block, read as before 1.10.
  const Bytes coded = WithClusterLabelsCoded(file, { 1, 2 });
  const CompressedFile reference = CompressedFile::FromBytes(coded);
  std::uint64_t labelBytes = 0;
  std::memcpy(&labelBytes, ChunkPayload(JoinBlockFiles({ file }), "CPCA").data() + 3, 8);
  EXPECT_EQ(coded.size(), file.size() + 2 * labelBytes);
  EXPECT_EQ(outcome.File.GeometryBytes, eager.GeometryBytes) << "the outcome counts the bytes left out";
  for (std::size_t b = 0; b < 3; ++b)
  {
    EXPECT_EQ(eager.Blocks[b].Trajectories(), reference.Blocks[b].Trajectories()) << b;
  }
  // Opened, a seek to the last window first: its labels from the first block.
  const auto bytes = std::make_shared<const Bytes>(file);
  CompressedFile lazy = CompressedFile::Open(bytes);
  EXPECT_EQ(lazy.Blocks[2].LabelsBlock, 0);
  lazy.DecodeBlock(2);
  lazy.DecodeBlock(1);
  for (std::size_t b = 0; b < 3; ++b)
  {
    EXPECT_EQ(lazy.Blocks[b].Trajectories(), reference.Blocks[b].Trajectories()) << b;
  }
  // Block 1 coding its labels again: block 2 takes block 1's, decoded alone while block 1 waits.
  CompressedFile second = CompressedFile::Open(std::make_shared<const Bytes>(WithClusterLabelsCoded(file, { 1 })));
  EXPECT_EQ(second.Blocks[2].LabelsBlock, 1);
  second.DecodeBlock(2);
  EXPECT_TRUE(second.Blocks[1].GeometryDeferred());
  EXPECT_EQ(second.Blocks[2].Trajectories(), reference.Blocks[2].Trajectories());
  // A first block cannot take labels; a block of other points before cannot give them.
  const Bytes later = JoinBlockFiles({ file }); // the whole file, for its chunks
  ContainerWriter alone;
  std::size_t block = 0;
  for (const Chunk& c : ParseContainer(later))
  {
    block += c.Type == "BLCK";
    if (block == 1 && c.Type != "AEND")
    {
      alone.Add(c.Type == "BLCK" ? "HEAD" : c.Type == "TPRV" ? "TOPO" : c.Type.c_str(),
        c.Type == "TPRV" ? ChunkPayload(file, "TOPO") : Bytes(c.Payload, c.Payload + c.Size));
    }
  }
  const Bytes firstTakes = alone.Finish();
  EXPECT_THROW(CompressedFile::FromBytes(firstTakes), FormatError);
  EXPECT_THROW(CompressedFile::Open(std::make_shared<const Bytes>(firstTakes)), FormatError);
  std::vector<Frame> other;
  for (int f = 0; f < 3; ++f)
  {
    other.push_back(Grid(4, 4, 0.1 * f));
  }
  EncoderOptions small = options;
  const CompressedSequence smaller = CompressedSequence::FromBytes(EncodeToTarget(Build(other).front(), small, {}).File.File);
  EXPECT_THROW(CompressedSequence::FromBytes(firstTakes, &smaller), FormatError);
  EXPECT_NO_THROW(CompressedSequence::FromBytes(firstTakes, &eager.Blocks[0]));
}
