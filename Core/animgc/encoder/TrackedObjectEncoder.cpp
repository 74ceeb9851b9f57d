#include "animgc/encoder/TrackedObjectEncoder.h"

#include "animgc/Errors.h"
#include "animgc/analysis/Segmentation.h"
#include "animgc/format/Container.h"
#include "animgc/file/FileReader.h"
#include "animgc/file/FileWriter.h"

#include <algorithm>
#include <limits>
#include <map>

namespace animgc
{
namespace
{

/// Coordinates of frame f of a block as 3 * N_v doubles.
std::vector<double> Frame(const Sequence& block, std::int64_t f)
{
  std::vector<double> xyz(static_cast<std::size_t>(3 * block.NumberOfPoints));
  for (std::int64_t i = 0; i < block.NumberOfPoints; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      xyz[static_cast<std::size_t>(3 * i + k)] = block.Trajectories(i, 3 * f + k);
    }
  }
  return xyz;
}

struct Unique
{
  std::int64_t Points = 0;
  std::vector<std::size_t> Blocks; // where it is present, ascending
  std::vector<std::int32_t> Component; // its component in each of those blocks
  bool Static = false;
  double Centroid[3] = { 0.0, 0.0, 0.0 }; // in its first frame
};

/// OMAP modes (part of the file format).
constexpr std::uint8_t ComponentPlacement = 0; // per component: object and first row
constexpr std::uint8_t IdentityPlacement = 1;  // point p at row p of object 0 (G-PCA)

/// Blocks without geometry, each with its OMAP after TOPO, then OBJS.
Bytes AssembleFile(const std::vector<Sequence>& blocks, const EncoderOptions& options, const std::vector<Bytes>& maps,
  const Bytes& objects)
{
  EncoderOptions blockOptions = options;
  blockOptions.OmitGeometry = true;
  std::vector<Bytes> files;
  for (const Sequence& block : blocks)
  {
    files.push_back(SequenceEncoder(block, blockOptions).Encode(options.Rate).File);
  }
  return JoinObjectBlockFiles(files, maps, objects);
}

/// The file's errors measured on its decoded blocks, its rate and geometry bytes.
void Measure(RateOutcome& total, const std::vector<Sequence>& blocks, const RateTarget& target)
{
  const CompressedFile decoded = CompressedFile::FromBytes(total.File.File);
  std::vector<ErrorSummary> errors;
  for (std::size_t b = 0; b < blocks.size(); ++b)
  {
    Eigen::MatrixXd widened;
    errors.push_back(SummarizeErrors(blocks[b].Trajectories.AsDouble(widened), decoded.Blocks[b].Trajectories()));
  }
  total.Errors = CombineErrors(errors);
  total.File.GeometryBytes = decoded.GeometryBytes;
  total.VertexFrames = VertexFrames(blocks);
  if (target.KGError > 0.0 && total.Errors.KGError > target.KGError)
  {
    total.Met = false;
    total.Note += (total.Note.empty() ? "" : "; ") + std::string("the file's KG error is above the target");
  }
}

/// Appends one coded object's entry to OBJS and its figures to total.
void AddObject(ByteWriter& objects, RateOutcome& total, double& largest, const RateOutcome& r, bool isStatic,
  const std::vector<std::size_t>& present, double share, std::size_t index)
{
  objects.U8(isStatic ? 1 : 0);
  objects.U64(present.size());
  for (std::size_t b : present)
  {
    objects.U32(static_cast<std::uint32_t>(b));
  }
  objects.Blob(r.File.File);
  AddPartOutcome(total, r, "object " + std::to_string(index));
  if (share > largest)
  {
    largest = share;
    total.EnergyThreshold = r.EnergyThreshold;
    total.QuantizationBits = r.QuantizationBits;
  }
}

} // namespace

