#include "TestSupport.h"

#include "animgc/format/Container.h"
#include "animgc/Figures.h"
#include "animgc/file/FileReader.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/Errors.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <random>

using namespace animgc;

namespace
{
ArrayValues Numeric(ScalarType type, std::int64_t tuples, int components, unsigned seed)
{
  ArrayValues v;
  v.Tuples = tuples;
  v.Values.resize(static_cast<std::size_t>(tuples * components * ScalarSize(type)));
  std::mt19937 rng(seed);
  for (auto& byte : v.Values)
  {
    byte = static_cast<std::uint8_t>(rng());
  }
  return v;
}

/// A grid sequence with arrays of every element type, some constant, some not.
Sequence RichSequence(DatasetKind kind, int frames)
{
  const int nx = 6, ny = 5;
  SequenceBuilder builder(frames);
  const Eigen::MatrixXd b = test::WavingSheet(nx, ny, frames);
  for (int f = 0; f < frames; ++f)
  {
    Topology t;
    if (kind == DatasetKind::PolyData)
    {
      t = test::GridTriangles(nx, ny);
      t.Lists[0].Connectivity = { 0, 7 }; // two vertex cells
      t.Lists[0].Offsets = { 0, 1, 2 };
      t.Lists[1].Connectivity = { 0, 1, 2, 3 }; // one polyline
      t.Lists[1].Offsets = { 0, 4 };
    }
    else
    {
      t.Kind = DatasetKind::UnstructuredGrid;
      t.Lists.resize(1);
      // A tetrahedron, a hexahedron, a triangle and a line.
      t.Lists[0].Connectivity = { 0, 1, 6, 7, 0, 1, 7, 6, 12, 13, 19, 18, 2, 3, 8, 4, 5 };
      t.Lists[0].Offsets = { 0, 4, 12, 15, 17 };
      t.CellTypes = { 10, 12, 5, 3 };
    }
    const std::int64_t cells = t.NumberOfCells();
    std::vector<std::pair<ArrayInfo, ArrayValues>> arrays;
    const ScalarType types[] = { ScalarType::Char, ScalarType::SignedChar, ScalarType::UnsignedChar,
      ScalarType::Short, ScalarType::UnsignedShort, ScalarType::Int, ScalarType::UnsignedInt, ScalarType::Long,
      ScalarType::UnsignedLong, ScalarType::LongLong, ScalarType::UnsignedLongLong, ScalarType::Float,
      ScalarType::Double, ScalarType::IdType };
    int n = 0;
    for (ScalarType type : types)
    {
      ArrayInfo info;
      info.Name = "point_" + std::to_string(n);
      info.Type = type;
      info.Components = 1 + n % 3;
      // Odd arrays change per frame.
      arrays.emplace_back(info, Numeric(type, nx * ny, info.Components, n % 2 ? 100 * f + n : n));
      info.Name = "cell_" + std::to_string(n);
      info.Where = Association::Cell;
      arrays.emplace_back(info, Numeric(type, cells, info.Components, n));
      ++n;
    }
    ArrayInfo vec{ "Velocity", Association::Point, ScalarType::Float, 3, { "U", "V", "W" }, 1 };
    arrays.emplace_back(vec, Numeric(ScalarType::Float, nx * ny, 3, 5000 + f));
    ArrayInfo label{ "Label", Association::Field, ScalarType::String, 1, {} };
    ArrayValues labelValues;
    labelValues.Tuples = 2;
    labelValues.Strings = { "frame", std::to_string(f) };
    arrays.emplace_back(label, labelValues);

    std::vector<double> xyz(3 * nx * ny);
    for (int i = 0; i < nx * ny; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        xyz[3 * i + k] = b(i, 3 * f + k);
      }
    }
    builder.AddFrame(0.5 * f + 0.25, xyz.data(), nx * ny, ScalarType::Double, std::move(t), std::move(arrays));
  }
  return builder.Finish();
}

