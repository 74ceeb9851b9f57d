#include "TestSupport.h"

#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/file/FileReader.h"
#include "animgc/methods/PcaCodec.h"
#include "animgc/metrics/KGError.h"
#include "animgc/parallel/Threads.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <vector>

using namespace animgc;

TEST(Threads, EveryPieceRunsOnceAndSerialInside)
{
  for (int threads : { 1, 2, 5 })
  {
    const ScopedThreads scope(threads);
    EXPECT_EQ(CurrentThreads(), threads);
    std::vector<std::atomic<int>> visits(1000);
    std::atomic<int> nestedThreads{ 0 };
    ForEachPiece(static_cast<std::int64_t>(visits.size()),
      [&](std::int64_t p)
      {
        ++visits[static_cast<std::size_t>(p)];
        nestedThreads += CurrentThreads();
      });
    for (const std::atomic<int>& v : visits)
    {
      ASSERT_EQ(v.load(), 1);
    }
    EXPECT_EQ(nestedThreads.load(), 1000) << "pieces run with one thread inside";
  }
  EXPECT_EQ(CurrentThreads(), 1) << "the scope restores the outer count";
  EXPECT_GE(ResolveThreads(0), 1);
  EXPECT_EQ(ResolveThreads(100000), MaximumThreads);
}

TEST(Threads, RangesCoverTheCountAndProgressEndsAtOne)
{
  const ScopedThreads scope(3);
  // Repeated: whether the calling thread runs the last piece is a race.
  for (int repeat = 0; repeat < 200; ++repeat)
  {
    std::vector<int> covered(1001, 0);
    double last = 0.0;
    ForEachRange(
      1001, 64,
      [&](std::int64_t first, std::int64_t size)
      {
        for (std::int64_t i = first; i < first + size; ++i)
        {
          ++covered[static_cast<std::size_t>(i)];
        }
      },
      [&](double p)
      {
        EXPECT_GE(p, last);
        last = p;
      });
    for (int c : covered)
    {
      ASSERT_EQ(c, 1);
    }
    ASSERT_DOUBLE_EQ(last, 1.0);
  }
}

TEST(Threads, AFailingPieceIsRethrownAfterTheOthersFinish)
{
  const ScopedThreads scope(4);
  std::atomic<int> finished{ 0 };
  EXPECT_THROW(ForEachPiece(64,
                 [&](std::int64_t p)
                 {
                   if (p == 17)
                   {
                     throw std::runtime_error("piece 17");
                   }
                   ++finished;
                 }),
    std::runtime_error);
  EXPECT_EQ(finished.load(), 63);
}

TEST(Threads, TheFileIsTheSameBytesWhateverTheThreads)
{
  // Enough rows for several pieces of every threaded pass (coefficient
  // fits, K-means, reconstruction errors), columns for two Gram panels, and
  // the sampled subtractive clustering.
  Sequence s;
  const int nx = 150, ny = 150, frames = 20;
  s.NumberOfPoints = nx * ny;
  s.Trajectories = test::WavingSheet(nx, ny, frames);
  s.Cells = test::GridTriangles(nx, ny);
  for (int f = 0; f < frames; ++f)
  {
    s.Times.push_back(f);
  }
  for (Method m : { Method::PCA, Method::CPCA, Method::SCPCA, Method::SVD })
  {
    EncoderOptions o;
    o.Codec = m;
    o.Rate.EnergyThreshold = 99.99;
    o.Clustered.Subtractive.ExactPotentialLimit = 1000;
    o.Clustered.Subtractive.PotentialSources = 2000;
    o.Clustered.MaxIterations = 4; // CPCA's rounds: a few are enough here
    o.Threads = 1;
    const Bytes serial = EncodeSequence(s, o).File;
    o.Threads = 3;
    const Bytes threaded = EncodeSequence(s, o).File;
    EXPECT_EQ(serial, threaded) << MethodName(m);
    EXPECT_LT(KGError(s.Trajectories.ToDouble(), CompressedSequence::FromBytes(serial).Trajectories()), 2.0) << MethodName(m);
  }
}

