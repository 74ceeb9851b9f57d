// Degenerate and hostile input through every method: a clear InputError or
// a correct file, never a crash (issue 7's input matrix, Core side).
#include "TestSupport.h"

#include "animgc/file/FileReader.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/Errors.h"
#include "animgc/encoder/RateControl.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace animgc;

namespace
{
const Method AllMethods[] = { Method::PCA, Method::CPCA, Method::SCPCA, Method::OPCA, Method::MOPCA, Method::GlobalPCA,
  Method::SVD };

std::vector<Sequence> Build(int nx, int ny, int frames, double scale, Topology cells, const std::vector<double>& times = {})
{
  return test::WavingGridBlocks(nx, ny, frames, scale, std::move(cells), times);
}

/// Encodes and decodes; returns the largest vertex error relative to the extent.
double RelativeError(const std::vector<Sequence>& blocks, Method method)
{
  EncoderOptions o;
  o.Codec = method;
  o.Rate.EnergyThreshold = 99.999;
  o.Rate.QuantizationBits = 14;
  o.Svd = { 3, 2, 0 };
  const RateOutcome r = EncodeBlocksToTarget(blocks, o, {});
  const CompressedFile f = CompressedFile::FromBytes(r.File.File);
  double error = 0.0, extent = 0.0;
  for (std::size_t b = 0; b < blocks.size(); ++b)
  {
    const Eigen::MatrixXd decoded = f.Blocks[b].Trajectories();
    EXPECT_TRUE(decoded.allFinite());
    error = std::max(error, (decoded - blocks[b].Trajectories.ToDouble()).cwiseAbs().maxCoeff());
    extent = std::max(extent, blocks[b].Trajectories.ToDouble().cwiseAbs().maxCoeff());
  }
  return extent > 0.0 ? error / extent : error;
}

Topology NoCells()
{
  Topology t;
  t.Lists.resize(4);
  return t;
}
}

TEST(HostileInput, EveryMethodHandlesDegenerateMeshes)
{
  // Degenerate triangles (a repeated corner, zero area) and duplicate points.
  Topology degenerate = test::GridTriangles(6, 5);
  degenerate.Lists[2].Connectivity.insert(degenerate.Lists[2].Connectivity.end(), { 3, 3, 4, 0, 1, 2 });
  degenerate.Lists[2].Offsets.push_back(degenerate.Lists[2].Offsets.back() + 3);
  degenerate.Lists[2].Offsets.push_back(degenerate.Lists[2].Offsets.back() + 3);
  for (Method m : AllMethods)
  {
    SCOPED_TRACE(MethodName(m));
    EXPECT_LT(RelativeError(Build(6, 5, 9, 1.0, degenerate), m), 1e-2);
    EXPECT_LT(RelativeError(Build(6, 5, 9, 1.0, NoCells()), m), 1e-2) << "points without cells";
  }
}

TEST(HostileInput, OneAndTwoFramesAndMoreClustersThanPoints)
{
  for (Method m : AllMethods)
  {
    SCOPED_TRACE(MethodName(m));
    for (int frames : { 1, 2 })
    {
      EXPECT_LT(RelativeError(Build(6, 5, frames, 1.0, test::GridTriangles(6, 5)), m), 1e-2) << frames << " frames";
    }
    // K = 5 clusters of 3 points.
    EXPECT_LT(RelativeError(Build(3, 1, 6, 1.0, NoCells()), m), 1e-2);
  }
}

TEST(HostileInput, HugeAndTinyCoordinatesKeepTheirRelativeError)
{
  for (double scale : { 1e30, 1e-30 })
  {
    for (Method m : AllMethods)
    {
      SCOPED_TRACE(std::string(MethodName(m)) + " at scale " + std::to_string(scale));
      EXPECT_LT(RelativeError(Build(6, 5, 9, scale, test::GridTriangles(6, 5)), m), 1e-2);
    }
  }
}

TEST(HostileInput, BadTimesAndNonFiniteCoordinatesNameTheStep)
{
  const auto message = [](const std::function<void()>& f)
  {
    try
    {
      f();
    }
    catch (const InputError& e)
    {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message([] { Build(4, 4, 4, 1.0, NoCells(), { 0.0, 1.0, 1.0, 2.0 }); }).find("time step 2"), std::string::npos);
  EXPECT_NE(message([] { Build(4, 4, 4, 1.0, NoCells(), { 0.0, 2.0, 1.0, 3.0 }); }).find("time step 2"), std::string::npos);
  EXPECT_NE(message([] { BlockSequenceBuilder(3).Finish(); }), "");
  for (double bad : { std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity() })
  {
    BlockSequenceBuilder builder(3);
    std::vector<double> xyz(12, 1.0);
    builder.AddFrame(0.0, xyz.data(), 4, ScalarType::Double, NoCells(), {});
    xyz[7] = bad;
    const std::string what = message([&] { builder.AddFrame(1.0, xyz.data(), 4, ScalarType::Double, NoCells(), {}); });
    EXPECT_NE(what.find("time step 1"), std::string::npos) << what;
    EXPECT_NE(what.find("point 2"), std::string::npos) << what;
  }
}
