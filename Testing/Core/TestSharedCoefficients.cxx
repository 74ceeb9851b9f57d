// Windows sharing the first window's coefficients (two passes): the
// Frequent Directions sketch against its guarantee, and files whose later
// windows code no coefficients (GPCS) against independent windows and one block.
#include "TestSupport.h"

#include "animgc/Errors.h"
#include "animgc/analysis/FrequentDirections.h"
#include "animgc/encoder/RateControl.h"
#include "animgc/encoder/SharedCoefficients.h"
#include "animgc/file/FileReader.h"
#include "animgc/format/Container.h"
#include "animgc/methods/PcaCodec.h"
#include "animgc/metrics/KGError.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <gtest/gtest.h>

#include <functional>
#include <random>

using namespace animgc;

namespace
{
Eigen::MatrixXd RandomMatrix(Eigen::Index rows, Eigen::Index cols, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i)
  {
    m.data()[i] = normal(rng);
  }
  return m;
}

/// S S^T of a sketch, from its directions.
Eigen::MatrixXd SketchGram(const FrequentDirections& sketch)
{
  const FrequentDirections::Directions d = sketch.Leading();
  return d.Vectors * d.SquaredValues.asDiagonal() * d.Vectors.transpose();
}

void AppendInPieces(FrequentDirections& sketch, const Eigen::MatrixXd& a, Eigen::Index piece)
{
  for (Eigen::Index first = 0; first < a.cols(); first += piece)
  {
    sketch.Append(a.middleCols(first, std::min(piece, a.cols() - first)));
  }
}

/// The frames of b (N_v x 3 frames) cut into windows of framesPerWindow
/// frames on these cells, as BlockSequenceBuilder marks them.
std::vector<Sequence> CutIntoWindows(const Eigen::MatrixXd& b, const Topology& cells, int framesPerWindow)
{
  const int frames = static_cast<int>(b.cols() / 3);
  std::vector<Sequence> windows;
  for (int first = 0; first < frames; first += framesPerWindow)
  {
    const int count = std::min(framesPerWindow, frames - first);
    Sequence w;
    w.NumberOfPoints = b.rows();
    w.Cells = cells;
    w.PointType = ScalarType::Double;
    w.Trajectories = Eigen::MatrixXd(b.middleCols(3 * first, 3 * count));
    for (int f = first; f < first + count; ++f)
    {
      w.Times.push_back(0.1 * f);
    }
    w.ContinuesPreviousCells = first > 0;
    windows.push_back(std::move(w));
  }
  return windows;
}

/// A sheet of nx x ny points waving over frames, cut into windows of
/// framesPerWindow frames.
std::vector<Sequence> SheetWindows(int nx, int ny, int frames, int framesPerWindow, Sequence* whole)
{
  const Eigen::MatrixXd b = test::WavingSheet(nx, ny, frames);
  whole->NumberOfPoints = nx * ny;
  whole->Cells = test::GridTriangles(nx, ny);
  whole->PointType = ScalarType::Double;
  whole->Trajectories = b;
  std::vector<Sequence> windows = CutIntoWindows(b, whole->Cells, framesPerWindow);
  whole->Times.clear();
  for (int f = 0; f < frames; ++f)
  {
    whole->Times.push_back(0.1 * f);
  }
  return windows;
}

std::size_t CountChunks(const CompressedFile& f, const std::string& type)
{
  return static_cast<std::size_t>(std::count_if(
    f.Chunks.begin(), f.Chunks.end(), [&](const ChunkSummary& c) { return c.Type == type; }));
}

Eigen::MatrixXd AllFrames(const CompressedFile& f)
{
  Eigen::MatrixXd b(f.Blocks.front().Header.NumberOfPoints, 3 * f.NumberOfFrames());
  for (std::size_t k = 0; k < f.Blocks.size(); ++k)
  {
    b.middleCols(3 * f.FirstFrame[k], 3 * f.Blocks[k].NumberOfFrames()) = f.Blocks[k].Trajectories();
  }
  return b;
}
}