TEST(Threads, ADecoderUsesEveryCoreUnlessItsCallerChose)
{
  EXPECT_EQ(DecoderThreads(), ResolveThreads(0)) << "no scope: every core";
  {
    const ScopedThreads scope(3);
    EXPECT_EQ(DecoderThreads(), 3);
  }
  std::atomic<int> insidePieces{ 0 };
  {
    const ScopedThreads scope(2);
    ForEachPiece(4, [&](std::int64_t) { insidePieces += DecoderThreads(); });
  }
  EXPECT_EQ(insidePieces.load(), 4) << "one thread in each piece of a parallel loop";
  EXPECT_EQ(DecoderThreads(), ResolveThreads(0)) << "the scopes are gone";
}

TEST(Threads, ALargeFrameIsTheSameBitsOnEveryCore)
{
  // Above two pieces of points, FramePoints runs on DecoderThreads().
  PcaGeometry g;
  const Eigen::Index points = 300000, frames = 2, components = 4;
  g.Mean = Eigen::RowVectorXd::LinSpaced(3 * frames, 0.1, 0.7);
  g.Basis = Eigen::MatrixXd::Random(3 * frames, components);
  g.Coefficients = Eigen::MatrixXd::Random(points, components);
  std::vector<double> serial(static_cast<std::size_t>(3 * points)), parallel(serial.size()), direct(serial.size());
  {
    const ScopedThreads one(1);
    g.FramePoints(1, serial.data());
  }
  {
    const ScopedThreads two(2);
    g.FramePoints(1, parallel.data());
  }
  EXPECT_EQ(serial, parallel);
  // The frame is the mean plus the coefficients times the basis (a second implementation).
  const Eigen::MatrixXd expected = (g.Coefficients * g.Basis.middleRows(3, 3).transpose()).rowwise() +
    g.Mean.segment(3, 3);
  double largest = 0.0;
  for (Eigen::Index p = 0; p < points; ++p)
  {
    for (int c = 0; c < 3; ++c)
    {
      largest = std::max(largest, std::abs(serial[static_cast<std::size_t>(3 * p + c)] - expected(p, c)));
    }
  }
  EXPECT_LT(largest, 1e-12);
}

TEST(Threads, AFrameOfClustersIsSharedOutByPiecesOfEveryCluster)
{
  // Clusters below two pieces each still share a frame out; each point is
  // its own cluster's frame at its place, and float rounding in the pieces
  // is RoundToPointType's (a GCC 12 vectorization once dropped it for x, y).
  ClusteredGeometry g;
  const Eigen::Index frames = 3;
  g.NumberOfFrames = frames;
  const std::vector<Eigen::Index> sizes = { 20000, 9000, 1 };
  for (std::size_t j = 0; j < sizes.size(); ++j)
  {
    PcaGeometry c;
    c.Mean = Eigen::RowVectorXd::LinSpaced(3 * frames, 0.1 * double(j + 1), 0.7);
    c.Basis = Eigen::MatrixXd::Random(3 * frames, static_cast<Eigen::Index>(j) + 2);
    c.Coefficients = Eigen::MatrixXd::Random(sizes[j], c.Basis.cols());
    g.Clusters.push_back(c);
    g.Members.emplace_back();
    g.NumberOfPoints += sizes[j];
  }
  // Members interleaved: point p is in cluster p % 3 while that one has room.
  for (Eigen::Index p = 0, j = 0; p < g.NumberOfPoints; ++j)
  {
    auto& members = g.Members[static_cast<std::size_t>(j % 3)];
    if (static_cast<Eigen::Index>(members.size()) < sizes[static_cast<std::size_t>(j % 3)])
    {
      members.push_back(p++);
    }
  }
  std::vector<double> expected(static_cast<std::size_t>(3 * g.NumberOfPoints));
  for (std::size_t j = 0; j < sizes.size(); ++j)
  {
    std::vector<double> own(static_cast<std::size_t>(3 * sizes[j]));
    g.Clusters[j].FramePoints(2, own.data());
    for (std::size_t i = 0; i < g.Members[j].size(); ++i)
    {
      std::copy_n(own.data() + 3 * i, 3, expected.data() + 3 * g.Members[j][i]);
    }
  }
  for (const bool roundToFloat : { false, true })
  {
    std::vector<double> reference = expected;
    if (roundToFloat)
    {
      RoundToPointType(ScalarType::Float, reference.data(), static_cast<std::int64_t>(reference.size()));
    }
    for (const int threads : { 1, 2 })
    {
      const ScopedThreads scope(threads);
      std::vector<double> decoded(expected.size(), std::nan(""));
      g.FramePoints(2, decoded.data(), roundToFloat);
      EXPECT_EQ(decoded, reference) << threads << " threads, rounded " << roundToFloat;
    }
  }
}
