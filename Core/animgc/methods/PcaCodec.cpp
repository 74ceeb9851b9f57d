#include "animgc/methods/PcaCodec.h"

#include "animgc/Errors.h"
#include "animgc/analysis/Pca.h"
#include "animgc/coding/Quantizer.h"
#include "animgc/coding/RangeCoder.h"
#include "animgc/parallel/Threads.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <type_traits>
#include <optional>
#include <string>
#include <vector>

namespace animgc
{

namespace
{
/// Quantizes each column of m with its own range, replaces m by the
/// dequantized values, and appends the ranges and the coded levels.
void EncodeColumns(Eigen::MatrixXd& m, int bits, ByteWriter& out, const LevelCoding& coding)
{
  std::vector<UniformQuantizer> quantizers;
  for (Eigen::Index j = 0; j < m.cols(); ++j)
  {
    quantizers.push_back(UniformQuantizer::ForValues(m.col(j).data(), m.rows(), bits));
  }
  WriteQuantizedColumns(quantizers, QuantizeColumns(m, quantizers), bits, out, coding);
}

/// GPCA's bits byte with this flag: a byte of the coefficients' own bits follows the component count (1.9).
constexpr std::uint8_t OwnCoefficientBits = 0x80;

/// Appends the bits (with flags) and the quantized mean; returns the dequantized mean.
Eigen::VectorXd EncodeMean(
  const Eigen::VectorXd& mean, int bits, ByteWriter& out, const LevelCoding& coding, std::uint8_t flags = 0)
{
  Eigen::MatrixXd quantized = mean;
  out.U8(static_cast<std::uint8_t>(bits | flags));
  EncodeColumns(quantized, bits, out, coding);
  return quantized.col(0);
}

/// The eigen-trajectories (3N_f x c) that fit B around mean best for the
/// given coefficients (N_v x c), by least squares: (C^T C)^-1 C^T (B - 1 mean^T).
template <typename Stored>
Eigen::MatrixXd FitEigenTrajectories(const Stored& stored, const Eigen::VectorXd& mean, const Eigen::MatrixXd& coefficients)
{
  const Eigen::Index c = coefficients.cols();
  // C^T B by blocks of rows: no double copy of a float32 B.
  Eigen::MatrixXd projected = Eigen::MatrixXd::Zero(c, stored.cols());
  const Eigen::Index rowsPerBlock = RowsPerBlock(stored.cols());
  for (Eigen::Index first = 0; first < stored.rows(); first += rowsPerBlock)
  {
    const Eigen::Index rows = std::min(rowsPerBlock, stored.rows() - first);
    projected.noalias() += coefficients.middleRows(first, rows).transpose() *
      stored.middleRows(first, rows).template cast<double>();
  }
  projected.noalias() -= coefficients.colwise().sum().transpose() * mean.transpose();
  const Eigen::LDLT<Eigen::MatrixXd> gram(coefficients.transpose() * coefficients);
  return gram.solve(projected).transpose();
}

Eigen::MatrixXd DecodeColumns(
  ByteReader& in, Eigen::Index rows, Eigen::Index cols, int bits, const char* what, const LevelCoding& coding)
{
  std::vector<UniformQuantizer> quantizers(static_cast<std::size_t>(cols));
  for (auto& q : quantizers)
  {
    q.Bits = bits;
    q.Minimum = in.F64();
    q.Maximum = in.F64();
    if (!std::isfinite(q.Minimum) || !std::isfinite(q.Maximum) || q.Maximum < q.Minimum)
    {
      in.Fail(std::string("invalid quantization range of the ") + what);
    }
  }
  const std::uint64_t size = in.Count(1);
  const std::uint8_t* coded = in.Take(size);
  const std::vector<std::vector<std::uint32_t>> levels = DecodeLevelColumns(coded, size,
    static_cast<std::size_t>(cols), static_cast<std::size_t>(rows), bits, coding, std::string("the ") + what);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
  {
    for (Eigen::Index i = 0; i < rows; ++i)
    {
      m(i, j) = quantizers[j].Dequantize(levels[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)]);
    }
  }
  return m;
}
}