TEST(FrequentDirections, TheSketchLosesNoMoreThanItsBound)
{
  // A decaying spectrum plus noise, appended a few columns at a time.
  const Eigen::Index rows = 120, cols = 300, directions = 12;
  Eigen::MatrixXd a = RandomMatrix(rows, 20, 1) * Eigen::VectorXd::LinSpaced(20, 3.0, 0.1).asDiagonal() *
    RandomMatrix(20, cols, 2);
  a += 0.05 * RandomMatrix(rows, cols, 3);
  FrequentDirections sketch(rows, directions);
  AppendInPieces(sketch, a, 7);
  EXPECT_NEAR(sketch.AppendedEnergy(), a.squaredNorm(), 1e-9 * a.squaredNorm());
  const Eigen::MatrixXd lost = a * a.transpose() - SketchGram(sketch);
  const Eigen::VectorXd lostEigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(lost).eigenvalues();
  const double scale = a.squaredNorm();
  EXPECT_GE(lostEigenvalues.minCoeff(), -1e-9 * scale); // the sketch never adds
  EXPECT_LE(lostEigenvalues.maxCoeff(), sketch.LostEnergyBound() * (1.0 + 1e-9));
  // |A - A_k|_F^2 / (L - k) for every k < L (Ghashami et al. 2016, Theorem 1.1).
  const Eigen::VectorXd singular = Eigen::JacobiSVD<Eigen::MatrixXd>(a).singularValues();
  EXPECT_GT(sketch.LostEnergyBound(), 0.0); // the sketch did shrink
  for (Eigen::Index k = 0; k < directions; ++k)
  {
    const double tail = singular.tail(singular.size() - k).squaredNorm();
    EXPECT_LE(lostEigenvalues.maxCoeff(), tail / static_cast<double>(directions - k) * (1.0 + 1e-9)) << k;
  }
}

TEST(FrequentDirections, AMatrixOfFewerDirectionsIsKeptExactly)
{
  const Eigen::MatrixXd a = RandomMatrix(80, 5, 4) * RandomMatrix(5, 200, 5);
  FrequentDirections sketch(80, 8);
  AppendInPieces(sketch, a, 9);
  const Eigen::MatrixXd gram = a * a.transpose();
  EXPECT_LE((gram - SketchGram(sketch)).norm(), 1e-9 * gram.norm());
  EXPECT_EQ(sketch.Leading().SquaredValues.size(), 5);
}

TEST(SharedCoefficients, LaterWindowsCodeNoCoefficientsAndTheTargetHolds)
{
  Sequence whole;
  const std::vector<Sequence> windows = SheetWindows(40, 30, 100, 20, &whole);
  EncoderOptions options;
  options.Codec = Method::PCA;
  RateTarget target;
  target.KGError = 1.0;
  BlockStreamEncoder independent(options, target), shared(options, target);
  CoefficientSketch sketch;
  for (const Sequence& w : windows)
  {
    sketch.Add(w);
  }
  shared.ShareCoefficients(sketch.Directions());
  for (const Sequence& w : windows)
  {
    independent.Add(w);
    shared.Add(w);
  }
  const RateOutcome alone = independent.Finish(), together = shared.Finish();
  const auto bytes = std::make_shared<const Bytes>(together.File.File);
  const CompressedFile file = CompressedFile::FromBytes(*bytes);
  ASSERT_EQ(file.Blocks.size(), windows.size());
  EXPECT_EQ(CountChunks(file, chunk::PcaGeometry), 1u);
  EXPECT_EQ(CountChunks(file, chunk::SharedPcaGeometry), windows.size() - 1);
  // The target holds over the decoded file, measured here on its frames.
  const double kg = KGError(test::WavingSheet(40, 30, 100), AllFrames(file));
  EXPECT_LE(kg, 1.0);
  EXPECT_NEAR(kg, together.Errors.KGError, 1e-9);
  // Coefficients once instead of once per window.
  const std::uint64_t oneBlock = EncodeToTarget(whole, options, target).File.File.size();
  EXPECT_LT(bytes->size(), alone.File.File.size() / 2);
  EXPECT_LT(static_cast<double>(bytes->size()), 1.5 * static_cast<double>(oneBlock)) << oneBlock;
  // Opened lazily, any block decodes first (its key block before it).
  CompressedFile lazy = CompressedFile::Open(bytes);
  for (std::size_t b = windows.size(); b-- > 1;)
  {
    EXPECT_TRUE(lazy.Blocks[b].GeometryDeferred());
    EXPECT_EQ(lazy.Blocks[b].CoefficientsBlock, 0);
    lazy.DecodeBlock(b);
    EXPECT_EQ(lazy.Blocks[b].Trajectories(), file.Blocks[b].Trajectories()) << b;
  }
}

