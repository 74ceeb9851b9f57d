#include "animgc/methods/SvdCodec.h"

#include "animgc/Errors.h"
#include "animgc/coding/RangeCoder.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>

namespace animgc
{
namespace
{
constexpr int MaxLayers = 16;
// Residual symbols take three bits more than their column (SymbolBits) and
// the range coder's symbols at most 24: finer requests are coded with 21.
constexpr int MaximumBits = 21;

/// Symbols are zig-zagged residual levels; a residual spans up to twice the
/// value range, hence two bits above the column's bits, and one for the sign.
int SymbolBits(int q)
{
  return std::min(24, q + 3);
}

std::int32_t ClampLevel(double level, int q)
{
  const double limit = std::ldexp(1.0, SymbolBits(q) - 1) - 1.0;
  return static_cast<std::int32_t>(std::clamp(std::round(level), -limit, limit));
}

/// Quantizes rows of m against their predictions with each column's step
/// (closed loop: m's rows become what the decoder reconstructs), one coded
/// stream per group of columns with equal bits (block arithmetic coding).
/// Returns the number of non-zero levels.
std::int64_t CodeRows(Eigen::MatrixXd& m, const std::vector<std::int64_t>& rows, const Eigen::MatrixXd& prediction,
  const std::vector<double>& step, const std::vector<int>& bits, ByteWriter& out)
{
  std::map<int, std::vector<std::uint32_t>, std::greater<int>> groups;
  std::int64_t nonZero = 0;
  for (std::size_t j = 0; j < bits.size(); ++j)
  {
    std::vector<std::uint32_t>& symbols = groups[bits[j]];
    const Eigen::Index c = static_cast<Eigen::Index>(j);
    for (std::size_t r = 0; r < rows.size(); ++r)
    {
      const double predicted = prediction(static_cast<Eigen::Index>(r), c);
      std::int32_t level = 0;
      if (step[j] > 0.0)
      {
        level = ClampLevel((m(rows[r], c) - predicted) / step[j], bits[j]);
      }
      symbols.push_back(ZigZag(level));
      nonZero += level != 0;
      m(rows[r], c) = predicted + step[j] * level;
    }
  }
  for (const auto& [q, symbols] : groups)
  {
    out.Blob(EncodeSymbols(symbols, SymbolBits(q)));
  }
  return nonZero;
}

void DecodeRows(ByteReader& in, Eigen::MatrixXd& m, const std::vector<std::int64_t>& rows,
  const Eigen::MatrixXd& prediction, const std::vector<double>& step, const std::vector<int>& bits, const char* what)
{
  std::map<int, std::vector<Eigen::Index>, std::greater<int>> groups;
  for (std::size_t j = 0; j < bits.size(); ++j)
  {
    groups[bits[j]].push_back(static_cast<Eigen::Index>(j));
  }
  for (const auto& [q, columns] : groups)
  {
    const std::uint64_t size = in.Count(1);
    const std::uint8_t* coded = in.Take(size);
    const std::vector<std::uint32_t> symbols =
      DecodeSymbols(coded, size, rows.size() * columns.size(), SymbolBits(q), what);
    std::size_t k = 0;
    for (Eigen::Index c : columns)
    {
      for (std::size_t r = 0; r < rows.size(); ++r)
      {
        m(rows[r], c) = prediction(static_cast<Eigen::Index>(r), c) + step[static_cast<std::size_t>(c)] * UnZigZag(symbols[k++]);
      }
    }
  }
}

/// Eq. 3.19: the mean of the decoded 1-ring in the layer below.
Eigen::MatrixXd SpatialPrediction(const Eigen::MatrixXd& u, const SpatialLayers& layers, const std::vector<std::int64_t>& rows)
{
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()), u.cols());
  for (std::size_t r = 0; r < rows.size(); ++r)
  {
    const std::int64_t begin = layers.RingOffsets[static_cast<std::size_t>(rows[r])];
    const std::int64_t end = layers.RingOffsets[static_cast<std::size_t>(rows[r]) + 1];
    for (std::int64_t k = begin; k < end; ++k)
    {
      p.row(static_cast<Eigen::Index>(r)) += u.row(layers.Rings[static_cast<std::size_t>(k)]);
    }
    if (end > begin)
    {
      p.row(static_cast<Eigen::Index>(r)) /= static_cast<double>(end - begin);
    }
  }
  return p;
}

