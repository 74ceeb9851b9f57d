#include "animgc/coding/MeshConnectivity.h"

#include "animgc/DataTree.h"

#include "animgc/Errors.h"
#include "animgc/GroupByKey.h"
#include "animgc/coding/RangeCoder.h"

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <array>
#include <limits>
#include <memory>
#include <numeric>
#include <type_traits>

namespace animgc
{
namespace
{

using Triangle = std::array<std::int64_t, 3>;

/// Draco's best-compression setting; its streams are deterministic.
constexpr int DracoSpeed = 0;
/// Draco's speed 2: a plain parallelogram predicts the point-index attribute
/// instead of the constrained multi-parallelogram, and its stream decodes
/// in about two thirds of the time (10^6 points: 0.52 -> 0.34 s); on some
/// meshes it is also the smaller stream.
constexpr int DracoFasterSpeed = 2;

/// The bitstream version Draco 1.5 writes, the only one a file of ours holds.
constexpr std::uint32_t DracoStreamMajor = 2;
constexpr std::uint32_t DracoStreamMinor = 2;

/// Draco's mesh of the triangles with one integer attribute per point as
/// its "position": the point's original index (Draco predicts it from the
/// neighbours, parallelogram, which is how the permutation gets cheap), or 0
/// for every point when the decoder's order is to be kept.
std::unique_ptr<draco::Mesh> DracoMesh(
  const std::vector<std::int64_t>& connectivity, std::int64_t numberOfPoints, bool withPointIndex)
{
  auto mesh = std::make_unique<draco::Mesh>();
  mesh->set_num_points(static_cast<draco::PointIndex::ValueType>(numberOfPoints));
  draco::GeometryAttribute index;
  index.Init(draco::GeometryAttribute::POSITION, nullptr, 1, draco::DT_INT32, false, 4, 0);
  const int attribute = mesh->AddAttribute(index, true, static_cast<std::uint32_t>(numberOfPoints));
  for (std::int64_t i = 0; i < numberOfPoints; ++i)
  {
    const std::int32_t value = withPointIndex ? static_cast<std::int32_t>(i) : 0;
    mesh->attribute(attribute)->SetAttributeValue(draco::AttributeValueIndex(static_cast<std::uint32_t>(i)), &value);
  }
  for (std::size_t c = 0; c + 2 < connectivity.size(); c += 3)
  {
    mesh->AddFace({ draco::PointIndex(static_cast<std::uint32_t>(connectivity[c])),
      draco::PointIndex(static_cast<std::uint32_t>(connectivity[c + 1])),
      draco::PointIndex(static_cast<std::uint32_t>(connectivity[c + 2])) });
  }
  return mesh;
}

/// The mesh's Edgebreaker stream at a Draco speed; empty if Draco refuses it.
Bytes DracoEncode(const draco::Mesh& mesh, int speed = DracoSpeed)
{
  draco::Encoder encoder;
  encoder.SetSpeedOptions(speed, speed);
  encoder.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  draco::EncoderBuffer buffer;
  if (!encoder.EncodeMeshToBuffer(mesh, &buffer).ok())
  {
    return {};
  }
  return Bytes(buffer.data(), buffer.data() + buffer.size());
}

struct DracoTriangles
{
  std::vector<Triangle> Triangles;       // in Draco's point numbering and order
  std::vector<std::int64_t> PointValues; // the integer attribute of each Draco point
};

/// Draco's decoder sizes its corner table from the face count in its own
/// stream, before it reads a symbol. Every stream of ours is one Draco 1.5
/// writes (bitstream 2.2, triangular mesh, Edgebreaker, no metadata), so its
/// header and connectivity counts are read here first (the layout of
/// MeshEdgebreakerDecoderImpl::DecodeConnectivity) and the face count must
/// be the list's, and plausible for the stream's size.
void CheckDracoCounts(const Bytes& stream, std::int64_t triangles, ByteReader& r)
{
  std::size_t at = 0;
  const auto byte = [&]() -> std::uint32_t {
    if (at >= stream.size())
    {
      r.Fail("the Draco stream ends inside its header");
    }
    return stream[at++];
  };
  const auto varint = [&]() {
    std::uint64_t value = 0;
    for (int shift = 0; shift < 35; shift += 7)
    {
      const std::uint32_t b = byte();
      value |= static_cast<std::uint64_t>(b & 0x7F) << shift;
      if ((b & 0x80) == 0)
      {
        return value;
      }
    }
    r.Fail("a Draco count is longer than 5 bytes");
  };
  static const char magic[] = "DRACO";
  for (int k = 0; k < 5; ++k)
  {
    if (byte() != static_cast<std::uint8_t>(magic[k]))
    {
      r.Fail("the triangle stream is not a Draco stream");
    }
  }
  const std::uint32_t major = byte(), minor = byte(), geometry = byte(), method = byte();
  const std::uint32_t flags = byte() | (byte() << 8);
  const std::uint32_t traversal = byte();
  if (major != DracoStreamMajor || minor != DracoStreamMinor || geometry != draco::TRIANGULAR_MESH ||
    method != draco::MESH_EDGEBREAKER_ENCODING || flags != 0 ||
    (traversal != draco::MESH_EDGEBREAKER_STANDARD_ENCODING && traversal != draco::MESH_EDGEBREAKER_VALENCE_ENCODING))
  {
    r.Fail("the Draco stream is not an Edgebreaker mesh of bitstream " + std::to_string(DracoStreamMajor) + "." +
      std::to_string(DracoStreamMinor));
  }
  varint(); // encoded vertices: Draco checks them against 3 faces
  const std::uint64_t faces = varint() & 0xFFFFFFFFu;
  if (faces != static_cast<std::uint64_t>(triangles))
  {
    r.Fail("the Draco stream announces " + std::to_string(faces) + " triangles, the list " +
      std::to_string(triangles));
  }
  if (faces / MaxDracoTrianglesPerByte > stream.size())
  {
    r.Fail("the Draco stream is too short for " + std::to_string(faces) + " triangles");
  }
}

DracoTriangles DracoDecode(const Bytes& stream, std::int64_t numberOfPoints, std::int64_t triangles, ByteReader& r)
{
  CheckDracoCounts(stream, triangles, r);
  draco::DecoderBuffer in;
  in.Init(reinterpret_cast<const char*>(stream.data()), stream.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&in);
  if (!decoded.ok())
  {
    r.Fail(std::string("Draco cannot decode the triangles: ") + decoded.status().error_msg());
  }
  const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  const draco::PointAttribute* index = mesh->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (index == nullptr || index->num_components() != 1 || index->data_type() != draco::DT_INT32)
  {
    r.Fail("the Draco stream has no point-index attribute");
  }
  DracoTriangles out;
  out.PointValues.resize(mesh->num_points());
  for (std::uint32_t p = 0; p < mesh->num_points(); ++p)
  {
    std::int32_t value = -1;
    index->GetMappedValue(draco::PointIndex(p), &value);
    if (value < 0 || value >= numberOfPoints)
    {
      r.Fail("a Draco point index is out of range");
    }
    out.PointValues[p] = value;
  }
  out.Triangles.resize(mesh->num_faces());
  for (std::uint32_t f = 0; f < mesh->num_faces(); ++f)
  {
    const draco::Mesh::Face& face = mesh->face(draco::FaceIndex(f));
    for (int k = 0; k < 3; ++k)
    {
      if (face[k].value() >= mesh->num_points())
      {
        r.Fail("a Draco face refers to a missing point");
      }
      out.Triangles[f][k] = face[k].value();
    }
  }
  return out;
}

/// The triangles of a stream with point indices, in original point numbers.
std::vector<Triangle> DracoDecodeOriginal(
  const Bytes& stream, std::int64_t numberOfPoints, std::int64_t triangles, ByteReader& r)
{
  DracoTriangles d = DracoDecode(stream, numberOfPoints, triangles, r);
  for (Triangle& t : d.Triangles)
  {
    for (std::int64_t& p : t)
    {
      p = d.PointValues[static_cast<std::size_t>(p)];
    }
  }
  return d.Triangles;
}

/// A triangle's corners rotated to start at its smallest index: equal for
/// the same triangle whichever corner a coder lists first.
Triangle Canonical(const Triangle& t)
{
  const int r = t[1] < t[0] && t[1] < t[2] ? 1 : (t[2] < t[0] && t[2] < t[1] ? 2 : 0);
  return { t[r], t[(r + 1) % 3], t[(r + 2) % 3] };
}

/// Each point's triangles, rotated to start at it, in an order both sides
/// rebuild from the triangle set alone; triangles leave as they are used.
/// The lists are one array (CSR), not a vector per point: a large mesh's
/// hundreds of thousands of small blocks stayed resident after they were
/// freed.
class Incidence
{
public:
  // (next, previous, triangle): Draco's point values are int32 and its
  // face count 32 bits, so a corner takes 12 bytes instead of 24.
  using Corner = std::array<std::uint32_t, 3>;
  /// A point's unused triangles.
  struct Range
  {
    const Corner* First;
    const Corner* Last;
    const Corner* begin() const { return First; }
    const Corner* end() const { return Last; }
    std::size_t size() const { return static_cast<std::size_t>(Last - First); }
    const Corner& operator[](std::size_t i) const { return First[i]; }
  };

