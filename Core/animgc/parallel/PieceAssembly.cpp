#include "animgc/parallel/PieceAssembly.h"

#include "animgc/Errors.h"
#include "animgc/coding/MeshConnectivity.h"
#include "animgc/format/FileHeader.h"

#include <algorithm>
#include <cstring>
#include <numeric>

namespace animgc
{

namespace
{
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

/// The side data's points: their number, the point type and, for each
/// global point, the first piece in rank order that holds it.
void AssemblePoints(const std::vector<Skeleton>& pieces, const Skeleton& root, std::size_t rootRank, Assembly& result)
{
  Sequence& side = result.Side;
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
      throw InputError("the pieces of processes " + std::to_string(rootRank) + " and " +
        std::to_string(r) + " differ in dataset type or in their arrays");
    }
    for (std::size_t a = 0; a < k.Arrays.size(); ++a)
    {
      if (!k.Arrays[a].Info.SameLayout(root.Arrays[a].Info))
      {
        throw InputError("array '" + root.Arrays[a].Info.Name + "' differs between the pieces of processes " +
          std::to_string(rootRank) + " and " + std::to_string(r));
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

}

/// Where a cell of the side data comes from.
struct CellSource
{
  std::int64_t Global;
  int Rank;
  std::size_t List;
  std::int64_t Index;     // in its list of that piece
  std::int64_t KeptIndex; // among that piece's kept cells
};

/// The side data's cells: in global cell order when every piece numbers
/// its cells, else piece after piece; their sources in that order.
std::vector<CellSource> AssembleCells(const std::vector<Skeleton>& pieces, Sequence& side)
{
  const std::int64_t points = side.NumberOfPoints;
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

  return cells;
}

/// The side data's point and cell arrays, each tuple from its source piece.
void AssembleArrays(const std::vector<Skeleton>& pieces, const Skeleton& root, const std::vector<CellSource>& cells,
  Assembly& result)
{
  Sequence& side = result.Side;
  const std::int64_t points = side.NumberOfPoints;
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
  AssemblePoints(pieces, root, static_cast<std::size_t>(reference - pieces.begin()), result);
  const std::vector<CellSource> cells = AssembleCells(pieces, side);
  AssembleArrays(pieces, root, cells, result);
  const std::int64_t points = side.NumberOfPoints;
  side.Trajectories = Eigen::MatrixXd(points, 0);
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
} // namespace

AssembledPieces AssemblePieces(const SequencePiece& piece, bool reorder, Communicator& comm)
{
  AssembledPieces result;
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
      Assembly files = Assemble(pieces, reorder);
      for (std::size_t r = 0; r < pieces.size(); ++r)
      {
        ByteWriter w;
        for (std::size_t i = 0; i < pieces[r].Points.size(); ++i)
        {
          const std::size_t g = static_cast<std::size_t>(pieces[r].Points[i]);
          const bool owned = files.PointOwner[g] == static_cast<int>(r) &&
            files.PointLocal[g] == static_cast<std::int64_t>(i);
          w.I64(files.FileRow[g]);
          w.U8(owned ? 1 : 0);
        }
        rowsOfPieces.push_back(std::move(w.Data));
      }
      result.Side = std::move(files.Side);
    });
  {
    const Bytes mine = comm.Scatter(rowsOfPieces);
    ByteReader r(mine.data(), mine.size(), "the file rows of this piece");
    result.FileRows.resize(piece.GlobalPoints.size());
    result.Stored.resize(piece.GlobalPoints.size());
    for (std::size_t i = 0; i < result.FileRows.size(); ++i)
    {
      result.FileRows[i] = r.I64();
      result.Stored[i] = r.U8();
    }
  }
  // Every process agrees on the whole sequence's size (rank 0 checked the times).
  Bytes size;
  if (comm.Rank() == 0)
  {
    ByteWriter w;
    w.I64(result.Side.NumberOfPoints);
    size = std::move(w.Data);
  }
  comm.Broadcast(size);
  result.NumberOfPoints = ByteReader(size.data(), size.size(), "the sequence size").I64();
  return result;
}

} // namespace animgc