/// The rows of W (3 per frame) of temporal layer l.
std::vector<std::int64_t> TemporalRows(std::int64_t frames, int layers, int l)
{
  std::vector<std::int64_t> rows;
  for (std::int64_t f = 0; f < frames; ++f)
  {
    if (TemporalLayerOfFrame(f, layers) == l)
    {
      for (int c = 0; c < 3; ++c)
      {
        rows.push_back(3 * f + c);
      }
    }
  }
  return rows;
}

/// Eq. 3.25: the mean of the two frames of the layers below at distance
/// 2^(T-l); the last frames of a count that is not a multiple of 2^(T-1)
/// have only the earlier one.
Eigen::MatrixXd TemporalPrediction(const Eigen::MatrixXd& w, int layers, int l, const std::vector<std::int64_t>& rows)
{
  const std::int64_t frames = w.rows() / 3;
  const std::int64_t d = std::int64_t(1) << (layers - l);
  Eigen::MatrixXd p(static_cast<Eigen::Index>(rows.size()), w.cols());
  for (std::size_t r = 0; r < rows.size(); ++r)
  {
    const std::int64_t f = rows[r] / 3, c = rows[r] % 3;
    p.row(static_cast<Eigen::Index>(r)) = w.row(3 * (f - d) + c);
    if (f + d < frames)
    {
      p.row(static_cast<Eigen::Index>(r)) = 0.5 * (p.row(static_cast<Eigen::Index>(r)) + w.row(3 * (f + d) + c));
    }
  }
  return p;
}

/// Each column's quantization step (its range in 2^q - 1 steps) and the
/// centre of its range, which predicts the base layer. Both are stored as
/// float32: the encoder uses exactly what the decoder reads.
struct ColumnQuantizers
{
  std::vector<double> Step, Centre;
};

/// With a share: each column's range over all processes' rows.
ColumnQuantizers ForColumns(const Eigen::MatrixXd& m, const std::vector<int>& bits, const RowShare* share = nullptr)
{
  const std::size_t n = bits.size();
  std::vector<double> low(n, std::numeric_limits<double>::infinity());
  std::vector<double> high(n, -std::numeric_limits<double>::infinity());
  for (std::size_t j = 0; j < n && m.rows() > 0; ++j)
  {
    low[j] = m.col(static_cast<Eigen::Index>(j)).minCoeff();
    high[j] = m.col(static_cast<Eigen::Index>(j)).maxCoeff();
  }
  if (share)
  {
    share->Comm->Minimum(low.data(), n);
    share->Comm->Maximum(high.data(), n);
  }
  ColumnQuantizers q;
  for (std::size_t j = 0; j < n; ++j)
  {
    if (!(low[j] <= high[j]))
    {
      low[j] = high[j] = 0.0; // no rows
    }
    q.Step.push_back(static_cast<float>((high[j] - low[j]) / (std::ldexp(1.0, bits[j]) - 1.0)));
    q.Centre.push_back(static_cast<float>(0.5 * (low[j] + high[j])));
  }
  return q;
}

/// The base layer's prediction: every row at its column's centre.
Eigen::MatrixXd Centres(const ColumnQuantizers& q, std::size_t rows)
{
  Eigen::MatrixXd p(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(q.Centre.size()));
  for (std::size_t j = 0; j < q.Centre.size(); ++j)
  {
    p.col(static_cast<Eigen::Index>(j)).setConstant(q.Centre[j]);
  }
  return p;
}

/// sigma minimizing ||B - U diag(sigma) W^T||: (U^T U o W^T W) sigma = diag(U^T B W).
/// With a share, b and u are this process's rows and the sums are over all processes.
Eigen::VectorXd FitSigma(const Eigen::MatrixXd& b, const Eigen::MatrixXd& u, const Eigen::MatrixXd& w, const RowShare* share)
{
  if (u.cols() == 0)
  {
    return Eigen::VectorXd();
  }
  Eigen::MatrixXd uu = u.transpose() * u;
  Eigen::MatrixXd ub = u.transpose() * b;
  if (share)
  {
    SumOver(*share->Comm, uu);
    SumOver(*share->Comm, ub);
  }
  const Eigen::MatrixXd normal = uu.cwiseProduct(w.transpose() * w);
  const Eigen::VectorXd rhs = (ub * w).diagonal();
  return normal.ldlt().solve(rhs).cwiseMax(0.0);
}

