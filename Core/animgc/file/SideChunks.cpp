#include "animgc/file/SideChunks.h"

#include "animgc/DataTree.h"

#include "animgc/Errors.h"
#include "animgc/coding/MeshConnectivity.h"
#include "animgc/coding/RangeCoder.h"
#include "animgc/format/Container.h"
#include "animgc/format/Lossless.h"
#include "animgc/methods/ArrayCodec.h"
#include "animgc/methods/MeshTraversal.h"
#include "animgc/methods/PredictiveArrayCodec.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace animgc
{

namespace
{
/// Prepares numeric array values for zstd: XOR with the previous frame's
/// values (zero where nothing changed), then bytes grouped by significance
/// (all first bytes, all second bytes, ...). Both steps are exact permutations
/// or involutions, so the values come back bit-exactly.
Bytes PredictAndShuffle(const Bytes& values, const Bytes* previous, int elementSize)
{
  const std::size_t n = values.size() / elementSize;
  Bytes out(values.size());
  for (std::size_t i = 0; i < n; ++i)
  {
    for (int b = 0; b < elementSize; ++b)
    {
      std::uint8_t v = values[i * elementSize + b];
      if (previous)
      {
        v ^= (*previous)[i * elementSize + b];
      }
      out[b * n + i] = v;
    }
  }
  return out;
}

Bytes UnshuffleAndUnpredict(const Bytes& coded, const Bytes* previous, int elementSize)
{
  const std::size_t n = coded.size() / elementSize;
  Bytes values(coded.size());
  for (std::size_t i = 0; i < n; ++i)
  {
    for (int b = 0; b < elementSize; ++b)
    {
      std::uint8_t v = coded[b * n + i];
      if (previous)
      {
        v ^= (*previous)[i * elementSize + b];
      }
      values[i * elementSize + b] = v;
    }
  }
  return values;
}
/// How a TOPO cell list is stored (part of the file format).
enum class CellListCoding : std::uint8_t
{
  General = 0,            // EncodeCellList: any cells
  Triangles = 1,          // EncodeTriangles: Draco's Edgebreaker, original orders kept
  TrianglesCoderOrder = 2, // EncodeTrianglesInCoderOrder (PreservePointOrder off)
  GeneralPatterned = 3,   // EncodeCellList with each cell's shape predicted from the previous cell's
  GeneralLagged = 4,      // EncodeCellList with each cell predicted from the cell a lag before (format 1.4)
  GeneralLaggedRuns = 5,  // as 4, runs of cells equal to their prediction coded as their length (format 1.7)
};

/// Positions in a cell with a model of their own (later ones share the last):
/// a tetrahedron's or hexahedron's corners differ in their typical offsets.
constexpr std::size_t CornerModels = 8;
// The lags a lagged cell list tries, on its first cells: a grid cut into
// cells of one pattern (a box into six tetrahedra per hexahedron, five, or
// two prisms) lists like cells that far apart.
constexpr std::int64_t CellLags[] = { 2, 3, 4, 5, 6, 8, 10, 12, 24 };
constexpr std::int64_t CellsToChooseLag = 8192;
constexpr std::uint32_t MaxCellLag = 1u << 16;
// The longest run a lagged list with runs codes; a longer one goes on after
// a cell coded in full.
constexpr std::uint32_t MaxCellRun = 1u << 30;
// A ceiling on the cells a byte of a list with runs holds, checked before
// anything is decoded, as MaxSymbolsPerByte bounds the other codings: a grid
// cut into cells alike codes about one cell per row in full (the 10^6-point
// sheet: 2,900 cells per byte); a list above it takes coding 4.
constexpr std::uint64_t MaxRunCellsPerByte = 1u << 16;

/// Whether a list with runs of this many cells may take a stream of this size.
bool RunsWithinBound(std::uint64_t cells, std::uint64_t streamBytes)
{
  return cells / MaxRunCellsPerByte < streamBytes;
}

/// How a cell list's cells are predicted: Lag 0, not at all; else a cell's
/// other indices are predicted by its first plus the offsets of the cell
/// Lag before from that cell's first, when both have the same size; with
/// FirstDelta, its first index's step from the previous cell is also
/// predicted by that cell's step.
struct CellPrediction
{
  std::int64_t Lag = 0;
  bool FirstDelta = false;
  /// Coding 5: before each cell coded in full, the number of cells before it
  /// that equal their prediction (the size of the cell Lag before, every
  /// residual 0), which are not coded otherwise. A grid's cells decode as
  /// copies, without a range-coded symbol each.
  bool Runs = false;
};

/// Cell lists coded as cell sizes and index deltas with adaptive integer
/// models: a cell's first index relative to the previous cell's first, the
/// others relative to their cell's first. Mesh files list neighbouring
/// cells together, so the deltas are small. Predicted from the previous
/// cell (coding 3), a mesh cut from a structured grid in rows of equal
/// shape is predicted exactly; from a cell a lag before (coding 4), so is
/// a grid whose every hexahedron is cut alike. Each corner position has its
/// own model. Returns nothing when a residual does not fit 32 bits.
std::optional<Bytes> EncodeCellList(const CellList& list, CellPrediction prediction, std::int64_t cells)
{
  RangeEncoder encoder;
  IntegerModel sizes, firsts, runs;
  std::vector<IntegerModel> others(prediction.Lag > 0 ? CornerModels : 1);
  std::int64_t previousFirst = 0, previousCell = -1;
  const std::int64_t lag = prediction.Lag;
  const auto fits = [](std::int64_t v) {
    return v <= std::numeric_limits<std::int32_t>::max() && v >= std::numeric_limits<std::int32_t>::min();
  };
  // The first index of each cell coded so far that holds one, for the lag's reference.
  std::vector<std::int64_t> firstOf(static_cast<std::size_t>(cells), -1);
  std::vector<std::uint32_t> residuals; // a cell's: its first index's step, then its other indices, zigzagged
  std::uint32_t run = 0;
  for (std::int64_t c = 0; c < cells; ++c)
  {
    const std::int64_t begin = list.Offsets[c], end = list.Offsets[c + 1];
    residuals.clear();
    std::int64_t first = 0;
    if (end > begin)
    {
      first = list.Connectivity[begin];
      firstOf[static_cast<std::size_t>(c)] = first;
      // Coding 3 refers to the previous cell that holds points.
      const std::int64_t reference = prediction.FirstDelta ? c - lag : previousCell;
      const bool shaped = lag > 0 && reference >= 0 && firstOf[static_cast<std::size_t>(reference)] >= 0 &&
        list.Offsets[reference + 1] - list.Offsets[reference] == end - begin;
      std::int64_t step = first - previousFirst;
      if (prediction.FirstDelta && reference >= 1 && firstOf[static_cast<std::size_t>(reference)] >= 0 &&
        firstOf[static_cast<std::size_t>(reference - 1)] >= 0 && firstOf[static_cast<std::size_t>(c - 1)] >= 0)
      {
        step -= firstOf[static_cast<std::size_t>(reference)] - firstOf[static_cast<std::size_t>(reference - 1)];
      }
      if (!fits(step))
      {
        return std::nullopt;
      }
      residuals.push_back(ZigZag(static_cast<std::int32_t>(step)));
      for (std::int64_t k = begin + 1; k < end; ++k)
      {
        const std::int64_t offset = list.Connectivity[k] - first;
        const std::int64_t predicted = shaped
          ? list.Connectivity[list.Offsets[reference] + (k - begin)] - firstOf[static_cast<std::size_t>(reference)]
          : 0;
        const std::int64_t residual = offset - predicted;
        if (!fits(residual))
        {
          return std::nullopt;
        }
        residuals.push_back(ZigZag(static_cast<std::int32_t>(residual)));
      }
    }
    const bool exact = prediction.Runs && c >= lag && run < MaxCellRun &&
      end - begin == list.Offsets[c - lag + 1] - list.Offsets[c - lag] &&
      std::all_of(residuals.begin(), residuals.end(), [](std::uint32_t r) { return r == 0; });
    if (exact)
    {
      ++run;
    }
    else
    {
      if (prediction.Runs)
      {
        runs.Encode(encoder, run);
        run = 0;
      }
      sizes.Encode(encoder, static_cast<std::uint32_t>(end - begin));
      for (std::size_t k = 0; k < residuals.size(); ++k)
      {
        IntegerModel& model = k == 0 ? firsts : others[std::min(k - 1, others.size() - 1)];
        model.Encode(encoder, residuals[k]);
      }
    }
    if (end > begin)
    {
      previousFirst = first;
      previousCell = c;
    }
  }
  if (run > 0)
  {
    runs.Encode(encoder, run);
  }
  return encoder.Finish();
}

struct GeneralCellList
{
  CellListCoding Coding;
  Bytes Stream;
};

/// The smallest stream of the codings of any cells: none, predicted from
/// the previous cell, or from the cell a lag before (the lag that codes the
/// first cells best).
GeneralCellList EncodeGeneralCellList(const CellList& list)
{
  const std::int64_t cells = list.NumberOfCells();
  GeneralCellList best{ CellListCoding::General, *EncodeCellList(list, {}, cells) };
  const auto keep = [&](CellListCoding coding, std::optional<Bytes> stream) {
    if (stream && stream->size() < best.Stream.size())
    {
      best = { coding, std::move(*stream) };
    }
  };
  keep(CellListCoding::GeneralPatterned, EncodeCellList(list, { 1, false }, cells));
  std::int64_t bestLag = 0;
  std::size_t bestSize = std::numeric_limits<std::size_t>::max();
  for (std::int64_t lag : CellLags)
  {
    const std::optional<Bytes> trial = EncodeCellList(list, { lag, true }, std::min(cells, CellsToChooseLag));
    if (lag < cells && trial && trial->size() < bestSize)
    {
      bestSize = trial->size();
      bestLag = lag;
    }
  }
  for (const bool runs : { false, true })
  {
    std::optional<Bytes> lagged = bestLag > 0 ? EncodeCellList(list, { bestLag, true, runs }, cells) : std::nullopt;
    if (lagged && runs && !RunsWithinBound(static_cast<std::uint64_t>(cells), lagged->size()))
    {
      lagged.reset();
    }
    if (lagged)
    {
      ByteWriter w;
      w.U32(static_cast<std::uint32_t>(bestLag));
      w.Raw(lagged->data(), lagged->size());
      keep(runs ? CellListCoding::GeneralLaggedRuns : CellListCoding::GeneralLagged, std::move(w.Data));
    }
  }
  return best;
}

CellList DecodeCellList(ByteReader& r, std::int64_t cellsInHeader, std::int64_t numberOfPoints)
{
  const std::uint64_t cells = r.Count(0);
  const std::uint64_t indices = r.U64();
  if (cells > static_cast<std::uint64_t>(cellsInHeader) || indices > static_cast<std::uint64_t>(MaxPoints) * 512)
  {
    r.Fail("implausible cell counts");
  }
  const std::uint8_t coding = r.U8();
  if (coding == static_cast<std::uint8_t>(CellListCoding::Triangles) ||
    coding == static_cast<std::uint8_t>(CellListCoding::TrianglesCoderOrder))
  {
    if (indices != 3 * cells)
    {
      r.Fail("a triangle list whose index count is not three per cell");
    }
    const std::int64_t triangles = static_cast<std::int64_t>(cells);
    CellList list;
    list.Connectivity = coding == static_cast<std::uint8_t>(CellListCoding::Triangles)
      ? DecodeTriangles(r, numberOfPoints, triangles)
      : DecodeTrianglesInCoderOrder(r, numberOfPoints, triangles);
    list.Offsets.resize(cells + 1);
    for (std::uint64_t c = 0; c <= cells; ++c)
    {
      list.Offsets[c] = static_cast<std::int64_t>(3 * c);
    }
    return list;
  }
  CellPrediction prediction;
  if (coding == static_cast<std::uint8_t>(CellListCoding::GeneralPatterned))
  {
    prediction = { 1, false };
  }
  else if (coding != static_cast<std::uint8_t>(CellListCoding::General) &&
    coding != static_cast<std::uint8_t>(CellListCoding::GeneralLagged) &&
    coding != static_cast<std::uint8_t>(CellListCoding::GeneralLaggedRuns))
  {
    r.Fail("unknown cell list coding " + std::to_string(coding));
  }
  const bool lagged = coding == static_cast<std::uint8_t>(CellListCoding::GeneralLagged) ||
    coding == static_cast<std::uint8_t>(CellListCoding::GeneralLaggedRuns);
  std::uint64_t size = r.Count(1);
  if (lagged)
  {
    const std::uint32_t lag = r.U32();
    if (lag < 1 || lag > MaxCellLag || size < 4)
    {
      r.Fail("a cell list lag of " + std::to_string(lag));
    }
    prediction = { static_cast<std::int64_t>(lag), true,
      coding == static_cast<std::uint8_t>(CellListCoding::GeneralLaggedRuns) };
    size -= 4;
    if (prediction.Runs && !RunsWithinBound(cells, size))
    {
      r.Fail(std::to_string(cells) + " cells in a " + std::to_string(size) + "-byte list with runs");
    }
  }
  const std::uint8_t* stream = r.Take(size);
  RangeDecoder decoder(stream, size, "connectivity");
  IntegerModel sizes, firsts, runs;
  std::vector<IntegerModel> others(prediction.Lag > 0 ? CornerModels : 1);
  CellList list;
  std::vector<std::int64_t> firstOf;
  // Room for the cells announced, as many as the stream can carry and at
  // most a cap, so that a corrupt count reserves little: the growth's
  // copies were a third of a 10^6-point grid's cell decode.
  constexpr std::uint64_t MaxReservedCells = 1 << 22, MaxReservedIndices = 1 << 24;
  const std::uint64_t carried = prediction.Runs ? cells : std::min<std::uint64_t>(cells, (size + 1) * MaxSymbolsPerByte(1));
  list.Offsets.reserve(std::min(carried, MaxReservedCells) + 1);
  firstOf.reserve(std::min(carried, MaxReservedCells));
  list.Connectivity.reserve(std::min(indices, MaxReservedIndices));
  std::int64_t previousFirst = 0, previousCell = -1;
  std::uint64_t run = 0;        // cells left in the current run
  bool runStarted = false;      // the run before the next cell coded in full was read
  for (std::uint64_t u = 0; u < cells; ++u)
  {
    const std::int64_t c = static_cast<std::int64_t>(u);
    if (prediction.Runs && !runStarted)
    {
      run = runs.Decode(decoder);
      if (run > cells - u)
      {
        r.Fail("a run of " + std::to_string(run) + " cells past the list's end");
      }
      runStarted = true;
    }
    // A cell of a run: the size of the cell a lag before, every residual 0.
    const bool exact = run > 0;
    if (exact)
    {
      if (c < prediction.Lag)
      {
        r.Fail("a run of cells before the lag's first reference");
      }
      --run;
    }
    else
    {
      runStarted = false;
    }
    const auto residual = [&](IntegerModel& model) { return exact ? 0 : UnZigZag(model.Decode(decoder)); };
    const std::uint32_t n = exact
      ? static_cast<std::uint32_t>(list.Offsets[c - prediction.Lag + 1] - list.Offsets[c - prediction.Lag])
      : sizes.Decode(decoder);
    if (list.Connectivity.size() + n > indices)
    {
      r.Fail("cells hold more indices than announced");
    }
    firstOf.push_back(-1);
    if (n > 0)
    {
      const std::int64_t reference = prediction.FirstDelta ? c - prediction.Lag : previousCell;
      const bool shaped = prediction.Lag > 0 && reference >= 0 && firstOf[static_cast<std::size_t>(reference)] >= 0 &&
        list.Offsets[reference + 1] - list.Offsets[reference] == static_cast<std::int64_t>(n);
      std::int64_t step = residual(firsts);
      if (prediction.FirstDelta && reference >= 1 && firstOf[static_cast<std::size_t>(reference)] >= 0 &&
        firstOf[static_cast<std::size_t>(reference - 1)] >= 0 && firstOf[static_cast<std::size_t>(c - 1)] >= 0)
      {
        step += firstOf[static_cast<std::size_t>(reference)] - firstOf[static_cast<std::size_t>(reference - 1)];
      }
      const std::int64_t first = previousFirst + step;
      if (std::abs(first) > static_cast<std::int64_t>(MaxPoints) * 4)
      {
        r.Fail("a cell's first index is out of range");
      }
      list.Connectivity.push_back(first);
      firstOf.back() = first;
      for (std::uint32_t k = 1; k < n; ++k)
      {
        const std::int64_t predicted =
          shaped ? list.Connectivity[list.Offsets[reference] + k] - firstOf[static_cast<std::size_t>(reference)] : 0;
        IntegerModel& model = others[std::min<std::size_t>(k - 1, others.size() - 1)];
        list.Connectivity.push_back(first + predicted + residual(model));
      }
      previousFirst = first;
      previousCell = c;
    }
    list.Offsets.push_back(static_cast<std::int64_t>(list.Connectivity.size()));
  }
  if (list.Connectivity.size() != indices)
  {
    r.Fail("cells hold fewer indices than announced");
  }
  return list; // indices are range-checked by Topology::Validate
}

/// Whether a coder-order stream (ReorderToCoderOrder) still decodes to the list.
bool DecodesTo(const Bytes& trianglesInCoderOrder, const std::vector<std::int64_t>& connectivity, std::int64_t points)
{
  ByteWriter framed;
  framed.Blob(trianglesInCoderOrder);
  ByteReader r(framed.Data.data(), framed.Data.size(), "triangles in coder order");
  try
  {
    return DecodeTrianglesInCoderOrder(r, points, static_cast<std::int64_t>(connectivity.size() / 3)) == connectivity;
  }
  catch (const FormatError&)
  {
    return false;
  }
}
} // namespace

Bytes SerializeTopology(const Topology& t, std::int64_t numberOfPoints, const Bytes& trianglesInCoderOrder)
{
  for (const CellList& list : t.Lists)
  {
    for (std::size_t c = 1; c < list.Offsets.size(); ++c)
    {
      if (list.Offsets[c] - list.Offsets[c - 1] > 0x7FFFFFFF)
      {
        throw InputError("a cell has more than 2^31 points");
      }
    }
  }
  ByteWriter w;
  w.U8(static_cast<std::uint8_t>(t.Kind));
  w.U32(static_cast<std::uint32_t>(t.Lists.size()));
  for (std::size_t l = 0; l < t.Lists.size(); ++l)
  {
    const CellList& list = t.Lists[l];
    w.U64(static_cast<std::uint64_t>(list.NumberOfCells()));
    w.U64(list.Connectivity.size());
    if (IsTriangleList(t, l) && !trianglesInCoderOrder.empty() &&
      DecodesTo(trianglesInCoderOrder, list.Connectivity, numberOfPoints))
    {
      w.U8(static_cast<std::uint8_t>(CellListCoding::TrianglesCoderOrder));
      w.Blob(trianglesInCoderOrder);
      continue;
    }
    // Triangles cut from a grid are predicted exactly from the cell a lag
    // before: smaller than Draco's stream and several times faster to decode.
    // Draco runs unless the general stream is below the fewest bytes a
    // Draco stream of the list can take (the decoder's bound).
    const GeneralCellList general = EncodeGeneralCellList(list);
    std::optional<Bytes> triangles;
    if (IsTriangleList(t, l) &&
      static_cast<std::uint64_t>(list.NumberOfCells()) / MaxDracoTrianglesPerByte <= general.Stream.size())
    {
      triangles = EncodeTriangles(list.Connectivity, numberOfPoints);
    }
    if (triangles && triangles->size() <= sizeof(std::uint64_t) + general.Stream.size())
    {
      w.U8(static_cast<std::uint8_t>(CellListCoding::Triangles));
      w.Raw(triangles->data(), triangles->size());
      continue;
    }
    w.U8(static_cast<std::uint8_t>(general.Coding));
    w.Blob(general.Stream);
  }
  ByteWriter rest;
  rest.U64(t.CellTypes.size());
  rest.Raw(t.CellTypes.data(), t.CellTypes.size());
  WriteIds(rest, t.Faces);
  WriteIds(rest, t.FaceLocations);
  const Bytes packed = CompressLossless(rest.Data);
  w.Raw(packed.data(), packed.size());
  return std::move(w.Data);
}

Topology ParseTopology(ByteReader r, const FileHeader& h)
{
  Topology t;
  const std::uint8_t kind = r.U8();
  if (kind != static_cast<std::uint8_t>(h.Kind))
  {
    r.Fail("connectivity kind differs from the header");
  }
  t.Kind = h.Kind;
  const std::uint32_t lists = r.U32();
  const std::uint32_t expectedLists = h.Kind == DatasetKind::PolyData ? 4 : 1;
  if (lists != expectedLists)
  {
    r.Fail("expected " + std::to_string(expectedLists) + " cell lists, found " + std::to_string(lists));
  }
  for (std::uint32_t l = 0; l < lists; ++l)
  {
    t.Lists.push_back(DecodeCellList(r, h.NumberOfCells, h.NumberOfPoints));
  }
  const Bytes raw = DecompressLossless(r, MaxLosslessBytes, "cell types and faces");
  if (!r.AtEnd())
  {
    r.Fail("unexpected bytes after the connectivity");
  }
  ByteReader in(raw.data(), raw.size(), "chunk TOPO (cell types and faces)");
  const std::uint64_t types = in.Count(1);
  const std::uint8_t* p = in.Take(types);
  t.CellTypes.assign(p, p + types);
  t.Faces = ReadIds(in);
  t.FaceLocations = ReadIds(in);
  if (!in.AtEnd())
  {
    in.Fail("unexpected bytes after the connectivity");
  }
  try
  {
    t.Validate(h.NumberOfPoints);
  }
  catch (const InputError& e)
  {
    in.Fail(std::string("invalid connectivity: ") + e.what());
  }
  if (t.NumberOfCells() != h.NumberOfCells)
  {
    in.Fail("cell count differs from the header");
  }
  return t;
}
namespace
{
void WriteArrayInfo(ByteWriter& w, const ArrayInfo& info)
{
  w.U8(static_cast<std::uint8_t>(info.Where));
  w.String(info.Name);
  w.U8(info.Role);
  w.U8(static_cast<std::uint8_t>(info.Type));
  w.U32(static_cast<std::uint32_t>(info.Components));
  w.U32(static_cast<std::uint32_t>(info.ComponentNames.size()));
  for (const auto& n : info.ComponentNames)
  {
    w.String(n);
  }
}

ArrayInfo ReadArrayInfo(ByteReader& in)
{
  ArrayInfo info;
  const std::uint8_t where = in.U8();
  if (where > static_cast<std::uint8_t>(Association::Field))
  {
    in.Fail("unknown array association " + std::to_string(where));
  }
  info.Where = static_cast<Association>(where);
  info.Name = in.String();
  info.Role = in.U8();
  const std::uint8_t type = in.U8();
  if (!IsKnownScalarType(type))
  {
    in.Fail("array '" + info.Name + "' has unknown element type " + std::to_string(type));
  }
  info.Type = static_cast<ScalarType>(type);
  const std::uint32_t components = in.U32();
  if (components < 1 || components > 1u << 20)
  {
    in.Fail("array '" + info.Name + "' has " + std::to_string(components) + " components");
  }
  info.Components = static_cast<int>(components);
  const std::uint32_t names = in.U32();
  if (names != 0 && names != components)
  {
    in.Fail("array '" + info.Name + "' has a wrong number of component names");
  }
  for (std::uint32_t i = 0; i < names; ++i)
  {
    info.ComponentNames.push_back(in.String());
  }
  return info;
}

std::int64_t TuplesOf(const ArrayInfo& info, const FileHeader& h)
{
  return info.Where == Association::Point ? h.NumberOfPoints : info.Where == Association::Cell ? h.NumberOfCells : -1;
}
} // namespace

Bytes SerializeArray(const ArrayTrack& track)
{
  ByteWriter w;
  const ArrayInfo& info = track.Info;
  WriteArrayInfo(w, info);
  w.U8(track.Constant ? 1 : 0);
  w.U64(track.Frames.size());
  const Bytes* previous = nullptr;
  for (const ArrayValues& v : track.Frames)
  {
    w.I64(v.Tuples);
    if (info.Type == ScalarType::String)
    {
      w.U64(v.Strings.size());
      for (const auto& s : v.Strings)
      {
        w.String(s);
      }
    }
    else
    {
      // Predict from the previous frame only when the layouts match.
      const Bytes* reference = previous && previous->size() == v.Values.size() ? previous : nullptr;
      w.Blob(PredictAndShuffle(v.Values, reference, ScalarSize(info.Type)));
      previous = &v.Values;
    }
  }
  return CompressLossless(w.Data);
}

ArrayTrack ParseArray(ByteReader r, const FileHeader& h)
{
  const Bytes raw = DecompressLossless(r, MaxLosslessBytes, "array");
  ByteReader in(raw.data(), raw.size(), "chunk ARAY (decompressed)");
  ArrayTrack track;
  track.Info = ReadArrayInfo(in);
  const ArrayInfo& info = track.Info;
  const std::uint64_t components = static_cast<std::uint64_t>(info.Components);
  track.Constant = in.U8() != 0;
  const std::uint64_t frames = in.Count(8);
  const std::uint64_t expectedFrames = track.Constant ? 1 : static_cast<std::uint64_t>(h.NumberOfFrames());
  if (frames != expectedFrames)
  {
    in.Fail("array '" + info.Name + "' has " + std::to_string(frames) + " frames, expected " +
      std::to_string(expectedFrames));
  }
  const std::int64_t expectedTuples = TuplesOf(info, h);
  track.Frames.resize(static_cast<std::size_t>(frames));
  const Bytes* previous = nullptr;
  for (ArrayValues& v : track.Frames)
  {
    v.Tuples = in.I64();
    if (v.Tuples < 0 || (expectedTuples >= 0 && v.Tuples != expectedTuples))
    {
      in.Fail("array '" + info.Name + "' has " + std::to_string(v.Tuples) + " tuples");
    }
    const std::uint64_t values = static_cast<std::uint64_t>(v.Tuples) * components;
    if (info.Type == ScalarType::String)
    {
      const std::uint64_t n = in.Count(4);
      if (n != values)
      {
        in.Fail("array '" + info.Name + "' has a wrong number of strings");
      }
      v.Strings.resize(static_cast<std::size_t>(n));
      for (auto& s : v.Strings)
      {
        s = in.String();
      }
    }
    else
    {
      const Bytes coded = in.Blob();
      if (coded.size() != values * ScalarSize(info.Type))
      {
        in.Fail("array '" + info.Name + "' has a wrong number of bytes");
      }
      const Bytes* reference = previous && previous->size() == coded.size() ? previous : nullptr;
      v.Values = UnshuffleAndUnpredict(coded, reference, ScalarSize(info.Type));
      previous = &v.Values;
    }
  }
  if (!in.AtEnd())
  {
    in.Fail("unexpected bytes after array '" + info.Name + "'");
  }
  return track;
}
Bytes SerializeBoundedArray(const ArrayInfo& info, const Bytes& payload)
{
  ByteWriter w;
  WriteArrayInfo(w, info);
  w.Raw(payload.data(), payload.size());
  return std::move(w.Data);
}

std::shared_ptr<const DecodedArray> ParseBoundedArray(
  ByteReader r, const ArrayCoder& coder, const FileHeader& h, const BlockMesh* mesh)
{
  const ArrayInfo info = ReadArrayInfo(r);
  if (info.Where == Association::Field)
  {
    r.Fail("bounded array '" + info.Name + "' is a field array");
  }
  std::shared_ptr<const DecodedArray> array = coder.Decode(r, info, TuplesOf(info, h), h.NumberOfFrames(), mesh);
  if (!r.AtEnd())
  {
    r.Fail("unexpected bytes after bounded array '" + info.Name + "'");
  }
  return array;
}

Bytes SerializePointReference(const PointReference& reference, ScalarType pointType)
{
  ByteWriter w;
  w.String(reference.Array);
  w.U64(reference.Points.size() / 3);
  // Component by component (all x, all y, all z): a mesh's coordinates
  // change slowly along its point numbering, not from x to y (on a 10^5-point
  // plate, 22 KB against 144 KB interleaved).
  const std::size_t n = reference.Points.size() / 3;
  Bytes values(reference.Points.size() * static_cast<std::size_t>(ScalarSize(pointType)));
  for (std::size_t k = 0; k < reference.Points.size(); ++k)
  {
    SetFloatingValue(pointType, values, (k % 3) * n + k / 3, reference.Points[k]);
  }
  const Bytes packed = CompressLossless(PredictAndShuffle(values, nullptr, ScalarSize(pointType)));
  w.Raw(packed.data(), packed.size());
  return std::move(w.Data);
}

PointReference ParsePointReference(ByteReader r, const FileHeader& h)
{
  PointReference reference;
  reference.Array = r.String();
  const std::uint64_t points = r.U64();
  const int size = ScalarSize(h.PointType);
  if (points != static_cast<std::uint64_t>(h.NumberOfPoints) || size == 0)
  {
    r.Fail("the point reference does not have the block's points");
  }
  const Bytes shuffled = DecompressLossless(r, 3 * points * static_cast<std::uint64_t>(size), "point reference");
  if (shuffled.size() != 3 * points * static_cast<std::uint64_t>(size) || !r.AtEnd())
  {
    r.Fail("the point reference does not hold 3 values per point");
  }
  const Bytes values = UnshuffleAndUnpredict(shuffled, nullptr, size);
  reference.Points.resize(static_cast<std::size_t>(3 * points));
  for (std::size_t k = 0; k < reference.Points.size(); ++k)
  {
    reference.Points[k] = NumericValue(h.PointType, values, (k % 3) * points + k / 3);
  }
  return reference;
}

namespace
{
ArrayInfo PointsAsArray(ScalarType pointType)
{
  ArrayInfo info;
  info.Where = Association::Point;
  info.Name = "Points";
  info.Type = pointType;
  info.Components = 3;
  return info;
}
} // namespace

std::optional<Bytes> SerializeBoundedPoints(const Sequence& sequence, double vertexBound, const BlockMesh& mesh)
{
  if (sequence.NumberOfFrames() != 1 || sequence.NumberOfPoints <= 0)
  {
    return std::nullopt;
  }
  const PointReference first = FirstFramePoints(sequence);
  ArrayTrack track;
  track.Info = PointsAsArray(sequence.PointType);
  track.Constant = true;
  ArrayValues values;
  values.Tuples = sequence.NumberOfPoints;
  values.Values.resize(first.Points.size() * static_cast<std::size_t>(ScalarSize(sequence.PointType)));
  for (std::size_t k = 0; k < first.Points.size(); ++k)
  {
    SetFloatingValue(sequence.PointType, values.Values, k, first.Points[k]);
  }
  track.Frames = { std::move(values) };
  return EncodePredictedArray(
    track, vertexBound / std::sqrt(3.0), mesh.Traversal(Association::Point, sequence.NumberOfPoints).get());
}

PointReference ParseBoundedPoints(ByteReader r, const FileHeader& h, const BlockMesh* mesh)
{
  if (h.NumberOfPoints <= 0 || (h.PointType != ScalarType::Float && h.PointType != ScalarType::Double))
  {
    r.Fail("bounded points in a block without floating-point points");
  }
  const std::shared_ptr<const DecodedArray> decoded =
    ArrayCoderOfChunk(chunk::PredictedArray)->Decode(r, PointsAsArray(h.PointType), h.NumberOfPoints, 1, mesh);
  if (!r.AtEnd())
  {
    r.Fail("unexpected bytes after the bounded points");
  }
  const ArrayValues values = decoded->Frame(0);
  PointReference reference;
  reference.Bound = decoded->Bound * std::sqrt(3.0);
  reference.Points.resize(static_cast<std::size_t>(3 * h.NumberOfPoints));
  for (std::size_t k = 0; k < reference.Points.size(); ++k)
  {
    reference.Points[k] = NumericValue(h.PointType, values.Values, k);
  }
  return reference;
}

std::vector<SideChunk> SideChunksOf(const Sequence& s, const ArrayBounds& bounds, std::optional<SideChunk> points,
  const BlockMesh& mesh, const Bytes* codedCells)
{
  std::vector<SideChunk> chunks{ { chunk::Topology,
    codedCells ? *codedCells : SerializeTopology(s.Cells, s.NumberOfPoints, s.TrianglesInCoderOrder) } };
  if (s.Structure)
  {
    chunks.push_back({ chunk::Tree, SerializeTree(*s.Structure) });
  }
  if (points)
  {
    chunks.push_back(std::move(*points)); // before the arrays: the reader has it for them
  }
  for (const ArrayTrack& track : s.Arrays)
  {
    Bytes exact = SerializeArray(track);
    const auto bound = bounds.find({ track.Info.Where, track.Info.Name });
    if (bound != bounds.end() && MayBeBounded(track))
    {
      // The smallest payload of the coders that code it, unless the exact
      // values take less (values of few digits compress well losslessly).
      std::optional<Bytes> smallest;
      const ArrayCoder* chosen = nullptr;
      for (const ArrayCoder* coder : ArrayCoders())
      {
        std::optional<Bytes> payload = coder->Encode(track, bound->second, &mesh);
        if (payload && (!smallest || payload->size() < smallest->size()))
        {
          smallest = std::move(payload);
          chosen = coder;
        }
      }
      if (chosen && smallest->size() < exact.size())
      {
        chunks.push_back({ chosen->ChunkType(), SerializeBoundedArray(track.Info, *smallest) });
        continue;
      }
    }
    chunks.push_back({ chunk::Array, std::move(exact) });
  }
  return chunks;
}
Bytes GeneralCellListStream(const CellList& list)
{
  return EncodeGeneralCellList(list).Stream;
}

} // namespace animgc
