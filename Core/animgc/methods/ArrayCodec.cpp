#include "animgc/methods/ArrayCodec.h"

#include "animgc/methods/ArrayLevels.h"

#include "animgc/analysis/Pca.h"
#include "animgc/Errors.h"
#include "animgc/coding/RangeCoder.h"
#include "animgc/format/Container.h"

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
using namespace levels;
constexpr int MaxBasisVectors = 128;
constexpr Eigen::Index MaxPcaColumns = 4096; // the Gram matrix of more columns is not worth it
// Quantization of the prediction, as fractions of the bound: coarse enough
// to cost little, fine enough that the residual stays near the bound
// (measured on plate, docs/DECISIONS.md).
constexpr double BasisStepOfBound = 0.125;  // at the basis vector's largest coefficient
constexpr double CoefficientStepOfBound = 2.0;
constexpr double MeanStepOfBound = 0.5;
constexpr std::uint64_t MaxValues = std::uint64_t(1) << 34; // per array and block
bool IsIdName(const std::string& name)
{
  return name == "GlobalIds" || name == "GlobalPointIds" || name == "GlobalCellIds" || name == "PedigreeIds" ||
    name.rfind("vtkOriginal", 0) == 0 || name == "vtkGhostType" || name == "vtkValidPointMask";
}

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

} // namespace

bool MayBeBounded(const ArrayTrack& track)
{
  const ArrayInfo& info = track.Info;
  constexpr std::uint8_t globalIds = 5, pedigreeIds = 6;
  return (info.Type == ScalarType::Float || info.Type == ScalarType::Double) &&
    (info.Where == Association::Point || info.Where == Association::Cell) && info.Role != globalIds &&
    info.Role != pedigreeIds && !IsIdName(info.Name) && !track.Frames.empty();
}

namespace
{
/// An array's trajectory matrix, a column per (frame, component); non-finite
/// values are stored exactly and replaced by the column's finite mean for
/// the analysis.
struct ArrayTrajectories
{
  Eigen::MatrixXd X;
  Eigen::VectorXd Mean;
  double Lowest = std::numeric_limits<double>::infinity();
  double Highest = -std::numeric_limits<double>::infinity();
};

ArrayTrajectories TrajectoriesOfArray(const ArrayTrack& track, std::int64_t tuples)
{
  const ScalarType type = track.Info.Type;
  const std::int64_t frames = static_cast<std::int64_t>(track.Frames.size());
  const int c = track.Info.Components;
  const std::int64_t cols = frames * c;
  ArrayTrajectories t;
  Eigen::MatrixXd& x = t.X;
  x.resize(tuples, cols);
  std::vector<std::uint8_t> finite(static_cast<std::size_t>(tuples * cols), 1);
  t.Mean = Eigen::VectorXd::Zero(cols);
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
          t.Mean(col) += v;
          ++count;
          t.Lowest = std::min(t.Lowest, v);
          t.Highest = std::max(t.Highest, v);
        }
        else
        {
          finite[static_cast<std::size_t>(col * tuples + i)] = 0;
        }
      }
      t.Mean(col) = count ? t.Mean(col) / static_cast<double>(count) : 0.0;
      for (std::int64_t i = 0; i < tuples; ++i)
      {
        if (!finite[static_cast<std::size_t>(col * tuples + i)])
        {
          x(i, col) = t.Mean(col);
        }
      }
    }
  }
  return t;
}

/// The quantized model the decoder rebuilds: the mean, k basis vectors and
/// the coefficients fitted to them, as levels and as values.
struct ArrayModel
{
  double MeanStep = 0.0;
  std::vector<std::int64_t> MeanLevels;
  std::vector<double> MeanValues;
  int K = 0;
  std::vector<double> BasisValues;       // cols x K, row-major
  std::vector<double> BasisSteps, CoefficientSteps;
  std::vector<std::int64_t> BasisLevels; // K columns of cols levels
  std::vector<std::vector<std::int64_t>> CoefficientLevels;
  std::vector<std::uint8_t> CoefficientDifferences;
  std::vector<double> CoefficientValues; // tuples x K, row-major
};