std::vector<std::uint32_t> QuantizeColumns(Eigen::MatrixXd& m, const std::vector<UniformQuantizer>& quantizers)
{
  std::vector<std::uint32_t> levels;
  levels.reserve(static_cast<std::size_t>(m.size()));
  for (Eigen::Index j = 0; j < m.cols(); ++j)
  {
    const UniformQuantizer& q = quantizers[static_cast<std::size_t>(j)];
    for (Eigen::Index i = 0; i < m.rows(); ++i)
    {
      const std::uint32_t level = q.Quantize(m(i, j));
      levels.push_back(level);
      m(i, j) = q.Dequantize(level);
    }
  }
  return levels;
}

void WriteQuantizedColumns(const std::vector<UniformQuantizer>& quantizers, const std::vector<std::uint32_t>& levels,
  int bits, ByteWriter& out, const LevelCoding& coding)
{
  for (const UniformQuantizer& q : quantizers)
  {
    out.F64(q.Minimum);
    out.F64(q.Maximum);
  }
  const std::size_t rows = quantizers.empty() ? 0 : levels.size() / quantizers.size();
  std::vector<std::vector<std::uint32_t>> columns;
  for (std::size_t j = 0; j < quantizers.size(); ++j)
  {
    columns.emplace_back(levels.begin() + static_cast<std::ptrdiff_t>(j * rows),
      levels.begin() + static_cast<std::ptrdiff_t>((j + 1) * rows));
  }
  std::vector<const std::vector<std::uint32_t>*> pointers;
  for (const auto& column : columns)
  {
    pointers.push_back(&column);
  }
  out.Blob(EncodeLevelColumns(pointers, bits, coding));
}

void PcaGeometry::FramePoints(Eigen::Index f, double* xyz) const
{
  // Large frames on every core, by pieces of points: each point's sum is
  // the same whichever thread makes it.
  const Eigen::Index n = NumberOfPoints();
  const ScopedThreads threads(n >= 2 * PiecePoints ? DecoderThreads() : 1);
  ForEachRange(n, PiecePoints, [&](std::int64_t first, std::int64_t count) {
    FramePointsOf(f, first, count, xyz, nullptr);
  });
}

namespace
{
/// One component's share of a block of points' x, y, z. Compiled for AVX2
/// as well, chosen when the processor has it: wider vectors of the same
/// IEEE products and sums (no fused multiply-add), so the same values.
[[gnu::target_clones("avx2", "default")]] void AddComponent(const double* __restrict column, double bx, double by,
  double bz, Eigen::Index count, double* __restrict x, double* __restrict y, double* __restrict z)
{
  for (Eigen::Index v = 0; v < count; ++v)
  {
    x[v] += column[v] * bx;
    y[v] += column[v] * by;
    z[v] += column[v] * bz;
  }
}
} // namespace

template <typename Coordinate>
void PcaGeometry::FramePointsOf(Eigen::Index f, Eigen::Index pieceFirst, Eigen::Index pieceSize, Coordinate* xyz,
  const std::int64_t* destination, bool roundToFloat) const
{
  // Points by blocks, components outermost: each step reads a column
  // segment of the coefficients and updates the block's x, y, z, a loop
  // the compiler vectorizes over the points (a general matrix product
  // would pack the N_v x c coefficients again for every frame).
  constexpr Eigen::Index BlockPoints = 256;
  const Eigen::Index c = Basis.cols();
  const double mx = Mean[3 * f], my = Mean[3 * f + 1], mz = Mean[3 * f + 2];
  alignas(64) double x[BlockPoints], y[BlockPoints], z[BlockPoints];
  for (Eigen::Index first = pieceFirst; first < pieceFirst + pieceSize; first += BlockPoints)
  {
    const Eigen::Index count = std::min(BlockPoints, pieceFirst + pieceSize - first);
    std::fill_n(x, count, 0.0);
    std::fill_n(y, count, 0.0);
    std::fill_n(z, count, 0.0);
    for (Eigen::Index k = 0; k < c; ++k)
    {
      AddComponent(Coefficients.col(k).data() + first, Basis(3 * f, k), Basis(3 * f + 1, k), Basis(3 * f + 2, k),
        count, x, y, z);
    }
    for (Eigen::Index v = 0; v < count; ++v)
    {
      x[v] += mx;
      y[v] += my;
      z[v] += mz;
    }
    if (roundToFloat && std::is_same_v<Coordinate, double>)
    {
      // In the block's own arrays: GCC 12's vectorizer dropped the rounding
      // of x and y when it was done in the scattered writes below.
      for (double* coordinates : { x, y, z })
      {
        for (Eigen::Index v = 0; v < count; ++v)
        {
          coordinates[v] = static_cast<float>(coordinates[v]);
        }
      }
    }
    for (Eigen::Index v = 0; v < count; ++v)
    {
      Coordinate* out = xyz + 3 * (destination ? destination[first + v] : first + v);
      out[0] = static_cast<Coordinate>(x[v]);
      out[1] = static_cast<Coordinate>(y[v]);
      out[2] = static_cast<Coordinate>(z[v]);
    }
  }
}
template void PcaGeometry::FramePointsOf(Eigen::Index, Eigen::Index, Eigen::Index, double*, const std::int64_t*, bool) const;
template void PcaGeometry::FramePointsOf(Eigen::Index, Eigen::Index, Eigen::Index, float*, const std::int64_t*, bool) const;

