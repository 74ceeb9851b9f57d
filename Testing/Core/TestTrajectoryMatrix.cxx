#include "TestSupport.h"

#include "animgc/Errors.h"
#include "animgc/Sequence.h"
#include "animgc/encoder/RateControl.h"
#include "animgc/encoder/SequenceEncoder.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

using namespace animgc;

namespace
{
/// A waving sheet with an odd number of points (odd columns start at an
/// unaligned address in a matrix of doubles), its values rounded to float.
Sequence FloatValuedSheet(int nx, int ny, int frames)
{
  Sequence s;
  s.NumberOfPoints = nx * ny;
  s.PointType = ScalarType::Float;
  s.Trajectories = Eigen::MatrixXd(test::WavingSheet(nx, ny, frames).cast<float>().cast<double>());
  s.Cells = test::GridTriangles(nx, ny);
  for (int f = 0; f < frames; ++f)
  {
    s.Times.push_back(f);
  }
  return s;
}

Sequence HeldAsFloat(Sequence s)
{
  s.Trajectories = Eigen::MatrixXf(s.Trajectories.Double().cast<float>());
  return s;
}
}

TEST(TrajectoryMatrix, TheBuilderHoldsFloatPointsAsFloat32)
{
  const std::vector<double> xyz{ 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.25 };
  Topology cells;
  cells.Lists.resize(4);
  cells.Lists[2].Offsets = { 0, 3 };
  cells.Lists[2].Connectivity = { 0, 1, 2 };
  for (const auto& [type, singleWhenFloat, expected] : { std::tuple{ ScalarType::Float, true, true },
         std::tuple{ ScalarType::Double, true, false }, std::tuple{ ScalarType::Float, false, false } })
  {
    SequenceBuilder builder(1, false, singleWhenFloat);
    builder.AddFrame(0.0, xyz.data(), 3, type, Topology(cells), {});
    const Sequence s = builder.Finish();
    EXPECT_EQ(s.Trajectories.SinglePrecision(), expected);
    EXPECT_EQ(s.Trajectories(2, 2), 0.25);
    EXPECT_EQ(s.Trajectories(1, 0), 1.0);
  }
  // A coordinate no float holds is an error, not an infinity.
  std::vector<double> huge = xyz;
  huge[4] = 1e39;
  SequenceBuilder builder(1);
  try
  {
    builder.AddFrame(0.0, huge.data(), 3, ScalarType::Float, Topology(cells), {});
    ADD_FAILURE() << "no error";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("outside float's range"), std::string::npos) << e.what();
  }
}

TEST(TrajectoryMatrix, ColumnMeansOfFloatsAreThoseOfTheSameDoubles)
{
  // Bit for bit. A sheet of 29,929 points: the means of a cast expression
  // differ from a double matrix's in the last bit of some columns here.
  std::vector<Eigen::MatrixXf> cases{ test::WavingSheet(173, 173, 100).cast<float>() };
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> value(-3.0f, 5.0f);
  for (Eigen::Index rows : { 1, 2, 1001, 4096 })
  {
    cases.emplace_back(rows, 29);
    for (Eigen::Index i = 0; i < cases.back().size(); ++i)
    {
      cases.back().data()[i] = value(rng);
    }
  }
  for (const Eigen::MatrixXf& b : cases)
  {
    const Eigen::MatrixXd doubles = b.cast<double>();
    const Eigen::RowVectorXd expected = doubles.colwise().mean();
    EXPECT_EQ(ColumnMeans(b), expected) << b.rows() << " rows";
  }
}

TEST(TrajectoryMatrix, FilesFromFloat32AreTheBytesFromTheSameDoubles)
{
  // 1,073 points: the exact subtractive clustering; with a lower limit, the sampled one.
  const Sequence doubles = FloatValuedSheet(37, 29, 12);
  const Sequence floats = HeldAsFloat(doubles);
  ASSERT_TRUE(floats.Trajectories.SinglePrecision());
  for (Method m : { Method::PCA, Method::CPCA, Method::SCPCA, Method::OPCA, Method::SVD })
  {
    for (bool sampled : { false, true })
    {
      EncoderOptions o;
      o.Codec = m;
      o.Rate.EnergyThreshold = 99.99;
      o.Clustered.MaxIterations = 4;
      if (sampled)
      {
        o.Clustered.Subtractive.ExactPotentialLimit = 500;
        o.Clustered.Subtractive.PotentialSources = 300;
      }
      EXPECT_EQ(EncodeSequence(floats, o).File, EncodeSequence(doubles, o).File) << MethodName(m) << sampled;
    }
  }
  EncoderOptions o;
  RateTarget target;
  target.KGError = 0.5;
  EXPECT_EQ(EncodeToTarget(floats, o, target).File.File, EncodeToTarget(doubles, o, target).File.File);
  target = {};
  target.MaxVertexError = 2e-3;
  EXPECT_EQ(EncodeToTarget(floats, o, target).File.File, EncodeToTarget(doubles, o, target).File.File);
}