namespace
{
/// The objects of the blocks and their identities across them (the blocks
/// were cut by the same rule as the segmentation's, so they are its blocks).
struct TrackedObjects
{
  SegmentationResult Segmentation;
  std::vector<Unique> Uniques;
  std::vector<std::vector<std::vector<std::int64_t>>> ComponentPoints; // per block and component
};

TrackedObjects TrackObjects(const std::vector<Sequence>& blocks, const EncoderOptions& options)
{
  SegmentationOptions segmentationOptions;
  segmentationOptions.StaticTolerance = options.StaticTolerance;
  Segmenter segmenter(segmentationOptions);
  for (const Sequence& block : blocks)
  {
    for (std::int64_t f = 0; f < block.NumberOfFrames(); ++f)
    {
      segmenter.AddFrame(block.NumberOfPoints, Frame(block, f).data(), block.Cells);
    }
  }
  TrackedObjects tracked;
  tracked.Segmentation = segmenter.Finish();
  const SegmentationResult& segmentation = tracked.Segmentation;
  if (segmentation.Blocks.size() != blocks.size())
  {
    throw InputError("the blocks given to M-OPCA are not the sequence's isomorphic blocks");
  }
  std::vector<Unique>& uniques = tracked.Uniques;
  uniques.resize(static_cast<std::size_t>(segmentation.NumberOfUniqueObjects));
  auto& componentPoints = tracked.ComponentPoints;
  componentPoints.resize(blocks.size());
  for (std::size_t b = 0; b < blocks.size(); ++b)
  {
    const SegmentedBlock& s = segmentation.Blocks[b];
    componentPoints[b].resize(static_cast<std::size_t>(s.NumberOfObjects()));
    for (std::int64_t p = 0; p < s.NumberOfPoints; ++p)
    {
      componentPoints[b][static_cast<std::size_t>(s.PointObject[static_cast<std::size_t>(p)])].push_back(p);
    }
    for (std::int32_t c = 0; c < s.NumberOfObjects(); ++c)
    {
      Unique& u = uniques[static_cast<std::size_t>(s.UniqueObject[static_cast<std::size_t>(c)])];
      const std::vector<std::int64_t>& points = componentPoints[b][static_cast<std::size_t>(c)];
      if (u.Blocks.empty())
      {
        for (std::int64_t p : points)
        {
          for (int k = 0; k < 3; ++k)
          {
            u.Centroid[k] += blocks[b].Trajectories(p, k) / static_cast<double>(points.size());
          }
        }
      }
      u.Points = static_cast<std::int64_t>(points.size());
      u.Blocks.push_back(b);
      u.Component.push_back(c);
      u.Static = s.Static[static_cast<std::size_t>(c)];
    }
  }

  return tracked;
}

/// The coded objects: the unique objects; a small one joins the nearest
/// large one present in the same blocks (then their rows share one PCA),
/// and small ones without such a partner are coded together. codedOf:
/// each unique object's coded object; returns each coded object's parts.
std::vector<std::vector<std::int32_t>> CodedObjects(
  const std::vector<Unique>& uniques, std::int64_t minimumObjectPoints, std::vector<std::int32_t>& codedOf)
{
  codedOf.assign(uniques.size(), -1);
  std::vector<std::vector<std::int32_t>> parts;
  const auto small = [&](const Unique& u) { return u.Points < minimumObjectPoints; };
  for (std::size_t u = 0; u < uniques.size(); ++u)
  {
    if (!small(uniques[u]))
    {
      codedOf[u] = static_cast<std::int32_t>(parts.size());
      parts.push_back({ static_cast<std::int32_t>(u) });
    }
  }
  std::map<std::pair<std::vector<std::size_t>, bool>, std::int32_t> smallGroups;
  for (std::size_t u = 0; u < uniques.size(); ++u)
  {
    if (codedOf[u] >= 0)
    {
      continue;
    }
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t v = 0; v < uniques.size(); ++v)
    {
      if (!small(uniques[v]) && uniques[v].Blocks == uniques[u].Blocks && uniques[v].Static == uniques[u].Static)
      {
        double d = 0.0;
        for (int k = 0; k < 3; ++k)
        {
          d += (uniques[v].Centroid[k] - uniques[u].Centroid[k]) * (uniques[v].Centroid[k] - uniques[u].Centroid[k]);
        }
        if (d < best)
        {
          best = d;
          codedOf[u] = codedOf[v];
        }
      }
    }
    if (codedOf[u] < 0)
    {
      const auto key = std::make_pair(uniques[u].Blocks, uniques[u].Static);
      auto it = smallGroups.find(key);
      if (it == smallGroups.end())
      {
        it = smallGroups.emplace(key, static_cast<std::int32_t>(parts.size())).first;
        parts.emplace_back();
      }
      codedOf[u] = it->second;
    }
    parts[static_cast<std::size_t>(codedOf[u])].push_back(static_cast<std::int32_t>(u));
  }

