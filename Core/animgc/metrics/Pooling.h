// What every metric of chapter 5 shares: a frame's points and edge
// lengths, and the pool of the vertices and edges a process counts, whose
// sums are added over the processes of a parallel run (serially: all).
#pragma once

#include "animgc/analysis/MeshGraph.h"
#include "animgc/metrics/KGError.h"

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <vector>

namespace animgc
{

class Communicator;

/// A process's share of a mesh distributed over the processes of a parallel
/// run. Each owned vertex must have its whole neighbourhood on this process
/// (ghost cells: at least TopologicalDistance layers); the other vertices
/// only complete neighbourhoods. Global values count the owned vertices and
/// the edges whose endpoint of smaller global id is owned, over all processes.
struct DistortionPiece
{
  Communicator* Comm = nullptr;
  std::vector<std::int64_t> GlobalIds; // of each local vertex
  std::vector<std::uint8_t> Owned;     // nonzero: this process counts the vertex
};

/// The points of one frame, N_v x 3.
using FramePoints = Eigen::Matrix<double, Eigen::Dynamic, 3>;
FramePoints FrameOf(const Eigen::MatrixXd& trajectories, Eigen::Index f);
/// Length of every unique edge of the graph in a frame.
Eigen::VectorXd EdgeLengths(const MeshGraph& g, const FramePoints& p);
/// num / den with the limits the metrics intend: 0 / 0 = 0, x / 0 = inf.
double Ratio(double numerator, double denominator);

/// Sums over the vertices and edges this process counts, added over the
/// processes: in a serial run all of them; in a parallel one the owned
/// vertices and the edges whose endpoint of smaller global id is owned.
class Pool
{
public:
  Pool(const MeshGraph& g, Eigen::Index nv, const DistortionPiece* piece);
  bool Vertex(Eigen::Index i) const { return VertexMask.empty() || VertexMask[static_cast<std::size_t>(i)]; }
  bool Edge(std::int64_t k) const { return EdgeMask.empty() || EdgeMask[static_cast<std::size_t>(k)]; }
  bool Parallel() const { return Comm != nullptr; }
  const std::vector<std::uint8_t>& VertexFlags() const { return VertexMask; }
  void Sum(double* v, std::size_t n);
  void Sum(Eigen::VectorXd& v) { Sum(v.data(), static_cast<std::size_t>(v.size())); }
  void Maximum(double* v, std::size_t n);
  /// Sum over the counted vertices of column c of m.
  double SumOfColumn(const Eigen::MatrixXd& m, Eigen::Index c) const
  {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < m.rows(); ++i)
    {
      sum += Vertex(i) ? m(i, c) : 0.0;
    }
    return sum;
  }
  /// Sum over the counted vertices of |values|^power.
  double SumOfPowers(const Eigen::VectorXd& values, double power) const
  {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < values.size(); ++i)
    {
      sum += Vertex(i) ? std::pow(std::abs(values[i]), power) : 0.0;
    }
    return sum;
  }
  /// The counted rows of m.
  Eigen::MatrixXd CountedRows(const Eigen::MatrixXd& m) const;

  Communicator* Comm;
  double Vertices = 0.0;
  double Edges = 0.0;

private:
  std::vector<std::uint8_t> VertexMask;
  std::vector<std::uint8_t> EdgeMask;
};

/// The diagonal of the bounding box of all frames of all processes.
double PooledBoundingBoxDiagonal(const Eigen::MatrixXd& trajectories, Pool& pool);
/// KG and the other summaries of KGError.h over the counted vertices of all processes.
ErrorSummary PooledErrors(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed, Pool& pool);
/// PointSetDiameter of the counted rows of all processes (gathered: exact).
double PooledDiameter(const FramePoints& p, Pool& pool);

} // namespace animgc
