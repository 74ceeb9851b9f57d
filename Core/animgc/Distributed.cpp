#include "animgc/Distributed.h"

#include "animgc/Errors.h"
#include "animgc/MeshConnectivity.h"
#include "animgc/Pca.h"
#include "animgc/PcaCodec.h"
#include "animgc/SpatialLayers.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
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

void Report(const ProgressCallback& progress, double value)
{
  if (progress)
  {
    progress(value);
  }
}

// What a piece sends rank 0: everything but its geometry, over global point
// indices and without its ghost cells. Trusted (the same program wrote it),
// but read with bounds checks all the same.
struct Skeleton
{
  std::vector<std::int64_t> Points;
  std::vector<double> Times;
  ScalarType PointType = ScalarType::Float;
  DatasetKind Kind = DatasetKind::PolyData;
  std::vector<CellList> Lists;          // over global point indices
  std::vector<std::uint8_t> CellTypes;  // of the kept cells
  std::vector<std::int64_t> GlobalCells; // of the kept cells, or empty
  std::vector<ArrayTrack> Arrays;       // cell arrays of the kept cells only
};

void WriteArray(ByteWriter& w, const ArrayTrack& track)
{
  const ArrayInfo& info = track.Info;
  w.String(info.Name);
  w.U8(static_cast<std::uint8_t>(info.Where));
  w.U8(static_cast<std::uint8_t>(info.Type));
  w.U32(static_cast<std::uint32_t>(info.Components));
  w.U32(static_cast<std::uint32_t>(info.ComponentNames.size()));
  for (const std::string& name : info.ComponentNames)
  {
    w.String(name);
  }
  w.U8(info.Role);
  w.U8(track.Constant ? 1 : 0);
  w.U64(track.Frames.size());
  for (const ArrayValues& v : track.Frames)
  {
    w.I64(v.Tuples);
    w.Blob(v.Values);
    w.U64(v.Strings.size());
    for (const std::string& s : v.Strings)
    {
      w.String(s);
    }
  }
}

ArrayTrack ReadArray(ByteReader& r)
{
  ArrayTrack track;
  ArrayInfo& info = track.Info;
  info.Name = r.String();
  info.Where = static_cast<Association>(r.U8());
  info.Type = static_cast<ScalarType>(r.U8());
  info.Components = static_cast<int>(r.U32());
  info.ComponentNames.resize(r.U32());
  for (std::string& name : info.ComponentNames)
  {
    name = r.String();
  }
  info.Role = r.U8();
  track.Constant = r.U8() != 0;
  track.Frames.resize(static_cast<std::size_t>(r.Count(16)));
  for (ArrayValues& v : track.Frames)
  {
    v.Tuples = r.I64();
    v.Values = r.Blob();
    v.Strings.resize(static_cast<std::size_t>(r.Count(4)));
    for (std::string& s : v.Strings)
    {
      s = r.String();
    }
  }
  return track;
}

Bytes SerializeSkeleton(const SequencePiece& piece)
{
  const Sequence& s = piece.Local;
  const std::int64_t cells = s.Cells.NumberOfCells();
  std::vector<std::int64_t> keptCells;
  for (std::int64_t c = 0; c < cells; ++c)
  {
    if (piece.GhostCells.empty() || piece.GhostCells[static_cast<std::size_t>(c)] == 0)
    {
      keptCells.push_back(c);
    }
  }
  ByteWriter w;
  WriteIds(w, piece.GlobalPoints);
  w.U64(s.Times.size());
  for (double t : s.Times)
  {
    w.F64(t);
  }
  w.U8(static_cast<std::uint8_t>(s.PointType));
  w.U8(static_cast<std::uint8_t>(s.Cells.Kind));
  w.U32(static_cast<std::uint32_t>(s.Cells.Lists.size()));
  std::int64_t first = 0; // VTK numbers the cells of all lists in turn
  for (const CellList& list : s.Cells.Lists)
  {
    CellList kept;
    for (std::int64_t c = 0; c < list.NumberOfCells(); ++c)
    {
      if (!piece.GhostCells.empty() && piece.GhostCells[static_cast<std::size_t>(first + c)] != 0)
      {
        continue;
      }
      for (std::int64_t k = list.Offsets[c]; k < list.Offsets[c + 1]; ++k)
      {
        kept.Connectivity.push_back(piece.GlobalPoints[static_cast<std::size_t>(list.Connectivity[k])]);
      }
      kept.Offsets.push_back(static_cast<std::int64_t>(kept.Connectivity.size()));
    }
    first += list.NumberOfCells();
    WriteIds(w, kept.Offsets);
    WriteIds(w, kept.Connectivity);
  }
  std::vector<std::uint8_t> types;
  std::vector<std::int64_t> globalCells;
  for (std::int64_t c : keptCells)
  {
    if (!s.Cells.CellTypes.empty())
    {
      types.push_back(s.Cells.CellTypes[static_cast<std::size_t>(c)]);
    }
    if (!piece.GlobalCells.empty())
    {
      globalCells.push_back(piece.GlobalCells[static_cast<std::size_t>(c)]);
    }
  }
  w.Blob(Bytes(types.begin(), types.end()));
  w.U8(piece.GlobalCells.empty() ? 0 : 1);
  WriteIds(w, globalCells);
  w.U32(static_cast<std::uint32_t>(s.Arrays.size()));
  for (const ArrayTrack& track : s.Arrays)
  {
    if (track.Info.Where != Association::Cell)
    {
      WriteArray(w, track);
      continue;
    }
    ArrayTrack kept{ track.Info, track.Constant, {} };
    for (const ArrayValues& v : track.Frames)
    {
      kept.Frames.push_back(SelectTuples(track.Info, v, keptCells));
    }
    WriteArray(w, kept);
  }
  return w.Data;
}

Skeleton ParseSkeleton(const Bytes& bytes, int rank)
{
  ByteReader r(bytes.data(), bytes.size(), "the piece of process " + std::to_string(rank));
  Skeleton k;
  k.Points = ReadIds(r);
  k.Times.resize(static_cast<std::size_t>(r.Count(8)));
  for (double& t : k.Times)
  {
    t = r.F64();
  }
  k.PointType = static_cast<ScalarType>(r.U8());
  k.Kind = static_cast<DatasetKind>(r.U8());
  k.Lists.resize(r.U32());
  for (CellList& list : k.Lists)
  {
    list.Offsets = ReadIds(r);
    list.Connectivity = ReadIds(r);
  }
  const Bytes types = r.Blob();
  k.CellTypes.assign(types.begin(), types.end());
  const bool hasGlobalCells = r.U8() != 0;
  k.GlobalCells = ReadIds(r);
  if (!hasGlobalCells)
  {
    k.GlobalCells.clear();
  }
  k.Arrays.resize(r.U32());
  for (ArrayTrack& track : k.Arrays)
  {
    track = ReadArray(r);
  }
  return k;
}

