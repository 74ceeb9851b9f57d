#include "TestSupport.h"

#include "animgc/methods/ClusteredCodec.h"
#include "animgc/analysis/Clustering.h"
#include "animgc/file/FileReader.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/metrics/KGError.h"

#include <gtest/gtest.h>

#include <optional>

#include <cstring>

#include <map>
#include <random>
#include <set>

using namespace animgc;

namespace
{
/// groups x perGroup trajectories, each group a distinct smooth motion plus
/// small noise; returns B and the true labels.
std::pair<Eigen::MatrixXd, std::vector<int>> SeparatedGroups(int groups, int perGroup, int frames, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  Eigen::MatrixXd b(groups * perGroup, 3 * frames);
  std::vector<int> labels;
  for (int g = 0; g < groups; ++g)
  {
    for (int k = 0; k < perGroup; ++k)
    {
      const int row = g * perGroup + k;
      labels.push_back(g);
      for (int f = 0; f < frames; ++f)
      {
        const double t = 0.3 * f;
        b(row, 3 * f) = 3.0 * g + std::sin(t + g) + noise(rng);
        b(row, 3 * f + 1) = std::cos(0.5 * t * (g + 1)) + noise(rng);
        b(row, 3 * f + 2) = noise(rng);
      }
    }
  }
  return { b, labels };
}

bool SamePartition(const std::vector<int>& a, const std::vector<int>& b)
{
  std::map<int, int> forward, backward;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    if ((forward.count(a[i]) && forward[a[i]] != b[i]) || (backward.count(b[i]) && backward[b[i]] != a[i]))
    {
      return false;
    }
    forward[a[i]] = b[i];
    backward[b[i]] = a[i];
  }
  return true;
}

/// 80 trajectories of 10 frames: two groups of 40, each exactly rank 3
/// around its own mean.
Eigen::MatrixXd TwoExactRankGroups()
{
  Eigen::MatrixXd b(80, 30);
  b.topRows(40) = test::ExactRankTrajectories(40, 10, 3, 1);
  b.bottomRows(40) = test::ExactRankTrajectories(40, 10, 3, 2).array() + 50.0;
  return b;
}

ClusterModel TwoClusters(const Eigen::MatrixXd& b)
{
  ClusteredSettings settings;
  settings.Clusters = 2;
  return AnalyzeClusters(b, settings);
}
}

TEST(Subtractive, CentresEqualTheLiteralComputation)
{
  const Eigen::MatrixXd sheet = test::WavingSheet(9, 7, 6);
  const auto groups = SeparatedGroups(4, 20, 5, 3).first;
  for (const Eigen::MatrixXd* b : { &sheet, &groups })
  {
    for (int k : { 1, 3, 6 })
    {
      EXPECT_EQ(SubtractiveCentres(*b, k), SubtractiveCentresLiteral(*b, k)) << k;
    }
  }
}

TEST(Subtractive, WellSeparatedClustersAreFoundExactly)
{
  const auto [b, truth] = SeparatedGroups(4, 25, 8, 11);
  const std::vector<std::int64_t> centres = SubtractiveCentres(b, 4);
  std::set<int> groupsHit;
  for (std::int64_t c : centres)
  {
    groupsHit.insert(truth[c]);
  }
  EXPECT_EQ(groupsHit.size(), 4u) << "one centre per group";
  ClusteredSettings settings;
  settings.Clusters = 4;
  EXPECT_TRUE(SamePartition(AnalyzeClusters(b, settings).Labels, truth));
}