void ExpectSameSideData(const Sequence& s, const CompressedSequence& d)
{
  EXPECT_EQ(d.Header.Times, s.Times);
  EXPECT_EQ(d.Header.NumberOfPoints, s.NumberOfPoints);
  EXPECT_EQ(d.Header.PointType, s.PointType);
  EXPECT_TRUE(d.Cells() == s.Cells);
  ASSERT_EQ(d.Arrays.size(), s.Arrays.size());
  for (std::size_t a = 0; a < s.Arrays.size(); ++a)
  {
    EXPECT_TRUE(d.Arrays[a].Info.SameLayout(s.Arrays[a].Info)) << s.Arrays[a].Info.Name;
    EXPECT_EQ(d.Arrays[a].Constant, s.Arrays[a].Constant) << s.Arrays[a].Info.Name;
    for (std::int64_t f = 0; f < s.NumberOfFrames(); ++f)
    {
      const ArrayValues& expected =
        s.Arrays[a].Constant ? s.Arrays[a].Frames.front() : s.Arrays[a].Frames[static_cast<std::size_t>(f)];
      EXPECT_TRUE(d.ArrayAt(a, f) == expected) << s.Arrays[a].Info.Name << " frame " << f;
    }
  }
}
}

/// Options that store every array exactly (ArrayErrorBound 0).
static EncoderOptions ExactArrays()
{
  EncoderOptions options;
  options.ArrayErrors.Relative = 0.0;
  return options;
}

TEST(Container, SideDataRoundTripsBitExactly)
{
  for (DatasetKind kind : { DatasetKind::PolyData, DatasetKind::UnstructuredGrid })
  {
    const Sequence s = RichSequence(kind, 6);
    // Even arrays are constant over time; odd point arrays are not.
    EXPECT_TRUE(s.Arrays[0].Constant);
    EXPECT_FALSE(s.Arrays[2].Constant);
    const EncodedFile enc = EncodeSequence(s, ExactArrays());
    const CompressedSequence d = CompressedSequence::FromBytes(enc.File);
    ExpectSameSideData(s, d);
    EXPECT_EQ(d.FileBytes, enc.File.size());
    EXPECT_EQ(d.GeometryBytes, enc.GeometryBytes);
  }
}

TEST(Container, EveryTruncationIsAnError)
{
  const EncodedFile enc = EncodeSequence(RichSequence(DatasetKind::PolyData, 3), EncoderOptions{});
  for (std::size_t cut = 0; cut < enc.File.size(); ++cut)
  {
    const Bytes truncated(enc.File.begin(), enc.File.begin() + cut);
    EXPECT_THROW(CompressedSequence::FromBytes(truncated), FormatError) << cut;
  }
}

TEST(Container, RandomByteFlipsAreDetectedAndNameTheChunk)
{
  const EncodedFile enc = EncodeSequence(RichSequence(DatasetKind::UnstructuredGrid, 3), EncoderOptions{});
  std::mt19937 rng(99);
  for (int trial = 0; trial < 2000; ++trial)
  {
    Bytes corrupt = enc.File;
    const std::size_t at = rng() % corrupt.size();
    corrupt[at] ^= static_cast<std::uint8_t>(1 + rng() % 255);
    try
    {
      CompressedSequence::FromBytes(corrupt);
      ADD_FAILURE() << "flip at " << at << " went unnoticed";
    }
    catch (const FormatError& e)
    {
      const std::string what = e.what();
      EXPECT_NE(what.find("offset"), std::string::npos) << what;
    }
  }
}

TEST(Container, UnknownAncillaryChunksAreSkippedCriticalOnesRefused)
{
  const Sequence s = RichSequence(DatasetKind::PolyData, 2);
  const EncodedFile enc = EncodeSequence(s, ExactArrays());
  // Rebuild the file with an extra chunk before the end chunk.
  const std::vector<Chunk> chunks = ParseContainer(enc.File);
  for (const char* extra : { "zzzz", "ZZZZ" })
  {
    ContainerWriter w;
    for (const Chunk& c : chunks)
    {
      w.Add(c.Type.c_str(), Bytes(c.Payload, c.Payload + c.Size));
    }
    w.Add(extra, Bytes{ 1, 2, 3 });
    const Bytes file = w.Finish();
    if (extra[0] == 'z')
    {
      ExpectSameSideData(s, CompressedSequence::FromBytes(file));
    }
    else
    {
      EXPECT_THROW(CompressedSequence::FromBytes(file), FormatError);
    }
  }
}

