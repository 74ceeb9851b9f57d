#include "animgc/methods/Corrections.h"

#include <algorithm>

#include "animgc/Errors.h"
#include "animgc/coding/RangeCoder.h"

#include <array>
#include <cmath>

namespace animgc
{

namespace
{
double RoundTo(double v, bool toFloat)
{
  return toFloat ? static_cast<double>(static_cast<float>(v)) : v;
}

/// Every process's corrections (vertices numbered in the whole file) merged
/// on rank 0, each frame's vertices ascending; elsewhere none.
VertexCorrections GatherCorrections(const VertexCorrections& mine, Communicator& comm)
{
  ByteWriter w;
  for (std::size_t k = 0; k < mine.Vertices.size(); ++k)
  {
    w.I64(mine.Vertices[k]);
    for (int c = 0; c < 3; ++c)
    {
      w.I64(mine.Levels[3 * k + static_cast<std::size_t>(c)]);
    }
  }
  ByteWriter offsets;
  for (std::int64_t offset : mine.FrameOffsets)
  {
    offsets.I64(offset);
  }
  w.Raw(offsets.Data.data(), offsets.Data.size());
  const std::vector<Bytes> parts = comm.Gather(w.Data);
  VertexCorrections whole;
  whole.Step = mine.Step;
  whole.FrameOffsets.assign(1, 0);
  if (comm.Rank() != 0)
  {
    return whole;
  }
  const std::size_t frames = mine.FrameOffsets.size() - 1;
  std::vector<std::vector<std::array<std::int64_t, 4>>> byFrame(frames);
  for (const Bytes& part : parts)
  {
    const std::size_t offsetBytes = 8 * (frames + 1);
    if (part.size() < offsetBytes || (part.size() - offsetBytes) % 32 != 0)
    {
      throw FormatError("a process sent corrections of a bad size");
    }
    ByteReader tail(part.data() + part.size() - offsetBytes, offsetBytes, "the corrections' frame offsets");
    std::vector<std::int64_t> partOffsets(frames + 1);
    for (std::int64_t& offset : partOffsets)
    {
      offset = tail.I64();
    }
    ByteReader r(part.data(), part.size() - offsetBytes, "the corrections of a process");
    for (std::size_t f = 0; f < frames; ++f)
    {
      for (std::int64_t k = partOffsets[f]; k < partOffsets[f + 1]; ++k)
      {
        std::array<std::int64_t, 4> entry{};
        for (std::int64_t& v : entry)
        {
          v = r.I64();
        }
        byFrame[f].push_back(entry);
      }
    }
  }
  for (auto& entries : byFrame)
  {
    std::sort(entries.begin(), entries.end());
    for (const auto& e : entries)
    {
      whole.Vertices.push_back(e[0]);
      for (int c = 1; c < 4; ++c)
      {
        whole.Levels.push_back(static_cast<std::int32_t>(e[static_cast<std::size_t>(c)]));
      }
    }
    whole.FrameOffsets.push_back(static_cast<std::int64_t>(whole.Vertices.size()));
  }
  return whole;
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

namespace
{
template <typename Stored>
VertexCorrections CorrectionsOf(const Stored& original, const Eigen::MatrixXd& decoded, double bound,
  bool roundToFloat, const RowShare* share)
{
  const Eigen::Index nv = original.rows();
  const Eigen::Index nf = original.cols() / 3;
  // Rounding the corrected value to float32 moves it by up to half an ulp per
  // coordinate; keep that margin out of the quantization's share of the bound.
  double largest =
    nv > 0 ? std::max(static_cast<double>(original.cwiseAbs().maxCoeff()), decoded.cwiseAbs().maxCoeff()) : 0.0;
  if (share)
  {
    share->Comm->Maximum(&largest, 1);
  }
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
      c.Vertices.push_back(share ? share->Rows[static_cast<std::size_t>(i)] : i);
      for (int k = 0; k < 3; ++k)
      {
        const double residual = original(i, 3 * f + k) - decoded(i, 3 * f + k);
        c.Levels.push_back(static_cast<std::int32_t>(std::lround(residual / c.Step)));
      }
    }
    c.FrameOffsets.push_back(static_cast<std::int64_t>(c.Vertices.size()));
  }
  return share ? GatherCorrections(c, *share->Comm) : c;
}
}

VertexCorrections ComputeCorrections(const TrajectoryMatrix& original, const Eigen::MatrixXd& decoded, double bound,
  bool roundToFloat, const RowShare* share)
{
  return original.Visit([&](const auto& b) { return CorrectionsOf(b, decoded, bound, roundToFloat, share); });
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