TEST(KMeans, ObjectiveNeverIncreasesAndStopsWhenNoLabelChanges)
{
  const auto [b, truth] = SeparatedGroups(5, 30, 6, 5);
  Eigen::MatrixXd start(5, b.cols());
  for (int j = 0; j < 5; ++j)
  {
    start.row(j) = b.row(j); // all from group 0: a poor start
  }
  const KMeansResult r = KMeans(b, start, 200);
  ASSERT_GE(r.Objective.size(), 2u);
  for (std::size_t k = 1; k < r.Objective.size(); ++k)
  {
    EXPECT_LE(r.Objective[k], r.Objective[k - 1] * (1 + 1e-12)) << k;
  }
  EXPECT_LT(r.Iterations, 200);
  // A further run from the result's centres changes nothing.
  const KMeansResult again = KMeans(b, r.Centres, 200);
  EXPECT_EQ(again.Labels, r.Labels);
  // The labels are set once (from none), then a second pass changes nothing and stops.
  EXPECT_EQ(again.Iterations, 1);
  ASSERT_EQ(again.Objective.size(), 2u);
  EXPECT_DOUBLE_EQ(again.Objective[0], again.Objective[1]);
}

TEST(KMeans, StopsWhenNoMoreThanTheSettledRowsMove)
{
  const auto [b, truth] = SeparatedGroups(3, 20, 5, 9);
  Eigen::MatrixXd start(3, b.cols());
  for (int j = 0; j < 3; ++j)
  {
    start.row(j) = b.row(j); // all from group 0
  }
  // Every row moves from none in the first pass: settled at once, the
  // labels are each row's nearest start (computed here directly).
  const KMeansResult once = KMeans(b, start, 200, nullptr, b.rows());
  EXPECT_EQ(once.Iterations, 0);
  ASSERT_EQ(once.Objective.size(), 1u);
  for (Eigen::Index i = 0; i < b.rows(); ++i)
  {
    Eigen::Index nearest = 0;
    (start.rowwise() - b.row(i)).rowwise().squaredNorm().minCoeff(&nearest);
    EXPECT_EQ(once.Labels[static_cast<std::size_t>(i)], nearest) << i;
  }
  EXPECT_EQ(once.Centres, start);
  const KMeansResult full = KMeans(b, start, 200);
  EXPECT_GT(full.Iterations, 1);
  EXPECT_LT(full.Objective.back(), once.Objective.back());
}

TEST(ClusteredCodec, SeedLabelsStartSubtractiveClusteringsKMeans)
{
  const auto [b, truth] = SeparatedGroups(4, 25, 8, 11);
  ClusteredSettings settings;
  settings.Clusters = 4;
  const std::vector<int> fresh = AnalyzeClusters(b, settings).Labels;
  // The groups numbered otherwise than a fresh clustering numbers them:
  // K-means from their means keeps that numbering.
  std::vector<int> renumbered(truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i)
  {
    renumbered[i] = (fresh[i] + 1) % 4;
  }
  settings.SeedLabels = renumbered;
  EXPECT_EQ(AnalyzeClusters(b, settings).Labels, renumbered);
  // Seeds that do not label every row with 0..K-1, or leave a cluster
  // empty, are not used.
  std::vector<int> three = renumbered;
  for (int& label : three)
  {
    label = std::min(label, 2);
  }
  std::vector<int> outOfRange = renumbered;
  outOfRange[7] = 4;
  for (const std::vector<int>& unusable : { std::vector<int>(renumbered.begin() + 1, renumbered.end()), three, outOfRange })
  {
    settings.SeedLabels = unusable;
    EXPECT_EQ(AnalyzeClusters(b, settings).Labels, fresh);
  }
}

TEST(ClusteredCodec, SeedLabelsAreKeptWhenKMeansWouldMoveFewerThanOneInTwenty)
{
  // 200 rows in 4 groups: K-means from any seed near the groups finds them.
  const auto [b, truth] = SeparatedGroups(4, 50, 8, 11);
  ClusteredSettings settings;
  settings.Clusters = 4;
  const std::vector<int> fresh = AnalyzeClusters(b, settings).Labels;
  ASSERT_TRUE(SamePartition(fresh, truth));
  const auto withWrong = [&fresh](int wrong)
  {
    std::vector<int> seed = fresh;
    for (int i = 0; i < wrong; ++i)
    {
      const std::size_t row = static_cast<std::size_t>(21 * i);
      seed[row] = (seed[row] + 1) % 4;
    }
    return seed;
  };
  // 9 rows in another group than their own (fewer than 200 / 20): kept.
  settings.SeedLabels = withWrong(9);
  EXPECT_EQ(AnalyzeClusters(b, settings).Labels, settings.SeedLabels);
  // 10 rows: K-means takes them back to their groups.
  settings.SeedLabels = withWrong(10);
  EXPECT_EQ(AnalyzeClusters(b, settings).Labels, fresh);
}

