#include "animgc/Corrections.h"

#include <algorithm>

#include "animgc/Errors.h"
#include "animgc/RangeCoder.h"

#include <cmath>

namespace animgc
{

namespace
{
double RoundTo(double v, bool toFloat)
{
  return toFloat ? static_cast<double>(static_cast<float>(v)) : v;
}
}

void VertexCorrections::Apply(std::int64_t f, double* xyz) const
{
  if (FrameOffsets.empty())
  {
    return;
  }
  for (std::int64_t k = FrameOffsets[f]; k < FrameOffsets[f + 1]; ++k)
  {
    for (int c = 0; c < 3; ++c)
    {
      xyz[3 * Vertices[k] + c] += Step * Levels[3 * k + c];
    }
  }
}

void VertexCorrections::Apply(std::int64_t f, const std::vector<std::int64_t>& points, double* xyz) const
{
  if (FrameOffsets.empty())
  {
    return;
  }
  for (std::int64_t k = FrameOffsets[f]; k < FrameOffsets[f + 1]; ++k)
  {
    const auto at = std::lower_bound(points.begin(), points.end(), Vertices[k]);
    if (at != points.end() && *at == Vertices[k])
    {
      for (int c = 0; c < 3; ++c)
      {
        xyz[3 * (at - points.begin()) + c] += Step * Levels[3 * k + c];
      }
    }
  }
}

VertexCorrections ComputeCorrections(
  const Eigen::MatrixXd& original, const Eigen::MatrixXd& decoded, double bound, bool roundToFloat)
{
  const Eigen::Index nv = original.rows();
  const Eigen::Index nf = original.cols() / 3;
  // Rounding the corrected value to float32 moves it by up to half an ulp per
  // coordinate; keep that margin out of the quantization's share of the bound.
  const double largest = std::max(original.cwiseAbs().maxCoeff(), decoded.cwiseAbs().maxCoeff());
  const double rounding = roundToFloat ? std::sqrt(3.0) * largest * std::ldexp(1.0, -23) : 0.0;
  if (!(bound > 2.0 * rounding))
  {
    throw InputError("MaxVertexError " + std::to_string(bound) +
      " is below what float32 coordinates of this size can hold (" + std::to_string(2.0 * rounding) + ")");
  }
  VertexCorrections c;
  c.Step = 2.0 * (bound - rounding) / std::sqrt(3.0) * (1.0 - 1e-9);
  c.FrameOffsets.assign(1, 0);
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    for (Eigen::Index i = 0; i < nv; ++i)
    {
      double error2 = 0.0;
      for (int k = 0; k < 3; ++k)
      {
        const double d = RoundTo(decoded(i, 3 * f + k), roundToFloat) - original(i, 3 * f + k);
        error2 += d * d;
      }
      if (error2 <= bound * bound)
      {
        continue;
      }
      c.Vertices.push_back(i);
      for (int k = 0; k < 3; ++k)
      {
        const double residual = original(i, 3 * f + k) - decoded(i, 3 * f + k);
        c.Levels.push_back(static_cast<std::int32_t>(std::lround(residual / c.Step)));
      }
    }
    c.FrameOffsets.push_back(static_cast<std::int64_t>(c.Vertices.size()));
  }
  return c;
}

Bytes VertexCorrections::Serialize() const
{
  ByteWriter w;
  w.F64(Step);
  w.U64(Vertices.size());
  RangeEncoder encoder;
  IntegerModel counts, gaps, levels;
  for (std::size_t f = 0; f + 1 < FrameOffsets.size(); ++f)
  {
    counts.Encode(encoder, static_cast<std::uint32_t>(FrameOffsets[f + 1] - FrameOffsets[f]));
    std::int64_t previous = -1;
    for (std::int64_t k = FrameOffsets[f]; k < FrameOffsets[f + 1]; ++k)
    {
      gaps.Encode(encoder, static_cast<std::uint32_t>(Vertices[k] - previous - 1));
      previous = Vertices[k];
      for (int c = 0; c < 3; ++c)
      {
        levels.Encode(encoder, ZigZag(Levels[3 * k + c]));
      }
    }
  }
  w.Blob(encoder.Finish());
  return std::move(w.Data);
}

VertexCorrections VertexCorrections::Parse(ByteReader& r, std::int64_t numberOfPoints, std::int64_t numberOfFrames)
{
  VertexCorrections c;
  c.Step = r.F64();
  if (!std::isfinite(c.Step) || !(c.Step > 0.0))
  {
    r.Fail("invalid correction step");
  }
  const std::uint64_t total = r.U64();
  if (total > static_cast<std::uint64_t>(numberOfPoints) * static_cast<std::uint64_t>(numberOfFrames))
  {
    r.Fail("more corrections than vertices");
  }
  const std::uint64_t size = r.Count(1);
  const std::uint8_t* stream = r.Take(size);
  RangeDecoder decoder(stream, size, "vertex corrections");
  IntegerModel counts, gaps, levels;
  c.FrameOffsets.assign(1, 0);
  for (std::int64_t f = 0; f < numberOfFrames; ++f)
  {
    const std::uint32_t n = counts.Decode(decoder);
    std::int64_t previous = -1;
    for (std::uint32_t k = 0; k < n; ++k)
    {
      const std::int64_t vertex = previous + 1 + gaps.Decode(decoder);
      if (vertex >= numberOfPoints || c.Vertices.size() >= total)
      {
        r.Fail("correction outside the sequence");
      }
      c.Vertices.push_back(vertex);
      previous = vertex;
      for (int i = 0; i < 3; ++i)
      {
        c.Levels.push_back(UnZigZag(levels.Decode(decoder)));
      }
    }
    c.FrameOffsets.push_back(static_cast<std::int64_t>(c.Vertices.size()));
  }
  if (c.Vertices.size() != total || !r.AtEnd())
  {
    r.Fail("correction count does not match");
  }
  return c;
}

} // namespace animgc