namespace
{
/// The file with the payload of its n-th GPCS chunk edited.
Bytes WithSharedPayload(const Bytes& file, std::size_t n, const std::function<void(Bytes&)>& edit)
{
  ContainerWriter rewritten;
  std::size_t seen = 0;
  for (const Chunk& c : ParseContainer(file))
  {
    Bytes payload(c.Payload, c.Payload + c.Size);
    if (c.Type == chunk::SharedPcaGeometry && seen++ == n)
    {
      edit(payload);
    }
    rewritten.Add(c.Type.c_str(), payload);
  }
  return rewritten.Finish();
}

/// The file with the blocks-back field of its n-th GPCS chunk replaced.
Bytes WithBlocksBack(const Bytes& file, std::size_t n, std::uint32_t back)
{
  return WithSharedPayload(file, n, [back](Bytes& payload)
    {
      for (int i = 0; i < 4; ++i)
      {
        payload[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(back >> (8 * i));
      }
    });
}

void ExpectRefused(const Bytes& file, const std::string& words)
{
  for (bool lazily : { false, true })
  {
    try
    {
      if (lazily)
      {
        CompressedFile f = CompressedFile::Open(std::make_shared<const Bytes>(file));
        for (std::size_t b = 0; b < f.Blocks.size(); ++b)
        {
          f.DecodeBlock(b);
        }
      }
      else
      {
        CompressedFile::FromBytes(file);
      }
      ADD_FAILURE() << "read a file whose block takes coefficients it cannot (" << words << ")";
    }
    catch (const FormatError& e)
    {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  }
}
}

TEST(SharedCoefficients, ABlockTakesTheCoefficientsOfAnEarlierKeyBlockOnly)
{
  Sequence whole;
  const std::vector<Sequence> windows = SheetWindows(14, 12, 30, 10, &whole);
  CoefficientSketch sketch;
  for (const Sequence& w : windows)
  {
    sketch.Add(w);
  }
  BlockStreamEncoder stream({}, {});
  stream.ShareCoefficients(sketch.Directions());
  for (const Sequence& w : windows)
  {
    stream.Add(w);
  }
  const Bytes file = stream.Finish().File.File;
  ASSERT_EQ(CountChunks(CompressedFile::FromBytes(file), chunk::SharedPcaGeometry), 2u);
  // The third block takes the first's (2 back); its own, the second's (a
  // block that takes coefficients itself) or a block before the file: refused.
  EXPECT_NO_THROW(CompressedFile::FromBytes(WithBlocksBack(file, 1, 2)));
  ExpectRefused(WithBlocksBack(file, 1, 0), "its own coefficients");
  ExpectRefused(WithBlocksBack(file, 1, 1), "codes none of its own");
  ExpectRefused(WithBlocksBack(file, 1, 3), "codes none of its own");
  // A block of both chunks cannot be a key: the decodes would chain.
  ContainerWriter both;
  std::size_t blocks = 0;
  Bytes keyPayload;
  const Bytes third = WithBlocksBack(file, 1, 1); // the chunks point into it
  for (const Chunk& c : ParseContainer(third))
  {
    blocks += c.Type == chunk::Header || c.Type == chunk::Block;
    if (c.Type == chunk::PcaGeometry)
    {
      keyPayload.assign(c.Payload, c.Payload + c.Size);
    }
    if (c.Type == chunk::SharedPcaGeometry && blocks == 2)
    {
      both.Add(chunk::PcaGeometry, keyPayload);
    }
    both.Add(c.Type.c_str(), Bytes(c.Payload, c.Payload + c.Size));
  }
  // (Read whole, block 1's two geometry chunks fail first, however they do.)
  ExpectRefused(both.Finish(), "");
  // GPCA's own-coefficient-bits flag has no place in a GPCS's bits byte.
  ExpectRefused(WithSharedPayload(file, 0, [](Bytes& payload) { payload[4] |= 0x80; }), "quantization bits");
  // One window alone: nothing to share, no sketch directions.
  CoefficientSketch one;
  one.Add(windows.front());
  EXPECT_EQ(one.Directions(), nullptr);
}

TEST(SharedCoefficients, TheResidualOffCoefficientsIsTheLeastSquaresFitsError)
{
  // A second implementation: B fitted to [1 C] by a QR least-squares solve.
  const Eigen::MatrixXd b = RandomMatrix(60, 24, 6) + 5.0 * Eigen::MatrixXd::Ones(60, 24);
  Eigen::MatrixXd c = RandomMatrix(60, 4, 7);
  c.col(3) = c.col(1) + 1e-14 * c.col(2); // a dependent column counts once
  Eigen::MatrixXd design(60, 4);
  design << Eigen::VectorXd::Ones(60), c.leftCols(3);
  const Eigen::MatrixXd fit = design * design.colPivHouseholderQr().solve(b);
  const double residual = (b - fit).squaredNorm();
  EXPECT_NEAR(ResidualOffCoefficients(b, c), residual, 1e-9 * residual);
  EXPECT_NEAR(ResidualOffCoefficients(Eigen::MatrixXf(b.cast<float>()), c), residual, 1e-5 * residual);
  // No coefficients: the spread around the column means.
  EXPECT_NEAR(ResidualOffCoefficients(b, Eigen::MatrixXd(60, 0)), (b.rowwise() - b.colwise().mean()).squaredNorm(),
    1e-9 * b.squaredNorm());
}

TEST(SharedCoefficients, AnExactSketchEstimatesTheWindowsResidualExactly)
{
  // Windows of a rank-5 motion: a sketch of 8 directions is exact (no
  // shrink), so its estimate of the residual off any coefficients is the
  // windows' own, measured window by window.
  const std::vector<Sequence> windows = CutIntoWindows(RandomMatrix(50, 5, 8) * RandomMatrix(5, 60, 9), {}, 5);
  CoefficientSketch sketch(8);
  for (const Sequence& w : windows)
  {
    sketch.Add(w);
  }
  const std::shared_ptr<const SequenceDirections> d = sketch.Directions();
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->Frames, 20);
  EXPECT_LE(d->ShrunkEnergy, 1e-9 * d->SequenceEnergy);
  for (int bits : { 4, 8, 16 })
  {
    const Eigen::MatrixXd key = QuantizedCoefficients(d->Columns.leftCols(3), bits);
    double measured = 0.0;
    for (const Sequence& w : windows)
    {
      measured += ResidualOffCoefficients(w.Trajectories.ToDouble(), key);
    }
    EXPECT_NEAR(EstimatedResidualOff(*d, key), measured, 1e-9 * d->SequenceEnergy) << bits;
  }
}

TEST(SharedCoefficients, AKeyCodesItsCoefficientsAtTheirOwnBits)
{
  const Eigen::MatrixXd b = RandomMatrix(40, 30, 10);
  const Eigen::MatrixXd columns = RandomMatrix(40, 6, 11);
  Rate rate;
  rate.QuantizationBits = 12;
  PcaGeometry coded;
  const PcaEncoding key = EncodePcaKeyGeometry(b, columns, rate, 5, {}, &coded);
  EXPECT_EQ(key.Payload.front(), 12 + 128); // the flag: a byte of the coefficients' bits follows the count
  ByteReader reader(key.Payload.data(), key.Payload.size(), "key");
  const PcaGeometry decoded = DecodePcaGeometry(reader, 40, 10);
  EXPECT_EQ(decoded.Coefficients, coded.Coefficients);
  EXPECT_EQ(decoded.Basis, coded.Basis);
  // Within half a step of 5 bits of each column's range, and at most 2^5 values.
  for (Eigen::Index j = 0; j < columns.cols(); ++j)
  {
    const double step = (columns.col(j).maxCoeff() - columns.col(j).minCoeff()) / 31.0;
    EXPECT_LE((decoded.Coefficients.col(j) - columns.col(j)).cwiseAbs().maxCoeff(), 0.5 * step * (1.0 + 1e-9));
    std::vector<double> values(decoded.Coefficients.col(j).data(), decoded.Coefficients.col(j).data() + 40);
    std::sort(values.begin(), values.end());
    EXPECT_LE(std::unique(values.begin(), values.end()) - values.begin(), 32);
  }
  EXPECT_EQ(decoded.Coefficients, QuantizedCoefficients(columns, 5));
  // The same bits as the rate's: no flag, GPCA as before 1.9.
  EXPECT_EQ(EncodePcaKeyGeometry(b, columns, rate, 12).Payload, EncodePcaKeyGeometry(b, columns, rate).Payload);
  EXPECT_EQ(EncodePcaKeyGeometry(b, columns, rate).Payload.front(), 12);
  // A corrupt byte of the coefficients' bits is refused.
  Bytes corrupt = key.Payload;
  // bits, the mean's range and coded length and bytes, the count: then the coefficients' bits.
  ByteReader prefix(key.Payload.data(), key.Payload.size(), "key");
  prefix.U8();
  for (int i = 0; i < 2; ++i)
  {
    prefix.F64();
  }
  const std::uint64_t meanBytes = prefix.U64();
  const std::size_t bitsAt = 1 + 16 + 8 + static_cast<std::size_t>(meanBytes) + 4;
  ASSERT_EQ(corrupt[bitsAt], 5);
  for (std::uint8_t bad : { 0, 25 })
  {
    corrupt[bitsAt] = bad;
    ByteReader r(corrupt.data(), corrupt.size(), "key");
    EXPECT_THROW(DecodePcaGeometry(r, 40, 10), FormatError) << int(bad);
  }
}

TEST(SharedCoefficients, TheSketchTakesAQuarterOfTheWritersBudgetAtMost)
{
  // 1,200 points within 1 MiB: the sketch's peak, 5 doubles a point and
  // direction, may take 256 KiB, so 5 directions (240,000 bytes), not 6.
  Sequence whole;
  const std::vector<Sequence> windows = SheetWindows(40, 30, 60, 20, &whole);
  CoefficientSketch sketch(CoefficientSketch::DefaultDirections, 1024.0 * 1024.0);
  for (const Sequence& w : windows)
  {
    sketch.Add(w);
  }
  const std::shared_ptr<const SequenceDirections> d = sketch.Directions();
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->Columns.cols(), 5);
  // Fewer directions than the target needs: the file still meets it.
  RateTarget target;
  target.KGError = 0.5;
  BlockStreamEncoder stream({}, target);
  stream.ShareCoefficients(d);
  for (const Sequence& w : windows)
  {
    stream.Add(w);
  }
  const CompressedFile file = CompressedFile::FromBytes(stream.Finish().File.File);
  EXPECT_LE(KGError(test::WavingSheet(40, 30, 60), AllFrames(file)), 0.5);
  // No budget: the default directions (as many as the motion has, at most).
  CoefficientSketch unbounded;
  for (const Sequence& w : windows)
  {
    unbounded.Add(w);
  }
  EXPECT_GT(unbounded.Directions()->Columns.cols(), 5);
  // Directions of another motion (rank 5: its own residual is nothing):
  // the key cannot meet the target on its window, so no window shares them.
  CoefficientSketch elsewhere;
  for (const Sequence& w : CutIntoWindows(RandomMatrix(1200, 5, 12) * RandomMatrix(5, 60, 13), {}, 10))
  {
    elsewhere.Add(w);
  }
  BlockStreamEncoder misled({}, target);
  misled.ShareCoefficients(elsewhere.Directions());
  for (const Sequence& w : windows)
  {
    misled.Add(w);
  }
  const CompressedFile alone = CompressedFile::FromBytes(misled.Finish().File.File);
  EXPECT_EQ(CountChunks(alone, chunk::SharedPcaGeometry), 0u);
  EXPECT_LE(KGError(test::WavingSheet(40, 30, 60), AllFrames(alone)), 0.5);
}