/// Bit plane p of every value: after p - 1 planes a value is known within
/// +-step / 2^p of its reconstruction; one bit says on which side it is.
double PlaneOffset(double step, int plane)
{
  return std::ldexp(step, -(plane + 1));
}

void Refine(Eigen::MatrixXd& m, const Eigen::MatrixXd& exact, const std::vector<double>& step, int plane, ByteWriter& out)
{
  std::vector<std::uint32_t> sides;
  for (Eigen::Index j = 0; j < m.cols(); ++j)
  {
    const double offset = PlaneOffset(step[static_cast<std::size_t>(j)], plane);
    for (Eigen::Index i = 0; i < m.rows(); ++i)
    {
      const bool above = exact(i, j) >= m(i, j);
      sides.push_back(above ? 1u : 0u);
      m(i, j) += above ? offset : -offset;
    }
  }
  out.Blob(EncodeSymbols(sides, 1));
}

void ApplyRefinement(ByteReader& r, Eigen::MatrixXd& m, const std::vector<double>& step, int plane)
{
  const std::uint64_t size = r.Count(1);
  const std::uint8_t* coded = r.Take(size);
  const std::vector<std::uint32_t> sides =
    DecodeSymbols(coded, size, static_cast<std::size_t>(m.size()), 1, "SVDQ");
  std::size_t k = 0;
  for (Eigen::Index j = 0; j < m.cols(); ++j)
  {
    const double offset = PlaneOffset(step[static_cast<std::size_t>(j)], plane);
    for (Eigen::Index i = 0; i < m.rows(); ++i)
    {
      m(i, j) += sides[k++] ? offset : -offset;
    }
  }
}

int SigmaBits(int q)
{
  return std::max(16, q + 4);
}

void CheckLayers(int spatial, int temporal)
{
  if (spatial < 1 || spatial > MaxLayers || temporal < 1 || temporal > MaxLayers)
  {
    throw InputError("SpatialLayers and TemporalLayers must be within 1.." + std::to_string(MaxLayers));
  }
}
}

int TemporalLayerOfFrame(std::int64_t f, int layers)
{
  for (int l = 1; l < layers; ++l)
  {
    if (f % (std::int64_t(1) << (layers - l)) == 0)
    {
      return l;
    }
  }
  return layers;
}

std::vector<std::int64_t> FramesUpTo(std::int64_t numberOfFrames, int layers, int t)
{
  std::vector<std::int64_t> frames;
  for (std::int64_t f = 0; f < numberOfFrames; ++f)
  {
    if (TemporalLayerOfFrame(f, layers) <= t)
    {
      frames.push_back(f);
    }
  }
  return frames;
}

SvdModel AnalyzeSvd(const Eigen::MatrixXd& b, const Topology& cells, const SvdLayerSettings& layers, const RowShare* share)
{
  CheckLayers(layers.SpatialLayers, layers.TemporalLayers);
  if (layers.QualityLayers < 0 || layers.QualityLayers > MaxLayers)
  {
    throw InputError("QualityLayers must be within 0.." + std::to_string(MaxLayers));
  }
  SvdModel model;
  model.TemporalLayers = layers.TemporalLayers;
  model.QualityLayers = layers.QualityLayers;
  if (!share)
  {
    model.Spectrum = ComputePrincipalTrajectories(b, std::min(b.rows(), b.cols()));
    model.Spatial = DecomposeSpatialLayers(cells, b.rows(), layers.SpatialLayers);
    return model;
  }
  const auto rows = [&b](Eigen::Index first, Eigen::MatrixXd& block) { block = b.middleRows(first, block.rows()); };
  model.Spectrum = PrincipalTrajectoriesByBlocks(
    b.rows(), b.cols(), rows, std::min<Eigen::Index>(share->TotalRows, b.cols()), share->Comm);
  return model;
}