TEST(BitAllocation, FollowsEquation215)
{
  Eigen::VectorXd ev(5);
  ev << 100, 25, 1, 0.01, 1e-9;
  // q_i = 12 - ceil(log2(lambda_1 / lambda_i) / 2): 12, 11, 8, 5, then 12 - 17 < 2 dropped.
  EXPECT_EQ(AllocateBits(ev, 12, BitAllocation::NonUniform), (std::vector<int>{ 12, 11, 8, 5 }));
  EXPECT_EQ(AllocateBits(ev, 12, BitAllocation::Uniform), (std::vector<int>{ 12, 12, 12, 12, 12 }));
}

TEST(ClusteredCodec, APayloadTakesThePreviousBlocksLabelsOnlyWhenTheyAreItsOwn)
{
  // Two groups of 40 rows; the second payload codes the same labels with
  // other trajectories. Left out (1.10), they come from the previous
  // block: the same geometry as the payload that codes them.
  const Eigen::MatrixXd b = TwoExactRankGroups();
  const ClusterModel model = TwoClusters(b);
  Rate rate;
  rate.Components = 2;
  const Bytes first = EncodeClusteredGeometry(b, model, rate, BitAllocation::Uniform).Payload;
  const Eigen::MatrixXd moved = b.array() * 1.5 + 2.0;
  const Bytes second = EncodeClusteredGeometry(moved, model, rate, BitAllocation::Uniform).Payload;
  const std::optional<Bytes> shorter = WithPreviousClusterLabels(second, first);
  ASSERT_TRUE(shorter.has_value());
  const ByteReader firstReader(first.data(), first.size(), "first");
  const std::vector<int> labels = DecodeClusterLabels(firstReader, 80);
  EXPECT_EQ(labels, model.Labels);
  EXPECT_FALSE(TakesPreviousClusterLabels(firstReader));
  const ByteReader shorterReader(shorter->data(), shorter->size(), "second");
  EXPECT_TRUE(TakesPreviousClusterLabels(shorterReader));
  // The label stream's bytes and no more are left out.
  std::uint64_t streamBytes = 0;
  std::memcpy(&streamBytes, first.data() + 3, 8);
  EXPECT_EQ(shorter->size(), second.size() - streamBytes);
  ByteReader whole(second.data(), second.size(), "whole");
  ByteReader taking = shorterReader;
  EXPECT_EQ(DecodeClusteredGeometry(taking, 80, 10, {}, &labels).Trajectories(),
    DecodeClusteredGeometry(whole, 80, 10).Trajectories());
  // Refused: no labels before, other points, an index beyond K.
  ByteReader none = shorterReader;
  EXPECT_THROW(DecodeClusteredGeometry(none, 80, 10), FormatError);
  const std::vector<int> fewer(79, 0);
  ByteReader shortLabels = shorterReader;
  EXPECT_THROW(DecodeClusteredGeometry(shortLabels, 80, 10, {}, &fewer), FormatError);
  std::vector<int> beyond = labels;
  beyond[7] = 2;
  ByteReader beyondK = shorterReader;
  EXPECT_THROW(DecodeClusteredGeometry(beyondK, 80, 10, {}, &beyond), FormatError);
  // Nothing is left out for other labels or another K.
  Bytes otherLabels = first;
  otherLabels[3 + 8] ^= 1; // the label stream's first byte
  EXPECT_FALSE(WithPreviousClusterLabels(second, otherLabels));
  Bytes otherK = first;
  otherK[0] = 3;
  EXPECT_FALSE(WithPreviousClusterLabels(second, otherK));
  EXPECT_FALSE(WithPreviousClusterLabels(second, {}));
}

