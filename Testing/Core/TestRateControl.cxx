#include "TestSupport.h"

#include "animgc/file/FileReader.h"
#include "animgc/Figures.h"
#include "animgc/methods/Corrections.h"
#include "animgc/metrics/KGError.h"
#include "animgc/coding/RangeCoder.h"
#include "animgc/encoder/RateControl.h"
#include "animgc/parallel/Threads.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <set>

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
      // Below the highest quality's rate on this sheet, above the lowest's.
      t.BitsPerVertexFrame = 3.5;
      const RateOutcome r = EncodeToTarget(s, o, t);
      const double bpvf = BitsPerVertexFrame(r.File.File.size(), s.NumberOfPoints, s.NumberOfFrames());
      EXPECT_LE(bpvf, t.BitsPerVertexFrame);
      EXPECT_GE(bpvf, 0.97 * t.BitsPerVertexFrame) << r.Note;
      EXPECT_TRUE(r.Met);
    }
    {
      RateTarget t;
      t.KGError = 0.5;
      const RateOutcome r = EncodeToTarget(s, o, t);
      const CompressedSequence d = CompressedSequence::FromBytes(r.File.File);
      EXPECT_LE(KGError(s.Trajectories.ToDouble(), d.Trajectories()), 0.5);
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
      EXPECT_LE(MaxDistance(s.Trajectories.ToDouble(), d.Trajectories()), 2e-3);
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
    const ErrorSummary byMatrix = SummarizeErrors(s.Trajectories.ToDouble(), d.Trajectories());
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

TEST(RateControl, TheMeasuredGeometryIsWhatTheReaderDecodes)
{
  // The search measures its trials on the clusters' geometry the encoder
  // holds; the reader's own decoding is the reference, compared value for
  // value (a measure that records each cluster's points where they go).
  Sequence s = Sheet(14, 12, 20);
  const std::int64_t coordinates = 3 * s.NumberOfPoints;
  for (ScalarType type : { ScalarType::Double, ScalarType::Float })
  {
    s.PointType = type;
    if (type == ScalarType::Float)
    {
      // Held as a writer holds float32 points.
      s.Trajectories = Eigen::MatrixXf(s.Trajectories.ToDouble().cast<float>());
    }
    for (Method m : { Method::PCA, Method::CPCA, Method::SCPCA })
    {
      for (CoefficientPrediction p : { CoefficientPrediction::None, CoefficientPrediction::LeastSquares })
      {
        EncoderOptions o = ThreeClusters(m);
        o.Prediction = p;
        const SequenceEncoder encoder(s, o);
        // 20 %: some clusters keep no component, their points decode to the mean.
        for (const Rate rate : { Rate{ 20.0, 0, 8 }, Rate{ 99.0, 0, 12 }, Rate{ 0.0, 5, 16 } })
        {
          SCOPED_TRACE(std::string(MethodName(m)) + " energy " + std::to_string(rate.EnergyThreshold) + " bits " +
            std::to_string(rate.QuantizationBits));
          std::vector<std::vector<double>> ours(static_cast<std::size_t>(s.NumberOfFrames()),
            std::vector<double>(static_cast<std::size_t>(coordinates), std::nan("")));
          ClusterTrials recorder(
            [&](const PcaGeometry& g, const std::vector<std::int64_t>& members)
            {
              std::vector<double> points(3 * members.size());
              for (Eigen::Index f = 0; f < s.NumberOfFrames(); ++f)
              {
                g.FramePoints(f, points.data());
                RoundToPointType(type, points.data(), static_cast<std::int64_t>(points.size()));
                for (std::size_t i = 0; i < members.size(); ++i)
                {
                  std::copy_n(points.data() + 3 * i, 3, ours[static_cast<std::size_t>(f)].data() + 3 * members[i]);
                }
              }
              return ErrorSummary{};
            });
          const SequenceEncoder::Measured measured = encoder.EncodeMeasured(rate, recorder);
          ASSERT_TRUE(measured.Errors.has_value());
          EXPECT_EQ(measured.File.File, encoder.Encode(rate).File);
          const CompressedSequence reader = CompressedSequence::FromBytes(measured.File.File);
          std::vector<double> theirs(static_cast<std::size_t>(coordinates));
          for (Eigen::Index f = 0; f < s.NumberOfFrames(); ++f)
          {
            reader.FramePoints(f, theirs.data());
            ASSERT_EQ(ours[static_cast<std::size_t>(f)], theirs) << "frame " << f;
            if (type == ScalarType::Float)
            {
              // The float32 output (the reader's VTK points) is the same values.
              std::vector<float> asFloat(theirs.size());
              reader.FramePoints(f, asFloat.data());
              ASSERT_EQ(std::vector<double>(asFloat.begin(), asFloat.end()), theirs) << "frame " << f;
            }
          }
        }
      }
    }
  }
  // SVD's layers are not one geometry: nothing is measured.
  EncoderOptions svd;
  svd.Codec = Method::SVD;
  ClusterTrials none([](const PcaGeometry&, const std::vector<std::int64_t>&) { return ErrorSummary{}; });
  EXPECT_FALSE(SequenceEncoder(s, svd).EncodeMeasured(svd.Rate, none).Errors.has_value());
}

TEST(RateControl, AFloatFramesCorrectionsComeBeforeItsRounding)
{
  // With vertex corrections the float32 output is the corrected doubles
  // rounded (the order CompressedSequence::FramePoints adds them in).
  Sequence s = Sheet(14, 12, 20);
  s.PointType = ScalarType::Float;
  s.Trajectories = Eigen::MatrixXf(s.Trajectories.ToDouble().cast<float>());
  RateTarget bound;
  bound.MaxVertexError = 2e-4;
  const CompressedSequence reader = CompressedSequence::FromBytes(EncodeToTarget(s, {}, bound).File.File);
  ASSERT_GT(reader.Corrections.Count(), 0);
  std::vector<double> doubles(static_cast<std::size_t>(3 * s.NumberOfPoints));
  std::vector<float> floats(doubles.size());
  for (Eigen::Index f = 0; f < s.NumberOfFrames(); ++f)
  {
    reader.FramePoints(f, doubles.data());
    reader.FramePoints(f, floats.data());
    ASSERT_EQ(std::vector<double>(floats.begin(), floats.end()), doubles) << "frame " << f;
  }
}

TEST(RateControl, ClustersReusedFromEarlierTrialsGiveTheSameFileAndErrors)
{
  // Trials sharing a ClusterTrials copy the clusters coded before at the
  // same bits; an encoder with a fresh one, and the decoded file, are the
  // references.
  const Sequence s = Sheet(14, 12, 20);
  const ErrorSummary spreads = SpreadsOf(s.Trajectories);
  int measured = 0;
  const ClusterTrials::Measure measure = [&](const PcaGeometry& g, const std::vector<std::int64_t>& members)
  {
    ++measured;
    return RowErrorsByFrames(s.Trajectories, members,
      [&](Eigen::Index f, double* xyz)
      {
        g.FramePoints(f, xyz);
        RoundToPointType(s.PointType, xyz, 3 * g.NumberOfPoints());
      });
  };
  const SequenceEncoder encoder(s, ThreeClusters(Method::SCPCA));
  ClusterTrials shared(measure);
  std::set<double> visited;
  for (double energy : { 90.0, 99.0, 99.99, 99.0, 90.0 })
  {
    const int before = measured;
    const SequenceEncoder::Measured reused = encoder.EncodeMeasured({ energy, 0, 12 }, shared);
    // An energy's second visit codes and measures nothing again; the first
    // codes at least one cluster.
    EXPECT_EQ(measured == before, !visited.insert(energy).second) << energy;
    ClusterTrials fresh(measure);
    const SequenceEncoder::Measured alone = encoder.EncodeMeasured({ energy, 0, 12 }, fresh);
    EXPECT_EQ(reused.File.File, alone.File.File) << energy;
    ASSERT_TRUE(reused.Errors && alone.Errors);
    EXPECT_EQ(reused.Errors->SquaredError, alone.Errors->SquaredError);
    EXPECT_EQ(reused.Errors->MaxError, alone.Errors->MaxError);
    const CompressedSequence d = CompressedSequence::FromBytes(reused.File.File);
    const ErrorSummary decoded = SummarizeErrors(s.Trajectories.ToDouble(), d.Trajectories());
    const ErrorSummary total = CombineErrors({ spreads, *reused.Errors });
    EXPECT_NEAR(total.KGError, decoded.KGError, 1e-12 * decoded.KGError) << energy;
    EXPECT_EQ(total.MaxError, decoded.MaxError);
  }
}

TEST(RateControl, TheReportedErrorsAndRateAreThoseOfTheChosenFile)
{
  // The final file is the chosen trial's, kept from the search: its errors
  // must be the decoded file's and its header's threshold the reported one.
  const Sequence s = Sheet(14, 12, 20);
  for (Method m : { Method::PCA, Method::SCPCA })
  {
    RateTarget byError, bySize;
    byError.KGError = 0.5;
    bySize.BitsPerVertexFrame = 4.0;
    for (const RateTarget* t : { &byError, &bySize })
    {
      const RateOutcome r = EncodeToTarget(s, ThreeClusters(m), *t);
      ASSERT_TRUE(r.Met) << r.Note;
      const CompressedSequence d = CompressedSequence::FromBytes(r.File.File);
      const ErrorSummary decoded = SummarizeErrors(s.Trajectories.ToDouble(), d.Trajectories());
      EXPECT_NEAR(r.Errors.KGError, decoded.KGError, 1e-12 * decoded.KGError) << MethodName(m);
      EXPECT_EQ(r.Errors.MaxError, decoded.MaxError);
      EXPECT_EQ(d.Header.Written.EnergyThreshold, r.EnergyThreshold);
      EXPECT_EQ(d.Header.Written.QuantizationBits, r.QuantizationBits);
    }
  }
}

TEST(RateControl, BitCountsSearchedSideBySideMakeTheSameTrialsAndChoice)
{
  // A closed-form trial: KG falls and the size grows with the energy and
  // the bits. The serial search is the reference.
  const RateTrialFunction trial = [](double energy, int bits)
  {
    RateTrial t;
    const double residual = 100.0 - energy;
    t.KGError = 0.05 * residual + 100.0 * std::pow(2.0, -bits);
    t.FileBytes = static_cast<std::uint64_t>(1000.0 * bits * (1.0 + std::log10(100.0 / std::max(residual, 1e-9))));
    t.BitsPerVertexFrame = static_cast<double>(t.FileBytes) / 1000.0;
    return t;
  };
  const ScopedThreads threads(2);
  RateTarget byError, bySize;
  byError.KGError = 0.1;
  bySize.BitsPerVertexFrame = 60.0;
  for (const RateTarget* t : { &byError, &bySize })
  {
    const RateChoice serial = SearchRate(*t, 12, trial, {}, {}, false);
    const RateChoice concurrent = SearchRate(*t, 12, trial, {}, {}, true);
    ASSERT_TRUE(serial.Met) << serial.Note;
    EXPECT_EQ(concurrent.EnergyThreshold, serial.EnergyThreshold);
    EXPECT_EQ(concurrent.QuantizationBits, serial.QuantizationBits);
    EXPECT_EQ(concurrent.Evaluations, serial.Evaluations);
    const RateTrial chosen = trial(serial.EnergyThreshold, serial.QuantizationBits);
    if (t == &byError)
    {
      EXPECT_LE(chosen.KGError, t->KGError);
    }
    else
    {
      EXPECT_LE(chosen.BitsPerVertexFrame, t->BitsPerVertexFrame);
    }
  }
}