SvdEncoding EncodeSvdGeometry(const Eigen::MatrixXd& b, const SvdModel& model, const Rate& rate, BitAllocation allocation, const RowShare* share)
{
  rate.Validate("SVD");
  const int referenceBits = std::min(rate.QuantizationBits, MaximumBits);
  const int spatialLayers = model.Spatial.Count, temporalLayers = model.TemporalLayers;
  const std::int64_t frames = b.cols() / 3;
  const Eigen::VectorXd& energy = model.Spectrum.Eigenvalues;
  Eigen::Index k = rate.Components > 0 ? std::min<Eigen::Index>(rate.Components, model.Spectrum.Basis.cols())
                                       : ComponentsForEnergy(model.Spectrum, rate.EnergyThreshold);
  k = std::min<Eigen::Index>(k, model.Spectrum.Basis.cols());
  const std::vector<int> bits = AllocateBits(energy.head(k), referenceBits, allocation);
  k = static_cast<Eigen::Index>(bits.size());

  SvdEncoding result;
  result.Components = k;
  const double total = TotalEnergy(model.Spectrum);
  result.RetainedEnergyPercent = total > 0.0 ? 100.0 * energy.head(k).sum() / total : 100.0;

  // Temporal vectors first (closed loop), then the spatial ones fitted to
  // the decoded W, then the singular values fitted to both.
  const Eigen::MatrixXd exactW = model.Spectrum.Basis.leftCols(k);
  Eigen::MatrixXd w = exactW;
  const ColumnQuantizers quantizerW = ForColumns(w, bits);
  const std::vector<double>& stepW = quantizerW.Step;
  ByteWriter baseW;
  {
    const std::vector<std::int64_t> rows = TemporalRows(frames, temporalLayers, 1);
    CodeRows(w, rows, Centres(quantizerW, rows.size()), stepW, bits, baseW);
  }
  for (int l = 2; l <= temporalLayers; ++l)
  {
    ByteWriter layer;
    layer.U8(static_cast<std::uint8_t>(l));
    const std::vector<std::int64_t> rows = TemporalRows(frames, temporalLayers, l);
    result.NonZeroTemporalResiduals.push_back(
      CodeRows(w, rows, TemporalPrediction(w, temporalLayers, l, rows), stepW, bits, layer));
    result.Temporal.push_back(std::move(layer.Data));
  }

  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(b.rows(), k);
  if (k > 0)
  {
    u = (b * w) * (w.transpose() * w).ldlt().solve(Eigen::MatrixXd::Identity(k, k));
    Eigen::MatrixXd squaredNorms(1, k);
    for (Eigen::Index j = 0; j < k; ++j)
    {
      squaredNorms(0, j) = u.col(j).squaredNorm();
    }
    if (share)
    {
      SumOver(*share->Comm, squaredNorms);
    }
    for (Eigen::Index j = 0; j < k; ++j)
    {
      const double norm = std::sqrt(squaredNorms(0, j));
      if (norm > 0.0)
      {
        u.col(j) /= norm;
      }
    }
  }
  const Eigen::MatrixXd exactU = u;
  const ColumnQuantizers quantizerU = ForColumns(u, bits, share);
  const std::vector<double>& stepU = quantizerU.Step;
  // The spatial layers predict rows from their neighbours: a parallel run
  // codes the whole U on rank 0 and gives each process its decoded rows.
  Eigen::MatrixXd wholeU, wholeExactU;
  if (share)
  {
    wholeU = RowsOnRoot(u, *share);
    wholeExactU = wholeU;
  }
  Eigen::MatrixXd& codedU = share ? wholeU : u;
  const Eigen::MatrixXd& codedExactU = share ? wholeExactU : exactU;
  ByteWriter baseU;
  {
    const std::vector<std::int64_t> rows = model.Spatial.PointsOf(1);
    CodeRows(codedU, rows, Centres(quantizerU, rows.size()), stepU, bits, baseU);
  }
  for (int l = 2; l <= spatialLayers; ++l)
  {
    ByteWriter layer;
    layer.U8(static_cast<std::uint8_t>(l));
    const std::vector<std::int64_t> rows = model.Spatial.PointsOf(l);
    result.NonZeroSpatialResiduals.push_back(
      CodeRows(codedU, rows, SpatialPrediction(codedU, model.Spatial, rows), stepU, bits, layer));
    result.Spatial.push_back(std::move(layer.Data));
  }
  if (share)
  {
    u = RowsFromRoot(wholeU, *share);
  }

  const Eigen::VectorXd sigma = FitSigma(b, u, w, share);
  const double sigmaMax = k > 0 ? sigma.maxCoeff() : 0.0;
  const int sb = SigmaBits(referenceBits);
  const double sigmaStep = sigmaMax / (std::ldexp(1.0, sb) - 1.0);
  const auto writeSigma = [&](const Eigen::VectorXd& values, ByteWriter& out)
  {
    for (Eigen::Index j = 0; j < k; ++j)
    {
      const double level = sigmaStep > 0.0 ? std::round(std::min(values[j], sigmaMax) / sigmaStep) : 0.0;
      out.U32(static_cast<std::uint32_t>(level));
    }
  };

  // Refinement planes: each halves every value's quantization interval.
  for (int plane = 1; plane <= model.QualityLayers; ++plane)
  {
    ByteWriter layer;
    layer.U8(static_cast<std::uint8_t>(plane));
    Refine(codedU, codedExactU, quantizerU.Step, plane, layer);
    if (share)
    {
      ByteWriter sidesOfOwnRows; // rank 0 writes them all
      Refine(u, exactU, quantizerU.Step, plane, sidesOfOwnRows);
    }
    Refine(w, exactW, quantizerW.Step, plane, layer);
    writeSigma(FitSigma(b, u, w, share), layer);
    result.Quality.push_back(std::move(layer.Data));
  }

  ByteWriter out;
  out.U8(static_cast<std::uint8_t>(spatialLayers));
  out.U8(static_cast<std::uint8_t>(temporalLayers));
  out.U8(static_cast<std::uint8_t>(model.QualityLayers));
  out.U8(static_cast<std::uint8_t>(referenceBits));
  out.U8(static_cast<std::uint8_t>(allocation));
  out.U32(static_cast<std::uint32_t>(k));
  for (int q : bits)
  {
    out.U8(static_cast<std::uint8_t>(q));
  }
  out.F64(sigmaMax);
  writeSigma(sigma, out);
  for (const ColumnQuantizers* q : { &quantizerU, &quantizerW })
  {
    for (std::size_t j = 0; j < bits.size(); ++j)
    {
      const float step = static_cast<float>(q->Step[j]), centre = static_cast<float>(q->Centre[j]);
      out.Raw(&step, 4);
      out.Raw(&centre, 4);
    }
  }
  out.Raw(baseU.Data.data(), baseU.Data.size());
  out.Raw(baseW.Data.data(), baseW.Data.size());
  result.Base = std::move(out.Data);
  return result;
}