TEST(ClusteredCodec, BlocksRoundTripAndExactRankClustersAreExact)
{
  const Eigen::MatrixXd b = TwoExactRankGroups();
  const ClusterModel model = TwoClusters(b);
  Rate rate;
  rate.Components = 3;
  rate.QuantizationBits = 24;
  const ClusteredEncoding enc = EncodeClusteredGeometry(b, model, rate, BitAllocation::Uniform);
  EXPECT_EQ(enc.ComponentsPerCluster, (std::vector<int>{ 3, 3 }));
  ByteReader r(enc.Payload.data(), enc.Payload.size(), "test");
  const ClusteredGeometry g = DecodeClusteredGeometry(r, 80, 10);
  EXPECT_LT((g.Trajectories() - b).cwiseAbs().maxCoeff(), 1e-5 * b.cwiseAbs().maxCoeff());
  // Non-uniform bits: several blocks per cluster, still decodable, and the
  // frame-by-frame decode equals the whole-matrix one.
  rate.QuantizationBits = 14;
  const ClusteredEncoding nonUniform = EncodeClusteredGeometry(b, model, rate, BitAllocation::NonUniform);
  ByteReader r2(nonUniform.Payload.data(), nonUniform.Payload.size(), "test");
  const ClusteredGeometry g2 = DecodeClusteredGeometry(r2, 80, 10);
  std::vector<double> xyz(240);
  g2.FramePoints(4, xyz.data());
  const Eigen::MatrixXd all = g2.Trajectories();
  for (int i = 0; i < 80; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_DOUBLE_EQ(xyz[3 * i + k], all(i, 12 + k));
    }
  }
  EXPECT_LT(KGError(b, all), 0.1);
}

TEST(ClusteredCodec, FilesAreDeterministic)
{
  const Eigen::MatrixXd b = test::WavingSheet(12, 10, 15);
  Sequence s;
  s.NumberOfPoints = b.rows();
  s.Cells = test::GridTriangles(12, 10);
  for (int f = 0; f < 15; ++f)
  {
    s.Times.push_back(f);
  }
  s.Trajectories = b;
  for (Method m : { Method::SCPCA, Method::CPCA })
  {
    EncoderOptions o;
    o.Codec = m;
    o.Clustered.Clusters = 4;
    o.Clustered.RandomSeed = 7;
    const Bytes first = EncodeSequence(s, o).File;
    EXPECT_EQ(EncodeSequence(s, o).File, first);
    const CompressedSequence d = CompressedSequence::FromBytes(first);
    EXPECT_EQ(d.Header.Codec, m);
    EXPECT_LT(KGError(b, d.Trajectories()), 5.0);
  }
}

TEST(Subtractive, SampledPotentialsFindTheSameGroups)
{
  // Above ExactPotentialLimit, eq. 2.9 sums over evenly spaced sources:
  // on well-separated groups the centres fall in the same groups as the
  // literal computation's, one per group.
  const auto [b, truth] = SeparatedGroups(5, 80, 8, 17);
  SubtractiveOptions sampled;
  sampled.ExactPotentialLimit = 100;
  sampled.PotentialSources = 37; // 400 points: every 11th one is a source
  const std::vector<std::int64_t> literal = SubtractiveCentresLiteral(b, 5);
  const std::vector<std::int64_t> approximate = SubtractiveCentres(b, 5, sampled);
  std::set<int> literalGroups, sampledGroups;
  for (std::size_t c = 0; c < literal.size(); ++c)
  {
    literalGroups.insert(truth[literal[c]]);
    sampledGroups.insert(truth[approximate[c]]);
  }
  EXPECT_EQ(sampledGroups.size(), 5u);
  EXPECT_EQ(sampledGroups, literalGroups);
  EXPECT_NE(approximate, SubtractiveCentres(b, 5)) << "the sampled path ran (it picks other points of the groups)";
}
