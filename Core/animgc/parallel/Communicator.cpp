#include "animgc/parallel/Communicator.h"

#include "animgc/Errors.h"

#include <algorithm>
#include <cstring>
#include <numeric>

namespace animgc
{

namespace
{
Bytes DoublesToBytes(const double* values, std::size_t count)
{
  Bytes b(count * sizeof(double));
  std::memcpy(b.data(), values, b.size());
  return b;
}

/// Folds every process's doubles into values with op, in rank order.
template <typename Op>
void Reduce(Communicator& comm, double* values, std::size_t count, Op op)
{
  const std::vector<Bytes> all = comm.AllGather(DoublesToBytes(values, count));
  std::memcpy(values, all.front().data(), count * sizeof(double));
  std::vector<double> other(count);
  for (std::size_t r = 1; r < all.size(); ++r)
  {
    std::memcpy(other.data(), all[r].data(), count * sizeof(double));
    for (std::size_t i = 0; i < count; ++i)
    {
      values[i] = op(values[i], other[i]);
    }
  }
}
} // namespace

void Communicator::Sum(double* values, std::size_t count)
{
  Reduce(*this, values, count, [](double a, double b) { return a + b; });
}

void Communicator::Minimum(double* values, std::size_t count)
{
  Reduce(*this, values, count, [](double a, double b) { return std::min(a, b); });
}

void Communicator::Maximum(double* values, std::size_t count)
{
  Reduce(*this, values, count, [](double a, double b) { return std::max(a, b); });
}

void Communicator::Broadcast(Bytes& bytes)
{
  bytes = AllGather(Rank() == 0 ? bytes : Bytes{}).front();
}

std::vector<Bytes> Communicator::Gather(const Bytes& mine)
{
  std::vector<Bytes> all = AllGather(mine);
  if (Rank() != 0)
  {
    all.clear();
  }
  return all;
}

Bytes Communicator::Scatter(const std::vector<Bytes>& parts)
{
  ByteWriter w;
  if (Rank() == 0)
  {
    for (const Bytes& part : parts)
    {
      w.Blob(part);
    }
  }
  Broadcast(w.Data);
  ByteReader r(w.Data.data(), w.Data.size(), "a scattered message");
  for (int k = 0; k < Rank(); ++k)
  {
    r.Blob();
  }
  return r.Blob();
}

void SumOver(Communicator& comm, Eigen::MatrixXd& m)
{
  comm.Sum(m.data(), static_cast<std::size_t>(m.size()));
}

void BroadcastMatrix(Communicator& comm, Eigen::MatrixXd& m)
{
  ByteWriter w;
  if (comm.Rank() == 0)
  {
    w.I64(m.rows());
    w.I64(m.cols());
    w.Raw(m.data(), sizeof(double) * static_cast<std::size_t>(m.size()));
  }
  comm.Broadcast(w.Data);
  ByteReader r(w.Data.data(), w.Data.size(), "a broadcast matrix");
  const Eigen::Index rows = static_cast<Eigen::Index>(r.I64()), cols = static_cast<Eigen::Index>(r.I64());
  m.resize(rows, cols);
  std::memcpy(m.data(), r.Take(sizeof(double) * static_cast<std::size_t>(m.size())), sizeof(double) * m.size());
}

namespace
{
/// The local rows that are wanted, each with where it is wanted, for WantedRows.
template <typename Stored>
Bytes PackWantedRows(const Stored& local, const RowShare& share, const std::vector<std::int64_t>& wanted)
{
  std::vector<std::pair<std::int64_t, std::int64_t>> positions; // (row, where it is wanted)
  for (std::size_t k = 0; k < wanted.size(); ++k)
  {
    positions.emplace_back(wanted[k], static_cast<std::int64_t>(k));
  }
  std::sort(positions.begin(), positions.end());
  ByteWriter w;
  for (std::size_t i = 0; i < share.Rows.size(); ++i)
  {
    auto at = std::lower_bound(positions.begin(), positions.end(), std::make_pair(share.Rows[i], std::int64_t(-1)));
    for (; at != positions.end() && at->first == share.Rows[i]; ++at)
    {
      w.I64(at->second);
      const Eigen::RowVectorXd row = local.row(static_cast<Eigen::Index>(i)).template cast<double>();
      w.Raw(row.data(), sizeof(double) * static_cast<std::size_t>(local.cols()));
    }
  }
  return std::move(w.Data);
}

/// Rows (count of them, cols each) at the positions the parts name.
Eigen::MatrixXd UnpackRows(const std::vector<Bytes>& parts, Eigen::Index count, Eigen::Index cols)
{
  Eigen::MatrixXd rows(count, cols);
  std::vector<double> row(static_cast<std::size_t>(cols));
  for (const Bytes& part : parts)
  {
    ByteReader r(part.data(), part.size(), "the rows of a process");
    while (!r.AtEnd())
    {
      const std::int64_t k = r.I64();
      if (k < 0 || k >= count)
      {
        r.Fail("row " + std::to_string(k) + " is not wanted");
      }
      std::memcpy(row.data(), r.Take(sizeof(double) * row.size()), sizeof(double) * row.size());
      rows.row(static_cast<Eigen::Index>(k)) = Eigen::Map<const Eigen::RowVectorXd>(row.data(), cols);
    }
  }
  return rows;
}

std::vector<std::int64_t> AllRows(std::int64_t count)
{
  std::vector<std::int64_t> rows(static_cast<std::size_t>(count));
  std::iota(rows.begin(), rows.end(), std::int64_t(0));
  return rows;
}
}

template <typename Stored>
Eigen::MatrixXd WholeRows(const Stored& local, const RowShare& share, const std::vector<std::int64_t>& wanted)
{
  return UnpackRows(share.Comm->AllGather(PackWantedRows(local, share, wanted)),
    static_cast<Eigen::Index>(wanted.size()), local.cols());
}
template Eigen::MatrixXd WholeRows(const Eigen::MatrixXd&, const RowShare&, const std::vector<std::int64_t>&);
template Eigen::MatrixXd WholeRows(const Eigen::MatrixXf&, const RowShare&, const std::vector<std::int64_t>&);

Eigen::MatrixXd RowsOnRoot(const Eigen::MatrixXd& local, const RowShare& share)
{
  const std::vector<Bytes> parts = share.Comm->Gather(PackWantedRows(local, share, AllRows(share.TotalRows)));
  return UnpackRows(parts, share.Comm->Rank() == 0 ? static_cast<Eigen::Index>(share.TotalRows) : 0, local.cols());
}

Eigen::MatrixXd RowsFromRoot(const Eigen::MatrixXd& whole, const RowShare& share)
{
  ByteWriter mine;
  for (std::int64_t row : share.Rows)
  {
    mine.I64(row);
  }
  const std::size_t rowBytes = sizeof(double) * static_cast<std::size_t>(whole.cols());
  const std::vector<Bytes> wanted = share.Comm->Gather(mine.Data);
  std::vector<Bytes> parts;
  for (std::size_t p = 0; p < wanted.size(); ++p)
  {
    ByteReader r(wanted[p].data(), wanted[p].size(), "the rows process " + std::to_string(p) + " wants");
    ByteWriter w;
    while (!r.AtEnd())
    {
      const std::int64_t row = r.I64();
      if (row < 0 || row >= whole.rows())
      {
        r.Fail("row " + std::to_string(row) + " is not in the matrix");
      }
      w.Raw(whole.row(static_cast<Eigen::Index>(row)).eval().data(), rowBytes);
    }
    parts.push_back(std::move(w.Data));
  }
  const Bytes rows = share.Comm->Scatter(parts);
  const Eigen::Index count = static_cast<Eigen::Index>(share.Rows.size());
  if (rows.size() != rowBytes * static_cast<std::size_t>(count))
  {
    throw FormatError("rank 0 sent " + std::to_string(rows.size()) + " bytes for " + std::to_string(count) + " rows");
  }
  Eigen::MatrixXd local(count, whole.cols());
  Eigen::RowVectorXd row(whole.cols());
  for (Eigen::Index i = 0; i < count; ++i)
  {
    std::memcpy(row.data(), rows.data() + rowBytes * static_cast<std::size_t>(i), rowBytes);
    local.row(i) = row;
  }
  return local;
}

void AgreeOnErrors(Communicator& comm, const std::string& localError)
{
  double failed = localError.empty() ? 0.0 : 1.0;
  comm.Sum(&failed, 1);
  if (failed == 0.0)
  {
    return;
  }
  const std::vector<Bytes> messages = comm.AllGather(Bytes(localError.begin(), localError.end()));
  for (std::size_t r = 0; r < messages.size(); ++r)
  {
    if (!messages[r].empty())
    {
      const std::string what(messages[r].begin(), messages[r].end());
      throw InputError(messages.size() > 1 ? "process " + std::to_string(r) + ": " + what : what);
    }
  }
  throw InputError("a process failed");
}

std::vector<std::uint8_t> OwnOnce(const std::vector<std::int64_t>& globalIds, std::vector<std::uint8_t> owned,
  const std::vector<std::uint8_t>& shared, Communicator& comm)
{
  std::vector<std::int64_t> candidates;
  for (std::size_t i = 0; i < globalIds.size(); ++i)
  {
    if (owned[i] && shared[i])
    {
      candidates.push_back(globalIds[i]);
    }
  }
  ByteWriter w;
  WriteIds(w, candidates);
  const std::vector<Bytes> all = comm.AllGather(w.Data);
  std::vector<std::int64_t> lower; // owned by a process of lower rank
  for (int r = 0; r < comm.Rank(); ++r)
  {
    ByteReader reader(all[static_cast<std::size_t>(r)].data(), all[static_cast<std::size_t>(r)].size(),
      "the shared points of process " + std::to_string(r));
    const std::vector<std::int64_t> theirs = ReadIds(reader);
    lower.insert(lower.end(), theirs.begin(), theirs.end());
  }
  std::sort(lower.begin(), lower.end());
  for (std::size_t i = 0; i < globalIds.size(); ++i)
  {
    if (owned[i] && shared[i] && std::binary_search(lower.begin(), lower.end(), globalIds[i]))
    {
      owned[i] = 0;
    }
  }
  return owned;
}

void CheckOwnedOnce(const std::vector<std::int64_t>& globalIds, const std::vector<std::uint8_t>& owned, Communicator& comm)
{
  double counts[2] = { 0.0, -1.0 }; // owned points, largest global id
  for (std::size_t i = 0; i < owned.size(); ++i)
  {
    counts[0] += owned[i] ? 1.0 : 0.0;
    counts[1] = std::max(counts[1], static_cast<double>(globalIds[i]));
  }
  comm.Sum(counts, 1);
  comm.Maximum(counts + 1, 1);
  if (counts[0] != counts[1] + 1.0)
  {
    throw InputError("the pieces own " + std::to_string(static_cast<long long>(counts[0])) + " points of a mesh of " +
      std::to_string(static_cast<long long>(counts[1] + 1.0)) +
      ": points on piece boundaries must be marked as ghosts on all but one piece (pieces with ghost cells, as "
      "the AnimGC reader gives)");
  }
}

} // namespace animgc