ScalableGeometry::ScalableGeometry(ByteReader& r, SpatialLayers spatial, std::int64_t numberOfFrames)
  : Spatial(std::move(spatial))
  , Frames(numberOfFrames)
{
  const int spatialLayers = r.U8();
  TemporalLayers = r.U8();
  QualityLayers = r.U8();
  const int q = r.U8();
  r.U8(); // the allocation, for information
  if (spatialLayers != Spatial.Count || TemporalLayers < 1 || TemporalLayers > MaxLayers || QualityLayers > MaxLayers ||
    q < MinimumQuantizationBits || q > MaximumBits)
  {
    r.Fail("bad layer counts or quantization bits");
  }
  const std::uint64_t k = r.U32();
  if (k > r.Remaining() || static_cast<std::int64_t>(k) > 3 * numberOfFrames)
  {
    r.Fail("more components than the data can hold");
  }
  for (std::uint64_t j = 0; j < k; ++j)
  {
    Bits.push_back(r.U8());
    if (Bits.back() < MinimumQuantizationBits || Bits.back() > q)
    {
      r.Fail("component bits out of range");
    }
  }
  const double sigmaMax = r.F64();
  if (!(sigmaMax >= 0.0) || !std::isfinite(sigmaMax))
  {
    r.Fail("bad singular value range");
  }
  SigmaMax = sigmaMax;
  SigmaStep = sigmaMax / (std::ldexp(1.0, SigmaBits(q)) - 1.0);
  Sigma = ReadSigma(r, static_cast<Eigen::Index>(k));
  for (std::vector<double>* step : { &StepU, &StepW })
  {
    std::vector<double>& centre = step == &StepU ? CentreU : CentreW;
    for (std::uint64_t j = 0; j < k; ++j)
    {
      float s, c;
      std::memcpy(&s, r.Take(4), 4);
      std::memcpy(&c, r.Take(4), 4);
      if (!(s >= 0.0f) || !std::isfinite(s) || !std::isfinite(c))
      {
        r.Fail("bad quantization step or centre");
      }
      step->push_back(s);
      centre.push_back(c);
    }
  }
  const Eigen::Index kk = static_cast<Eigen::Index>(k);
  U = Eigen::MatrixXd::Zero(Spatial.NumberOfPoints(), kk);
  W = Eigen::MatrixXd::Zero(3 * numberOfFrames, kk);
  const std::vector<std::int64_t> base = Spatial.PointsOf(1);
  DecodeRows(r, U, base, Centres({ StepU, CentreU }, base.size()), StepU, Bits,
    "SVDB spatial base layer");
  const std::vector<std::int64_t> frames = TemporalRows(Frames, TemporalLayers, 1);
  DecodeRows(r, W, frames, Centres({ StepW, CentreW }, frames.size()), StepW, Bits,
    "SVDB temporal base layer");
  if (!r.AtEnd())
  {
    r.Fail("unexpected bytes after the base layer");
  }
}

