#include "TestSupport.h"

#include "animgc/metrics/KGError.h"
#include "animgc/analysis/Pca.h"
#include "animgc/methods/PcaCodec.h"
#include "animgc/coding/Quantizer.h"

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include <random>

using namespace animgc;

TEST(Matrices, FrameAndTrajectoryLayoutsFollowTheThesis)
{
  const Eigen::MatrixXd b = test::ExactRankTrajectories(5, 4, 2, 1);
  const Eigen::MatrixXd a = FrameMatrix(b);
  ASSERT_EQ(a.rows(), 15);
  ASSERT_EQ(a.cols(), 4);
  // eq. 1.5: a_f = [x_1..x_Nv, y_1..y_Nv, z_1..z_Nv]; eq. 1.7: t_i = [x^1 y^1 z^1 x^2 ...].
  for (int i = 0; i < 5; ++i)
  {
    for (int f = 0; f < 4; ++f)
    {
      for (int k = 0; k < 3; ++k)
      {
        EXPECT_EQ(a(k * 5 + i, f), b(i, 3 * f + k));
      }
    }
  }
  EXPECT_EQ(TrajectoriesOfFrames(a), b);
}

TEST(Pca, EigenvaluesMatchAnIndependentSvdOnBothSides)
{
  for (auto [nv, nf] : { std::pair<int, int>{ 60, 7 }, std::pair<int, int>{ 12, 30 } })
  {
    const Eigen::MatrixXd b = test::WavingSheet(nv / 6, 6, nf);
    const Eigen::MatrixXd centred = b.rowwise() - b.colwise().mean();
    const PrincipalTrajectories pca = ComputePrincipalTrajectories(centred, 4);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinV);
    for (int j = 0; j < 4; ++j)
    {
      const double sigma2 = svd.singularValues()[j] * svd.singularValues()[j];
      EXPECT_NEAR(pca.Eigenvalues[j], sigma2, 1e-9 * svd.singularValues()[0] * svd.singularValues()[0]);
      // Same subspace direction up to sign.
      EXPECT_NEAR(std::abs(pca.Basis.col(j).dot(svd.matrixV().col(j))), 1.0, 1e-6) << nv << " " << j;
    }
  }
}

namespace
{
/// A Gram matrix Q diag(values) Q^T with a random orthogonal Q: its
/// eigenpairs are known without an eigensolver.
Eigen::MatrixXd GramOfSpectrum(const Eigen::VectorXd& values, Eigen::MatrixXd& q)
{
  const Eigen::Index n = values.size();
  std::srand(7);
  const Eigen::MatrixXd random = Eigen::MatrixXd::Random(n, n);
  q = Eigen::HouseholderQR<Eigen::MatrixXd>(random).householderQ();
  return q * values.asDiagonal() * q.transpose();
}
}

TEST(Pca, LargeGramMatricesAreDecomposedForTheNeededLeadingPairsOnly)
{
  const Eigen::Index n = PartialSpectrumRows;
  Eigen::VectorXd values(n);
  for (Eigen::Index i = 0; i < n; ++i)
  {
    // 99 % of the energy in 21 components: the first 16 Lanczos pairs are too few.
    values[i] = i < 40 ? std::pow(0.8, static_cast<double>(i)) : 1e-9 * static_cast<double>(n - i);
  }
  Eigen::MatrixXd q;
  const Eigen::MatrixXd gram = GramOfSpectrum(values, q);
  const double total = values.sum();

  const PrincipalTrajectories partial = PrincipalTrajectoriesOfGram(gram, n, SpectrumNeed{ 99.0, 0 });
  const Eigen::Index resolved = partial.Eigenvalues.size();
  ASSERT_GE(resolved, ComponentsForEnergy(values, 99.0));
  ASSERT_LT(resolved, n / 4);
  EXPECT_EQ(partial.Basis.cols(), resolved);
  for (Eigen::Index j = 0; j < resolved; ++j)
  {
    EXPECT_NEAR(partial.Eigenvalues[j], values[j], 1e-10) << j;
    EXPECT_NEAR(std::abs(partial.Basis.col(j).dot(q.col(j))), 1.0, 1e-6) << j;
  }
  EXPECT_NEAR(TotalEnergy(partial), total, 1e-10 * total);
  EXPECT_NEAR(partial.UnresolvedEnergy, values.tail(n - resolved).sum(), 1e-10 * total);
  for (double percent : { 50.0, 90.0, 99.0 })
  {
    EXPECT_EQ(ComponentsForEnergy(partial, percent), ComponentsForEnergy(values, percent)) << percent;
  }
  // A fixed component count beyond the energy's is resolved too.
  EXPECT_GE(PrincipalTrajectoriesOfGram(gram, n, SpectrumNeed{ 99.0, 100 }).Eigenvalues.size(), 100);
  // 100 % needs every eigenvalue: the full decomposition.
  const PrincipalTrajectories full = PrincipalTrajectoriesOfGram(gram, 8, SpectrumNeed{});
  EXPECT_EQ(full.Eigenvalues.size(), n);
  EXPECT_EQ(full.UnresolvedEnergy, 0.0);
  EXPECT_EQ(full.Basis.cols(), 8);
}

