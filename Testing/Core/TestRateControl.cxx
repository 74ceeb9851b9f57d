#include "TestSupport.h"

#include "animgc/format/FileReader.h"
#include "animgc/Figures.h"
#include "animgc/methods/Corrections.h"
#include "animgc/metrics/KGError.h"
#include "animgc/coding/RangeCoder.h"
#include "animgc/encoder/RateControl.h"

#include <gtest/gtest.h>

#include <random>

using namespace animgc;

namespace
{
Sequence Sheet(int nx, int ny, int nf)
{
  Sequence s;
  s.NumberOfPoints = nx * ny;
  s.Cells = test::GridTriangles(nx, ny);
  for (int f = 0; f < nf; ++f)
  {
    s.Times.push_back(0.1 * f);
  }
  s.Trajectories = test::WavingSheet(nx, ny, nf);
  s.PointType = ScalarType::Double;
  return s;
}

/// The method with 3 clusters, which the 168-point sheet gives room for.
EncoderOptions ThreeClusters(Method m)
{
  EncoderOptions o;
  o.Codec = m;
  o.Clustered.Clusters = 3;
  return o;
}

double MaxDistance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b)
{
  return VertexDistances(a, b).maxCoeff();
}
}

TEST(IntegerModel, RoundTripsSmallAndHugeValues)
{
  std::mt19937 rng(4);
  std::vector<std::uint32_t> values{ 0, 1, 2, 3, 0xFFFFFFFFu, 0x80000000u, 12345 };
  for (int i = 0; i < 3000; ++i)
  {
    values.push_back(rng() >> (rng() % 32));
  }
  RangeEncoder encoder;
  IntegerModel model;
  for (std::uint32_t v : values)
  {
    model.Encode(encoder, v);
  }
  const Bytes coded = encoder.Finish();
  RangeDecoder decoder(coded.data(), coded.size(), "test");
  IntegerModel decoding;
  for (std::uint32_t v : values)
  {
    EXPECT_EQ(decoding.Decode(decoder), v);
  }
  for (std::int32_t v : { 0, -1, 1, -2147483647 - 1, 2147483647 })
  {
    EXPECT_EQ(UnZigZag(ZigZag(v)), v);
  }
}

TEST(Corrections, BoundEveryVertexAndRoundTrip)
{
  const Eigen::MatrixXd b = test::WavingSheet(10, 8, 12);
  std::mt19937 rng(8);
  std::normal_distribution<double> noise(0.0, 0.02);
  Eigen::MatrixXd decoded = b;
  for (Eigen::Index i = 0; i < decoded.size(); ++i)
  {
    decoded.data()[i] += noise(rng);
  }
  for (bool toFloat : { false, true })
  {
    const double bound = 0.01;
    const VertexCorrections c = ComputeCorrections(b, decoded, bound, toFloat);
    EXPECT_GT(c.Count(), 0);
    const Bytes bytes = c.Serialize();
    ByteReader r(bytes.data(), bytes.size(), "test");
    const VertexCorrections parsed = VertexCorrections::Parse(r, 80, 12);
    EXPECT_EQ(parsed.Vertices, c.Vertices);
    EXPECT_EQ(parsed.Levels, c.Levels);
    EXPECT_EQ(parsed.FrameOffsets, c.FrameOffsets);
    // Apply frame by frame, round as a float32 output would, measure.
    double worst = 0.0;
    std::vector<double> xyz(240);
    for (int f = 0; f < 12; ++f)
    {
      for (int i = 0; i < 80; ++i)
      {
        for (int k = 0; k < 3; ++k)
        {
          xyz[3 * i + k] = decoded(i, 3 * f + k);
        }
      }
      parsed.Apply(f, xyz.data());
      for (int i = 0; i < 80; ++i)
      {
        double d2 = 0.0;
        for (int k = 0; k < 3; ++k)
        {
          const double out = toFloat ? static_cast<float>(xyz[3 * i + k]) : xyz[3 * i + k];
          d2 += (out - b(i, 3 * f + k)) * (out - b(i, 3 * f + k));
        }
        worst = std::max(worst, std::sqrt(d2));
      }
    }
    EXPECT_LE(worst, bound);
  }
  EXPECT_THROW(ComputeCorrections(b, decoded, 1e-12, true), InputError);
}