  /// Returns false if a point is in more than MaxTrianglesPerVertex triangles.
  /// Memory follows the triangles, not the point count a file claims.
  bool Build(const std::vector<Triangle>& triangles, std::int64_t)
  {
    Points.clear();
    Dense.clear();
    std::int64_t lowest = 0, highest = -1;
    for (const Triangle& t : triangles)
    {
      for (std::int64_t p : t)
      {
        lowest = std::min(lowest, p);
        highest = std::max(highest, p);
      }
    }
    if (lowest >= 0 && highest < 3 * static_cast<std::int64_t>(triangles.size()))
    {
      // Indices from 0 below the corner count (every mesh's): a table of
      // slots instead of a binary search per corner, the same slots.
      Dense.assign(static_cast<std::size_t>(highest + 1), -1);
      for (const Triangle& t : triangles)
      {
        for (std::int64_t p : t)
        {
          Dense[static_cast<std::size_t>(p)] = 0;
        }
      }
      for (std::int64_t p = 0; p <= highest; ++p)
      {
        if (Dense[static_cast<std::size_t>(p)] == 0)
        {
          Dense[static_cast<std::size_t>(p)] = static_cast<std::int64_t>(Points.size());
          Points.push_back(p);
        }
      }
    }
    else
    {
      for (const Triangle& t : triangles)
      {
        Points.insert(Points.end(), t.begin(), t.end());
      }
      std::sort(Points.begin(), Points.end());
      Points.erase(std::unique(Points.begin(), Points.end()), Points.end());
      Points.shrink_to_fit(); // it held every corner
    }
    GroupByKey<Corner>(Points.size(), [this, &triangles](const auto& emit) {
      for (std::size_t t = 0; t < triangles.size(); ++t)
      {
        for (int k = 0; k < 3; ++k)
        {
          emit(static_cast<std::size_t>(Slot(triangles[t][k])),
            Corner{ static_cast<std::uint32_t>(triangles[t][(k + 1) % 3]),
              static_cast<std::uint32_t>(triangles[t][(k + 2) % 3]), static_cast<std::uint32_t>(t) });
        }
      }
    }, Offsets, Corners);
    Ends.assign(Offsets.begin() + 1, Offsets.end());
    for (std::size_t slot = 0; slot < Points.size(); ++slot)
    {
      if (Ends[slot] - Offsets[slot] > static_cast<std::int64_t>(MaxTrianglesPerVertex))
      {
        return false;
      }
    }
    for (std::size_t slot = 0; slot < Points.size(); ++slot)
    {
      std::sort(Corners.begin() + Offsets[slot], Corners.begin() + Ends[slot]);
    }
    Used.assign(triangles.size(), false);
    return true;
  }