TEST(Pca, ComponentsForEnergyIsTheSmallestSufficientCount)
{
  Eigen::VectorXd ev(4);
  ev << 50, 30, 15, 5;
  EXPECT_EQ(ComponentsForEnergy(ev, 50.0), 1);
  EXPECT_EQ(ComponentsForEnergy(ev, 80.0), 2);
  EXPECT_EQ(ComponentsForEnergy(ev, 80.1), 3);
  EXPECT_EQ(ComponentsForEnergy(ev, 100.0), 4);
  EXPECT_EQ(ComponentsForEnergy(Eigen::VectorXd::Zero(3), 99.0), 0);
  // A partial spectrum: the leading two and the energy of the others (20).
  EXPECT_EQ(ComponentsForEnergy(ev.head(2), 80.0, 20.0), 2);
  EXPECT_EQ(ComponentsForEnergy(ev.head(2), 90.0, 20.0), 2); // not reached: all it has
}

TEST(PcaCodec, ExactRankSequenceIsReconstructedToFloatPrecision)
{
  for (auto [nv, nf] : { std::pair<int, int>{ 400, 20 }, std::pair<int, int>{ 30, 50 } })
  {
    const int rank = 5;
    const Eigen::MatrixXd b = test::ExactRankTrajectories(nv, nf, rank, 11);
    Rate settings;
    settings.Components = rank;
    settings.QuantizationBits = 24;
    const PcaEncoding enc = EncodePcaGeometry(b, settings);
    ASSERT_EQ(enc.Components, rank);
    EXPECT_NEAR(enc.RetainedEnergyPercent, 100.0, 1e-9);
    ByteReader r(enc.Payload.data(), enc.Payload.size(), "test");
    const PcaGeometry g = DecodePcaGeometry(r, nv, nf);
    const Eigen::MatrixXd rec = g.Trajectories();
    // float precision relative to the coordinate scale (24-bit levels).
    EXPECT_LT((rec - b).cwiseAbs().maxCoeff(), 1e-5 * b.cwiseAbs().maxCoeff()) << nv;
    // The energy rule picks the rank as well.
    settings.Components = 0;
    settings.EnergyThreshold = 99.9999;
    EXPECT_EQ(EncodePcaGeometry(b, settings).Components, rank);
  }
}

TEST(PcaCodec, ErrorMatchesADirectProjectionWithinTheQuantizationBound)
{
  const Eigen::MatrixXd b = test::WavingSheet(20, 15, 40);
  const int c = 6;
  for (int bits : { 8, 12, 16 })
  {
    Rate settings;
    settings.Components = c;
    settings.QuantizationBits = bits;
    const PcaEncoding enc = EncodePcaGeometry(b, settings);
    ByteReader r(enc.Payload.data(), enc.Payload.size(), "test");
    const Eigen::MatrixXd rec = DecodePcaGeometry(r, b.rows(), 40).Trajectories();

    // Second implementation: unquantized projection onto the top-c right
    // singular vectors of the centred matrix.
    const Eigen::RowVectorXd mean = b.colwise().mean();
    const Eigen::MatrixXd centred = b.rowwise() - mean;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinV);
    const Eigen::MatrixXd v = svd.matrixV().leftCols(c);
    Eigen::MatrixXd direct = centred * v * v.transpose();
    direct.rowwise() += mean;

    // Each reconstructed value is a sum of c products of quantized factors;
    // bound the extra error by the quantization steps of the factors.
    const double coordinateRange = b.maxCoeff() - b.minCoeff();
    const double coefRange = (centred * v).cwiseAbs().maxCoeff() * 2;
    const double basisStep = 2.0 / ((1 << bits) - 1);
    const double coefStep = coefRange / ((1 << bits) - 1);
    const double bound = 0.5 * coordinateRange / ((1 << bits) - 1) + c * 0.5 * (basisStep * coefRange + coefStep);
    EXPECT_LT((rec - direct).cwiseAbs().maxCoeff(), bound) << bits;
    // Closed-loop quantization never does worse in KG than the direct projection by more than the bound's share.
    EXPECT_LT(KGError(b, rec), KGError(b, direct) + 100.0 * bound * std::sqrt(double(b.size())) /
        (b.rowwise() - mean).norm());
  }
}