Eigen::MatrixXd PcaGeometry::Trajectories() const
{
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(NumberOfPoints(), Mean.size());
  b.rowwise() = Mean;
  if (Basis.cols() > 0)
  {
    b.noalias() += Coefficients * Basis.transpose();
  }
  return b;
}

template <typename Stored>
PrincipalTrajectories PcaSpectrum(const Stored& stored, const SpectrumNeed& need)
{
  decltype(auto) trajectories = stored.template cast<double>();
  const Eigen::RowVectorXd mean = ColumnMeans(stored);
  const Eigen::Index rows = trajectories.rows(), cols = trajectories.cols();
  if (rows < cols)
  {
    const Eigen::MatrixXd centred = trajectories.rowwise() - mean;
    return ComputePrincipalTrajectories(centred, rows, need);
  }
  // Centred block by block: no second copy of the trajectories.
  const auto centredRows = [&](Eigen::Index first, Eigen::MatrixXd& block)
  { block = trajectories.middleRows(first, block.rows()).rowwise() - mean; };
  return PrincipalTrajectoriesByBlocks(rows, cols, centredRows, cols, nullptr, need);
}

PcaModel EncodePcaModel(
  const Eigen::VectorXd& mean, const PrincipalTrajectories& pca, const Rate& rate, bool predictInTime)
{
  const LevelCoding inTime{ nullptr, predictInTime };
  rate.Validate("PCA");
  const int bits = rate.QuantizationBits;
  PcaModel model;
  // Closed loop: each stage is computed from the already-quantized earlier
  // stages, so quantization errors of the mean and basis are compensated.
  model.Mean = EncodeMean(mean, bits, model.Prefix, inTime);

  const Eigen::Index c = ComponentsAtRate(pca, rate);
  const double total = TotalEnergy(pca);
  model.Components = c;
  model.RetainedEnergyPercent = total > 0.0 ? 100.0 * pca.Eigenvalues.head(c).sum() / total : 100.0;

  model.Basis = pca.Basis.leftCols(c);
  model.Prefix.U32(static_cast<std::uint32_t>(c));
  if (c > 0)
  {
    EncodeColumns(model.Basis, bits, model.Prefix, inTime);
  }
  return model;
}

template <typename Stored>
Eigen::MatrixXd FitPcaCoefficients(const Stored& stored, const PcaModel& model)
{
  decltype(auto) trajectories = stored.template cast<double>();
  // Least squares for the dequantized (slightly non-orthogonal) basis,
  // around the dequantized mean.
  // By blocks of rows: no centred copy of the whole trajectory matrix.
  const Eigen::LDLT<Eigen::MatrixXd> gram(model.Basis.transpose() * model.Basis);
  Eigen::MatrixXd coefficients(trajectories.rows(), model.Basis.cols());
  ForEachRange(trajectories.rows(), RowsPerBlock(trajectories.cols()),
    [&](Eigen::Index first, Eigen::Index rows)
    {
      const Eigen::MatrixXd centred = trajectories.middleRows(first, rows).rowwise() - model.Mean.transpose();
      coefficients.middleRows(first, rows) = gram.solve(model.Basis.transpose() * centred.transpose()).transpose();
    });
  return coefficients;
}