/// The mean, quantized from the lowest value as the decoder has it, taken off x.
void QuantizeMean(Eigen::MatrixXd& x, const Eigen::VectorXd& mean, double lowest, double bound, ArrayModel& m)
{
  const std::int64_t cols = x.cols();
  m.MeanStep = MeanStepOfBound * bound;
  m.MeanLevels.resize(static_cast<std::size_t>(cols));
  m.MeanValues.resize(static_cast<std::size_t>(cols));
  for (std::int64_t col = 0; col < cols; ++col)
  {
    m.MeanLevels[static_cast<std::size_t>(col)] = std::llround((mean(col) - lowest) / m.MeanStep);
    m.MeanValues[static_cast<std::size_t>(col)] =
      lowest + static_cast<double>(m.MeanLevels[static_cast<std::size_t>(col)]) * m.MeanStep;
    x.col(col).array() -= m.MeanValues[static_cast<std::size_t>(col)];
  }
}

/// The number of basis vectors with the smallest estimated payload, from
/// the residuals of the exact projections of the centred x (their
/// quantization adds little); basis receives the principal trajectories.
int ChooseBasisVectors(Eigen::MatrixXd& x, double range, double bound, double step, Eigen::MatrixXd& basis)
{
  const std::int64_t cols = x.cols(), tuples = x.rows();
  int k = 0;
  const Eigen::Index largestK = std::min<Eigen::Index>({ MaxBasisVectors, cols, tuples - 1 });
  if (cols > MaxPcaColumns || largestK <= 0)
  {
    return k;
  }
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
  return k;
}

/// The first m.K basis vectors quantized, and the coefficients fitted to them.
void QuantizeBasis(const Eigen::MatrixXd& x, const Eigen::MatrixXd& basis, double bound, ArrayModel& m)
{
  const int k = m.K;
  const std::int64_t cols = x.cols(), tuples = x.rows();
  m.BasisValues.assign(static_cast<std::size_t>(cols * k), 0.0);
  m.BasisSteps.assign(static_cast<std::size_t>(k), 0.0);
  m.CoefficientSteps.assign(static_cast<std::size_t>(k), 0.0);
  m.BasisLevels.assign(static_cast<std::size_t>(cols * k), 0);
  m.CoefficientLevels.assign(static_cast<std::size_t>(k), {});
  m.CoefficientDifferences.assign(static_cast<std::size_t>(k), 0);
  m.CoefficientValues.assign(static_cast<std::size_t>(tuples * k), 0.0);
  if (k == 0)
  {
    return;
  }
  Eigen::MatrixXd quantizedBasis(cols, k);
  const Eigen::MatrixXd projected = x * basis.leftCols(k);
  for (int j = 0; j < k; ++j)
  {
    const double largest = std::max(projected.col(j).cwiseAbs().maxCoeff(), bound);
    m.BasisSteps[static_cast<std::size_t>(j)] = std::max(BasisStepOfBound * bound / largest, 1.0 / LargestLevel);
    for (Eigen::Index col = 0; col < cols; ++col)
    {
      const std::int64_t l = std::llround(basis(col, j) / m.BasisSteps[static_cast<std::size_t>(j)]);
      m.BasisLevels[static_cast<std::size_t>(j * cols + col)] = l;
      quantizedBasis(col, j) = static_cast<double>(l) * m.BasisSteps[static_cast<std::size_t>(j)];
      m.BasisValues[static_cast<std::size_t>(col * k + j)] = quantizedBasis(col, j);
    }
  }
  const Eigen::MatrixXd gram = quantizedBasis.transpose() * quantizedBasis;
  const Eigen::MatrixXd fitted = gram.ldlt().solve(quantizedBasis.transpose() * x.transpose()).transpose();
  for (int j = 0; j < k; ++j)
  {
    const double largest = fitted.col(j).cwiseAbs().maxCoeff();
    const double s = std::max(CoefficientStepOfBound * bound, largest / LargestLevel);
    m.CoefficientSteps[static_cast<std::size_t>(j)] = s;
    auto& levels = m.CoefficientLevels[static_cast<std::size_t>(j)];
    levels.resize(static_cast<std::size_t>(tuples));
    for (std::int64_t i = 0; i < tuples; ++i)
    {
      levels[static_cast<std::size_t>(i)] = std::llround(fitted(i, j) / s);
      m.CoefficientValues[static_cast<std::size_t>(i * k + j)] = static_cast<double>(levels[static_cast<std::size_t>(i)]) * s;
    }
    const auto costs =
      ColumnCosts(1, tuples, [&](std::int64_t, std::int64_t i) { return levels[static_cast<std::size_t>(i)]; });
    m.CoefficientDifferences[static_cast<std::size_t>(j)] = costs[1] < costs[0] ? 1 : 0;
  }
}

/// Residual levels, column by column (col * tuples + tuple), and per frame
/// the values the bound cannot hold.
struct ArrayResiduals
{
  std::vector<std::int32_t> Levels;
  std::vector<std::vector<Escape>> Escapes;
};