  return parts;
}

/// A coded object as a sequence of its own: its parts' points in order,
/// over the frames of its blocks (static: the first frame only); firstRow
/// receives each part's first row.
Sequence ObjectSequence(const std::vector<std::int32_t>& members, const TrackedObjects& tracked,
  const std::vector<Sequence>& blocks, std::vector<std::int64_t>& firstRow)
{
  const Unique& lead = tracked.Uniques[static_cast<std::size_t>(members.front())];
  Sequence object;
  object.PointType = blocks.front().PointType;
  object.Cells.Kind = DatasetKind::PolyData;
  object.Cells.Lists.resize(4);
  for (std::int32_t u : members)
  {
    firstRow[static_cast<std::size_t>(u)] = object.NumberOfPoints;
    object.NumberOfPoints += tracked.Uniques[static_cast<std::size_t>(u)].Points;
  }
  std::int64_t frames = 0;
  for (std::size_t b : lead.Blocks)
  {
    frames += blocks[b].NumberOfFrames();
  }
  if (lead.Static)
  {
    frames = 1;
  }
  Eigen::MatrixXd trajectories(object.NumberOfPoints, 3 * frames);
  std::int64_t column = 0;
  for (std::size_t k = 0; k < lead.Blocks.size() && column < frames; ++k)
  {
    const Sequence& block = blocks[lead.Blocks[k]];
    for (std::int64_t f = 0; f < block.NumberOfFrames() && column < frames; ++f, ++column)
    {
      object.Times.push_back(block.Times[static_cast<std::size_t>(f)]);
      for (std::int32_t u : members)
      {
        const Unique& part = tracked.Uniques[static_cast<std::size_t>(u)];
        const std::int32_t c = part.Component[k];
        const std::vector<std::int64_t>& points = tracked.ComponentPoints[lead.Blocks[k]][static_cast<std::size_t>(c)];
        block.Trajectories.Visit(
          [&](const auto& b)
          {
            for (std::size_t r = 0; r < points.size(); ++r)
            {
              trajectories.block(firstRow[static_cast<std::size_t>(u)] + static_cast<std::int64_t>(r), 3 * column, 1, 3) =
                b.block(points[r], 3 * f, 1, 3).template cast<double>();
            }
          });
      }
    }
  }
  object.Trajectories = std::move(trajectories);
  return object;
}

/// Each block's OMAP: where its components are among the coded objects' rows.
std::vector<Bytes> ObjectMaps(const SegmentationResult& segmentation, const std::vector<std::int32_t>& codedOf,
  const std::vector<std::int64_t>& firstRow)
{
  std::vector<Bytes> maps;
  for (std::size_t b = 0; b < segmentation.Blocks.size(); ++b)
  {
    const SegmentedBlock& s = segmentation.Blocks[b];
    ByteWriter map;
    map.U8(ComponentPlacement);
    map.U64(static_cast<std::uint64_t>(s.NumberOfObjects()));
    for (std::int32_t c = 0; c < s.NumberOfObjects(); ++c)
    {
      const std::int32_t u = s.UniqueObject[static_cast<std::size_t>(c)];
      map.U32(static_cast<std::uint32_t>(codedOf[static_cast<std::size_t>(u)]));
      map.U64(static_cast<std::uint64_t>(firstRow[static_cast<std::size_t>(u)]));
    }
    maps.push_back(std::move(map.Data));
  }
  return maps;
}

} // namespace