template <typename Stored>
PcaEncoding EncodePcaGeometry(const Stored& stored, const Rate& rate,
  const ProgressCallback& progress, const PrincipalTrajectories* spectrum, const GeometryPrediction& prediction,
  PcaGeometry* decoded)
{
  decltype(auto) trajectories = stored.template cast<double>();
  rate.Validate("PCA");
  ReportProgress(progress, 0.1);
  // The basis comes from the data around its exact mean; the coefficients
  // are fitted to the data around the dequantized mean.
  PrincipalTrajectories computed;
  if (!spectrum)
  {
    computed = PcaSpectrum(stored);
    spectrum = &computed;
  }
  ReportProgress(progress, 0.6);
  PcaModel model = EncodePcaModel(ColumnMeans(stored).transpose(), *spectrum, rate, prediction.InTime);
  ReportProgress(progress, 0.75);
  Eigen::MatrixXd coefficients(trajectories.rows(), 0);
  if (model.Components > 0)
  {
    coefficients = FitPcaCoefficients(stored, model);
    CoefficientCoding coding(prediction);
    EncodeColumns(coefficients, rate.QuantizationBits, model.Prefix, coding.Coding());
  }
  if (decoded)
  {
    // EncodeColumns left every matrix dequantized, as DecodePcaGeometry reads it.
    decoded->Mean = model.Mean.transpose();
    decoded->Basis = model.Basis;
    decoded->Coefficients = std::move(coefficients);
  }
  ReportProgress(progress, 1.0);
  PcaEncoding result;
  result.Payload = std::move(model.Prefix.Data);
  result.Components = model.Components;
  result.RetainedEnergyPercent = model.RetainedEnergyPercent;
  return result;
}

template <typename Stored>
PcaEncoding EncodePcaKeyGeometry(const Stored& stored, const Eigen::MatrixXd& columns, const Rate& rate,
  int coefficientBits, const GeometryPrediction& prediction, PcaGeometry* decoded)
{
  rate.Validate("PCA");
  const int bits = rate.QuantizationBits;
  if (coefficientBits == 0)
  {
    coefficientBits = bits;
  }
  Rate{ 0.0, 0, coefficientBits }.Validate("PCA");
  const LevelCoding inTime{ nullptr, prediction.InTime };
  ByteWriter out;
  const bool ownBits = coefficientBits != bits;
  const Eigen::VectorXd mean =
    EncodeMean(ColumnMeans(stored).transpose(), bits, out, inTime, ownBits ? OwnCoefficientBits : 0);
  Eigen::MatrixXd coefficients = columns;
  ByteWriter coded;
  if (columns.cols() > 0)
  {
    CoefficientCoding coding(prediction);
    EncodeColumns(coefficients, coefficientBits, coded, coding.Coding());
  }
  // The coefficients first, then what fits them: the closed loop runs the other way than GPCA's.
  Eigen::MatrixXd basis = columns.cols() > 0 ? FitEigenTrajectories(stored, mean, coefficients)
                                             : Eigen::MatrixXd(stored.cols(), 0);
  out.U32(static_cast<std::uint32_t>(columns.cols()));
  if (ownBits)
  {
    out.U8(static_cast<std::uint8_t>(coefficientBits));
  }
  if (columns.cols() > 0)
  {
    EncodeColumns(basis, bits, out, inTime);
    out.Raw(coded.Data.data(), coded.Data.size());
  }
  if (decoded)
  {
    decoded->Mean = mean.transpose();
    decoded->Basis = std::move(basis);
    decoded->Coefficients = std::move(coefficients);
  }
  PcaEncoding result;
  result.Payload = std::move(out.Data);
  result.Components = columns.cols();
  return result;
}