TEST(RateControl, LandsWhereItPromisesCheckedOnTheDecodedFile)
{
  const Sequence s = Sheet(14, 12, 20);
  for (Method m : { Method::PCA, Method::SCPCA })
  {
    const EncoderOptions o = ThreeClusters(m);
    {
      RateTarget t;
      t.BitsPerVertexFrame = 4.0;
      const RateOutcome r = EncodeToTarget(s, o, t);
      const double bpvf = BitsPerVertexFrame(r.File.File.size(), s.NumberOfPoints, s.NumberOfFrames());
      EXPECT_LE(bpvf, 4.0);
      EXPECT_GE(bpvf, 0.97 * 4.0) << r.Note;
      EXPECT_TRUE(r.Met);
    }
    {
      RateTarget t;
      t.KGError = 0.5;
      const RateOutcome r = EncodeToTarget(s, o, t);
      const CompressedSequence d = CompressedSequence::FromBytes(r.File.File);
      EXPECT_LE(KGError(s.Trajectories, d.Trajectories()), 0.5);
      // A looser target gives a smaller file.
      t.KGError = 2.0;
      EXPECT_LT(EncodeToTarget(s, o, t).File.File.size(), r.File.File.size());
    }
    {
      RateTarget t;
      t.KGError = 1.0;
      t.MaxVertexError = 2e-3;
      const RateOutcome r = EncodeToTarget(s, o, t);
      const CompressedSequence d = CompressedSequence::FromBytes(r.File.File);
      EXPECT_LE(MaxDistance(s.Trajectories, d.Trajectories()), 2e-3);
      EXPECT_GT(r.File.CorrectedVertices, 0);
    }
  }
  RateTarget impossible;
  impossible.BitsPerVertexFrame = 0.01;
  const RateOutcome r = EncodeToTarget(s, EncoderOptions{}, impossible);
  EXPECT_FALSE(r.Met);
  EXPECT_FALSE(r.Note.empty());
  RateTarget conflicting;
  conflicting.BitsPerVertexFrame = 2.0;
  conflicting.KGError = 1.0;
  EXPECT_THROW(EncodeToTarget(s, EncoderOptions{}, conflicting), InputError);
}

TEST(RateControl, FrameByFrameErrorsAreTheMatrixOnes)
{
  // The search and the outcome measure frame by frame; the matrix form is
  // the independent reference (SummarizeErrors on the decoded trajectories).
  const Sequence s = Sheet(14, 12, 20);
  for (Method m : { Method::PCA, Method::SCPCA, Method::CPCA })
  {
    EncoderOptions o = ThreeClusters(m);
    o.Rate.EnergyThreshold = 99.0;
    const CompressedSequence d = CompressedSequence::FromBytes(EncodeSequence(s, o).File);
    const ErrorSummary byMatrix = SummarizeErrors(s.Trajectories, d.Trajectories());
    const ErrorSummary byFrames = SummarizeErrorsByFrames(s.Trajectories, SpreadsOf(s.Trajectories),
      [&d](Eigen::Index f, double* xyz) { d.FramePoints(f, xyz); });
    EXPECT_GT(byMatrix.KGError, 0.01);
    EXPECT_NEAR(byFrames.KGError, byMatrix.KGError, 1e-12 * byMatrix.KGError) << MethodName(m);
    EXPECT_NEAR(byFrames.KGErrorTemporalMean, byMatrix.KGErrorTemporalMean, 1e-12 * byMatrix.KGErrorTemporalMean);
    EXPECT_NEAR(byFrames.RMS, byMatrix.RMS, 1e-12 * byMatrix.RMS);
    EXPECT_EQ(byFrames.MaxError, byMatrix.MaxError);
    EXPECT_EQ(byFrames.VertexFrames, byMatrix.VertexFrames);
    EXPECT_EQ(byFrames.Spread, byMatrix.Spread);
  }
}

TEST(RateControl, ClustersKeepingOnlySelectableVectorsGiveTheSameFiles)
{
  // An analysis told its rate (KeptEnergy, KeptComponents) drops basis
  // vectors; at that rate, and below it, the files must not change.
  const Sequence s = Sheet(14, 12, 20);
  for (Method m : { Method::SCPCA, Method::CPCA })
  {
    const EncoderOptions all = ThreeClusters(m);
    EncoderOptions kept = all;
    kept.Clustered.KeptEnergy = 99.9;
    const SequenceEncoder full(s, all), truncated(s, kept);
    for (double energy : { 90.0, 99.0, 99.9 })
    {
      EXPECT_EQ(full.Encode({ energy, 0, 12 }).File, truncated.Encode({ energy, 0, 12 }).File) << energy;
    }
    kept.Clustered.KeptComponents = 7;
    const SequenceEncoder counted(s, kept);
    EXPECT_EQ(full.Encode({ 0.0, 7, 12 }).File, counted.Encode({ 0.0, 7, 12 }).File);
    // Above the kept energy the truncated analysis has fewer vectors to give.
    EXPECT_LT(truncated.Encode({ 100.0, 0, 12 }).Components, full.Encode({ 100.0, 0, 12 }).Components);
  }
}
