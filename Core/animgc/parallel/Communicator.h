// The collective operations of a parallel run, as the Core sees them, and
// the primitives every parallel algorithm builds on: rows of a distributed
// matrix gathered or scattered, errors agreed on, points owned once. The
// parallel steps themselves live beside their serial algorithms.
#pragma once

#include "animgc/Bytes.h"

#include <Eigen/Core>

#include <cstdint>
#include <exception>
#include <string>
#include <vector>

namespace animgc
{

/// Collective operations of a parallel run: every process calls each one,
/// in the same order. Rank 0 is the root. The VTK layer implements them with
/// vtkMultiProcessController; every operation has a default made of
/// AllGather, which is all a test double must provide.
class Communicator
{
public:
  virtual ~Communicator() = default;
  virtual int Rank() const = 0;
  virtual int Size() const = 0;
  /// Every process's bytes, in rank order, on every process.
  virtual std::vector<Bytes> AllGather(const Bytes& mine) = 0;
  /// Element-wise sum, minimum and maximum over the processes, on every process.
  virtual void Sum(double* values, std::size_t count);
  virtual void Minimum(double* values, std::size_t count);
  virtual void Maximum(double* values, std::size_t count);
  /// Rank 0's bytes on every process.
  virtual void Broadcast(Bytes& bytes);
  /// Every process's bytes, in rank order, on rank 0; empty elsewhere.
  virtual std::vector<Bytes> Gather(const Bytes& mine);
  /// parts[r], given on rank 0 (ignored elsewhere), to process r.
  virtual Bytes Scatter(const std::vector<Bytes>& parts);
};

/// The communicator of a run of one process.
class SerialCommunicator final : public Communicator
{
public:
  int Rank() const override { return 0; }
  int Size() const override { return 1; }
  std::vector<Bytes> AllGather(const Bytes& mine) override { return { mine }; }
};

/// A process's share of the rows of a matrix distributed over processes
/// (the vertices of a sequence): each row is on exactly one process.
struct RowShare
{
  Communicator* Comm = nullptr;
  std::vector<std::int64_t> Rows; // index in the whole matrix of each local row
  std::int64_t TotalRows = 0;
};

/// m replaced by its element-wise sum over the processes.
void SumOver(Communicator& comm, Eigen::MatrixXd& m);
/// Rank 0's m on every process.
void BroadcastMatrix(Communicator& comm, Eigen::MatrixXd& m);
/// The rows wanted (indices in the whole matrix), in that order, on every process.
template <typename Stored> // Eigen::MatrixXd or MatrixXf (a float32 trajectory matrix's rows, widened)
Eigen::MatrixXd WholeRows(const Stored& local, const RowShare& share, const std::vector<std::int64_t>& wanted);
/// The whole matrix (TotalRows rows, in order) on rank 0; no rows elsewhere.
Eigen::MatrixXd RowsOnRoot(const Eigen::MatrixXd& local, const RowShare& share);
/// Each process's rows (share.Rows, in that order) of the whole matrix rank 0
/// gives; whole has the same columns on every process.
Eigen::MatrixXd RowsFromRoot(const Eigen::MatrixXd& whole, const RowShare& share);

/// Throws InputError on every process when any process reports an error
/// (the first in rank order), so that no process waits in a collective
/// operation another has left.
void AgreeOnErrors(Communicator& comm, const std::string& localError);

/// Runs work on rank 0 and agrees on its outcome (an error thrown there
/// is thrown on every process).
template <typename Work>
void OnRoot(Communicator& comm, Work work)
{
  std::string error;
  if (comm.Rank() == 0)
  {
    try
    {
      work();
    }
    catch (const std::exception& e)
    {
      error = e.what();
      if (error.empty())
      {
        error = "unknown error";
      }
    }
  }
  AgreeOnErrors(comm, error);
}

/// Ownership of the points a process holds, each owned by one process: of
/// the points it owns that may be owned elsewhere too (shared: on the
/// boundary of its piece), it keeps those no process of lower rank owns.
/// Collective; returns the new owned flags.
std::vector<std::uint8_t> OwnOnce(const std::vector<std::int64_t>& globalIds, std::vector<std::uint8_t> owned,
  const std::vector<std::uint8_t>& shared, Communicator& comm);
/// Throws InputError (on every process) unless every point of the whole
/// mesh is owned by exactly one process: the owned counts add up to the
/// number of distinct global ids, 0 .. largest. Collective.
void CheckOwnedOnce(const std::vector<std::int64_t>& globalIds, const std::vector<std::uint8_t>& owned, Communicator& comm);

} // namespace animgc