template <typename Stored>
PcaEncoding EncodePcaSharedGeometry(const Stored& stored, const PcaGeometry& key, std::uint32_t blocksBack,
  const Rate& rate, const GeometryPrediction& prediction, PcaGeometry* decoded)
{
  rate.Validate("PCA");
  if (blocksBack < 1 || key.NumberOfPoints() != stored.rows())
  {
    throw std::logic_error("a shared-coefficient block needs an earlier key block of its points");
  }
  const int bits = rate.QuantizationBits;
  const LevelCoding inTime{ nullptr, prediction.InTime };
  ByteWriter out;
  out.U32(blocksBack);
  const Eigen::VectorXd mean = EncodeMean(ColumnMeans(stored).transpose(), bits, out, inTime);
  const Eigen::Index c = key.Coefficients.cols();
  Eigen::MatrixXd basis = c > 0 ? FitEigenTrajectories(stored, mean, key.Coefficients) : Eigen::MatrixXd(stored.cols(), 0);
  out.U32(static_cast<std::uint32_t>(c));
  if (c > 0)
  {
    EncodeColumns(basis, bits, out, inTime);
  }
  if (decoded)
  {
    decoded->Mean = mean.transpose();
    decoded->Basis = std::move(basis);
    decoded->Coefficients = key.Coefficients;
  }
  PcaEncoding result;
  result.Payload = std::move(out.Data);
  result.Components = c;
  return result;
}

template <typename Stored>
double ResidualOffCoefficients(const Stored& stored, const Eigen::MatrixXd& coefficients)
{
  if (coefficients.rows() != stored.rows())
  {
    throw std::logic_error("coefficients of other points");
  }
  const Eigen::RowVectorXd mean = ColumnMeans(stored);
  Eigen::MatrixXd centred = coefficients.rowwise() - coefficients.colwise().mean();
  const Eigen::Index c = centred.cols();
  Eigen::MatrixXd projected = Eigen::MatrixXd::Zero(c, stored.cols());
  double energy = 0.0;
  const Eigen::Index rowsPerBlock = RowsPerBlock(stored.cols());
  Eigen::MatrixXd rowsAround;
  for (Eigen::Index first = 0; first < stored.rows(); first += rowsPerBlock)
  {
    const Eigen::Index rows = std::min(rowsPerBlock, stored.rows() - first);
    rowsAround = stored.middleRows(first, rows).template cast<double>().rowwise() - mean;
    energy += rowsAround.squaredNorm();
    projected.noalias() += centred.middleRows(first, rows).transpose() * rowsAround;
  }
  if (c == 0)
  {
    return energy;
  }
  // |P B|^2 = tr(B^T C G^+ C^T B): G's eigen-decomposition, small directions dropped.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> gram(centred.transpose() * centred);
  const Eigen::VectorXd& values = gram.eigenvalues();
  const double floor = values.size() > 0 ? 1e-12 * values.maxCoeff() : 0.0;
  const Eigen::MatrixXd along = gram.eigenvectors().transpose() * projected;
  double explained = 0.0;
  for (Eigen::Index j = 0; j < values.size(); ++j)
  {
    if (values[j] > floor)
    {
      explained += along.row(j).squaredNorm() / values[j];
    }
  }
  return std::max(0.0, energy - explained);
}

template double ResidualOffCoefficients(const Eigen::MatrixXd&, const Eigen::MatrixXd&);
template double ResidualOffCoefficients(const Eigen::MatrixXf&, const Eigen::MatrixXd&);
template PrincipalTrajectories PcaSpectrum(const Eigen::MatrixXd&, const SpectrumNeed&);
template PrincipalTrajectories PcaSpectrum(const Eigen::MatrixXf&, const SpectrumNeed&);
template Eigen::MatrixXd FitPcaCoefficients(const Eigen::MatrixXd&, const PcaModel&);
template Eigen::MatrixXd FitPcaCoefficients(const Eigen::MatrixXf&, const PcaModel&);
template PcaEncoding EncodePcaGeometry(const Eigen::MatrixXd&, const Rate&, const ProgressCallback&,
  const PrincipalTrajectories*, const GeometryPrediction&, PcaGeometry*);
template PcaEncoding EncodePcaGeometry(const Eigen::MatrixXf&, const Rate&, const ProgressCallback&,
  const PrincipalTrajectories*, const GeometryPrediction&, PcaGeometry*);

template PcaEncoding EncodePcaKeyGeometry(
  const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Rate&, int, const GeometryPrediction&, PcaGeometry*);
template PcaEncoding EncodePcaKeyGeometry(
  const Eigen::MatrixXf&, const Eigen::MatrixXd&, const Rate&, int, const GeometryPrediction&, PcaGeometry*);

