// The trajectory matrix B of a sequence, held in the precision of its points.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace animgc
{

/// Trajectory matrix B (thesis eq. 1.7-1.8): row i is vertex i, columns
/// 3f..3f+2 its x, y, z in frame f. Float32 points are held as float32
/// (half the memory of doubles, the same values); everything computed
/// from them is computed in double. Algorithms that read B are templates
/// over the two storages, reached through Visit.
class TrajectoryMatrix
{
public:
  TrajectoryMatrix() = default;
  TrajectoryMatrix(Eigen::MatrixXd values)
    : Doubles(std::move(values))
  {
  }
  TrajectoryMatrix(Eigen::MatrixXf values)
    : Floats(std::move(values))
    , Single(true)
  {
  }

  Eigen::Index rows() const { return Single ? Floats.rows() : Doubles.rows(); }
  Eigen::Index cols() const { return Single ? Floats.cols() : Doubles.cols(); }
  bool SinglePrecision() const { return Single; }

  /// Value (i, c), widened to double.
  double operator()(Eigen::Index i, Eigen::Index c) const { return Single ? Floats(i, c) : Doubles(i, c); }
  /// Stores value at (i, c); rounded to float when single precision.
  void Set(Eigen::Index i, Eigen::Index c, double value)
  {
    if (Single)
    {
      Floats(i, c) = static_cast<float>(value);
    }
    else
    {
      Doubles(i, c) = value;
    }
  }

  /// An uninitialized rows x cols matrix in the given precision.
  void Resize(Eigen::Index rows, Eigen::Index cols, bool singlePrecision)
  {
    Single = singlePrecision;
    Floats.resize(Single ? rows : 0, Single ? cols : 0);
    Doubles.resize(Single ? 0 : rows, Single ? 0 : cols);
  }
  /// Keeps the first cols columns.
  void KeepColumns(Eigen::Index cols)
  {
    if (Single)
    {
      Floats.conservativeResize(Eigen::NoChange, cols);
    }
    else
    {
      Doubles.conservativeResize(Eigen::NoChange, cols);
    }
  }

  /// f(const Eigen::MatrixXf&) or f(const Eigen::MatrixXd&), whichever is held.
  template <typename Function>
  decltype(auto) Visit(Function&& f) const
  {
    return Single ? f(Floats) : f(Doubles);
  }
  template <typename Function>
  decltype(auto) Visit(Function&& f)
  {
    return Single ? f(Floats) : f(Doubles);
  }

  /// The doubles of a matrix held in double (std::logic_error otherwise):
  /// for the code that reads B only in double.
  const Eigen::MatrixXd& Double() const
  {
    if (Single)
    {
      throw std::logic_error("a single-precision trajectory matrix read as doubles");
    }
    return Doubles;
  }
  /// B in double: the matrix itself, or its values widened into storage.
  const Eigen::MatrixXd& AsDouble(Eigen::MatrixXd& storage) const
  {
    if (!Single)
    {
      return Doubles;
    }
    storage = Floats.cast<double>();
    return storage;
  }
  Eigen::MatrixXd ToDouble() const { return Single ? Eigen::MatrixXd(Floats.cast<double>()) : Doubles; }

  bool operator==(const TrajectoryMatrix& o) const
  {
    return Single == o.Single && rows() == o.rows() && cols() == o.cols() &&
      (Single ? Floats == o.Floats : Doubles == o.Doubles);
  }

private:
  Eigen::MatrixXf Floats;
  Eigen::MatrixXd Doubles;
  bool Single = false;
};

/// The mean of every column of B (Eigen::MatrixXd or MatrixXf), in double.
/// A float32 B is widened a few columns at a time, the first of them an
/// even column, into doubles whose columns start at the same alignment as
/// a double B's: Eigen's vectorized sums follow the alignment, so the means
/// are those of the same values held in double, bit for bit.
template <typename Stored>
Eigen::RowVectorXd ColumnMeans(const Stored& b)
{
  if constexpr (std::is_same_v<typename Stored::Scalar, double>)
  {
    return b.colwise().mean();
  }
  else
  {
    constexpr Eigen::Index ColumnsAtOnce = 8; // even
    Eigen::RowVectorXd means(b.cols());
    Eigen::MatrixXd widened;
    for (Eigen::Index first = 0; first < b.cols(); first += ColumnsAtOnce)
    {
      const Eigen::Index count = std::min(ColumnsAtOnce, b.cols() - first);
      widened = b.middleCols(first, count).template cast<double>();
      means.segment(first, count) = widened.colwise().mean();
    }
    return means;
  }
}

} // namespace animgc
