#include "animgc/format/FileHeader.h"

#include <algorithm>
#include <limits>
#include <string>

namespace animgc
{

Bytes SerializeHeader(const FileHeader& h)
{
  ByteWriter w;
  w.U8(static_cast<std::uint8_t>(h.Codec));
  w.U8(static_cast<std::uint8_t>(h.Kind));
  w.U8(static_cast<std::uint8_t>(h.PointType));
  w.U8(static_cast<std::uint8_t>(h.Written.QuantizationBits));
  w.U64(static_cast<std::uint64_t>(h.NumberOfPoints));
  w.U64(static_cast<std::uint64_t>(h.NumberOfCells));
  w.U64(h.Times.size());
  for (double t : h.Times)
  {
    w.F64(t);
  }
  for (double b : h.Bounds)
  {
    w.F64(b);
  }
  w.F64(h.Written.EnergyThreshold);
  w.U32(static_cast<std::uint32_t>(h.Written.Components));
  return std::move(w.Data);
}

FileHeader ParseHeader(ByteReader r, bool (*isMethod)(Method))
{
  FileHeader h;
  const std::uint8_t method = r.U8();
  if (!isMethod(static_cast<Method>(method)))
  {
    r.Fail("unknown geometry method " + std::to_string(method));
  }
  h.Codec = static_cast<Method>(method);
  const std::uint8_t kind = r.U8();
  if (kind != static_cast<std::uint8_t>(DatasetKind::PolyData) &&
    kind != static_cast<std::uint8_t>(DatasetKind::UnstructuredGrid))
  {
    r.Fail("unknown dataset kind " + std::to_string(kind));
  }
  h.Kind = static_cast<DatasetKind>(kind);
  const std::uint8_t pointType = r.U8();
  if (pointType != static_cast<std::uint8_t>(ScalarType::Float) &&
    pointType != static_cast<std::uint8_t>(ScalarType::Double))
  {
    r.Fail("point coordinates must be float or double, got type " + std::to_string(pointType));
  }
  h.PointType = static_cast<ScalarType>(pointType);
  h.Written.QuantizationBits = r.U8();
  const std::uint64_t points = r.U64();
  const std::uint64_t cells = r.U64();
  if (points > static_cast<std::uint64_t>(MaxPoints))
  {
    r.Fail("number of points " + std::to_string(points) + " outside 0.." + std::to_string(MaxPoints));
  }
  if (cells > static_cast<std::uint64_t>(MaxPoints) * 64)
  {
    r.Fail("number of cells " + std::to_string(cells) + " is not plausible");
  }
  h.NumberOfPoints = static_cast<std::int64_t>(points);
  h.NumberOfCells = static_cast<std::int64_t>(cells);
  const std::uint64_t frames = r.Count(8);
  if (frames < 1 || frames > static_cast<std::uint64_t>(MaxFrames))
  {
    r.Fail("number of frames " + std::to_string(frames) + " outside 1.." + std::to_string(MaxFrames));
  }
  if (points * frames > static_cast<std::uint64_t>(MaxVertexFrames))
  {
    r.Fail(std::to_string(points) + " points in " + std::to_string(frames) + " frames exceed the limit of " +
      std::to_string(MaxVertexFrames) + " vertex-frames");
  }
  h.Times.resize(static_cast<std::size_t>(frames));
  for (auto& t : h.Times)
  {
    t = r.F64();
  }
  for (std::size_t f = 1; f < h.Times.size(); ++f)
  {
    if (!(h.Times[f] > h.Times[f - 1]))
    {
      r.Fail("time values do not increase at frame " + std::to_string(f));
    }
  }
  for (auto& b : h.Bounds)
  {
    b = r.F64();
  }
  h.Written.EnergyThreshold = r.F64();
  h.Written.Components = static_cast<int>(r.U32());
  if (!r.AtEnd())
  {
    r.Fail("unexpected bytes after the header");
  }
  return h;
}

namespace
{
template <typename Stored>
std::array<double, 6> BoundsOfMatrix(const Stored& trajectories)
{
  std::array<double, 6> b{};
  if (trajectories.size() == 0)
  {
    return b;
  }
  for (int k = 0; k < 3; ++k)
  {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (Eigen::Index c = k; c < trajectories.cols(); c += 3)
    {
      lo = std::min(lo, static_cast<double>(trajectories.col(c).minCoeff()));
      hi = std::max(hi, static_cast<double>(trajectories.col(c).maxCoeff()));
    }
    b[2 * k] = lo;
    b[2 * k + 1] = hi;
  }
  return b;
}
}

std::array<double, 6> BoundsOf(const TrajectoryMatrix& stored)
{
  return stored.Visit([](const auto& trajectories) { return BoundsOfMatrix(trajectories); });
}

} // namespace animgc