/// Where the points and cells of the whole sequence come from.
struct Assembly
{
  Sequence Side;                         // everything but the geometry (Trajectories has no columns)
  std::vector<int> PointOwner;           // rank storing each global point
  std::vector<std::int64_t> PointLocal;  // its index in that rank's piece
  std::vector<std::int64_t> FileRow;     // row of each global point in the file
};

std::size_t TupleBytes(const ArrayInfo& info)
{
  return static_cast<std::size_t>(info.Components) * static_cast<std::size_t>(ScalarSize(info.Type));
}

/// One frame of an assembled array: tuple t comes from source[t] = (rank, tuple there).
ArrayValues AssembleValues(const std::vector<Skeleton>& pieces, const ArrayInfo& info, std::size_t a, std::size_t f,
  const std::vector<std::pair<int, std::int64_t>>& source)
{
  ArrayValues out;
  out.Tuples = static_cast<std::int64_t>(source.size());
  const std::size_t components = static_cast<std::size_t>(info.Components);
  const std::size_t tupleBytes = TupleBytes(info);
  if (info.Type == ScalarType::String)
  {
    out.Strings.resize(source.size() * components);
  }
  else
  {
    out.Values.resize(source.size() * tupleBytes);
  }
  for (std::size_t t = 0; t < source.size(); ++t)
  {
    const ArrayTrack& track = pieces[static_cast<std::size_t>(source[t].first)].Arrays[a];
    const ArrayValues& v = track.Constant ? track.Frames.front() : track.Frames[f];
    const std::size_t from = static_cast<std::size_t>(source[t].second);
    if (info.Type == ScalarType::String)
    {
      std::copy_n(v.Strings.begin() + static_cast<std::ptrdiff_t>(from * components), components,
        out.Strings.begin() + static_cast<std::ptrdiff_t>(t * components));
    }
    else
    {
      std::memcpy(out.Values.data() + t * tupleBytes, v.Values.data() + from * tupleBytes, tupleBytes);
    }
  }
  return out;
}