RateOutcome EncodeMergedObjects(const std::vector<Sequence>& blocks, const EncoderOptions& options,
  const RateTarget& target, const ProgressCallback& progress)
{
  const TrackedObjects tracked = TrackObjects(blocks, options);
  const std::vector<Unique>& uniques = tracked.Uniques;
  std::vector<std::int32_t> codedOf;
  const std::vector<std::vector<std::int32_t>> parts = CodedObjects(uniques, options.MinimumObjectPoints, codedOf);

  // Each coded object as a sequence of its own: its parts' points in order,
  // over the frames of its blocks (static: the first frame only).
  EncoderOptions objectOptions = options;
  objectOptions.Codec = Method::PCA;
  objectOptions.OmitGeometry = false;
  std::vector<std::int64_t> firstRow(uniques.size(), 0);
  ByteWriter objects;
  objects.U64(parts.size());
  RateOutcome total;
  double largest = -1.0;
  for (std::size_t o = 0; o < parts.size(); ++o)
  {
    const Unique& lead = uniques[static_cast<std::size_t>(parts[o].front())];
    const Sequence object = ObjectSequence(parts[o], tracked, blocks, firstRow);
    const std::int64_t frames = object.NumberOfFrames();
    const RateOutcome r = EncodeToTarget(object, objectOptions, target, [&](double p)
      { if (progress) progress(0.9 * (static_cast<double>(o) + p) / static_cast<double>(parts.size())); });
    AddObject(objects, total, largest, r, lead.Static, lead.Blocks,
      static_cast<double>(object.NumberOfPoints) * static_cast<double>(frames), o);
  }

  const std::vector<Bytes> maps = ObjectMaps(tracked.Segmentation, codedOf, firstRow);
  total.File.File = AssembleFile(blocks, options, maps, objects.Data);
  Measure(total, blocks, target);
  if (progress)
  {
    progress(1.0);
  }
  return total;
}

RateOutcome EncodePaddedGlobal(const std::vector<Sequence>& blocks, const EncoderOptions& options,
  const RateTarget& target, const ProgressCallback& progress)
{
  // One PCA over every frame, each frame's points padded with zero rows to
  // the largest block's count (thesis section 4.6, G-PCA).
  Sequence padded;
  padded.PointType = blocks.front().PointType;
  padded.Cells.Kind = DatasetKind::PolyData;
  padded.Cells.Lists.resize(4);
  std::int64_t frames = 0;
  std::vector<std::size_t> all;
  for (std::size_t b = 0; b < blocks.size(); ++b)
  {
    padded.NumberOfPoints = std::max(padded.NumberOfPoints, blocks[b].NumberOfPoints);
    frames += blocks[b].NumberOfFrames();
    padded.Times.insert(padded.Times.end(), blocks[b].Times.begin(), blocks[b].Times.end());
    all.push_back(b);
  }
  Eigen::MatrixXd trajectories = Eigen::MatrixXd::Zero(padded.NumberOfPoints, 3 * frames);
  std::int64_t column = 0;
  for (const Sequence& block : blocks)
  {
    block.Trajectories.Visit([&](const auto& b)
      { trajectories.block(0, column, block.NumberOfPoints, b.cols()) = b.template cast<double>(); });
    column += block.Trajectories.cols();
  }
  padded.Trajectories = std::move(trajectories);
  EncoderOptions objectOptions = options;
  objectOptions.Codec = Method::PCA;
  objectOptions.OmitGeometry = false;
  const RateOutcome r = EncodeToTarget(padded, objectOptions, target, [&](double p) { if (progress) progress(0.9 * p); });
  RateOutcome total;
  double largest = -1.0;
  ByteWriter objects;
  objects.U64(1);
  AddObject(objects, total, largest, r, false, all, 1.0, 0);
  std::vector<Bytes> maps;
  for (std::size_t b = 0; b < blocks.size(); ++b)
  {
    maps.push_back({ IdentityPlacement });
  }
  total.File.File = AssembleFile(blocks, options, maps, objects.Data);
  Measure(total, blocks, target);
  if (progress)
  {
    progress(1.0);
  }
  return total;
}

} // namespace animgc