TEST(PcaCodec, SingleFrameAndStaticSequences)
{
  // One frame: the PCA of the 3 coordinates reproduces the shape.
  const Eigen::MatrixXd one = test::WavingSheet(10, 10, 1);
  Rate settings;
  settings.QuantizationBits = 16;
  const PcaEncoding enc = EncodePcaGeometry(one, settings);
  ByteReader r(enc.Payload.data(), enc.Payload.size(), "test");
  const Eigen::MatrixXd rec = DecodePcaGeometry(r, 100, 1).Trajectories();
  EXPECT_LT((rec - one).cwiseAbs().maxCoeff(), 1e-3);
  // All vertices at one point: no component, exact mean.
  Eigen::MatrixXd same = Eigen::MatrixXd::Constant(8, 6, 2.5);
  const PcaEncoding flat = EncodePcaGeometry(same, settings);
  EXPECT_EQ(flat.Components, 0);
  ByteReader r2(flat.Payload.data(), flat.Payload.size(), "test");
  EXPECT_EQ(DecodePcaGeometry(r2, 8, 2).Trajectories(), same);
}

TEST(Quantizer, ErrorIsAtMostHalfAStep)
{
  const double values[] = { -3.0, -1.2345, 0.0, 0.5, 2.75, 4.0 };
  for (int bits : { 2, 8, 12 })
  {
    const UniformQuantizer q = UniformQuantizer::ForValues(values, 6, bits);
    for (double v : values)
    {
      EXPECT_LE(std::abs(q.Dequantize(q.Quantize(v)) - v), q.ErrorBound() * (1 + 1e-12));
    }
    EXPECT_EQ(q.Dequantize(q.Quantize(-3.0)), -3.0);
    EXPECT_DOUBLE_EQ(q.Dequantize(q.Quantize(4.0)), 4.0);
  }
}

TEST(Metrics, KGErrorVariantsMatchTheirClosedForms)
{
  // Two vertices, two frames; hand-computed denominators.
  Eigen::MatrixXd b(2, 6), r(2, 6);
  b << 0, 0, 0, 1, 0, 0, //
    2, 0, 0, 5, 0, 0;
  r = b;
  r(0, 0) += 0.1;
  // Frame centroids (per coordinate): x = 1 (frame 1), 3 (frame 2): spread^2 = 1+1+4+4 = 10.
  EXPECT_NEAR(KGError(b, r), 100.0 * 0.1 / std::sqrt(10.0), 1e-12);
  // Mean frame over time: vertex 0 x = 0.5, vertex 1 x = 3.5: spread^2 = 0.25*2 + 2.25*2 = 5.
  EXPECT_NEAR(KGErrorTemporalMean(b, r), 100.0 * 0.1 / std::sqrt(5.0), 1e-12);
  EXPECT_EQ(KGError(b, b), 0.0);
  const ErrorSummary s = SummarizeErrors(b, r);
  EXPECT_NEAR(s.MaxError, 0.1, 1e-12);
  EXPECT_NEAR(s.RMS, std::sqrt(0.01 / 4), 1e-12);
  // A zero spread with a non-zero error is infinite, not NaN.
  Eigen::MatrixXd flat = Eigen::MatrixXd::Ones(2, 3);
  EXPECT_TRUE(std::isinf(KGErrorTemporalMean(flat, flat * 1.1)));
}

TEST(PcaCodec, AFramesPointsAreItsSumsInTheStatedOrderExactly)
{
  // FramePoints sums sum_k c_ik b_k in k order from 0, then adds the mean,
  // whichever vector width the processor runs it with: the same doubles as
  // these plain loops, bit for bit (a file decodes to the same points on
  // every machine), over several blocks of points and an odd tail; the
  // float output is those doubles rounded.
  std::mt19937 rng(17);
  std::normal_distribution<double> value(0.0, 3.0);
  PcaGeometry g;
  const Eigen::Index points = 1000, frames = 4, components = 5;
  g.Mean = Eigen::RowVectorXd::NullaryExpr(3 * frames, [&] { return value(rng); });
  g.Basis = Eigen::MatrixXd::NullaryExpr(3 * frames, components, [&] { return value(rng); });
  g.Coefficients = Eigen::MatrixXd::NullaryExpr(points, components, [&] { return value(rng); });
  std::vector<double> xyz(3 * points);
  std::vector<float> xyzFloat(3 * points);
  for (Eigen::Index f = 0; f < frames; ++f)
  {
    g.FramePoints(f, xyz.data());
    g.FramePointsOf(f, 0, points, xyzFloat.data(), nullptr);
    for (Eigen::Index i = 0; i < points; ++i)
    {
      for (int axis = 0; axis < 3; ++axis)
      {
        double sum = 0.0;
        for (Eigen::Index k = 0; k < components; ++k)
        {
          sum += g.Coefficients(i, k) * g.Basis(3 * f + axis, k);
        }
        sum += g.Mean[3 * f + axis];
        ASSERT_EQ(xyz[3 * i + axis], sum) << i << " " << axis;
        ASSERT_EQ(xyzFloat[3 * i + axis], static_cast<float>(sum)) << i << " " << axis;
      }
    }
  }
}