void ScalableGeometry::AddSpatialLayer(ByteReader& r)
{
  const int l = r.U8();
  if (l != SpatialDecoded + 1 || l > Spatial.Count)
  {
    r.Fail("spatial layer " + std::to_string(l) + " out of order (expected " + std::to_string(SpatialDecoded + 1) + ")");
  }
  const std::vector<std::int64_t> rows = Spatial.PointsOf(l);
  DecodeRows(r, U, rows, SpatialPrediction(U, Spatial, rows), StepU, Bits, "SVDS");
  if (!r.AtEnd())
  {
    r.Fail("unexpected bytes after the layer");
  }
  SpatialDecoded = l;
}

void ScalableGeometry::AddTemporalLayer(ByteReader& r)
{
  const int l = r.U8();
  if (l != TemporalDecoded + 1 || l > TemporalLayers)
  {
    r.Fail("temporal layer " + std::to_string(l) + " out of order (expected " + std::to_string(TemporalDecoded + 1) + ")");
  }
  const std::vector<std::int64_t> rows = TemporalRows(Frames, TemporalLayers, l);
  DecodeRows(r, W, rows, TemporalPrediction(W, TemporalLayers, l, rows), StepW, Bits, "SVDT");
  if (!r.AtEnd())
  {
    r.Fail("unexpected bytes after the layer");
  }
  TemporalDecoded = l;
}

Eigen::VectorXd ScalableGeometry::ReadSigma(ByteReader& r, Eigen::Index k) const
{
  Eigen::VectorXd sigma(k);
  for (Eigen::Index j = 0; j < k; ++j)
  {
    sigma[j] = SigmaStep * r.U32();
    if (sigma[j] > SigmaMax * (1.0 + 1e-12))
    {
      r.Fail("singular value above its range");
    }
  }
  return sigma;
}

void ScalableGeometry::AddQualityLayer(ByteReader& r)
{
  const int plane = r.U8();
  if (!Complete() || plane != QualityDecoded + 1 || plane > QualityLayers)
  {
    r.Fail("refinement plane " + std::to_string(plane) + " out of order or before the last layer");
  }
  ApplyRefinement(r, U, StepU, plane);
  ApplyRefinement(r, W, StepW, plane);
  Sigma = ReadSigma(r, Sigma.size());
  if (!r.AtEnd())
  {
    r.Fail("unexpected bytes after the plane");
  }
  QualityDecoded = plane;
}

void ScalableGeometry::Points(const std::vector<std::int64_t>& points, std::int64_t f, double* xyz) const
{
  const Eigen::MatrixXd frame = W.middleRows(3 * f, 3) * Sigma.asDiagonal(); // 3 x k
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    const Eigen::Vector3d p = frame * U.row(points[i]).transpose();
    for (int c = 0; c < 3; ++c)
    {
      xyz[3 * i + c] = p[c];
    }
  }
}

PcaGeometry ScalableGeometry::Full() const
{
  PcaGeometry g;
  g.Mean = Eigen::RowVectorXd::Zero(W.rows());
  g.Basis = W;
  g.Coefficients = U * Sigma.asDiagonal();
  return g;
}

} // namespace animgc