TEST(Container, NewerMajorVersionIsRefused)
{
  Bytes file = EncodeSequence(RichSequence(DatasetKind::PolyData, 2), EncoderOptions{}).File;
  file[8] = 2;
  EXPECT_THROW(CompressedSequence::FromBytes(file), FormatError);
}

TEST(Container, AtomicWriteLeavesNoPartialFile)
{
  const auto dir = std::filesystem::temp_directory_path() / ("animgc-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const Bytes data(1000, 7);
  const std::string good = (dir / "out.agc").string();
  WriteFileAtomically(good, data);
  EXPECT_EQ(ReadWholeFile(good), data);
  // A target that is a directory cannot be replaced: error, and no stray file.
  const auto blocked = dir / "blocked.agc";
  std::filesystem::create_directories(blocked / "inside");
  EXPECT_THROW(WriteFileAtomically(blocked.string(), data), std::runtime_error);
  std::size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
  {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 2u); // out.agc and blocked.agc only
  EXPECT_THROW(WriteFileAtomically((dir / "missing" / "x.agc").string(), data), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(SequenceBuilder, RejectsChangesAndNonFiniteInputNamingTheStep)
{
  const Eigen::MatrixXd b = test::WavingSheet(4, 4, 3);
  auto frame = [&](int f)
  {
    std::vector<double> xyz(48);
    for (int i = 0; i < 16; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        xyz[3 * i + k] = b(i, 3 * f + k);
      }
    }
    return xyz;
  };
  {
    SequenceBuilder builder(3);
    builder.AddFrame(0, frame(0).data(), 16, ScalarType::Float, test::GridTriangles(4, 4), {});
    try
    {
      builder.AddFrame(1, frame(1).data(), 12, ScalarType::Float, test::GridTriangles(4, 3), {});
      FAIL();
    }
    catch (const InputError& e)
    {
      EXPECT_NE(std::string(e.what()).find("time step 1"), std::string::npos) << e.what();
    }
  }
  {
    SequenceBuilder builder(3);
    builder.AddFrame(0, frame(0).data(), 16, ScalarType::Float, test::GridTriangles(4, 4), {});
    Topology changed = test::GridTriangles(4, 4);
    std::swap(changed.Lists[2].Connectivity[0], changed.Lists[2].Connectivity[1]);
    EXPECT_THROW(builder.AddFrame(1, frame(1).data(), 16, ScalarType::Float, std::move(changed), {}), InputError);
  }
  {
    SequenceBuilder builder(3);
    builder.AddFrame(0, frame(0).data(), 16, ScalarType::Float, test::GridTriangles(4, 4), {});
    std::vector<double> bad = frame(1);
    bad[7] = std::nan("");
    try
    {
      builder.AddFrame(1, bad.data(), 16, ScalarType::Float, test::GridTriangles(4, 4), {});
      FAIL();
    }
    catch (const InputError& e)
    {
      const std::string what = e.what();
      EXPECT_NE(what.find("time step 1"), std::string::npos) << what;
      EXPECT_NE(what.find("point 2"), std::string::npos) << what;
    }
  }
}

TEST(Codec, GeometryRoundTripMatchesTheEncoderAndBitRateCountsTheWholeFile)
{
  const Sequence s = RichSequence(DatasetKind::PolyData, 12);
  EncoderOptions options;
  options.Rate.QuantizationBits = 14;
  options.Rate.EnergyThreshold = 99.99;
  const EncodedFile enc = EncodeSequence(s, options);
  const CompressedSequence d = CompressedSequence::FromBytes(enc.File);
  const Eigen::MatrixXd rec = d.Trajectories();
  ASSERT_EQ(rec.rows(), s.Trajectories.rows());
  ASSERT_EQ(rec.cols(), s.Trajectories.cols());
  EXPECT_LT((rec - s.Trajectories.ToDouble()).cwiseAbs().maxCoeff(), 0.01);
  std::vector<double> xyz(3 * s.NumberOfPoints);
  d.FramePoints(5, xyz.data());
  for (std::int64_t i = 0; i < s.NumberOfPoints; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_DOUBLE_EQ(xyz[3 * i + k], rec(i, 15 + k));
    }
  }
  EXPECT_DOUBLE_EQ(BitsPerVertexFrame(enc.File.size(), 30, 12), 8.0 * enc.File.size() / 360.0);
}