Assembly Assemble(const std::vector<Skeleton>& pieces, bool reorder)
{
  Assembly result;
  Sequence& side = result.Side;
  // Pieces without points (a process with no share of the data) may lack
  // the arrays too; the first piece with points is the reference.
  const auto reference = std::find_if(pieces.begin(), pieces.end(), [](const Skeleton& k) { return !k.Points.empty(); });
  if (reference == pieces.end())
  {
    throw InputError("no piece has points");
  }
  const Skeleton& root = *reference;
  std::int64_t points = 0;
  for (const Skeleton& k : pieces)
  {
    for (std::int64_t g : k.Points)
    {
      if (g < 0 || g >= MaxPoints)
      {
        throw InputError("a piece has the global point id " + std::to_string(g) + ", outside 0 .. " +
          std::to_string(MaxPoints - 1));
      }
      points = std::max(points, g + 1);
    }
  }
  side.NumberOfPoints = points;
  side.Times = root.Times;
  side.Cells.Kind = root.Kind;
  side.Cells.Lists.resize(root.Lists.size());
  result.PointOwner.assign(static_cast<std::size_t>(points), -1);
  result.PointLocal.assign(static_cast<std::size_t>(points), -1);
  bool anyPoints = false;
  for (std::size_t r = 0; r < pieces.size(); ++r)
  {
    const Skeleton& k = pieces[r];
    if (k.Times != root.Times)
    {
      throw InputError("process " + std::to_string(r) + " has other time steps than process 0");
    }
    if (k.Points.empty())
    {
      continue;
    }
    if (k.Kind != root.Kind || k.Lists.size() != root.Lists.size() || k.Arrays.size() != root.Arrays.size())
    {
      throw InputError("the pieces of processes " + std::to_string(reference - pieces.begin()) + " and " +
        std::to_string(r) + " differ in dataset type or in their arrays");
    }
    for (std::size_t a = 0; a < k.Arrays.size(); ++a)
    {
      if (!k.Arrays[a].Info.SameLayout(root.Arrays[a].Info))
      {
        throw InputError("array '" + root.Arrays[a].Info.Name + "' differs between the pieces of processes " +
          std::to_string(reference - pieces.begin()) + " and " + std::to_string(r));
      }
    }
    side.PointType = anyPoints && side.PointType == ScalarType::Double ? side.PointType : k.PointType;
    anyPoints = true;
    for (std::size_t i = 0; i < k.Points.size(); ++i)
    {
      const std::size_t g = static_cast<std::size_t>(k.Points[i]);
      if (result.PointOwner[g] == static_cast<int>(r))
      {
        throw InputError("the piece of process " + std::to_string(r) + " holds global point " + std::to_string(g) +
          " twice");
      }
      if (result.PointOwner[g] < 0)
      {
        result.PointOwner[g] = static_cast<int>(r);
        result.PointLocal[g] = static_cast<std::int64_t>(i);
      }
    }
  }
  for (std::size_t g = 0; g < result.PointOwner.size(); ++g)
  {
    if (result.PointOwner[g] < 0)
    {
      throw InputError("global point id " + std::to_string(g) + " is in no piece (the ids must number the points "
        "0 .. N-1)");
    }
  }

  // Cells: in global cell order when every piece numbers its cells, else piece after piece.
  struct CellSource
  {
    std::int64_t Global;
    int Rank;
    std::size_t List;
    std::int64_t Index;     // in its list of that piece
    std::int64_t KeptIndex; // among that piece's kept cells
  };
  std::vector<CellSource> cells;
  bool numbered = true;
  for (std::size_t r = 0; r < pieces.size(); ++r)
  {
    const Skeleton& k = pieces[r];
    if (k.Points.empty())
    {
      continue;
    }
    std::int64_t kept = 0;
    for (std::size_t l = 0; l < k.Lists.size(); ++l)
    {
      for (std::int64_t c = 0; c < k.Lists[l].NumberOfCells(); ++c, ++kept)
      {
        cells.push_back({ 0, static_cast<int>(r), l, c, kept });
      }
    }
    numbered = numbered && (kept == 0 || static_cast<std::int64_t>(k.GlobalCells.size()) == kept);
    if (!k.CellTypes.empty() && static_cast<std::int64_t>(k.CellTypes.size()) != kept)
    {
      throw InputError("the piece of process " + std::to_string(r) + " has cell types for some cells only");
    }
  }
  if (numbered)
  {
    for (CellSource& c : cells)
    {
      c.Global = pieces[static_cast<std::size_t>(c.Rank)].GlobalCells[static_cast<std::size_t>(c.KeptIndex)];
    }
    std::stable_sort(cells.begin(), cells.end(), [](const CellSource& a, const CellSource& b) { return a.Global < b.Global; });
    for (std::size_t i = 1; i < cells.size(); ++i)
    {
      if (cells[i].Global == cells[i - 1].Global)
      {
        throw InputError("global cell id " + std::to_string(cells[i].Global) + " is in two pieces (mark one as a ghost cell)");
      }
    }
  }
  // VTK numbers polydata cells list after list.
  std::stable_sort(cells.begin(), cells.end(), [](const CellSource& a, const CellSource& b) { return a.List < b.List; });
  for (const CellSource& c : cells)
  {
    const CellList& from = pieces[static_cast<std::size_t>(c.Rank)].Lists[c.List];
    CellList& to = side.Cells.Lists[c.List];
    to.Connectivity.insert(to.Connectivity.end(), from.Connectivity.begin() + from.Offsets[c.Index],
      from.Connectivity.begin() + from.Offsets[c.Index + 1]);
    to.Offsets.push_back(static_cast<std::int64_t>(to.Connectivity.size()));
    const std::vector<std::uint8_t>& types = pieces[static_cast<std::size_t>(c.Rank)].CellTypes;
    if (!types.empty())
    {
      side.Cells.CellTypes.push_back(types[static_cast<std::size_t>(c.KeptIndex)]);
    }
  }
  side.Cells.Validate(points);

  std::vector<std::pair<int, std::int64_t>> pointSource(static_cast<std::size_t>(points));
  for (std::size_t g = 0; g < pointSource.size(); ++g)
  {
    pointSource[g] = { result.PointOwner[g], result.PointLocal[g] };
  }
  std::vector<std::pair<int, std::int64_t>> cellSource;
  for (const CellSource& c : cells)
  {
    cellSource.emplace_back(c.Rank, c.KeptIndex);
  }
  for (std::size_t a = 0; a < root.Arrays.size(); ++a)
  {
    const ArrayInfo& info = root.Arrays[a].Info;
    ArrayTrack track{ info, true, {} };
    if (info.Where == Association::Field)
    {
      side.Arrays.push_back(root.Arrays[a]); // field data is the whole dataset's on every piece
      continue;
    }
    for (const Skeleton& k : pieces)
    {
      track.Constant = track.Constant && (k.Points.empty() || k.Arrays[a].Constant);
    }
    const std::size_t frames = track.Constant ? 1 : side.Times.size();
    for (const Skeleton& k : pieces)
    {
      if (!k.Points.empty() && !k.Arrays[a].Constant && k.Arrays[a].Frames.size() != frames)
      {
        throw InputError("array '" + info.Name + "' has another number of frames on some piece");
      }
    }
    for (std::size_t f = 0; f < frames; ++f)
    {
      track.Frames.push_back(
        AssembleValues(pieces, info, a, f, info.Where == Association::Point ? pointSource : cellSource));
    }
    side.Arrays.push_back(std::move(track));
  }

  side.Trajectories.resize(points, 0);
  result.FileRow.resize(static_cast<std::size_t>(points));
  std::iota(result.FileRow.begin(), result.FileRow.end(), std::int64_t(0));
  if (reorder)
  {
    if (auto pointFromFile = ReorderToCoderOrder(side))
    {
      for (std::size_t row = 0; row < pointFromFile->size(); ++row)
      {
        result.FileRow[static_cast<std::size_t>((*pointFromFile)[row])] = static_cast<std::int64_t>(row);
      }
    }
  }
  return result;
}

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

/// Rows rows of m, for the block of owned rows that starts at first.
void GatherRows(const Eigen::MatrixXd& m, const std::vector<Eigen::Index>& rows, Eigen::Index first, Eigen::MatrixXd& block)
{
  GatherRowsInto(m, rows.data() + first, block);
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
Bytes PackWantedRows(const Eigen::MatrixXd& local, const RowShare& share, const std::vector<std::int64_t>& wanted)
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
      w.Raw(local.row(static_cast<Eigen::Index>(i)).eval().data(), sizeof(double) * static_cast<std::size_t>(local.cols()));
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

Eigen::MatrixXd WholeRows(const Eigen::MatrixXd& local, const RowShare& share, const std::vector<std::int64_t>& wanted)
{
  return UnpackRows(share.Comm->AllGather(PackWantedRows(local, share, wanted)),
    static_cast<Eigen::Index>(wanted.size()), local.cols());
}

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

ErrorSummary SummarizeErrors(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed,
  const std::vector<std::uint8_t>& counted, Communicator& comm)
{
  std::vector<Eigen::Index> rows;
  for (std::size_t i = 0; i < counted.size(); ++i)
  {
    if (counted[i])
    {
      rows.push_back(static_cast<Eigen::Index>(i));
    }
  }
  Eigen::MatrixXd a(static_cast<Eigen::Index>(rows.size()), original.cols());
  Eigen::MatrixXd b(a.rows(), a.cols());
  GatherRows(original, rows, 0, a);
  GatherRows(reconstructed, rows, 0, b);
  const Eigen::Index nf = original.cols() / 3;
  const Eigen::MatrixXd d = VertexDistances(a, b);
  double count = static_cast<double>(a.rows());
  comm.Sum(&count, 1);
  Eigen::VectorXd centroids = a.colwise().sum().transpose();
  comm.Sum(centroids.data(), static_cast<std::size_t>(centroids.size()));
  centroids /= count;
  Eigen::MatrixXd meanFrame = Eigen::MatrixXd::Zero(a.rows(), 3);
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    meanFrame += a.middleCols(3 * f, 3) / static_cast<double>(nf);
  }
  double sums[4] = { d.squaredNorm(), (a.rowwise() - centroids.transpose()).squaredNorm(), 0.0,
    d.size() > 0 ? d.maxCoeff() : 0.0 };
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    sums[2] += (a.middleCols(3 * f, 3) - meanFrame).squaredNorm();
  }
  comm.Sum(sums, 3);
  comm.Maximum(sums + 3, 1);
  ErrorSummary s;
  s.SquaredError = sums[0];
  s.Spread = sums[1];
  s.SpreadTemporalMean = sums[2];
  s.MaxError = sums[3];
  s.VertexFrames = count * static_cast<double>(nf);
  return CombineErrors({ s });
}