ArrayResiduals ResidualsOfArray(
  const ArrayTrack& track, std::int64_t tuples, const ArrayModel& m, double step, double bound)
{
  const ScalarType type = track.Info.Type;
  const std::int64_t frames = static_cast<std::int64_t>(track.Frames.size());
  const int c = track.Info.Components;
  ArrayResiduals r;
  r.Levels.resize(static_cast<std::size_t>(tuples * frames * c));
  r.Escapes.resize(static_cast<std::size_t>(frames));
  for (std::int64_t f = 0; f < frames; ++f)
  {
    const ArrayValues& values = track.Frames[static_cast<std::size_t>(f)];
    for (int comp = 0; comp < c; ++comp)
    {
      const std::int64_t col = f * c + comp;
      for (std::int64_t i = 0; i < tuples; ++i)
      {
        const double v = NumericValue(type, values.Values, static_cast<std::size_t>(i * c + comp));
        const double p = Predict(m.MeanValues, m.BasisValues, m.CoefficientValues, m.K, i, col);
        double level = std::isfinite(v) ? std::round((v - p) / step) : 0.0;
        const bool held = std::isfinite(v) && std::abs(level) <= LargestLevel &&
          std::abs(Rounded(p + level * step, type) - v) <= bound;
        if (!held)
        {
          level = 0.0;
          r.Escapes[static_cast<std::size_t>(f)].push_back({ comp * tuples + i, v });
        }
        r.Levels[static_cast<std::size_t>(col * tuples + i)] = static_cast<std::int32_t>(level);
      }
    }
  }
  return r;
}

/// The residual streams, one per group of FramesPerStream frames: the
/// levels, the exact values' places, then their bytes.
void WriteResidualStreams(ByteWriter& w, const ArrayResiduals& r, ScalarType type, std::int64_t frames, int c,
  std::int64_t tuples, bool predictResidual)
{
  w.U32(static_cast<std::uint32_t>(FramesPerStream));
  for (std::int64_t first = 0; first < frames; first += FramesPerStream)
  {
    // The models carry over the group's frames: they learn once per group.
    RangeEncoder encoder;
    LevelCoder coder;
    EscapeWriter exact(type);
    for (std::int64_t f = first; f < std::min<std::int64_t>(frames, first + FramesPerStream); ++f)
    {
      for (int comp = 0; comp < c; ++comp)
      {
        const std::int32_t* column = r.Levels.data() + (f * c + comp) * tuples;
        std::int64_t previous = 0;
        for (std::int64_t i = 0; i < tuples; ++i)
        {
          coder.Encode(encoder, predictResidual ? column[i] - previous : column[i]);
          previous = column[i];
        }
      }
      exact.Frame(encoder, r.Escapes[static_cast<std::size_t>(f)]);
    }
    w.U32(exact.Stored());
    w.Blob(exact.Finish(encoder.Finish()));
  }
}
} // namespace

std::optional<Bytes> EncodeBoundedArray(const ArrayTrack& track, double bound)
{
  const ScalarType type = track.Info.Type;
  const std::int64_t frames = static_cast<std::int64_t>(track.Frames.size());
  const std::int64_t tuples = track.Frames.front().Tuples;
  const int c = track.Info.Components;
  const std::int64_t cols = frames * c;
  if (!(bound > 0.0) || !std::isfinite(bound) || tuples <= 0 || !MayBeBounded(track) || track.Constant)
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
  ArrayTrajectories t = TrajectoriesOfArray(track, tuples);
  const double range = t.Highest - t.Lowest;
  if (!(t.Lowest <= t.Highest) || !std::isfinite(range) || range * FinestRelativeBound > bound)
  {
    return std::nullopt; // no finite value, or a bound the levels cannot reach
  }
  const double step = 2.0 * bound * StepShrink;
  ArrayModel model;
  QuantizeMean(t.X, t.Mean, t.Lowest, bound, model);
  Eigen::MatrixXd basis;
  model.K = ChooseBasisVectors(t.X, range, bound, step, basis);
  QuantizeBasis(t.X, basis, bound, model);
  t.X.resize(0, 0);
  basis.resize(0, 0);
  const ArrayResiduals residuals = ResidualsOfArray(track, tuples, model, step, bound);
  const auto residualCosts = ColumnCosts(cols, tuples,
    [&](std::int64_t col, std::int64_t i) { return residuals.Levels[static_cast<std::size_t>(col * tuples + i)]; });
  const bool predictResidual = residualCosts[1] < residualCosts[0];

  ByteWriter w;
  w.F64(bound);
  w.F64(step);
  w.F64(t.Lowest);
  w.F64(model.MeanStep);
  w.Blob(EncodeLevels(model.MeanLevels, true));
  w.U32(static_cast<std::uint32_t>(model.K));
  w.U8(predictResidual ? 1 : 0);
  for (int j = 0; j < model.K; ++j)
  {
    w.F64(model.BasisSteps[static_cast<std::size_t>(j)]);
    w.F64(model.CoefficientSteps[static_cast<std::size_t>(j)]);
    w.U8(model.CoefficientDifferences[static_cast<std::size_t>(j)]);
    const std::vector<std::int64_t> column(model.BasisLevels.begin() + j * cols, model.BasisLevels.begin() + (j + 1) * cols);
    w.Blob(EncodeLevels(column, true));
    w.Blob(EncodeLevels(model.CoefficientLevels[static_cast<std::size_t>(j)],
      model.CoefficientDifferences[static_cast<std::size_t>(j)] != 0));
  }
  WriteResidualStreams(w, residuals, type, frames, c, tuples, predictResidual);
  const std::uint64_t rawBytes = static_cast<std::uint64_t>(tuples * cols * ScalarSize(type));
  if (w.Data.size() >= rawBytes)
  {
    return std::nullopt;
  }
  return std::move(w.Data);
}