  /// The unused triangles at point p, as (next, previous, triangle).
  Range Candidates(std::int64_t p)
  {
    const std::int64_t slot = Slot(p);
    if (slot < 0)
    {
      return { nullptr, nullptr };
    }
    Corner* first = Corners.data() + Offsets[static_cast<std::size_t>(slot)];
    std::int64_t& end = Ends[static_cast<std::size_t>(slot)];
    end = Offsets[static_cast<std::size_t>(slot)] +
      (std::remove_if(first, Corners.data() + end, [this](const Corner& c) { return Used[static_cast<std::size_t>(c[2])]; }) -
        first);
    return { first, Corners.data() + end };
  }

  void Use(std::int64_t triangle) { Used[static_cast<std::size_t>(triangle)] = true; }

private:
  /// Index of p among the points of the triangles, or -1.
  std::int64_t Slot(std::int64_t p) const
  {
    if (!Dense.empty())
    {
      return p >= 0 && p < static_cast<std::int64_t>(Dense.size()) ? Dense[static_cast<std::size_t>(p)] : -1;
    }
    const auto it = std::lower_bound(Points.begin(), Points.end(), p);
    return it != Points.end() && *it == p ? it - Points.begin() : -1;
  }

  std::vector<std::int64_t> Points;  // the points of the triangles, ascending
  std::vector<std::int64_t> Dense;   // when not empty: the slot of each index up to the largest, -1 for none
  std::vector<std::int64_t> Offsets; // per point, CSR into Corners
  std::vector<std::int64_t> Ends;    // per point, the end of its unused corners
  std::vector<Corner> Corners;
  std::vector<bool> Used;
};

/// The models of the order stream: where each triangle's first point comes
/// from (a corner of the previous triangle, or a delta), then which of that
/// point's unused triangles it is.
struct OrderModels
{
  SymbolModel FirstSource{ 2 }; // 0-2: corner of the previous triangle, 3: delta
  IntegerModel FirstDelta;
  IntegerModel Choice;
};

/// The order stream of EncodeTriangles: which of Draco's triangles comes
/// next, as DecodeTriangles reads it. Its triangle set and incidence are
/// freed before the caller decodes the result to check it.
std::optional<Bytes> EncodeOrder(
  const std::vector<std::int64_t>& connectivity, const Bytes& draco, std::int64_t numberOfPoints, std::int64_t count)
{
  std::vector<Triangle> set;
  try
  {
    ByteReader context(draco.data(), draco.size(), "Draco triangles");
    set = DracoDecodeOriginal(draco, numberOfPoints, count, context);
  }
  catch (const FormatError&)
  {
    return std::nullopt;
  }
  Incidence incidence;
  if (static_cast<std::int64_t>(set.size()) != count || !incidence.Build(set, numberOfPoints))
  {
    return std::nullopt;
  }
  set = {};
  RangeEncoder encoder;
  OrderModels models;
  std::int64_t previousFirst = 0;
  for (std::int64_t t = 0; t < count; ++t)
  {
    const std::int64_t* corner = &connectivity[static_cast<std::size_t>(3 * t)];
    std::uint32_t source = 3;
    for (std::uint32_t k = 0; t > 0 && k < 3; ++k)
    {
      if (corner[static_cast<std::ptrdiff_t>(k) - 3] == corner[0])
      {
        source = k;
        break;
      }
    }
    models.FirstSource.Encode(encoder, source);
    if (source == 3)
    {
      models.FirstDelta.Encode(encoder, ZigZag(static_cast<std::int32_t>(corner[0] - previousFirst)));
    }
    previousFirst = corner[0];
    const Incidence::Range candidates = incidence.Candidates(corner[0]);
    const auto match = std::find_if(candidates.begin(), candidates.end(),
      [corner](const Incidence::Corner& c) { return c[0] == corner[1] && c[1] == corner[2]; });
    if (match == candidates.end())
    {
      return std::nullopt; // Draco changed or dropped this triangle
    }
    if (candidates.size() > 1)
    {
      models.Choice.Encode(encoder, static_cast<std::uint32_t>(match - candidates.begin()));
    }
    incidence.Use((*match)[2]);
  }
  return encoder.Finish();
}

} // namespace

std::optional<Bytes> EncodeTriangles(const std::vector<std::int64_t>& connectivity, std::int64_t numberOfPoints)
{
  if (connectivity.empty() || connectivity.size() % 3 != 0 || numberOfPoints < 3 ||
    numberOfPoints > std::numeric_limits<std::int32_t>::max())
  {
    return std::nullopt;
  }
  // The smaller of two Draco streams, the faster to decode when they tie
  // (the order stream is the same for both: it reads the triangle set).
  Bytes draco, bestCompression;
  {
    const std::unique_ptr<draco::Mesh> mesh = DracoMesh(connectivity, numberOfPoints, true);
    draco = DracoEncode(*mesh, DracoFasterSpeed);
    bestCompression = DracoEncode(*mesh, DracoSpeed);
  }
  if (!bestCompression.empty() && (draco.empty() || bestCompression.size() < draco.size()))
  {
    draco = std::move(bestCompression);
  }
  if (draco.empty())
  {
    return std::nullopt;
  }
  const std::int64_t count = static_cast<std::int64_t>(connectivity.size() / 3);
  const std::optional<Bytes> order = EncodeOrder(connectivity, draco, numberOfPoints, count);
  if (!order)
  {
    return std::nullopt;
  }
  ByteWriter w;
  w.Blob(draco);
  w.Blob(*order);
  try
  {
    ByteReader check(w.Data.data(), w.Data.size(), "triangle list");
    if (DecodeTriangles(check, numberOfPoints, count) != connectivity)
    {
      return std::nullopt;
    }
  }
  catch (const FormatError&)
  {
    return std::nullopt;
  }
  return std::move(w.Data);
}


std::vector<std::int64_t> DecodeTriangles(ByteReader& r, std::int64_t numberOfPoints, std::int64_t triangles)
{
  const Bytes draco = r.Blob();
  const std::uint64_t orderSize = r.Count(1);
  const std::uint8_t* order = r.Take(orderSize);
  const std::vector<Triangle> set = DracoDecodeOriginal(draco, numberOfPoints, triangles, r);
  if (static_cast<std::int64_t>(set.size()) != triangles)
  {
    r.Fail("the Draco stream holds " + std::to_string(set.size()) + " triangles, the list " +
      std::to_string(triangles));
  }
  Incidence incidence;
  if (!incidence.Build(set, numberOfPoints))
  {
    r.Fail("a point is in more than " + std::to_string(MaxTrianglesPerVertex) + " triangles");
  }
  RangeDecoder decoder(order, orderSize, "triangle order");
  OrderModels models;
  std::vector<std::int64_t> connectivity;
  connectivity.reserve(static_cast<std::size_t>(3 * triangles));
  std::int64_t previousFirst = 0;
  for (std::int64_t t = 0; t < triangles; ++t)
  {
    const std::uint32_t source = models.FirstSource.Decode(decoder);
    std::int64_t first = 0;
    if (source < 3)
    {
      if (t == 0)
      {
        r.Fail("the first triangle refers to a previous one");
      }
      first = connectivity[connectivity.size() - 3 + source];
    }
    else
    {
      first = previousFirst + UnZigZag(models.FirstDelta.Decode(decoder));
      if (first < 0 || first >= numberOfPoints)
      {
        r.Fail("a triangle's first point is out of range");
      }
    }
    previousFirst = first;
    const Incidence::Range candidates = incidence.Candidates(first);
    const std::uint32_t choice = candidates.size() > 1 ? models.Choice.Decode(decoder) : 0;
    if (choice >= candidates.size())
    {
      r.Fail("triangle " + std::to_string(t) + " is not in the Draco stream");
    }
    const Incidence::Corner chosen = candidates[choice];
    connectivity.insert(connectivity.end(), { first, chosen[0], chosen[1] });
    incidence.Use(chosen[2]);
  }
  return connectivity;
}

/// VTK's VTK_TRIANGLE, the cell type code the file stores for unstructured grids.
constexpr std::uint8_t TriangleCellType = 5;

/// Polygons of polydata, or the cells of an unstructured grid, that are all triangles.
bool IsTriangleList(const Topology& t, std::size_t l)
{
  const CellList& list = t.Lists[l];
  if (list.NumberOfCells() == 0 || list.Connectivity.size() != 3 * static_cast<std::size_t>(list.NumberOfCells()))
  {
    return false;
  }
  for (std::size_t c = 1; c < list.Offsets.size(); ++c)
  {
    if (list.Offsets[c] - list.Offsets[c - 1] != 3)
    {
      return false;
    }
  }
  if (t.Kind == DatasetKind::PolyData)
  {
    return l == 2;
  }
  return std::all_of(t.CellTypes.begin(), t.CellTypes.end(), [](std::uint8_t type) { return type == TriangleCellType; });
}


std::optional<CoderOrder> EncodeTrianglesInCoderOrder(
  const std::vector<std::int64_t>& connectivity, std::int64_t numberOfPoints)
{
  if (connectivity.empty() || connectivity.size() % 3 != 0 || numberOfPoints < 3 ||
    numberOfPoints > std::numeric_limits<std::int32_t>::max())
  {
    return std::nullopt;
  }
  // The stream with point indices tells which original point each decoded
  // one is; the stream without them is the one stored. Both traverse the
  // same connectivity, which the comparison below confirms.
  const Bytes indexed = DracoEncode(*DracoMesh(connectivity, numberOfPoints, true));
  CoderOrder order;
  order.Stream = DracoEncode(*DracoMesh(connectivity, numberOfPoints, false));
  if (indexed.empty() || order.Stream.empty())
  {
    return std::nullopt;
  }
  const std::size_t count = connectivity.size() / 3;
  DracoTriangles withIndex, stored;
  try
  {
    ByteReader context(indexed.data(), indexed.size(), "Draco triangles");
    withIndex = DracoDecode(indexed, numberOfPoints, static_cast<std::int64_t>(count), context);
    stored = DracoDecode(order.Stream, numberOfPoints, static_cast<std::int64_t>(count), context);
  }
  catch (const FormatError&)
  {
    return std::nullopt;
  }
  if (withIndex.Triangles != stored.Triangles || withIndex.PointValues.size() != stored.PointValues.size() ||
    withIndex.Triangles.size() != count)
  {
    return std::nullopt;
  }
  std::vector<bool> seen(static_cast<std::size_t>(numberOfPoints), false);
  for (std::int64_t p : withIndex.PointValues)
  {
    if (seen[static_cast<std::size_t>(p)])
    {
      return std::nullopt; // a split point
    }
    seen[static_cast<std::size_t>(p)] = true;
  }
  order.PointFromCoder = withIndex.PointValues;
  for (std::int64_t p = 0; p < numberOfPoints; ++p)
  {
    if (!seen[static_cast<std::size_t>(p)])
    {
      order.PointFromCoder.push_back(p);
    }
  }
  // Match decoded triangles to the input's; a repeated triangle takes its
  // copies in input order. Sorted pairs, not a map: a map's node per
  // triangle is tens of megabytes of small allocations on a large mesh.
  std::vector<std::pair<Triangle, std::int64_t>> where(count);
  for (std::size_t t = 0; t < count; ++t)
  {
    where[t] = { Canonical({ connectivity[3 * t], connectivity[3 * t + 1], connectivity[3 * t + 2] }),
      static_cast<std::int64_t>(t) };
  }
  std::sort(where.begin(), where.end());
  std::vector<std::uint32_t> copiesTaken(count, 0); // at the first entry of each triangle
  order.Connectivity.reserve(connectivity.size());
  for (const Triangle& t : withIndex.Triangles)
  {
    const Triangle original = Canonical({ withIndex.PointValues[static_cast<std::size_t>(t[0])],
      withIndex.PointValues[static_cast<std::size_t>(t[1])], withIndex.PointValues[static_cast<std::size_t>(t[2])] });
    const std::size_t first = static_cast<std::size_t>(
      std::lower_bound(where.begin(), where.end(), std::make_pair(original, std::int64_t(-1))) - where.begin());
    if (first == count)
    {
      return std::nullopt;
    }
    const std::size_t copy = first + copiesTaken[first];
    if (copy >= count || where[copy].first != original)
    {
      return std::nullopt;
    }
    ++copiesTaken[first];
    order.TriangleFromCoder.push_back(where[copy].second);
    order.Connectivity.insert(order.Connectivity.end(), t.begin(), t.end());
  }
  return order;
}

std::vector<std::int64_t> DecodeTrianglesInCoderOrder(ByteReader& r, std::int64_t numberOfPoints, std::int64_t triangles)
{
  const Bytes stream = r.Blob();
  const DracoTriangles d = DracoDecode(stream, numberOfPoints, triangles, r);
  if (static_cast<std::int64_t>(d.Triangles.size()) != triangles)
  {
    r.Fail("the Draco stream holds " + std::to_string(d.Triangles.size()) + " triangles, the list " +
      std::to_string(triangles));
  }
  std::vector<std::int64_t> connectivity;
  connectivity.reserve(static_cast<std::size_t>(3 * triangles));
  if (static_cast<std::int64_t>(d.PointValues.size()) > numberOfPoints)
  {
    r.Fail("the Draco stream has more points than the file");
  }
  for (const Triangle& t : d.Triangles)
  {
    connectivity.insert(connectivity.end(), t.begin(), t.end());
  }
  return connectivity;
}

namespace
{

/// Reorders the tuples of v: new tuple i is old tuple from[i].
void PermuteTuples(ArrayValues& v, const ArrayInfo& info, const std::vector<std::int64_t>& from)
{
  if (v.Tuples != static_cast<std::int64_t>(from.size()))
  {
    throw InputError("array '" + info.Name + "' has " + std::to_string(v.Tuples) + " tuples, expected " +
      std::to_string(from.size()));
  }
  if (info.Type == ScalarType::String)
  {
    const std::size_t width = static_cast<std::size_t>(info.Components);
    std::vector<std::string> out(v.Strings.size());
    for (std::size_t i = 0; i < from.size(); ++i)
    {
      std::copy_n(v.Strings.begin() + static_cast<std::ptrdiff_t>(from[i] * width), width,
        out.begin() + static_cast<std::ptrdiff_t>(i * width));
    }
    v.Strings = std::move(out);
    return;
  }
  const std::size_t width = static_cast<std::size_t>(info.Components) * ScalarSize(info.Type);
  Bytes out(v.Values.size());
  for (std::size_t i = 0; i < from.size(); ++i)
  {
    std::copy_n(v.Values.begin() + static_cast<std::ptrdiff_t>(from[i] * width), width,
      out.begin() + static_cast<std::ptrdiff_t>(i * width));
  }
  v.Values = std::move(out);
}

} // namespace

std::optional<std::vector<std::int64_t>> ReorderToCoderOrder(Sequence& s)
{
  std::size_t list = s.Cells.Lists.size();
  for (std::size_t l = 0; l < s.Cells.Lists.size(); ++l)
  {
    if (IsTriangleList(s.Cells, l))
    {
      list = l;
    }
  }
  if (list == s.Cells.Lists.size())
  {
    return std::nullopt;
  }
  std::optional<CoderOrder> order = EncodeTrianglesInCoderOrder(s.Cells.Lists[list].Connectivity, s.NumberOfPoints);
  if (!order)
  {
    return std::nullopt;
  }
  const std::vector<std::int64_t>& pointFrom = order->PointFromCoder;
  std::vector<std::int64_t> coderFromPoint(pointFrom.size());
  for (std::size_t j = 0; j < pointFrom.size(); ++j)
  {
    coderFromPoint[static_cast<std::size_t>(pointFrom[j])] = static_cast<std::int64_t>(j);
  }
  // VTK numbers the cells of polydata verts, lines, polygons, strips.
  std::vector<std::int64_t> cellFrom;
  for (std::size_t l = 0; l < s.Cells.Lists.size(); ++l)
  {
    CellList& cells = s.Cells.Lists[l];
    const std::int64_t first = static_cast<std::int64_t>(cellFrom.size());
    for (std::int64_t c = 0; c < cells.NumberOfCells(); ++c)
    {
      cellFrom.push_back(first + (l == list ? order->TriangleFromCoder[static_cast<std::size_t>(c)] : c));
    }
    if (l == list)
    {
      cells.Connectivity = order->Connectivity;
    }
    else
    {
      for (std::int64_t& p : cells.Connectivity)
      {
        p = coderFromPoint[static_cast<std::size_t>(p)];
      }
    }
  }
  // In place, a column at a time: a second matrix would double the
  // encoder's largest allocation at the moment the sequence is complete.
  s.Trajectories.Visit(
    [&](auto& b)
    {
      Eigen::Matrix<typename std::decay_t<decltype(b)>::Scalar, Eigen::Dynamic, 1> column(b.rows());
      for (Eigen::Index c = 0; c < b.cols(); ++c)
      {
        for (std::size_t j = 0; j < pointFrom.size(); ++j)
        {
          column[static_cast<Eigen::Index>(j)] = b(static_cast<Eigen::Index>(pointFrom[j]), c);
        }
        b.col(c) = column;
      }
    });
  for (ArrayTrack& track : s.Arrays)
  {
    if (track.Info.Where == Association::Field)
    {
      continue;
    }
    for (ArrayValues& v : track.Frames)
    {
      PermuteTuples(v, track.Info, track.Info.Where == Association::Point ? pointFrom : cellFrom);
    }
  }
  s.TrianglesInCoderOrder = std::move(order->Stream);
  return pointFrom;
}

std::vector<std::vector<std::int64_t>> ReorderBlocksToCoderOrder(std::vector<Sequence>& blocks)
{
  std::vector<std::vector<std::int64_t>> pointFromFile(blocks.size());
  for (std::size_t b = 0; b < blocks.size(); ++b)
  {
    if (blocks[b].Structure && NeedsPointOrder(*blocks[b].Structure))
    {
      continue;
    }
    if (auto order = ReorderToCoderOrder(blocks[b]))
    {
      pointFromFile[b] = std::move(*order);
    }
  }
  return pointFromFile;
}

} // namespace animgc