PieceSegmenter::PieceSegmenter(double staticTolerance)
  : Tolerance(staticTolerance)
{
  if (!(staticTolerance >= 0.0))
  {
    throw InputError("StaticTolerance must not be negative");
  }
}

void PieceSegmenter::AddFrame(std::int64_t numberOfPoints, const double* xyz, const Topology& cells)
{
  if (Frames == 0)
  {
    cells.Validate(numberOfPoints);
    Points = numberOfPoints;
    Cells = cells;
    First.assign(xyz, xyz + 3 * numberOfPoints);
    MaxDeviation.assign(static_cast<std::size_t>(numberOfPoints), 0.0);
  }
  else if (numberOfPoints != Points || !(cells == Cells))
  {
    throw InputError("the piece's points or cells change at time step " + std::to_string(Frames) +
      " (a parallel run segments isomorphic sequences only)");
  }
  for (std::int64_t p = 0; p < numberOfPoints; ++p)
  {
    const double* a = xyz + 3 * p;
    const double* b = &First[static_cast<std::size_t>(3 * p)];
    const double d = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
    MaxDeviation[static_cast<std::size_t>(p)] = std::max(MaxDeviation[static_cast<std::size_t>(p)], d);
  }
  ++Frames;
}

SegmentationResult PieceSegmenter::Finish(
  const std::vector<std::int64_t>& globalIds, const std::vector<std::uint8_t>& ghostCells, Communicator& comm)
{
  std::string error;
  if (static_cast<std::int64_t>(globalIds.size()) != Points)
  {
    error = "the piece has " + std::to_string(Points) + " points but " + std::to_string(globalIds.size()) +
      " global point ids";
  }
  AgreeOnErrors(comm, error);
  // Local components, each keyed by its smallest global point id.
  const std::vector<std::int32_t> local = ConnectedComponents(Points, Cells);
  const std::int32_t count = local.empty() ? 0 : *std::max_element(local.begin(), local.end()) + 1;
  std::vector<std::int64_t> keys(static_cast<std::size_t>(count), std::numeric_limits<std::int64_t>::max());
  for (std::size_t p = 0; p < local.size(); ++p)
  {
    std::int64_t& key = keys[static_cast<std::size_t>(local[p])];
    key = std::min(key, globalIds[p]);
  }
  // Rank 0 merges the components that share a point and numbers the objects.
  ByteWriter mine;
  mine.U64(local.size());
  for (std::size_t p = 0; p < local.size(); ++p)
  {
    mine.I64(globalIds[p]);
    mine.I64(keys[static_cast<std::size_t>(local[p])]);
  }
  const std::vector<Bytes> all = comm.Gather(mine.Data);
  Bytes labels;
  OnRoot(comm,
    [&]
    {
      std::vector<std::pair<std::int64_t, std::int64_t>> pointKeys; // (global point, component key)
      for (std::size_t r = 0; r < all.size(); ++r)
      {
        ByteReader reader(all[r].data(), all[r].size(), "the components of process " + std::to_string(r));
        const std::size_t n = static_cast<std::size_t>(reader.Count(16));
        for (std::size_t k = 0; k < n; ++k)
        {
          const std::int64_t g = reader.I64();
          pointKeys.emplace_back(g, reader.I64());
        }
      }
      std::vector<std::int64_t> distinct;
      for (const auto& pk : pointKeys)
      {
        distinct.push_back(pk.second);
      }
      std::sort(distinct.begin(), distinct.end());
      distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
      auto indexOf = [&](std::int64_t key)
      { return static_cast<std::size_t>(std::lower_bound(distinct.begin(), distinct.end(), key) - distinct.begin()); };
      // Union-find whose root is the set's smallest key: the object's smallest point.
      std::vector<std::size_t> parent(distinct.size());
      std::iota(parent.begin(), parent.end(), std::size_t(0));
      std::function<std::size_t(std::size_t)> root = [&](std::size_t k)
      { return parent[k] == k ? k : parent[k] = root(parent[k]); };
      std::sort(pointKeys.begin(), pointKeys.end());
      for (std::size_t k = 1; k < pointKeys.size(); ++k)
      {
        if (pointKeys[k].first == pointKeys[k - 1].first)
        {
          const std::size_t a = root(indexOf(pointKeys[k].second)), b = root(indexOf(pointKeys[k - 1].second));
          parent[std::max(a, b)] = std::min(a, b);
        }
      }
      // Keys ascend, so the roots in key order number the objects by their smallest point.
      std::vector<std::int64_t> objectOfRoot(distinct.size(), -1);
      std::int64_t objects = 0;
      ByteWriter w;
      w.U64(distinct.size());
      for (std::size_t k = 0; k < distinct.size(); ++k)
      {
        const std::size_t r = root(k);
        if (objectOfRoot[r] < 0)
        {
          objectOfRoot[r] = objects++;
        }
        w.I64(distinct[k]);
        w.I64(objectOfRoot[r]);
      }
      labels = std::move(w.Data);
    });
  comm.Broadcast(labels);
  ByteReader reader(labels.data(), labels.size(), "the object numbering");
  std::vector<std::pair<std::int64_t, std::int32_t>> objectOfKey(static_cast<std::size_t>(reader.Count(16)));
  std::int32_t objects = 0;
  for (auto& ko : objectOfKey)
  {
    ko.first = reader.I64();
    ko.second = static_cast<std::int32_t>(reader.I64());
    objects = std::max(objects, ko.second + 1);
  }
  std::vector<std::int32_t> objectOfComponent(static_cast<std::size_t>(count));
  for (std::int32_t c = 0; c < count; ++c)
  {
    const auto it = std::lower_bound(objectOfKey.begin(), objectOfKey.end(),
      std::make_pair(keys[static_cast<std::size_t>(c)], std::numeric_limits<std::int32_t>::min()));
    objectOfComponent[static_cast<std::size_t>(c)] = it->second;
  }

  SegmentedBlock block;
  block.FirstFrame = 0;
  block.LastFrame = Frames - 1;
  block.NumberOfComponents = objects;
  for (std::int32_t label : local)
  {
    block.PointObject.push_back(objectOfComponent[static_cast<std::size_t>(label)]);
  }
  std::vector<double> deviation(static_cast<std::size_t>(objects), 0.0);
  for (std::size_t p = 0; p < local.size(); ++p)
  {
    double& d = deviation[static_cast<std::size_t>(block.PointObject[p])];
    d = std::max(d, MaxDeviation[p]);
  }
  comm.Maximum(deviation.data(), deviation.size());
  for (std::int32_t o = 0; o < objects; ++o)
  {
    block.UniqueObject.push_back(o);
    block.Static.push_back(deviation[static_cast<std::size_t>(o)] <= Tolerance);
  }
  double counts[2] = { -1.0, 0.0 }; // largest global id, owned cells
  for (std::int64_t g : globalIds)
  {
    counts[0] = std::max(counts[0], static_cast<double>(g));
  }
  std::int64_t cellIndex = 0;
  for (const CellList& list : Cells.Lists)
  {
    for (std::int64_t c = 0; c < list.NumberOfCells(); ++c, ++cellIndex)
    {
      const std::int64_t begin = list.Offsets[c];
      block.CellObject.push_back(
        begin == list.Offsets[c + 1] ? -1 : block.PointObject[static_cast<std::size_t>(list.Connectivity[begin])]);
      counts[1] += ghostCells.empty() || ghostCells[static_cast<std::size_t>(cellIndex)] == 0 ? 1.0 : 0.0;
    }
  }
  comm.Maximum(counts, 1);
  comm.Sum(counts + 1, 1);
  block.NumberOfPoints = static_cast<std::int64_t>(counts[0]) + 1;
  block.NumberOfCells = static_cast<std::int64_t>(counts[1]);
  SegmentationResult result;
  result.Blocks.push_back(std::move(block));
  result.FrameBlock.assign(static_cast<std::size_t>(Frames), 0);
  result.NumberOfUniqueObjects = objects;
  return result;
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

namespace
{
/// Rank 0's file size and geometry bytes, on every process.
void ShareFigures(DistributedEncoding& result, Communicator& comm)
{
  Bytes figures;
  if (comm.Rank() == 0)
  {
    ByteWriter w;
    w.U64(result.File.File.size());
    w.U64(result.File.GeometryBytes);
    w.U64(result.File.CorrectionBytes);
    w.I64(result.File.CorrectedVertices);
    figures = std::move(w.Data);
  }
  comm.Broadcast(figures);
  ByteReader r(figures.data(), figures.size(), "the file's figures");
  result.FileBytes = r.U64();
  result.File.GeometryBytes = r.U64();
  result.File.CorrectionBytes = r.U64();
  result.File.CorrectedVertices = r.I64();
}
}

/// What the rate does not change: the file's side data, each piece's rows,
/// the reduced sums and the method's model.
struct DistributedEncoder::Analysis
{
  Analysis(const SequencePiece& piece, const EncoderOptions& options, Communicator& comm)
    : Piece(piece)
    , Options(options)
    , Comm(comm)
  {
  }
  const SequencePiece& Piece;
  EncoderOptions Options;
  Communicator& Comm;
  Assembly Files;                  // rank 0 only
  DistributedEncoding Layout;      // the figures every encoding shares: rows, sizes
  std::vector<Eigen::Index> Owned; // local points this piece stores
  std::array<double, 6> Bounds{};
  Eigen::VectorXd Mean;                // PCA
  PrincipalTrajectories Spectrum;      // PCA
  Eigen::MatrixXd Rows;                // CPCA, S-CPCA, SVD: the stored rows
  RowShare Share;                      // their rows in the file
  ClusterModel Clusters;               // CPCA, S-CPCA
  SvdModel Svd;                        // SVD

  DistributedEncoding EncodePca(const RateSettings& rate) const;
};

DistributedEncoder::DistributedEncoder(const SequencePiece& piece, const EncoderOptions& options, bool reorder,
  Communicator& comm, const ProgressCallback& progress)
  : State(std::make_unique<Analysis>(piece, options, comm))
{
  Analysis& a = *State;
  const Sequence& local = piece.Local;
  {
    std::string error;
    if (options.Codec == Method::MOPCA || options.Codec == Method::GPCA)
    {
      error = std::string("a parallel run compresses with PCA, CPCA, S-CPCA, OPCA or SVD, not ") +
        MethodName(options.Codec) + " (choose one of them, or compress in a serial run)";
    }
    else if (options.Codec == Method::OPCA && options.MinimumObjectPoints > 0)
    {
      error = "a parallel run keeps every connected component as an object: MinimumObjectPoints must be 0";
    }
    else if (static_cast<std::int64_t>(piece.GlobalPoints.size()) != local.NumberOfPoints)
    {
      error = "the piece has " + std::to_string(local.NumberOfPoints) + " points but " +
        std::to_string(piece.GlobalPoints.size()) + " global point ids";
    }
    else if ((!piece.GhostCells.empty() &&
               static_cast<std::int64_t>(piece.GhostCells.size()) != local.Cells.NumberOfCells()) ||
      (!piece.GlobalCells.empty() && static_cast<std::int64_t>(piece.GlobalCells.size()) != local.Cells.NumberOfCells()))
    {
      error = "the piece's ghost or global cell ids do not match its cells";
    }
    else if (!local.Cells.Faces.empty())
    {
      error = "a parallel run cannot store polyhedra";
    }
    else if (local.NumberOfFrames() < 1)
    {
      error = "the piece has no frames";
    }
    AgreeOnErrors(comm, error);
  }

  // Rank 0 assembles the side data; each piece learns its points' file rows.
  const std::vector<Bytes> skeletons = comm.Gather(SerializeSkeleton(piece));
  std::vector<Bytes> rowsOfPieces;
  OnRoot(comm,
    [&]
    {
      std::vector<Skeleton> pieces;
      for (std::size_t r = 0; r < skeletons.size(); ++r)
      {
        pieces.push_back(ParseSkeleton(skeletons[r], static_cast<int>(r)));
      }
      a.Files = Assemble(pieces, reorder);
      for (std::size_t r = 0; r < pieces.size(); ++r)
      {
        ByteWriter w;
        for (std::size_t i = 0; i < pieces[r].Points.size(); ++i)
        {
          const std::size_t g = static_cast<std::size_t>(pieces[r].Points[i]);
          const bool owned = a.Files.PointOwner[g] == static_cast<int>(r) &&
            a.Files.PointLocal[g] == static_cast<std::int64_t>(i);
          w.I64(a.Files.FileRow[g]);
          w.U8(owned ? 1 : 0);
        }
        rowsOfPieces.push_back(std::move(w.Data));
      }
    });
  Report(progress, 0.2);
  DistributedEncoding& layout = a.Layout;
  {
    const Bytes mine = comm.Scatter(rowsOfPieces);
    ByteReader r(mine.data(), mine.size(), "the file rows of this piece");
    layout.FileRows.resize(piece.GlobalPoints.size());
    layout.Stored.resize(piece.GlobalPoints.size());
    for (std::size_t i = 0; i < layout.FileRows.size(); ++i)
    {
      layout.FileRows[i] = r.I64();
      layout.Stored[i] = r.U8();
    }
  }
  // Every process agrees on the whole sequence's size (rank 0 checked the times).
  Bytes size;
  if (comm.Rank() == 0)
  {
    ByteWriter w;
    w.I64(a.Files.Side.NumberOfPoints);
    size = std::move(w.Data);
  }
  comm.Broadcast(size);
  layout.NumberOfPoints = ByteReader(size.data(), size.size(), "the sequence size").I64();
  layout.NumberOfFrames = local.NumberOfFrames();
  const Eigen::Index points = static_cast<Eigen::Index>(layout.NumberOfPoints);
  const Eigen::Index cols = 3 * static_cast<Eigen::Index>(layout.NumberOfFrames);
  for (std::size_t i = 0; i < layout.Stored.size(); ++i)
  {
    if (layout.Stored[i])
    {
      a.Owned.push_back(static_cast<Eigen::Index>(i));
    }
  }
  const Eigen::Index ownedRows = static_cast<Eigen::Index>(a.Owned.size());

  // The reduced quantities: bounds, mean trajectory.
  double lower[3], upper[3];
  std::fill_n(lower, 3, std::numeric_limits<double>::infinity());
  std::fill_n(upper, 3, -std::numeric_limits<double>::infinity());
  a.Mean = Eigen::VectorXd::Zero(cols);
  for (Eigen::Index i : a.Owned)
  {
    for (Eigen::Index c = 0; c < cols; ++c)
    {
      const double v = local.Trajectories(i, c);
      lower[c % 3] = std::min(lower[c % 3], v);
      upper[c % 3] = std::max(upper[c % 3], v);
    }
    a.Mean += local.Trajectories.row(i).transpose();
  }
  comm.Minimum(lower, 3);
  comm.Maximum(upper, 3);
  comm.Sum(a.Mean.data(), static_cast<std::size_t>(cols));
  a.Mean /= static_cast<double>(points);
  for (int k = 0; k < 3; ++k)
  {
    a.Bounds[2 * k] = lower[k];
    a.Bounds[2 * k + 1] = upper[k];
  }
  const auto analysed = [&](double p) { Report(progress, 0.2 + 0.8 * p); };
  if (options.Codec == Method::PCA)
  {
    // The Gram matrix around the mean, summed block by block without a copy of the rows.
    const auto centredRows = [&](Eigen::Index first, Eigen::MatrixXd& block)
    {
      GatherRows(local.Trajectories, a.Owned, first, block);
      block.rowwise() -= a.Mean.transpose();
    };
    a.Spectrum = PrincipalTrajectoriesByBlocks(ownedRows, cols, centredRows, std::min(points, cols), &comm);
    analysed(1.0);
    return;
  }
  // The stored rows of all processes, in the file's row numbering.
  a.Share = RowShare{ &comm, {}, points };
  a.Rows.resize(ownedRows, cols);
  GatherRowsInto(local.Trajectories, a.Owned.data(), a.Rows);
  for (Eigen::Index i : a.Owned)
  {
    a.Share.Rows.push_back(layout.FileRows[static_cast<std::size_t>(i)]);
  }
  if (options.Codec == Method::SVD)
  {
    // The spectrum over all rows; rank 0 decomposes the file's cells into spatial layers.
    a.Svd = AnalyzeSvd(a.Rows, {}, options.Svd, &a.Share);
    OnRoot(comm,
      [&] { a.Svd.Spatial = DecomposeSpatialLayers(a.Files.Side.Cells, points, options.Svd.SpatialLayers); });
    analysed(1.0);
    return;
  }
  ClusteredSettings settings = options.Clustered;
  settings.Method = options.Codec == Method::SCPCA ? Clusterer::Subtractive : Clusterer::ReconstructionError;
  if (options.Codec == Method::OPCA)
  {
    // The objects are the connected components of the file's cells, found on rank 0.
    settings.Method = Clusterer::Fixed;
    Eigen::MatrixXd objects(0, 1);
    OnRoot(comm,
      [&]
      {
        const std::vector<std::int32_t> components = ConnectedComponents(points, a.Files.Side.Cells);
        objects = Eigen::Map<const Eigen::Matrix<std::int32_t, Eigen::Dynamic, 1>>(
          components.data(), static_cast<Eigen::Index>(components.size()))
                    .cast<double>();
      });
    const Eigen::MatrixXd mine = RowsFromRoot(objects, a.Share);
    for (Eigen::Index i = 0; i < mine.rows(); ++i)
    {
      settings.Labels.push_back(static_cast<int>(mine(i, 0)));
    }
  }
  a.Clusters = AnalyzeClusters(a.Rows, settings, analysed, &a.Share);
}

DistributedEncoder::~DistributedEncoder() = default;

const DistributedEncoding& DistributedEncoder::Layout() const
{
  return State->Layout;
}

DistributedEncoding DistributedEncoder::Encode(const RateSettings& rate) const
{
  const Analysis& a = *State;
  Communicator& comm = a.Comm;
  const ClusteredRate clusteredRate{ rate.EnergyThreshold, rate.Components, rate.QuantizationBits, a.Options.Allocation };
  if (a.Options.Codec == Method::PCA)
  {
    return a.EncodePca(rate);
  }
  DistributedEncoding result = a.Layout;
  if (a.Options.Codec == Method::SVD)
  {
    const SvdEncoding encoding = EncodeSvdGeometry(a.Rows, a.Svd, clusteredRate, &a.Share);
    OnRoot(comm, [&] { result.File = AssembleSvdFile(a.Files.Side, a.Bounds, rate, encoding); });
    ShareFigures(result, comm);
    result.File.Components = encoding.Components;
    result.File.RetainedEnergyPercent = encoding.RetainedEnergyPercent;
    return result;
  }
  const ClusteredEncoding encoding = EncodeClusteredGeometry(a.Rows, a.Clusters, clusteredRate, &a.Share);
  OnRoot(comm, [&] { result.File = AssembleClusteredFile(a.Files.Side, a.Bounds, rate, a.Options.Codec, encoding); });
  ShareFigures(result, comm);
  result.File.ComponentsPerCluster = encoding.ComponentsPerCluster;
  result.File.Components = 0;
  for (int c : encoding.ComponentsPerCluster)
  {
    result.File.Components += c;
  }
  return result;
}

DistributedEncoding DistributedEncoder::Analysis::EncodePca(const RateSettings& rate) const
{
  Communicator& comm = Comm;
  const Sequence& local = Piece.Local;
  DistributedEncoding result = Layout;
  const Eigen::Index points = static_cast<Eigen::Index>(Layout.NumberOfPoints);
  const Eigen::Index cols = 3 * static_cast<Eigen::Index>(Layout.NumberOfFrames);
  const Eigen::Index ownedRows = static_cast<Eigen::Index>(Owned.size());

  // Rank 0 quantizes the model; every process fits its points to it.
  PcaSettings settings;
  settings.EnergyThreshold = rate.EnergyThreshold;
  settings.Components = rate.Components;
  settings.QuantizationBits = rate.QuantizationBits;
  PcaModel model;
  OnRoot(comm, [&] { model = EncodePcaModel(Mean, Spectrum, settings); });
  Eigen::MatrixXd quantizedMean = model.Mean;
  Eigen::MatrixXd energy = Eigen::MatrixXd::Constant(1, 1, model.RetainedEnergyPercent);
  BroadcastMatrix(comm, quantizedMean);
  BroadcastMatrix(comm, model.Basis);
  BroadcastMatrix(comm, energy);
  model.Mean = quantizedMean.col(0);
  model.Components = model.Basis.cols();
  model.RetainedEnergyPercent = energy(0, 0);

  const Eigen::Index c = model.Components;
  std::vector<UniformQuantizer> quantizers(static_cast<std::size_t>(c));
  ByteWriter mine;
  if (c > 0)
  {
    Eigen::MatrixXd block;
    Eigen::MatrixXd coefficients(ownedRows, c);
    const Eigen::Index rowsPerBlock = RowsPerBlock(cols);
    for (Eigen::Index first = 0; first < ownedRows; first += rowsPerBlock)
    {
      block.resize(std::min(rowsPerBlock, ownedRows - first), cols);
      GatherRows(local.Trajectories, Owned, first, block);
      coefficients.middleRows(first, block.rows()) = FitPcaCoefficients(block, model);
    }
    std::vector<double> low(static_cast<std::size_t>(c), std::numeric_limits<double>::infinity());
    std::vector<double> high(static_cast<std::size_t>(c), -std::numeric_limits<double>::infinity());
    if (ownedRows > 0)
    {
      for (Eigen::Index j = 0; j < c; ++j)
      {
        low[static_cast<std::size_t>(j)] = coefficients.col(j).minCoeff();
        high[static_cast<std::size_t>(j)] = coefficients.col(j).maxCoeff();
      }
    }
    comm.Minimum(low.data(), low.size());
    comm.Maximum(high.data(), high.size());
    for (std::size_t j = 0; j < quantizers.size(); ++j)
    {
      quantizers[j].Bits = rate.QuantizationBits;
      quantizers[j].Minimum = low[j];
      quantizers[j].Maximum = high[j];
    }
    const std::vector<std::uint32_t> levels = QuantizeColumns(coefficients, quantizers);
    mine.U64(Owned.size());
    for (Eigen::Index i : Owned)
    {
      mine.I64(result.FileRows[static_cast<std::size_t>(i)]);
    }
    for (std::uint32_t level : levels)
    {
      mine.U32(level);
    }
  }
  const std::vector<Bytes> parts = comm.Gather(mine.Data);

  // Rank 0 codes all coefficients in file order and writes the file.
  OnRoot(comm,
    [&]
    {
      if (c > 0)
      {
        std::vector<std::uint32_t> levels(static_cast<std::size_t>(points * c));
        std::vector<bool> filled(static_cast<std::size_t>(points), false);
        for (std::size_t p = 0; p < parts.size(); ++p)
        {
          ByteReader r(parts[p].data(), parts[p].size(), "the coefficients of process " + std::to_string(p));
          const std::size_t n = static_cast<std::size_t>(r.Count(8));
          std::vector<std::int64_t> rows(n);
          for (std::int64_t& row : rows)
          {
            row = r.I64();
            if (row < 0 || row >= points || filled[static_cast<std::size_t>(row)])
            {
              throw InputError("process " + std::to_string(p) + " sent coefficients for row " + std::to_string(row) +
                ", which is not its own");
            }
            filled[static_cast<std::size_t>(row)] = true;
          }
          for (Eigen::Index j = 0; j < c; ++j)
          {
            for (std::size_t i = 0; i < n; ++i)
            {
              levels[static_cast<std::size_t>(j * points + rows[i])] = r.U32();
            }
          }
        }
        if (std::find(filled.begin(), filled.end(), false) != filled.end())
        {
          throw InputError("some points of the sequence have no coefficients");
        }
        WriteQuantizedColumns(quantizers, levels, rate.QuantizationBits, model.Prefix);
      }
      PcaEncoding pca;
      pca.Payload = std::move(model.Prefix.Data);
      pca.Components = c;
      pca.RetainedEnergyPercent = model.RetainedEnergyPercent;
      result.File = AssemblePcaFile(Files.Side, Bounds, rate, pca);
    });

  ShareFigures(result, comm);
  result.File.Components = c;
  result.File.RetainedEnergyPercent = model.RetainedEnergyPercent;
  return result;
}

DistributedEncoding EncodeDistributed(const SequencePiece& piece, const EncoderOptions& options,
  const RateSettings& rate, bool reorder, Communicator& comm, const ProgressCallback& progress)
{
  const DistributedEncoder encoder(piece, options, reorder, comm, [&](double p) { Report(progress, 0.7 * p); });
  DistributedEncoding result = encoder.Encode(rate);
  result.Rate.EnergyThreshold = rate.EnergyThreshold;
  result.Rate.QuantizationBits = rate.QuantizationBits;
  Report(progress, 1.0);
  return result;
}

namespace
{
/// An encoding's file on every process, decoded, and this piece's points' trajectories in it.
struct PieceReconstruction
{
  CompressedSequence File;
  Eigen::MatrixXd Trajectories;
};

PieceReconstruction ReconstructPiece(const DistributedEncoding& encoded, Communicator& comm)
{
  Bytes file = encoded.File.File;
  comm.Broadcast(file);
  PieceReconstruction r{ CompressedSequence::FromBytes(file), {} };
  r.Trajectories = DecodedPiece(r.File, encoded.FileRows).Trajectories();
  return r;
}

/// The rows of m of the points this piece stores.
Eigen::MatrixXd StoredRows(const Eigen::MatrixXd& m, const std::vector<std::uint8_t>& stored)
{
  std::vector<Eigen::Index> kept;
  for (std::size_t i = 0; i < stored.size(); ++i)
  {
    if (stored[i])
    {
      kept.push_back(static_cast<Eigen::Index>(i));
    }
  }
  Eigen::MatrixXd rows(static_cast<Eigen::Index>(kept.size()), m.cols());
  GatherRowsInto(m, kept.data(), rows);
  return rows;
}
}

DistributedEncoding EncodeDistributedToTarget(const SequencePiece& piece, const EncoderOptions& options,
  const RateTarget& target, bool reorder, Communicator& comm, const ProgressCallback& progress)
{
  CheckTarget(target);
  const bool searched = target.BitsPerVertexFrame > 0.0 || target.KGError > 0.0;
  // The analysis is most of a run at a given rate, a small part of a search.
  const double analysis = searched ? 0.3 : 0.7;
  const DistributedEncoder encoder(piece, options, reorder, comm, [&](double p) { Report(progress, analysis * p); });
  const DistributedEncoding& layout = encoder.Layout();
  RateChoice choice;
  if (searched)
  {
    const RateTrialFunction trial = [&](double energy, int bits)
    {
      const DistributedEncoding encoded = encoder.Encode({ energy, 0, bits, nullptr });
      const PieceReconstruction decoded = ReconstructPiece(encoded, comm);
      RateTrial t;
      t.FileBytes = encoded.FileBytes;
      t.BitsPerVertexFrame = BitsPerVertexFrame(t.FileBytes, layout.NumberOfPoints, layout.NumberOfFrames);
      // Rank 0's figure on every process, so that every search takes the same path.
      const ErrorSummary errors = SummarizeErrors(piece.Local.Trajectories, decoded.Trajectories, layout.Stored, comm);
      Eigen::MatrixXd kg = Eigen::MatrixXd::Constant(1, 1, errors.KGError);
      BroadcastMatrix(comm, kg);
      t.KGError = kg(0, 0);
      return t;
    };
    choice = SearchRate(target, options.Pca.QuantizationBits, trial, [&](double p) { Report(progress, 0.3 + 0.6 * p); });
  }
  else
  {
    choice.EnergyThreshold = options.Pca.EnergyThreshold;
    choice.QuantizationBits = options.Pca.QuantizationBits;
  }
  RateSettings rate{ choice.EnergyThreshold, searched ? 0 : options.Pca.Components, choice.QuantizationBits, nullptr };
  DistributedEncoding result = encoder.Encode(rate);
  if (target.MaxVertexError > 0.0)
  {
    // Each process finds its stored points' corrections; rank 0 codes them all.
    const PieceReconstruction decoded = ReconstructPiece(result, comm);
    RowShare stored{ &comm, {}, layout.NumberOfPoints };
    for (std::size_t i = 0; i < layout.Stored.size(); ++i)
    {
      if (layout.Stored[i])
      {
        stored.Rows.push_back(layout.FileRows[i]);
      }
    }
    const VertexCorrections corrections = ComputeCorrections(StoredRows(piece.Local.Trajectories, layout.Stored),
      StoredRows(decoded.Trajectories, layout.Stored), target.MaxVertexError,
      decoded.File.Header.PointType == ScalarType::Float, &stored);
    rate.Corrections = &corrections;
    result = encoder.Encode(rate);
    const ErrorSummary errors = SummarizeErrors(
      piece.Local.Trajectories, ReconstructPiece(result, comm).Trajectories, layout.Stored, comm);
    if (errors.MaxError > target.MaxVertexError)
    {
      choice.Met = false;
      choice.Note = "max vertex error " + std::to_string(errors.MaxError) + " above the bound";
    }
  }
  result.Rate = choice;
  Report(progress, 1.0);
  return result;
}

DecodedPiece::DecodedPiece(const CompressedSequence& block, const std::vector<std::int64_t>& fileRows)
  : Block(&block)
{
  std::vector<std::int64_t> ascending = fileRows;
  std::sort(ascending.begin(), ascending.end());
  for (std::int64_t row : fileRows)
  {
    Position.push_back(
      static_cast<std::size_t>(std::lower_bound(ascending.begin(), ascending.end(), row) - ascending.begin()));
  }
  Gathered = block.Gather(std::move(ascending));
}

void DecodedPiece::FramePoints(std::int64_t f, double* xyz) const
{
  std::vector<double> ascending(3 * Position.size());
  Block->FramePoints(f, Gathered, ascending.data());
  for (std::size_t i = 0; i < Position.size(); ++i)
  {
    std::copy_n(&ascending[3 * Position[i]], 3, xyz + 3 * i);
  }
}

Eigen::MatrixXd DecodedPiece::Trajectories() const
{
  const std::int64_t frames = Block->NumberOfFrames();
  Eigen::MatrixXd m(static_cast<Eigen::Index>(Position.size()), 3 * static_cast<Eigen::Index>(frames));
  std::vector<double> xyz(3 * Position.size());
  for (std::int64_t f = 0; f < frames; ++f)
  {
    FramePoints(f, xyz.data());
    for (Eigen::Index i = 0; i < m.rows(); ++i)
    {
      m.block<1, 3>(i, 3 * f) = Eigen::RowVector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    }
  }
  return m;
}

} // namespace animgc