std::optional<PointReference> StaticPoints(const Sequence& sequence, double within)
{
  const std::int64_t frames = sequence.NumberOfFrames();
  const TrajectoryMatrix& b = sequence.Trajectories;
  if (sequence.NumberOfPoints == 0 || frames < 2 || b.rows() != sequence.NumberOfPoints)
  {
    return std::nullopt;
  }
  const bool same = b.Visit([&](const auto& m)
    {
      for (Eigen::Index f = 1; f < frames; ++f)
      {
        // Bit for bit as held (a NaN never equals itself: such a mesh is not static).
        if (within > 0.0)
        {
          const auto moved = (m.middleCols(3 * f, 3).template cast<double>() - m.leftCols(3).template cast<double>())
                               .rowwise()
                               .norm()
                               .array();
          if (!(moved <= within).all())
          {
            return false;
          }
        }
        else if (!(m.middleCols(3 * f, 3).array() == m.leftCols(3).array()).all())
        {
          return false;
        }
      }
      return true;
    });
  if (!same)
  {
    return std::nullopt;
  }
  return FirstFramePoints(sequence);
}

PointReference FirstFramePoints(const Sequence& sequence)
{
  const TrajectoryMatrix& b = sequence.Trajectories;
  PointReference reference;
  reference.Points.resize(static_cast<std::size_t>(3 * sequence.NumberOfPoints));
  for (Eigen::Index i = 0; i < sequence.NumberOfPoints; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      reference.Points[static_cast<std::size_t>(3 * i + c)] = b(i, c);
    }
  }
  return reference;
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
    if (info.Where != Association::Point || info.Components != 3 || !MayBeBounded(track) || track.Constant ||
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
  EscapeReader exact(Streams[g], StreamEscapes[g], type);
  const std::string context = "bounded array '" + Info.Name + "' frame " + std::to_string(f);
  RangeDecoder decoder(Streams[g].data(), exact.RangeBytes(), context);
  ArrayValues out;
  out.Tuples = Tuples;
  out.Values.resize(static_cast<std::size_t>(Tuples * c) * elementSize);
  LevelCoder coder;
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
    exact.Frame(decoder, Tuples, c, wanted ? &out.Values : nullptr, context);
  }
  return out;
}

} // namespace animgc

namespace animgc
{

namespace
{
class TrajectoryArrayCoder final : public ArrayCoder
{
public:
  const char* Name() const override { return "TrajectoryPCA"; }
  const char* ChunkType() const override { return chunk::BoundedArray; }
  std::optional<Bytes> Encode(const ArrayTrack& track, double bound, const BlockMesh*) const override
  {
    return EncodeBoundedArray(track, bound);
  }
  std::shared_ptr<const DecodedArray> Decode(ByteReader& reader, const ArrayInfo& info, std::int64_t tuples,
    std::int64_t frames, const BlockMesh*) const override
  {
    return std::make_shared<BoundedArray>(BoundedArray::Parse(reader, info, tuples, frames));
  }
};
}

std::unique_ptr<ArrayCoder> MakeTrajectoryArrayCoder()
{
  return std::make_unique<TrajectoryArrayCoder>();
}

} // namespace animgc