Eigen::MatrixXd QuantizedCoefficients(const Eigen::MatrixXd& columns, int bits)
{
  Eigen::MatrixXd quantized = columns;
  ByteWriter unused;
  EncodeColumns(quantized, bits, unused, LevelCoding{});
  return quantized;
}
template PcaEncoding EncodePcaSharedGeometry(
  const Eigen::MatrixXd&, const PcaGeometry&, std::uint32_t, const Rate&, const GeometryPrediction&, PcaGeometry*);
template PcaEncoding EncodePcaSharedGeometry(
  const Eigen::MatrixXf&, const PcaGeometry&, std::uint32_t, const Rate&, const GeometryPrediction&, PcaGeometry*);

namespace
{
int CheckedBits(ByteReader& in, int bits)
{
  if (bits < 1 || bits > 24)
  {
    in.Fail("quantization bits " + std::to_string(bits) + " outside 1..24");
  }
  return bits;
}

int DecodeBits(ByteReader& in)
{
  return CheckedBits(in, in.U8());
}
}

std::uint32_t SharedCoefficientsBlocksBack(ByteReader& in)
{
  const std::uint32_t back = in.U32();
  if (back < 1)
  {
    in.Fail("a block cannot take its own coefficients");
  }
  return back;
}

PcaGeometry DecodePcaSharedGeometry(ByteReader& in, Eigen::Index numberOfPoints, Eigen::Index numberOfFrames,
  const GeometryPrediction& prediction, const PcaGeometry& key)
{
  const LevelCoding inTime{ nullptr, prediction.InTime };
  const int bits = DecodeBits(in);
  PcaGeometry g;
  g.Mean = DecodeColumns(in, 3 * numberOfFrames, 1, bits, "mean trajectory", inTime).transpose();
  const std::uint32_t c = in.U32();
  if (key.NumberOfPoints() != numberOfPoints || c > key.Coefficients.cols() || c > in.Remaining() / 16)
  {
    in.Fail(std::to_string(c) + " components of a key block of " + std::to_string(key.Coefficients.cols()) +
      " components and " + std::to_string(key.NumberOfPoints()) + " points, for " + std::to_string(numberOfPoints));
  }
  g.Basis = c > 0 ? DecodeColumns(in, 3 * numberOfFrames, c, bits, "eigen-trajectories", inTime)
                  : Eigen::MatrixXd(3 * numberOfFrames, 0);
  g.Coefficients = key.Coefficients.leftCols(c);
  if (!in.AtEnd())
  {
    in.Fail("unexpected bytes after the geometry");
  }
  return g;
}

PcaGeometry DecodePcaGeometry(
  ByteReader& in, Eigen::Index numberOfPoints, Eigen::Index numberOfFrames, const GeometryPrediction& prediction)
{
  const LevelCoding inTime{ nullptr, prediction.InTime };
  const std::uint8_t bitsByte = in.U8();
  const int bits = CheckedBits(in, bitsByte & ~OwnCoefficientBits);
  PcaGeometry g;
  g.Mean = DecodeColumns(in, 3 * numberOfFrames, 1, bits, "mean trajectory", inTime).transpose();
  const std::uint32_t c = in.U32();
  const int coefficientBits = (bitsByte & OwnCoefficientBits) != 0 ? DecodeBits(in) : bits;
  // Not bounded by 3N_f: a key block codes coefficients for the windows
  // after it too (EncodePcaKeyGeometry). Each column has two ranges of 16
  // bytes, so a corrupt count allocates nothing the payload cannot hold.
  if (c > numberOfPoints || c > in.Remaining() / 32)
  {
    in.Fail("component count " + std::to_string(c) + " exceeds the sequence's " + std::to_string(numberOfPoints) + " points");
  }
  if (c > 0)
  {
    g.Basis = DecodeColumns(in, 3 * numberOfFrames, c, bits, "eigen-trajectories", inTime);
    CoefficientCoding coding(prediction);
    g.Coefficients = DecodeColumns(in, numberOfPoints, c, coefficientBits, "coefficients", coding.Coding());
  }
  else
  {
    g.Basis.resize(3 * numberOfFrames, 0);
    g.Coefficients.resize(numberOfPoints, 0);
  }
  if (!in.AtEnd())
  {
    in.Fail("unexpected bytes after the geometry");
  }
  return g;
}

} // namespace animgc
