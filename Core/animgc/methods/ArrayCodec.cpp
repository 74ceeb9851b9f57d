#include "animgc/methods/ArrayCodec.h"

#include "animgc/analysis/Pca.h"
#include "animgc/Errors.h"
#include "animgc/coding/RangeCoder.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

namespace animgc
{

namespace
{
// The residual step leaves the bound a margin for the rounding of the
// prediction (the decoder computes it with the same code, in the same order).
constexpr double StepShrink = 1.0 - 1.0 / (1 << 20);
// Bounds finer than this fraction of the range are stored losslessly: the
// levels must fit the integer coder, and float32 values hold no more.
constexpr double FinestRelativeBound = 1.0 / (1 << 26);
constexpr int MaxBasisVectors = 128;
constexpr Eigen::Index MaxPcaColumns = 4096; // the Gram matrix of more columns is not worth it
// Quantization of the prediction, as fractions of the bound: coarse enough
// to cost little, fine enough that the residual stays near the bound
// (measured on plate, docs/DECISIONS.md).
constexpr double BasisStepOfBound = 0.125;  // at the basis vector's largest coefficient
constexpr double CoefficientStepOfBound = 2.0;
constexpr double MeanStepOfBound = 0.5;
constexpr double LargestLevel = double(1 << 27);
constexpr std::uint64_t MaxValues = std::uint64_t(1) << 34; // per array and block
// Frames whose residual levels share one range-coder stream: the adaptive
// models learn once per group instead of once per frame (2.6 % smaller on
// plate), and a frame decodes with at most FramesPerStream - 1 others.
constexpr std::int64_t FramesPerStream = 16;
constexpr std::uint32_t MaxFramesPerStream = 1u << 16;

bool IsIdName(const std::string& name)
{
  return name == "GlobalIds" || name == "GlobalPointIds" || name == "GlobalCellIds" || name == "PedigreeIds" ||
    name.rfind("vtkOriginal", 0) == 0 || name == "vtkGhostType" || name == "vtkValidPointMask";
}

/// value in the array's type, as the reader outputs it.
double Rounded(double value, ScalarType type)
{
  return type == ScalarType::Float ? static_cast<double>(static_cast<float>(value)) : value;
}

std::uint32_t Signed(std::int64_t v)
{
  return ZigZag(static_cast<std::int32_t>(v));
}

/// The bits an adaptive integer coder spends on a set of levels, estimated
/// from their bit lengths (IntegerModel codes the length, then the bits
/// below the leading one).
class LevelCost
{
public:
  void Add(std::int64_t level)
  {
    std::uint32_t z = Signed(level);
    int length = 0;
    while (z)
    {
      ++length;
      z >>= 1;
    }
    ++Lengths[static_cast<std::size_t>(length)];
  }
  double Bits() const
  {
    double n = 0.0, bits = 0.0;
    for (std::size_t l = 0; l < Lengths.size(); ++l)
    {
      n += static_cast<double>(Lengths[l]);
      bits += static_cast<double>(Lengths[l]) * static_cast<double>(l > 0 ? l - 1 : 0);
    }
    for (std::int64_t c : Lengths)
    {
      if (c > 0)
      {
        bits -= static_cast<double>(c) * std::log2(static_cast<double>(c) / n);
      }
    }
    return bits;
  }

private:
  std::array<std::int64_t, 34> Lengths{};
};

/// Cost of columns x n levels coded in one stream, as they are and as
/// differences from the previous entry of their column: {as is, differences}.
template <typename Levels>
std::array<double, 2> ColumnCosts(std::int64_t columns, std::int64_t n, const Levels& level)
{
  LevelCost plain, differences;
  for (std::int64_t col = 0; col < columns; ++col)
  {
    std::int64_t previous = 0;
    for (std::int64_t i = 0; i < n; ++i)
    {
      const std::int64_t l = level(col, i);
      plain.Add(l);
      differences.Add(l - previous);
      previous = l;
    }
  }
  return { plain.Bits(), differences.Bits() };
}

/// Levels coded with three adaptive models chosen by the previous symbol's size.
class LevelCoder
{
public:
  void Encode(RangeEncoder& encoder, std::int64_t level)
  {
    const std::uint32_t z = Signed(level);
    Models[Context].Encode(encoder, z);
    Context = z == 0 ? 0 : z < 5 ? 1 : 2;
  }
  std::int64_t Decode(RangeDecoder& decoder)
  {
    const std::uint32_t z = Models[Context].Decode(decoder);
    Context = z == 0 ? 0 : z < 5 ? 1 : 2;
    return UnZigZag(z);
  }

private:
  std::array<IntegerModel, 3> Models;
  int Context = 0;
};

/// The prediction of value (row, col) from the dequantized mean, basis and
/// coefficients: one function for the encoder and the decoder, so that both
/// round alike.
inline double Predict(const std::vector<double>& mean, const std::vector<double>& basis,
  const std::vector<double>& coefficients, int k, std::int64_t row, std::int64_t col)
{
  double p = mean[static_cast<std::size_t>(col)];
  const double* b = basis.data() + col * k;
  const double* c = coefficients.data() + row * k;
  for (int j = 0; j < k; ++j)
  {
    p += c[j] * b[j];
  }
  return p;
}

/// Codes ints (any count) with one adaptive model, as they are or as
/// differences from the previous one.
Bytes EncodeLevels(const std::vector<std::int64_t>& levels, bool differences)
{
  RangeEncoder encoder;
  LevelCoder coder;
  std::int64_t previous = 0;
  for (std::int64_t l : levels)
  {
    coder.Encode(encoder, differences ? l - previous : l);
    previous = l;
  }
  return encoder.Finish();
}

std::vector<std::int64_t> DecodeLevels(ByteReader& r, std::size_t count, bool differences, const std::string& what)
{
  const Bytes stream = r.Blob();
  if (count > stream.size() * MaxSymbolsPerByte(1) + 64)
  {
    r.Fail("too many " + what + " for their stream");
  }
  RangeDecoder decoder(stream.data(), stream.size(), what);
  LevelCoder coder;
  std::vector<std::int64_t> levels(count);
  std::int64_t previous = 0;
  for (std::int64_t& l : levels)
  {
    l = coder.Decode(decoder) + (differences ? previous : 0);
    if (std::abs(l) > static_cast<std::int64_t>(4 * LargestLevel))
    {
      r.Fail("a level of the " + what + " is out of range");
    }
    previous = l;
  }
  return levels;
}

struct Escape
{
  std::int64_t Position; // within the frame: component * tuples + tuple
  double Value;
};
} // namespace

bool MayBeBounded(const ArrayTrack& track)
{
  const ArrayInfo& info = track.Info;
  constexpr std::uint8_t globalIds = 5, pedigreeIds = 6;
  return !track.Constant && (info.Type == ScalarType::Float || info.Type == ScalarType::Double) &&
    (info.Where == Association::Point || info.Where == Association::Cell) && info.Role != globalIds &&
    info.Role != pedigreeIds && !IsIdName(info.Name) && !track.Frames.empty();
}

std::optional<Bytes> EncodeBoundedArray(const ArrayTrack& track, double bound)
{
  const ScalarType type = track.Info.Type;
  const std::int64_t frames = static_cast<std::int64_t>(track.Frames.size());
  const std::int64_t tuples = track.Frames.front().Tuples;
  const int c = track.Info.Components;
  const std::int64_t cols = frames * c;
  if (!(bound > 0.0) || !std::isfinite(bound) || tuples <= 0 || !MayBeBounded(track))
  {
    return std::nullopt;
  }
  for (const ArrayValues& v : track.Frames)
  {
    if (v.Tuples != tuples)
    {
      return std::nullopt;
    }
  }
  // Trajectory matrix, a column per (frame, component); non-finite values are
  // stored exactly and replaced by the column's finite mean for the analysis.
  Eigen::MatrixXd x(tuples, cols);
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
  std::vector<std::uint8_t> finite(static_cast<std::size_t>(tuples * cols), 1);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(cols);
  for (std::int64_t f = 0; f < frames; ++f)
  {
    for (int k = 0; k < c; ++k)
    {
      const std::int64_t col = f * c + k;
      std::int64_t count = 0;
      for (std::int64_t i = 0; i < tuples; ++i)
      {
        const double v =
          NumericValue(type, track.Frames[static_cast<std::size_t>(f)].Values, static_cast<std::size_t>(i * c + k));
        if (std::isfinite(v))
        {
          x(i, col) = v;
          mean(col) += v;
          ++count;
          lowest = std::min(lowest, v);
          highest = std::max(highest, v);
        }
        else
        {
          finite[static_cast<std::size_t>(col * tuples + i)] = 0;
        }
      }
      mean(col) = count ? mean(col) / static_cast<double>(count) : 0.0;
      for (std::int64_t i = 0; i < tuples; ++i)
      {
        if (!finite[static_cast<std::size_t>(col * tuples + i)])
        {
          x(i, col) = mean(col);
        }
      }
    }
  }
  const double range = highest - lowest;
  if (!(lowest <= highest) || !std::isfinite(range) || range * FinestRelativeBound > bound)
  {
    return std::nullopt; // no finite value, or a bound the levels cannot reach
  }
  const double step = 2.0 * bound * StepShrink;

  // The mean, quantized from the lowest value, as the decoder has it.
  const double meanStep = MeanStepOfBound * bound;
  std::vector<std::int64_t> meanLevels(static_cast<std::size_t>(cols));
  std::vector<double> meanValues(static_cast<std::size_t>(cols));
  for (std::int64_t col = 0; col < cols; ++col)
  {
    meanLevels[static_cast<std::size_t>(col)] = std::llround((mean(col) - lowest) / meanStep);
    meanValues[static_cast<std::size_t>(col)] = lowest + static_cast<double>(meanLevels[static_cast<std::size_t>(col)]) * meanStep;
    x.col(col).array() -= meanValues[static_cast<std::size_t>(col)];
  }

  // The number of basis vectors: the smallest estimated payload, from the
  // residuals of the exact projections (their quantization adds little).
  int k = 0;
  Eigen::MatrixXd basis;
  const Eigen::Index largestK = std::min<Eigen::Index>({ MaxBasisVectors, cols, tuples - 1 });
  if (cols <= MaxPcaColumns && largestK > 0)
  {
    // The spectrum of the values in units of their range: squares of values
    // near 1e300 would overflow.
    const double unit = range > 0.0 ? range : 1.0;
    x /= unit;
    basis = ComputePrincipalTrajectories(x, largestK).Basis;
    x *= unit;
    const Eigen::MatrixXd projected = x * basis;
    Eigen::MatrixXd residual = x;
    double best = std::numeric_limits<double>::infinity();
    double sideBits = 0.0;
    for (Eigen::Index j = 0; j <= basis.cols(); ++j)
    {
      const bool candidate = j <= 2 || j == basis.cols() || (j & (j - 1)) == 0 || j % 16 == 0 || (j < 64 && j % 4 == 0);
      if (candidate)
      {
        double bits = sideBits;
        const auto costs = ColumnCosts(cols, tuples, [&](std::int64_t col, std::int64_t i)
          { return std::llround(std::clamp(residual(i, col) / step, -LargestLevel, LargestLevel)); });
        bits += std::min(costs[0], costs[1]);
        if (bits < best)
        {
          best = bits;
          k = static_cast<int>(j);
        }
      }
      if (j == basis.cols())
      {
        break;
      }
      const double largest = projected.col(j).cwiseAbs().maxCoeff();
      const double coefficientStep = std::max(CoefficientStepOfBound * bound, largest / LargestLevel);
      const auto costs = ColumnCosts(
        1, tuples, [&](std::int64_t, std::int64_t i) { return std::llround(projected(i, j) / coefficientStep); });
      // The basis vector's levels, differences in time: about log2 of their spread.
      const double basisLevels = largest / (BasisStepOfBound * bound);
      sideBits += std::min(costs[0], costs[1]) + static_cast<double>(cols) * std::max(1.0, std::log2(1.0 + basisLevels) - 2.0);
      residual.noalias() -= projected.col(j) * basis.col(j).transpose();
    }
  }

  // The quantized basis and the coefficients fitted to it.
  std::vector<double> basisValues(static_cast<std::size_t>(cols * k));
  std::vector<double> basisSteps(static_cast<std::size_t>(k)), coefficientSteps(static_cast<std::size_t>(k));
  std::vector<std::int64_t> basisLevels(static_cast<std::size_t>(cols * k));
  std::vector<std::vector<std::int64_t>> coefficientLevels(static_cast<std::size_t>(k));
  std::vector<std::uint8_t> coefficientDifferences(static_cast<std::size_t>(k));
  std::vector<double> coefficientValues(static_cast<std::size_t>(tuples * k));
  if (k > 0)
  {
    Eigen::MatrixXd quantizedBasis(cols, k);
    const Eigen::MatrixXd projected = x * basis.leftCols(k);
    for (int j = 0; j < k; ++j)
    {
      const double largest = std::max(projected.col(j).cwiseAbs().maxCoeff(), bound);
      basisSteps[static_cast<std::size_t>(j)] = std::max(BasisStepOfBound * bound / largest, 1.0 / LargestLevel);
      for (Eigen::Index col = 0; col < cols; ++col)
      {
        const std::int64_t l = std::llround(basis(col, j) / basisSteps[static_cast<std::size_t>(j)]);
        basisLevels[static_cast<std::size_t>(j * cols + col)] = l;
        quantizedBasis(col, j) = static_cast<double>(l) * basisSteps[static_cast<std::size_t>(j)];
        basisValues[static_cast<std::size_t>(col * k + j)] = quantizedBasis(col, j);
      }
    }
    const Eigen::MatrixXd gram = quantizedBasis.transpose() * quantizedBasis;
    const Eigen::MatrixXd fitted = gram.ldlt().solve(quantizedBasis.transpose() * x.transpose()).transpose();
    for (int j = 0; j < k; ++j)
    {
      const double largest = fitted.col(j).cwiseAbs().maxCoeff();
      const double s = std::max(CoefficientStepOfBound * bound, largest / LargestLevel);
      coefficientSteps[static_cast<std::size_t>(j)] = s;
      auto& levels = coefficientLevels[static_cast<std::size_t>(j)];
      levels.resize(static_cast<std::size_t>(tuples));
      for (std::int64_t i = 0; i < tuples; ++i)
      {
        levels[static_cast<std::size_t>(i)] = std::llround(fitted(i, j) / s);
        coefficientValues[static_cast<std::size_t>(i * k + j)] = static_cast<double>(levels[static_cast<std::size_t>(i)]) * s;
      }
      const auto costs =
        ColumnCosts(1, tuples, [&](std::int64_t, std::int64_t i) { return levels[static_cast<std::size_t>(i)]; });
      coefficientDifferences[static_cast<std::size_t>(j)] = costs[1] < costs[0] ? 1 : 0;
    }
  }
  x.resize(0, 0);
  basis.resize(0, 0);

  // Residual levels, column by column, and the values the bound cannot hold.
  std::vector<std::int32_t> levels(static_cast<std::size_t>(tuples * cols));
  std::vector<std::vector<Escape>> escapes(static_cast<std::size_t>(frames));
  for (std::int64_t f = 0; f < frames; ++f)
  {
    const ArrayValues& values = track.Frames[static_cast<std::size_t>(f)];
    for (int comp = 0; comp < c; ++comp)
    {
      const std::int64_t col = f * c + comp;
      for (std::int64_t i = 0; i < tuples; ++i)
      {
        const double v = NumericValue(type, values.Values, static_cast<std::size_t>(i * c + comp));
        const double p = Predict(meanValues, basisValues, coefficientValues, k, i, col);
        double level = std::isfinite(v) ? std::round((v - p) / step) : 0.0;
        const bool held = std::isfinite(v) && std::abs(level) <= LargestLevel &&
          std::abs(Rounded(p + level * step, type) - v) <= bound;
        if (!held)
        {
          level = 0.0;
          escapes[static_cast<std::size_t>(f)].push_back({ comp * tuples + i, v });
        }
        levels[static_cast<std::size_t>(col * tuples + i)] = static_cast<std::int32_t>(level);
      }
    }
  }
  const auto residualCosts = ColumnCosts(
    cols, tuples, [&](std::int64_t col, std::int64_t i) { return levels[static_cast<std::size_t>(col * tuples + i)]; });
  const bool predictResidual = residualCosts[1] < residualCosts[0];

  ByteWriter w;
  w.F64(bound);
  w.F64(step);
  w.F64(lowest);
  w.F64(meanStep);
  w.Blob(EncodeLevels(meanLevels, true));
  w.U32(static_cast<std::uint32_t>(k));
  w.U8(predictResidual ? 1 : 0);
  for (int j = 0; j < k; ++j)
  {
    w.F64(basisSteps[static_cast<std::size_t>(j)]);
    w.F64(coefficientSteps[static_cast<std::size_t>(j)]);
    w.U8(coefficientDifferences[static_cast<std::size_t>(j)]);
    const std::vector<std::int64_t> column(
      basisLevels.begin() + j * cols, basisLevels.begin() + (j + 1) * cols);
    w.Blob(EncodeLevels(column, true));
    w.Blob(EncodeLevels(coefficientLevels[static_cast<std::size_t>(j)], coefficientDifferences[static_cast<std::size_t>(j)] != 0));
  }
  const int elementSize = ScalarSize(type);
  w.U32(static_cast<std::uint32_t>(FramesPerStream));
  for (std::int64_t first = 0; first < frames; first += FramesPerStream)
  {
    // The models carry over the group's frames: they learn once per group.
    RangeEncoder encoder;
    LevelCoder coder;
    IntegerModel count, gaps;
    Bytes exact;
    std::uint32_t exactValues = 0;
    for (std::int64_t f = first; f < std::min<std::int64_t>(frames, first + FramesPerStream); ++f)
    {
      for (int comp = 0; comp < c; ++comp)
      {
        const std::int32_t* column = levels.data() + (f * c + comp) * tuples;
        std::int64_t previous = 0;
        for (std::int64_t i = 0; i < tuples; ++i)
        {
          coder.Encode(encoder, predictResidual ? column[i] - previous : column[i]);
          previous = column[i];
        }
      }
      const auto& frameEscapes = escapes[static_cast<std::size_t>(f)];
      count.Encode(encoder, static_cast<std::uint32_t>(frameEscapes.size()));
      std::int64_t previousPosition = -1;
      for (const Escape& e : frameEscapes)
      {
        gaps.Encode(encoder, static_cast<std::uint32_t>(e.Position - previousPosition - 1));
        previousPosition = e.Position;
        exact.resize(exact.size() + static_cast<std::size_t>(elementSize));
        SetFloatingValue(type, exact, exactValues++, e.Value);
      }
    }
    Bytes stream = encoder.Finish();
    stream.insert(stream.end(), exact.begin(), exact.end());
    w.U32(exactValues);
    w.Blob(stream);
  }
  const std::uint64_t rawBytes = static_cast<std::uint64_t>(tuples * cols * elementSize);
  if (w.Data.size() >= rawBytes)
  {
    return std::nullopt;
  }
  return std::move(w.Data);
}

std::optional<PointReference> FindPointReference(const Sequence& sequence, const ArrayBounds& bounds)
{
  const std::int64_t n = sequence.NumberOfPoints;
  const TrajectoryMatrix& b = sequence.Trajectories;
  if (n == 0 || b.rows() != n)
  {
    return std::nullopt;
  }
  // Points and array are each rounded once to their type when stored.
  const double unit = sequence.PointType == ScalarType::Float ? std::ldexp(1.0, -22) : std::ldexp(1.0, -50);
  for (const ArrayTrack& track : sequence.Arrays)
  {
    const ArrayInfo& info = track.Info;
    if (info.Where != Association::Point || info.Components != 3 || !MayBeBounded(track) ||
      !bounds.count({ info.Where, info.Name }) || track.Frames.size() != static_cast<std::size_t>(sequence.NumberOfFrames()))
    {
      continue;
    }
    const double largest =
      std::max(b.Visit([](const auto& m) { return static_cast<double>(m.cwiseAbs().maxCoeff()); }), 1e-300);
    PointReference reference;
    reference.Array = info.Name;
    reference.Points.resize(static_cast<std::size_t>(3 * n));
    bool constant = true;
    for (std::size_t f = 0; constant && f < track.Frames.size(); ++f)
    {
      const ArrayValues& v = track.Frames[f];
      if (v.Tuples != n)
      {
        constant = false;
        break;
      }
      for (std::int64_t i = 0; constant && i < n; ++i)
      {
        for (int c = 0; c < 3; ++c)
        {
          const double a = NumericValue(info.Type, v.Values, static_cast<std::size_t>(3 * i + c));
          const double difference = b(i, 3 * static_cast<Eigen::Index>(f) + c) - a;
          double& r = reference.Points[static_cast<std::size_t>(3 * i + c)];
          if (f == 0)
          {
            r = difference;
          }
          if (!std::isfinite(difference) || std::abs(difference - r) > unit * std::max(largest, std::abs(a)))
          {
            constant = false;
            break;
          }
        }
      }
    }
    if (constant)
    {
      return reference;
    }
  }
  return std::nullopt;
}

BoundedArray BoundedArray::Parse(ByteReader& r, const ArrayInfo& info, std::int64_t tuples, std::int64_t frames)
{
  BoundedArray a;
  a.Info = info;
  a.Tuples = tuples;
  a.Frames = frames;
  const int c = info.Components;
  const std::int64_t cols = frames * c;
  if (info.Type != ScalarType::Float && info.Type != ScalarType::Double)
  {
    r.Fail("bounded array '" + info.Name + "' is not of a floating-point type");
  }
  if (tuples <= 0 || frames <= 0 || static_cast<std::uint64_t>(cols) > MaxValues / static_cast<std::uint64_t>(tuples))
  {
    r.Fail("bounded array '" + info.Name + "' has an implausible size");
  }
  a.Bound = r.F64();
  a.Step = r.F64();
  const double lowest = r.F64();
  const double meanStep = r.F64();
  if (!(a.Bound > 0.0) || !std::isfinite(a.Bound) || !(a.Step > 0.0) || a.Step > 2.0 * a.Bound ||
    !std::isfinite(lowest) || !(meanStep > 0.0) || !std::isfinite(meanStep))
  {
    r.Fail("bounded array '" + info.Name + "' has invalid steps");
  }
  const std::vector<std::int64_t> meanLevels = DecodeLevels(r, static_cast<std::size_t>(cols), true, "array mean");
  a.Mean.resize(static_cast<std::size_t>(cols));
  for (std::int64_t col = 0; col < cols; ++col)
  {
    a.Mean[static_cast<std::size_t>(col)] = lowest + static_cast<double>(meanLevels[static_cast<std::size_t>(col)]) * meanStep;
  }
  const std::uint32_t k = r.U32();
  if (k > static_cast<std::uint32_t>(MaxBasisVectors) || k > cols || k >= static_cast<std::uint64_t>(tuples))
  {
    r.Fail("bounded array '" + info.Name + "' has " + std::to_string(k) + " basis vectors");
  }
  a.Components = static_cast<int>(k);
  a.PredictsResidual = r.U8() != 0;
  for (std::uint32_t j = 0; j < k; ++j)
  {
    const double basisStep = r.F64();
    const double coefficientStep = r.F64();
    if (!(basisStep > 0.0) || !std::isfinite(basisStep) || !(coefficientStep > 0.0) || !std::isfinite(coefficientStep))
    {
      r.Fail("bounded array '" + info.Name + "' has invalid basis steps");
    }
    const bool differences = r.U8() != 0;
    const auto basisLevels = DecodeLevels(r, static_cast<std::size_t>(cols), true, "array basis");
    const auto coefficientLevels = DecodeLevels(r, static_cast<std::size_t>(tuples), differences, "array coefficients");
    if (j == 0)
    {
      // The streams just decoded hold the counts: the sizes are plausible.
      a.Basis.resize(static_cast<std::size_t>(cols) * k);
      a.Coefficients.resize(static_cast<std::size_t>(tuples) * k);
    }
    for (std::int64_t col = 0; col < cols; ++col)
    {
      a.Basis[static_cast<std::size_t>(col) * k + j] = static_cast<double>(basisLevels[static_cast<std::size_t>(col)]) * basisStep;
    }
    for (std::int64_t i = 0; i < tuples; ++i)
    {
      a.Coefficients[static_cast<std::size_t>(i) * k + j] =
        static_cast<double>(coefficientLevels[static_cast<std::size_t>(i)]) * coefficientStep;
    }
  }
  const std::size_t elementSize = static_cast<std::size_t>(ScalarSize(info.Type));
  const std::uint32_t group = r.U32();
  if (group < 1 || group > MaxFramesPerStream)
  {
    r.Fail("bounded array '" + info.Name + "' has " + std::to_string(group) + " frames per stream");
  }
  a.FramesPerStream = static_cast<std::int64_t>(group);
  for (std::int64_t first = 0; first < frames; first += a.FramesPerStream)
  {
    const std::uint64_t framesInGroup = static_cast<std::uint64_t>(std::min(frames - first, a.FramesPerStream));
    const std::uint32_t escapes = r.U32();
    Bytes stream = r.Blob();
    const std::uint64_t values = static_cast<std::uint64_t>(tuples) * c * framesInGroup;
    if (escapes > values || stream.size() < escapes * elementSize)
    {
      r.Fail("bounded array '" + info.Name + "' frame " + std::to_string(first) + " has too many exact values");
    }
    if (values > (stream.size() - escapes * elementSize) * MaxSymbolsPerByte(1) + 64)
    {
      r.Fail("bounded array '" + info.Name + "' frame " + std::to_string(first) + " cannot hold its values");
    }
    a.StreamEscapes.push_back(escapes);
    a.Streams.push_back(std::move(stream));
  }
  return a;
}

ArrayValues BoundedArray::Frame(std::int64_t f) const
{
  const int c = Info.Components;
  const ScalarType type = Info.Type;
  const std::size_t elementSize = static_cast<std::size_t>(ScalarSize(type));
  const std::size_t g = static_cast<std::size_t>(f / FramesPerStream);
  const Bytes& stream = Streams[g];
  const std::size_t exactBytes = StreamEscapes[g] * elementSize;
  const std::string context = "bounded array '" + Info.Name + "' frame " + std::to_string(f);
  RangeDecoder decoder(stream.data(), stream.size() - exactBytes, context);
  ArrayValues out;
  out.Tuples = Tuples;
  out.Values.resize(static_cast<std::size_t>(Tuples * c) * elementSize);
  LevelCoder coder;
  IntegerModel count, gaps;
  std::uint64_t exactBefore = 0; // the group's exact values of the frames before f
  for (std::int64_t frame = static_cast<std::int64_t>(g) * FramesPerStream; frame <= f; ++frame)
  {
    const bool wanted = frame == f;
    for (int comp = 0; comp < c; ++comp)
    {
      const std::int64_t col = frame * c + comp;
      std::int64_t previous = 0;
      for (std::int64_t i = 0; i < Tuples; ++i)
      {
        const std::int64_t level = coder.Decode(decoder) + (PredictsResidual ? previous : 0);
        if (std::abs(static_cast<double>(level)) > 4 * LargestLevel)
        {
          throw FormatError(context + ": a residual level is out of range");
        }
        previous = level;
        if (wanted)
        {
          const double p = Predict(Mean, Basis, Coefficients, Components, i, col);
          SetFloatingValue(type, out.Values, static_cast<std::size_t>(i * c + comp), p + static_cast<double>(level) * Step);
        }
      }
    }
    const std::uint32_t escapes = count.Decode(decoder);
    if (exactBefore + escapes > StreamEscapes[g])
    {
      throw FormatError(context + ": more exact values than the stream holds");
    }
    std::int64_t position = -1;
    for (std::uint32_t e = 0; e < escapes; ++e)
    {
      position += 1 + static_cast<std::int64_t>(gaps.Decode(decoder));
      if (position >= Tuples * c)
      {
        throw FormatError(context + ": an exact value is outside the array");
      }
      if (wanted)
      {
        const std::int64_t comp = position / Tuples, tuple = position % Tuples;
        const std::uint8_t* exact = stream.data() + stream.size() - exactBytes + (exactBefore + e) * elementSize;
        std::memcpy(out.Values.data() + static_cast<std::size_t>(tuple * c + comp) * elementSize, exact, elementSize);
      }
    }
    exactBefore += escapes;
  }
  return out;
}

} // namespace animgc
