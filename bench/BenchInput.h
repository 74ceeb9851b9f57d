// Reading the dumps the benchmark scripts write (animgc_tools.series.dump_*).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace bench
{

/// u64 N_v, u64 N_f, then B (N_v x 3N_f) as float64, row-major. Read row
/// by row, so that the benchmarks' peak memory holds one copy of B.
inline Eigen::MatrixXd ReadTrajectories(const char* path)
{
  std::ifstream in(path, std::ios::binary);
  std::uint64_t nv = 0, nf = 0;
  in.read(reinterpret_cast<char*>(&nv), 8);
  in.read(reinterpret_cast<char*>(&nf), 8);
  Eigen::MatrixXd b(static_cast<Eigen::Index>(nv), static_cast<Eigen::Index>(3 * nf));
  Eigen::RowVectorXd row(b.cols());
  for (Eigen::Index i = 0; in && i < b.rows(); ++i)
  {
    in.read(reinterpret_cast<char*>(row.data()), static_cast<std::streamsize>(row.size() * 8));
    b.row(i) = row;
  }
  if (!in)
  {
    throw std::runtime_error(std::string("cannot read ") + path);
  }
  return b;
}

/// u64 count, then count x 3 int64 point indices.
inline std::vector<std::int64_t> ReadTriangles(const char* path)
{
  std::ifstream in(path, std::ios::binary);
  std::uint64_t count = 0;
  in.read(reinterpret_cast<char*>(&count), 8);
  std::vector<std::int64_t> ids(3 * count);
  in.read(reinterpret_cast<char*>(ids.data()), static_cast<std::streamsize>(24 * count));
  if (!in)
  {
    throw std::runtime_error(std::string("cannot read ") + path);
  }
  return ids;
}

} // namespace bench
