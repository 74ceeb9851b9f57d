// Synthetic sequences for the Core tests.
#pragma once

#include "animgc/Sequence.h"
#include "animgc/file/FileReader.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <string>
#include <initializer_list>
#include <random>
#include <vector>

namespace animgc::test
{

/// Whether a decoded block holds a chunk of the given type.
inline bool HasChunk(const CompressedSequence& decoded, const std::string& type)
{
  return std::any_of(
    decoded.Chunks.begin(), decoded.Chunks.end(), [&](const ChunkSummary& c) { return c.Type == type; });
}

/// Frames of a waving grid (scaled), through the builder the VTK layer uses.
inline std::vector<Sequence> WavingGridBlocks(int nx, int ny, int frames, double scale, Topology cells, const std::vector<double>& times = {})
{
  BlockSequenceBuilder builder(frames);
  for (int f = 0; f < frames; ++f)
  {
    std::vector<double> xyz(static_cast<std::size_t>(3 * nx * ny));
    for (int i = 0; i < nx * ny; ++i)
    {
      const double x = i % nx, y = i / nx;
      xyz[3 * i] = scale * (x + 0.1 * std::sin(0.4 * f + y));
      xyz[3 * i + 1] = scale * y;
      xyz[3 * i + 2] = scale * 0.3 * std::cos(0.3 * f + x);
    }
    Topology t = cells;
    builder.AddFrame(times.empty() ? 0.5 * f : times[static_cast<std::size_t>(f)], xyz.data(), nx * ny,
      ScalarType::Double, std::move(t), {});
  }
  return builder.Finish();
}

/// A grid of nx x ny vertices, each square two triangles or one
/// quadrilateral (whose diagonal is then no mesh edge).
inline Topology GridPolygons(int nx, int ny, bool quads)
{
  Topology t;
  t.Kind = DatasetKind::PolyData;
  t.Lists.resize(4);
  CellList& polys = t.Lists[2];
  const auto add = [&polys](std::initializer_list<std::int64_t> cell)
  {
    polys.Connectivity.insert(polys.Connectivity.end(), cell);
    polys.Offsets.push_back(polys.Offsets.back() + static_cast<std::int64_t>(cell.size()));
  };
  for (int j = 0; j + 1 < ny; ++j)
  {
    for (int i = 0; i + 1 < nx; ++i)
    {
      const std::int64_t a = j * nx + i, b = a + 1, c = a + nx, d = c + 1;
      if (quads)
      {
        add({ a, b, d, c });
      }
      else
      {
        add({ a, b, d });
        add({ a, d, c });
      }
    }
  }
  return t;
}

/// A grid of nx x ny vertices in two triangles per square.
inline Topology GridTriangles(int nx, int ny)
{
  return GridPolygons(nx, ny, false);
}

/// B = mean + sum_k coefficient_k(i) * basis_k(t): exactly rank k after centring.
inline Eigen::MatrixXd ExactRankTrajectories(Eigen::Index nv, Eigen::Index nf, Eigen::Index rank, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd coefficients(nv, rank), basis(3 * nf, rank);
  for (Eigen::Index i = 0; i < coefficients.size(); ++i)
  {
    coefficients.data()[i] = normal(rng);
  }
  for (Eigen::Index i = 0; i < basis.size(); ++i)
  {
    basis.data()[i] = normal(rng);
  }
  Eigen::RowVectorXd mean(3 * nf);
  for (Eigen::Index c = 0; c < mean.size(); ++c)
  {
    mean[c] = 5.0 + std::sin(0.1 * c);
  }
  Eigen::MatrixXd b = coefficients * basis.transpose();
  b.rowwise() += mean;
  return b;
}

/// A waving sheet: smooth, full rank, realistic energy decay.
inline Eigen::MatrixXd WavingSheet(int nx, int ny, int nf)
{
  Eigen::MatrixXd b(nx * ny, 3 * nf);
  for (int f = 0; f < nf; ++f)
  {
    const double t = 0.15 * f;
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i)
      {
        const double x = double(i) / (nx - 1), y = double(j) / (ny - 1);
        const int v = j * nx + i;
        b(v, 3 * f) = x + 0.05 * std::sin(3.0 * y + t);
        b(v, 3 * f + 1) = y;
        b(v, 3 * f + 2) = 0.2 * std::sin(6.0 * x - 2.0 * t) * std::cos(2.0 * y + t) + 0.1 * x * x * std::sin(t);
      }
    }
  }
  return b;
}

} // namespace animgc::test
