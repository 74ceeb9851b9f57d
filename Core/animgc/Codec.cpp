#include "animgc/Codec.h"

#include "animgc/Errors.h"
#include "animgc/Lossless.h"
#include "animgc/MeshConnectivity.h"
#include "animgc/Segmentation.h"
#include "animgc/RangeCoder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace animgc
{

namespace
{
constexpr const char* EncoderName = "AnimGC 0.1.0";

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

Bytes SerializeHeader(const FileHeader& h)
{
  ByteWriter w;
  w.U8(static_cast<std::uint8_t>(h.Codec));
  w.U8(static_cast<std::uint8_t>(h.Kind));
  w.U8(static_cast<std::uint8_t>(h.PointType));
  w.U8(static_cast<std::uint8_t>(h.QuantizationBits));
  w.U64(static_cast<std::uint64_t>(h.NumberOfPoints));
  w.U64(static_cast<std::uint64_t>(h.NumberOfCells));
  w.U64(h.Times.size());
  for (double t : h.Times)
  {
    w.F64(t);
  }
  for (double b : h.Bounds)
  {
    w.F64(b);
  }
  w.F64(h.EnergyThreshold);
  w.U32(static_cast<std::uint32_t>(h.RequestedComponents));
  return std::move(w.Data);
}

FileHeader ParseHeader(ByteReader r)
{
  FileHeader h;
  const std::uint8_t method = r.U8();
  if (method < static_cast<std::uint8_t>(Method::PCA) || method > static_cast<std::uint8_t>(Method::SVD))
  {
    r.Fail("unknown geometry method " + std::to_string(method));
  }
  h.Codec = static_cast<Method>(method);
  const std::uint8_t kind = r.U8();
  if (kind != static_cast<std::uint8_t>(DatasetKind::PolyData) &&
    kind != static_cast<std::uint8_t>(DatasetKind::UnstructuredGrid))
  {
    r.Fail("unknown dataset kind " + std::to_string(kind));
  }
  h.Kind = static_cast<DatasetKind>(kind);
  const std::uint8_t pointType = r.U8();
  if (pointType != static_cast<std::uint8_t>(ScalarType::Float) &&
    pointType != static_cast<std::uint8_t>(ScalarType::Double))
  {
    r.Fail("point coordinates must be float or double, got type " + std::to_string(pointType));
  }
  h.PointType = static_cast<ScalarType>(pointType);
  h.QuantizationBits = r.U8();
  const std::uint64_t points = r.U64();
  const std::uint64_t cells = r.U64();
  if (points > static_cast<std::uint64_t>(MaxPoints))
  {
    r.Fail("number of points " + std::to_string(points) + " outside 0.." + std::to_string(MaxPoints));
  }
  if (cells > static_cast<std::uint64_t>(MaxPoints) * 64)
  {
    r.Fail("number of cells " + std::to_string(cells) + " is not plausible");
  }
  h.NumberOfPoints = static_cast<std::int64_t>(points);
  h.NumberOfCells = static_cast<std::int64_t>(cells);
  const std::uint64_t frames = r.Count(8);
  if (frames < 1 || frames > static_cast<std::uint64_t>(MaxFrames))
  {
    r.Fail("number of frames " + std::to_string(frames) + " outside 1.." + std::to_string(MaxFrames));
  }
  if (points * frames > static_cast<std::uint64_t>(MaxVertexFrames))
  {
    r.Fail(std::to_string(points) + " points in " + std::to_string(frames) + " frames exceed the limit of " +
      std::to_string(MaxVertexFrames) + " vertex-frames");
  }
  h.Times.resize(static_cast<std::size_t>(frames));
  for (auto& t : h.Times)
  {
    t = r.F64();
  }
  for (std::size_t f = 1; f < h.Times.size(); ++f)
  {
    if (!(h.Times[f] > h.Times[f - 1]))
    {
      r.Fail("time values do not increase at frame " + std::to_string(f));
    }
  }
  for (auto& b : h.Bounds)
  {
    b = r.F64();
  }
  h.EnergyThreshold = r.F64();
  h.RequestedComponents = static_cast<int>(r.U32());
  if (!r.AtEnd())
  {
    r.Fail("unexpected bytes after the header");
  }
  return h;
}

/// How a TOPO cell list is stored (part of the file format).
enum class CellListCoding : std::uint8_t
{
  General = 0,            // EncodeCellList: any cells
  Triangles = 1,          // EncodeTriangles: Draco's Edgebreaker, original orders kept
  TrianglesCoderOrder = 2, // EncodeTrianglesInCoderOrder (PreservePointOrder off)
};

/// Cell lists coded as cell sizes and index deltas with adaptive integer
/// models: a cell's first index relative to the previous cell's first, the
/// others relative to their cell's first. Mesh files list neighbouring
/// cells together, so the deltas are small.
Bytes EncodeCellList(const CellList& list)
{
  RangeEncoder encoder;
  IntegerModel sizes, firsts, others;
  std::int64_t previousFirst = 0;
  for (std::int64_t c = 0; c < list.NumberOfCells(); ++c)
  {
    const std::int64_t begin = list.Offsets[c], end = list.Offsets[c + 1];
    sizes.Encode(encoder, static_cast<std::uint32_t>(end - begin));
    if (end == begin)
    {
      continue;
    }
    const std::int64_t first = list.Connectivity[begin];
    firsts.Encode(encoder, ZigZag(static_cast<std::int32_t>(first - previousFirst)));
    for (std::int64_t k = begin + 1; k < end; ++k)
    {
      others.Encode(encoder, ZigZag(static_cast<std::int32_t>(list.Connectivity[k] - first)));
    }
    previousFirst = first;
  }
  return encoder.Finish();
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
  if (coding != static_cast<std::uint8_t>(CellListCoding::General))
  {
    r.Fail("unknown cell list coding " + std::to_string(coding));
  }
  const std::uint64_t size = r.Count(1);
  const std::uint8_t* stream = r.Take(size);
  RangeDecoder decoder(stream, size, "connectivity");
  IntegerModel sizes, firsts, others;
  CellList list;
  std::int64_t previousFirst = 0;
  for (std::uint64_t c = 0; c < cells; ++c)
  {
    const std::uint32_t n = sizes.Decode(decoder);
    if (list.Connectivity.size() + n > indices)
    {
      r.Fail("cells hold more indices than announced");
    }
    if (n > 0)
    {
      const std::int64_t first = previousFirst + UnZigZag(firsts.Decode(decoder));
      list.Connectivity.push_back(first);
      for (std::uint32_t k = 1; k < n; ++k)
      {
        list.Connectivity.push_back(first + UnZigZag(others.Decode(decoder)));
      }
      previousFirst = first;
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
    std::optional<Bytes> triangles;
    if (IsTriangleList(t, l))
    {
      triangles = EncodeTriangles(list.Connectivity, numberOfPoints);
    }
    w.U8(static_cast<std::uint8_t>(triangles ? CellListCoding::Triangles : CellListCoding::General));
    if (triangles)
    {
      w.Raw(triangles->data(), triangles->size());
    }
    else
    {
      w.Blob(EncodeCellList(list));
    }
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

Bytes SerializeArray(const ArrayTrack& track)
{
  ByteWriter w;
  const ArrayInfo& info = track.Info;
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
  ArrayInfo& info = track.Info;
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
  track.Constant = in.U8() != 0;
  const std::uint64_t frames = in.Count(8);
  const std::uint64_t expectedFrames = track.Constant ? 1 : static_cast<std::uint64_t>(h.NumberOfFrames());
  if (frames != expectedFrames)
  {
    in.Fail("array '" + info.Name + "' has " + std::to_string(frames) + " frames, expected " +
      std::to_string(expectedFrames));
  }
  const std::int64_t expectedTuples = info.Where == Association::Point ? h.NumberOfPoints
    : info.Where == Association::Cell                                  ? h.NumberOfCells
                                                                       : -1;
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

std::array<double, 6> ComputeBounds(const Eigen::MatrixXd& trajectories)
{
  std::array<double, 6> b{};
  if (trajectories.size() == 0)
  {
    return b;
  }
  for (int k = 0; k < 3; ++k)
  {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (Eigen::Index c = k; c < trajectories.cols(); c += 3)
    {
      lo = std::min(lo, trajectories.col(c).minCoeff());
      hi = std::max(hi, trajectories.col(c).maxCoeff());
    }
    b[2 * k] = lo;
    b[2 * k + 1] = hi;
  }
  return b;
}

/// TOPO, then one ARAY per array.
std::vector<Bytes> SideChunksOf(const Sequence& s)
{
  std::vector<Bytes> chunks{ SerializeTopology(s.Cells, s.NumberOfPoints, s.TrianglesInCoderOrder) };
  for (const ArrayTrack& track : s.Arrays)
  {
    chunks.push_back(SerializeArray(track));
  }
  return chunks;
}

/// A container started with the file's header and side chunks.
ContainerWriter StartFile(const Sequence& s, Method codec, const std::array<double, 6>& bounds,
  const RateSettings& rate, const std::vector<Bytes>& sideChunks)
{
  FileHeader header;
  header.Codec = codec;
  header.Kind = s.Cells.Kind;
  header.PointType = s.PointType;
  header.NumberOfPoints = s.NumberOfPoints;
  header.NumberOfCells = s.Cells.NumberOfCells();
  header.Times = s.Times;
  header.Bounds = bounds;
  header.QuantizationBits = rate.QuantizationBits;
  header.EnergyThreshold = rate.EnergyThreshold;
  header.RequestedComponents = rate.Components;
  ContainerWriter container;
  container.Add(chunk::Header, SerializeHeader(header));
  container.Add(chunk::Topology, sideChunks.front());
  for (std::size_t a = 1; a < sideChunks.size(); ++a)
  {
    container.Add(chunk::Array, sideChunks[a]);
  }
  return container;
}

void AddEncoderInfo(ContainerWriter& container, const EncodedFile& result)
{
  ByteWriter info;
  info.String(EncoderName);
  info.U32(static_cast<std::uint32_t>(result.Components));
  info.F64(result.RetainedEnergyPercent);
  container.Add(chunk::EncoderInfo, info.Data);
}
} // namespace

Bytes GeneralCellListStream(const CellList& list)
{
  return EncodeCellList(list);
}

const char* MethodName(Method method)
{
  switch (method)
  {
    case Method::PCA:
      return "PCA";
    case Method::CPCA:
      return "CPCA";
    case Method::SCPCA:
      return "S-CPCA";
    case Method::OPCA:
      return "OPCA";
    case Method::MOPCA:
      return "M-OPCA";
    case Method::GPCA:
      return "G-PCA";
    case Method::SVD:
      return "SVD";
  }
  return "unknown";
}

double BitsPerVertexFrame(std::uint64_t bytes, std::int64_t numberOfPoints, std::int64_t numberOfFrames)
{
  return 8.0 * static_cast<double>(bytes) / (static_cast<double>(numberOfPoints) * numberOfFrames);
}

EncodedFile EncodeSequence(const Sequence& sequence, const EncoderOptions& options, const ProgressCallback& progress)
{
  // One rate: the clusters keep only the basis vectors it selects.
  EncoderOptions analysed = options;
  analysed.Clustered.KeptEnergy = options.Pca.EnergyThreshold;
  analysed.Clustered.KeptComponents = options.Pca.Components;
  const SequenceEncoder encoder(sequence, analysed, progress);
  return encoder.Encode({ options.Pca.EnergyThreshold, options.Pca.Components, options.Pca.QuantizationBits });
}

SequenceEncoder::SequenceEncoder(const Sequence& sequence, const EncoderOptions& options, const ProgressCallback& progress)
  : Source(sequence)
  , Settings(options)
{
  if (sequence.NumberOfPoints < 0 || sequence.NumberOfFrames() < 1)
  {
    throw InputError("the sequence is empty");
  }
  SideChunks = SideChunksOf(sequence);
  if (progress)
  {
    progress(0.05);
  }
  const auto stage = [&progress](double p)
  {
    if (progress)
    {
      progress(0.05 + 0.95 * p);
    }
  };
  if (UsesObjects(options.Codec) && !options.OmitGeometry)
  {
    throw InputError(std::string(MethodName(options.Codec)) + " codes a whole sequence of blocks (EncodeBlocksToTarget)");
  }
  if (sequence.NumberOfPoints == 0 || options.OmitGeometry)
  {
    // An empty block, or an M-OPCA block whose geometry is in OBJS.
  }
  else if (options.Codec == Method::PCA)
  {
    Spectrum = PcaSpectrum(sequence.Trajectories);
  }
  else if (options.Codec == Method::SVD)
  {
    Svd = AnalyzeSvd(sequence.Trajectories, sequence.Cells, options.Svd);
  }
  else
  {
    ClusteredSettings settings = options.Clustered;
    settings.Method = options.Codec == Method::SCPCA ? Clusterer::Subtractive : Clusterer::ReconstructionError;
    if (options.Codec == Method::OPCA)
    {
      settings.Method = Clusterer::Fixed;
      settings.Labels = ObjectLabels(sequence, options.MinimumObjectPoints);
    }
    Clusters = AnalyzeClusters(sequence.Trajectories, settings, stage);
  }
  stage(1.0);
}

namespace
{
/// The chunk VCOR of a rate with corrections (MaxVertexError).
void AddCorrections(ContainerWriter& container, const RateSettings& rate, EncodedFile& figures)
{
  if (rate.Corrections)
  {
    const Bytes corrections = rate.Corrections->Serialize();
    container.Add(chunk::Corrections, corrections);
    figures.CorrectionBytes = corrections.size() + ChunkOverhead;
    figures.CorrectedVertices = rate.Corrections->Count();
  }
}

/// The SVD layers, last in the file so that a cut keeps the lower ones.
void AddSvdLayers(ContainerWriter& container, const SvdEncoding& layered, EncodedFile& figures)
{
  container.Add(chunk::SvdBase, layered.Base);
  figures.GeometryBytes = layered.Base.size() + ChunkOverhead;
  for (const std::vector<Bytes>* layers : { &layered.Spatial, &layered.Temporal, &layered.Quality })
  {
    const char* type = layers == &layered.Spatial ? chunk::SvdSpatial
      : layers == &layered.Temporal              ? chunk::SvdTemporal
                                                 : chunk::SvdQuality;
    for (const Bytes& layer : *layers)
    {
      container.Add(type, layer);
      figures.GeometryBytes += layer.size() + ChunkOverhead;
    }
  }
}
}

EncodedFile SequenceEncoder::Encode(const RateSettings& rate) const
{
  ContainerWriter container =
    StartFile(Source, Settings.Codec, ComputeBounds(Source.Trajectories), rate, SideChunks);
  EncodedFile result;
  Bytes geometry;
  SvdEncoding layered;
  const char* geometryChunk = chunk::PcaGeometry;
  if (Source.NumberOfPoints == 0 || Settings.OmitGeometry)
  {
    geometryChunk = nullptr;
  }
  else if (Settings.Codec == Method::PCA)
  {
    PcaSettings pcaRate;
    pcaRate.EnergyThreshold = rate.EnergyThreshold;
    pcaRate.Components = rate.Components;
    pcaRate.QuantizationBits = rate.QuantizationBits;
    const PcaEncoding pca = EncodePcaGeometry(Source.Trajectories, pcaRate, {}, &Spectrum);
    geometry = pca.Payload;
    result.Components = pca.Components;
    result.RetainedEnergyPercent = pca.RetainedEnergyPercent;
  }
  else if (Settings.Codec == Method::SVD)
  {
    ClusteredRate svdRate;
    svdRate.EnergyThreshold = rate.EnergyThreshold;
    svdRate.Components = rate.Components;
    svdRate.QuantizationBits = rate.QuantizationBits;
    svdRate.Allocation = Settings.Allocation;
    layered = EncodeSvdGeometry(Source.Trajectories, Svd, svdRate);
    result.Components = layered.Components;
    result.RetainedEnergyPercent = layered.RetainedEnergyPercent;
    geometryChunk = nullptr; // the layers go last, so that a cut file keeps the lower ones
  }
  else
  {
    ClusteredRate clusteredRate;
    clusteredRate.EnergyThreshold = rate.EnergyThreshold;
    clusteredRate.Components = rate.Components;
    clusteredRate.QuantizationBits = rate.QuantizationBits;
    clusteredRate.Allocation = Settings.Allocation;
    const ClusteredEncoding clustered = EncodeClusteredGeometry(Source.Trajectories, Clusters, clusteredRate);
    geometry = clustered.Payload;
    geometryChunk = chunk::ClusteredGeometry;
    for (int c : clustered.ComponentsPerCluster)
    {
      result.Components += c;
    }
    result.ComponentsPerCluster = clustered.ComponentsPerCluster;
  }
  if (geometryChunk)
  {
    container.Add(geometryChunk, geometry);
    result.GeometryBytes = geometry.size() + ChunkOverhead;
  }
  AddCorrections(container, rate, result);
  AddEncoderInfo(container, result);
  if (!layered.Base.empty())
  {
    AddSvdLayers(container, layered, result);
  }
  result.File = container.Finish();
  return result;
}

namespace
{
/// A single-block file of side data and one geometry chunk; figures holds
/// the components and energy for the encoder information.
EncodedFile AssembleFile(const Sequence& side, const std::array<double, 6>& bounds, const RateSettings& rate,
  Method codec, const char* geometryChunk, const Bytes& payload, EncodedFile figures)
{
  ContainerWriter container = StartFile(side, codec, bounds, rate, SideChunksOf(side));
  container.Add(geometryChunk, payload);
  figures.GeometryBytes = payload.size() + ChunkOverhead;
  AddCorrections(container, rate, figures);
  AddEncoderInfo(container, figures);
  figures.File = container.Finish();
  return figures;
}
}

EncodedFile AssemblePcaFile(
  const Sequence& side, const std::array<double, 6>& bounds, const RateSettings& rate, const PcaEncoding& geometry)
{
  EncodedFile figures;
  figures.Components = geometry.Components;
  figures.RetainedEnergyPercent = geometry.RetainedEnergyPercent;
  return AssembleFile(side, bounds, rate, Method::PCA, chunk::PcaGeometry, geometry.Payload, figures);
}

EncodedFile AssembleClusteredFile(const Sequence& side, const std::array<double, 6>& bounds, const RateSettings& rate,
  Method codec, const ClusteredEncoding& geometry)
{
  EncodedFile figures;
  figures.ComponentsPerCluster = geometry.ComponentsPerCluster;
  for (int c : geometry.ComponentsPerCluster)
  {
    figures.Components += c;
  }
  return AssembleFile(side, bounds, rate, codec, chunk::ClusteredGeometry, geometry.Payload, figures);
}

EncodedFile AssembleSvdFile(
  const Sequence& side, const std::array<double, 6>& bounds, const RateSettings& rate, const SvdEncoding& geometry)
{
  ContainerWriter container = StartFile(side, Method::SVD, bounds, rate, SideChunksOf(side));
  EncodedFile figures;
  figures.Components = geometry.Components;
  figures.RetainedEnergyPercent = geometry.RetainedEnergyPercent;
  AddCorrections(container, rate, figures);
  AddEncoderInfo(container, figures);
  AddSvdLayers(container, geometry, figures);
  figures.File = container.Finish();
  return figures;
}

namespace
{
/// One block's chunks: chunks[begin] is its HEAD or BLCK, the block ends
/// before end.
CompressedSequence ParseBlock(const std::vector<Chunk>& chunks, std::size_t begin, std::size_t end, bool truncated)
{
  CompressedSequence s;
  s.Header = ParseHeader(chunks[begin].Reader());
  s.Chunks.push_back({ chunks[begin].Type, chunks[begin].Offset, chunks[begin].Size });
  bool haveTopology = false;
  bool haveGeometry = false;
  for (std::size_t i = begin + 1; i < end; ++i)
  {
    const Chunk& c = chunks[i];
    s.Chunks.push_back({ c.Type, c.Offset, c.Size });
    if (c.Type == chunk::Topology)
    {
      if (haveTopology)
      {
        throw FormatError("second TOPO chunk in a block at offset " + std::to_string(c.Offset));
      }
      s.Cells = ParseTopology(c.Reader(), s.Header);
      haveTopology = true;
    }
    else if (c.Type == chunk::Array)
    {
      s.Arrays.push_back(ParseArray(c.Reader(), s.Header));
    }
    else if (c.Type == chunk::PcaGeometry || c.Type == chunk::ClusteredGeometry)
    {
      const bool clustered = c.Type == chunk::ClusteredGeometry;
      if (haveGeometry || clustered != (s.Header.Codec != Method::PCA) || s.Header.NumberOfPoints == 0 ||
        UsesObjects(s.Header.Codec) || s.Header.Codec == Method::SVD)
      {
        throw FormatError("unexpected geometry chunk " + c.Type + " at offset " + std::to_string(c.Offset));
      }
      ByteReader r = c.Reader();
      s.Geometry = clustered
        ? DecodeClusteredGeometry(r, s.Header.NumberOfPoints, s.Header.NumberOfFrames())
        : ClusteredGeometry::FromPca(DecodePcaGeometry(r, s.Header.NumberOfPoints, s.Header.NumberOfFrames()));
      s.GeometryBytes = c.Size + ChunkOverhead;
      haveGeometry = true;
    }
    else if (c.Type == chunk::SvdBase)
    {
      if (s.Scalable || s.Header.Codec != Method::SVD || s.Header.NumberOfPoints == 0 || !haveTopology)
      {
        throw FormatError("unexpected SVDB chunk at offset " + std::to_string(c.Offset));
      }
      ByteReader r = c.Reader();
      const int layers = r.U8();
      // Every point's row of U is coded in the block's SVD chunks, at least
      // 5 bits per symbol: the points must fit those bytes before the
      // decomposition allocates per point.
      std::uint64_t svdBytes = 0;
      for (std::size_t k = i; k < end; ++k)
      {
        svdBytes += chunks[k].Size + ChunkOverhead;
      }
      if (static_cast<std::uint64_t>(s.Header.NumberOfPoints) / MaxSymbolsPerByte(5) > svdBytes + (1u << 10))
      {
        r.Fail(std::to_string(s.Header.NumberOfPoints) + " points cannot be coded in " + std::to_string(svdBytes) +
          " bytes of SVD layers");
      }
      ByteReader base = c.Reader();
      s.Scalable = std::make_shared<ScalableGeometry>(base,
        DecomposeSpatialLayers(s.Cells, s.Header.NumberOfPoints, std::max(layers, 1)), s.Header.NumberOfFrames());
      s.GeometryBytes += c.Size + ChunkOverhead;
    }
    else if ((c.Type == chunk::SvdSpatial || c.Type == chunk::SvdTemporal || c.Type == chunk::SvdQuality) && s.Scalable)
    {
      ByteReader r = c.Reader();
      if (c.Type == chunk::SvdSpatial)
      {
        s.Scalable->AddSpatialLayer(r);
      }
      else if (c.Type == chunk::SvdTemporal)
      {
        s.Scalable->AddTemporalLayer(r);
      }
      else
      {
        s.Scalable->AddQualityLayer(r);
      }
      s.GeometryBytes += c.Size + ChunkOverhead;
    }
    else if (c.Type == chunk::Corrections)
    {
      ByteReader r = c.Reader();
      s.Corrections = VertexCorrections::Parse(r, s.Header.NumberOfPoints, s.Header.NumberOfFrames());
    }
    else if (c.Type == chunk::EncoderInfo)
    {
      ByteReader r = c.Reader();
      s.EncoderVersion = r.String();
    }
    else if (c.Type == chunk::ObjectMap && UsesObjects(s.Header.Codec) && s.ObjectMap.empty())
    {
      s.ObjectMap.assign(c.Payload, c.Payload + c.Size);
    }
    else if (c.Type[0] >= 'A' && c.Type[0] <= 'Z')
    {
      throw FormatError("unexpected or unknown critical chunk " + c.Type + " at offset " + std::to_string(c.Offset) +
        " (written by a newer AnimGC?)");
    }
  }
  const std::string where = " in the block at offset " + std::to_string(chunks[begin].Offset);
  if (UsesObjects(s.Header.Codec) && s.ObjectMap.empty())
  {
    throw FormatError("no OMAP chunk" + where);
  }
  if (!haveTopology)
  {
    throw FormatError("no TOPO chunk" + where);
  }
  if (s.Scalable)
  {
    if (s.Scalable->Complete())
    {
      s.Geometry = ClusteredGeometry::FromPca(s.Scalable->Full());
    }
    else if (!truncated)
    {
      throw FormatError("SVD layers missing" + where);
    }
    haveGeometry = true;
  }
  if (!haveGeometry && s.Header.NumberOfPoints > 0 && !UsesObjects(s.Header.Codec))
  {
    throw FormatError("no geometry chunk" + where);
  }
  return s;
}

ObjectGeometry ParseObjects(const Chunk& c, const CompressedFile& f)
{
  ByteReader r = c.Reader();
  ObjectGeometry g;
  const std::uint64_t count = r.Count(9);
  for (std::uint64_t o = 0; o < count; ++o)
  {
    CodedObject object;
    object.Static = r.U8() != 0;
    const std::uint64_t blocks = r.Count(4);
    for (std::uint64_t k = 0; k < blocks; ++k)
    {
      const std::uint32_t b = r.U32();
      if (b >= f.Blocks.size() || (k > 0 && !(b > static_cast<std::uint32_t>(f.Locate(object.Frames.back()).first))))
      {
        r.Fail("object " + std::to_string(o) + " lists block " + std::to_string(b) + " out of order or range");
      }
      for (std::int64_t t = 0; t < f.Blocks[b].NumberOfFrames(); ++t)
      {
        object.Frames.push_back(f.FirstFrame[b] + t);
      }
    }
    const Bytes nested = r.Blob();
    try
    {
      object.Geometry = CompressedSequence::FromBytes(nested);
    }
    catch (const FormatError& e)
    {
      r.Fail("object " + std::to_string(o) + ": " + e.what());
    }
    const std::int64_t frames = object.Static ? 1 : static_cast<std::int64_t>(object.Frames.size());
    if (UsesObjects(object.Geometry.Header.Codec) || object.Geometry.NumberOfFrames() != frames ||
      object.Frames.empty())
    {
      r.Fail("object " + std::to_string(o) + " does not match its frames");
    }
    g.Objects.push_back(std::move(object));
  }
  if (!r.AtEnd())
  {
    r.Fail("unexpected bytes after the objects");
  }
  return g;
}

/// Resolves a block's OMAP: each connected component's object and rows.
void PlaceBlock(CompressedSequence& block, const std::shared_ptr<const ObjectGeometry>& objects)
{
  ByteReader r(block.ObjectMap.data(), block.ObjectMap.size(), "chunk OMAP of the block at frame " +
    std::to_string(block.FirstFrame));
  const std::uint8_t mode = r.U8();
  if (mode == 1)
  {
    // G-PCA: point p is row p of the one object.
    if (objects->Objects.size() != 1 || block.Header.NumberOfPoints > objects->Objects[0].Geometry.Header.NumberOfPoints ||
      !r.AtEnd())
    {
      r.Fail("an identity placement needs one object with rows for every point");
    }
    block.PointObject.assign(static_cast<std::size_t>(block.Header.NumberOfPoints), 0);
    block.PointRow.resize(static_cast<std::size_t>(block.Header.NumberOfPoints));
    std::iota(block.PointRow.begin(), block.PointRow.end(), 0);
    block.Objects = objects;
    return;
  }
  if (mode != 0)
  {
    r.Fail("unknown placement mode " + std::to_string(mode));
  }
  const std::vector<std::int32_t> components = ConnectedComponents(block.Header.NumberOfPoints, block.Cells);
  const std::uint64_t count = r.Count(12);
  const std::int32_t expected = components.empty() ? 0 : *std::max_element(components.begin(), components.end()) + 1;
  if (count != static_cast<std::uint64_t>(expected))
  {
    r.Fail("places " + std::to_string(count) + " components, the block has " + std::to_string(expected));
  }
  std::vector<ObjectPlacement> placement(count);
  for (ObjectPlacement& p : placement)
  {
    p.Object = static_cast<std::int32_t>(r.U32());
    const std::uint64_t firstRow = r.U64();
    if (p.Object < 0 || static_cast<std::size_t>(p.Object) >= objects->Objects.size())
    {
      r.Fail("a component refers to a missing object");
    }
    if (firstRow >= static_cast<std::uint64_t>(objects->Objects[static_cast<std::size_t>(p.Object)].Geometry.Header.NumberOfPoints))
    {
      r.Fail("a component starts past its object's rows");
    }
    p.FirstRow = static_cast<std::int64_t>(firstRow);
    const CodedObject& o = objects->Objects[static_cast<std::size_t>(p.Object)];
    for (std::int64_t f : { block.FirstFrame, block.FirstFrame + block.NumberOfFrames() - 1 })
    {
      if (!std::binary_search(o.Frames.begin(), o.Frames.end(), f))
      {
        r.Fail("a component's object is not present in the block's frames");
      }
    }
  }
  if (!r.AtEnd())
  {
    r.Fail("unexpected bytes after the placements");
  }
  block.PointObject.resize(components.size());
  block.PointRow.resize(components.size());
  std::vector<std::int64_t> next(placement.size());
  for (std::size_t c = 0; c < placement.size(); ++c)
  {
    next[c] = placement[c].FirstRow;
  }
  for (std::size_t p = 0; p < components.size(); ++p)
  {
    const std::size_t c = static_cast<std::size_t>(components[p]);
    block.PointObject[p] = placement[c].Object;
    block.PointRow[p] = next[c]++;
    if (block.PointRow[p] >= objects->Objects[static_cast<std::size_t>(placement[c].Object)].Geometry.Header.NumberOfPoints)
    {
      r.Fail("a component has more points than its object's rows");
    }
  }
  block.Objects = objects;
}
}

std::int64_t CodedObject::LocalFrame(std::int64_t f) const
{
  if (Static)
  {
    return 0;
  }
  return static_cast<std::int64_t>(std::lower_bound(Frames.begin(), Frames.end(), f) - Frames.begin());
}

CompressedFile CompressedFile::FromBytes(const Bytes& file)
{
  std::uint64_t truncatedAt = 0;
  const std::vector<Chunk> chunks = ParseContainer(file, &truncatedAt);
  if (chunks.empty() || chunks.front().Type != chunk::Header)
  {
    throw FormatError("the first chunk at offset " + std::to_string(FilePreambleSize) + " is not HEAD");
  }
  // Only an SVD file's enhancement layers may be missing: a cut anywhere
  // else is an error, as without truncatedAt.
  const std::string& lastType = chunks.back().Type;
  if (truncatedAt > 0 && lastType != chunk::SvdBase && lastType != chunk::SvdSpatial && lastType != chunk::SvdTemporal &&
    lastType != chunk::SvdQuality)
  {
    throw FormatError("truncated file: it ends at offset " + std::to_string(truncatedAt) + " before its end chunk");
  }
  CompressedFile f;
  f.FileBytes = file.size();
  // M-OPCA's objects come last, after every block.
  const bool withObjects = chunks.back().Type == chunk::Objects;
  const std::size_t blockChunks = chunks.size() - (withObjects ? 1 : 0);
  std::size_t begin = 0;
  for (std::size_t i = 1; i <= blockChunks; ++i)
  {
    if (i < blockChunks && chunks[i].Type == chunk::Header)
    {
      throw FormatError("second HEAD chunk at offset " + std::to_string(chunks[i].Offset));
    }
    if (i < blockChunks && chunks[i].Type != chunk::Block)
    {
      continue;
    }
    CompressedSequence block = ParseBlock(chunks, begin, i, truncatedAt > 0 && i == blockChunks);
    if (!f.Blocks.empty() && block.Header.Codec != f.Blocks.front().Header.Codec && (UsesObjects(block.Header.Codec) || UsesObjects(f.Blocks.front().Header.Codec)))
    {
      throw FormatError("the block at offset " + std::to_string(chunks[begin].Offset) + " mixes M-OPCA with other methods");
    }
    block.FirstFrame = f.NumberOfFrames();
    if (!f.Blocks.empty())
    {
      const CompressedSequence& previous = f.Blocks.back();
      if (block.Header.Kind != previous.Header.Kind || !(block.Header.Times.front() > f.Times.back()))
      {
        throw FormatError("the block at offset " + std::to_string(chunks[begin].Offset) +
          " does not continue the previous one (dataset kind or time values)");
      }
    }
    f.FirstFrame.push_back(f.NumberOfFrames());
    f.Times.insert(f.Times.end(), block.Header.Times.begin(), block.Header.Times.end());
    f.GeometryBytes += block.GeometryBytes;
    f.VertexFrames += block.Header.NumberOfPoints * block.NumberOfFrames();
    f.Chunks.insert(f.Chunks.end(), block.Chunks.begin(), block.Chunks.end());
    block.FileBytes = file.size();
    f.Blocks.push_back(std::move(block));
    begin = i;
  }
  if (f.NumberOfFrames() > MaxFrames)
  {
    throw FormatError("the file holds more than " + std::to_string(MaxFrames) + " frames");
  }
  if (truncatedAt > 0)
  {
    const ScalableGeometry& g = *f.Blocks.back().Scalable;
    f.Truncation = "the file ends at offset " + std::to_string(truncatedAt) + ", before its end chunk: the last block holds spatial layers 1.." +
      std::to_string(g.DecodedSpatialLayers()) + " of " + std::to_string(g.SpatialLayerCount()) + " and temporal layers 1.." +
      std::to_string(g.DecodedTemporalLayers()) + " of " + std::to_string(g.TemporalLayerCount());
    if (g.QualityLayerCount() > 0)
    {
      f.Truncation += ", refinement planes " + std::to_string(g.DecodedQualityLayers()) + " of " +
        std::to_string(g.QualityLayerCount());
    }
  }
  const bool mopca = UsesObjects(f.Blocks.front().Header.Codec);
  if (mopca != withObjects)
  {
    throw FormatError(mopca ? "an M-OPCA or G-PCA file without its OBJS chunk" : "an OBJS chunk in a file that is neither M-OPCA nor G-PCA");
  }
  if (mopca)
  {
    const Chunk& objects = chunks.back();
    f.Chunks.push_back({ objects.Type, objects.Offset, objects.Size });
    f.GeometryBytes += objects.Size + ChunkOverhead;
    const auto geometry = std::make_shared<const ObjectGeometry>(ParseObjects(objects, f));
    for (CompressedSequence& block : f.Blocks)
    {
      PlaceBlock(block, geometry);
      f.GeometryBytes += block.ObjectMap.size() + ChunkOverhead;
    }
  }
  return f;
}

CompressedFile CompressedFile::FromFile(const std::string& path)
{
  return FromBytes(ReadWholeFile(path));
}

std::pair<std::size_t, std::int64_t> CompressedFile::Locate(std::int64_t f) const
{
  const auto next = std::upper_bound(FirstFrame.begin(), FirstFrame.end(), f);
  const std::size_t block = static_cast<std::size_t>(next - FirstFrame.begin()) - 1;
  return { block, f - FirstFrame[block] };
}

CompressedSequence CompressedSequence::FromBytes(const Bytes& file)
{
  CompressedFile f = CompressedFile::FromBytes(file);
  if (f.Blocks.size() != 1)
  {
    throw FormatError("the file holds a block-isomorphic sequence of " + std::to_string(f.Blocks.size()) +
      " blocks; read it as a CompressedFile");
  }
  return std::move(f.Blocks.front());
}

Bytes JoinBlockFiles(const std::vector<Bytes>& files)
{
  if (files.size() == 1)
  {
    return files.front();
  }
  ContainerWriter container;
  for (std::size_t b = 0; b < files.size(); ++b)
  {
    for (const Chunk& c : ParseContainer(files[b]))
    {
      const bool header = c.Type == chunk::Header;
      container.Add(header && b > 0 ? chunk::Block : c.Type.c_str(), Bytes(c.Payload, c.Payload + c.Size));
    }
  }
  return container.Finish();
}

void CompressedSequence::FramePoints(std::int64_t f, double* xyz) const
{
  if (!HasFullGeometry())
  {
    throw FormatError("the file holds only the lower SVD layers: no full-resolution frames");
  }
  if (Objects)
  {
    std::vector<std::int64_t> all(PointObject.size());
    std::iota(all.begin(), all.end(), 0);
    FramePoints(f, all, xyz);
    return;
  }
  Geometry.FramePoints(f, xyz);
  Corrections.Apply(f, xyz);
  if (Header.PointType == ScalarType::Float)
  {
    for (std::int64_t i = 0; i < 3 * Header.NumberOfPoints; ++i)
    {
      xyz[i] = static_cast<float>(xyz[i]);
    }
  }
}

void CompressedSequence::FramePoints(std::int64_t f, const std::vector<std::int64_t>& points, double* xyz) const
{
  FramePoints(f, Gather(points), xyz);
}

CompressedSequence::GatheredPoints CompressedSequence::Gather(std::vector<std::int64_t> ascending) const
{
  GatheredPoints g;
  if (!Objects && HasFullGeometry())
  {
    g.Geometry = Geometry.Restricted(ascending);
  }
  g.Points = std::move(ascending);
  return g;
}

void CompressedSequence::FramePoints(std::int64_t f, const GatheredPoints& gathered, double* xyz) const
{
  if (!HasFullGeometry())
  {
    throw FormatError("the file holds only the lower SVD layers: no full-resolution frames");
  }
  const std::vector<std::int64_t>& points = gathered.Points;
  if (Objects)
  {
    // Each object present decoded once, its rows scattered to the points.
    std::map<std::int32_t, std::vector<double>> frames;
    for (std::size_t k = 0; k < points.size(); ++k)
    {
      const std::size_t p = static_cast<std::size_t>(points[k]);
      auto it = frames.find(PointObject[p]);
      if (it == frames.end())
      {
        const CodedObject& o = Objects->Objects[static_cast<std::size_t>(PointObject[p])];
        std::vector<double> rows(static_cast<std::size_t>(3 * o.Geometry.Header.NumberOfPoints));
        o.Geometry.FramePoints(o.LocalFrame(FirstFrame + f), rows.data());
        it = frames.emplace(PointObject[p], std::move(rows)).first;
      }
      std::copy_n(&it->second[static_cast<std::size_t>(3 * PointRow[p])], 3, xyz + 3 * k);
    }
    return;
  }
  gathered.Geometry.FramePoints(f, xyz);
  Corrections.Apply(f, points, xyz);
  if (Header.PointType == ScalarType::Float)
  {
    for (std::size_t i = 0; i < 3 * points.size(); ++i)
    {
      xyz[i] = static_cast<float>(xyz[i]);
    }
  }
}

Eigen::MatrixXd CompressedSequence::Trajectories() const
{
  if (!HasFullGeometry())
  {
    throw FormatError("the file holds only the lower SVD layers: no full-resolution frames");
  }
  if (Objects)
  {
    Eigen::MatrixXd b(Header.NumberOfPoints, 3 * NumberOfFrames());
    std::vector<double> xyz(static_cast<std::size_t>(3 * Header.NumberOfPoints));
    for (std::int64_t f = 0; f < NumberOfFrames(); ++f)
    {
      FramePoints(f, xyz.data());
      for (std::int64_t i = 0; i < Header.NumberOfPoints; ++i)
      {
        for (int k = 0; k < 3; ++k)
        {
          b(i, 3 * f + k) = xyz[static_cast<std::size_t>(3 * i + k)];
        }
      }
    }
    return b;
  }
  Eigen::MatrixXd b = Geometry.Trajectories();
  std::vector<double> xyz(static_cast<std::size_t>(3 * Header.NumberOfPoints));
  for (std::int64_t f = 0; f + 1 < static_cast<std::int64_t>(Corrections.FrameOffsets.size()); ++f)
  {
    if (Corrections.FrameOffsets[f + 1] == Corrections.FrameOffsets[f])
    {
      continue;
    }
    for (std::int64_t i = 0; i < Header.NumberOfPoints; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        xyz[3 * i + k] = b(i, 3 * f + k);
      }
    }
    Corrections.Apply(f, xyz.data());
    for (std::int64_t i = 0; i < Header.NumberOfPoints; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        b(i, 3 * f + k) = xyz[3 * i + k];
      }
    }
  }
  if (Header.PointType == ScalarType::Float)
  {
    b = b.cast<float>().cast<double>();
  }
  return b;
}

CompressedSequence CompressedSequence::FromFile(const std::string& path)
{
  return FromBytes(ReadWholeFile(path));
}

} // namespace animgc
