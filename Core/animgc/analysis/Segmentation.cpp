#include "animgc/analysis/Segmentation.h"

#include "animgc/Errors.h"
#include "animgc/parallel/Communicator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>

namespace animgc
{

std::vector<std::int32_t> ConnectedComponents(std::int64_t numberOfPoints, const Topology& cells)
{
  std::vector<std::int64_t> parent(static_cast<std::size_t>(numberOfPoints));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<std::int64_t> size(parent.size(), 1);
  const auto find = [&parent](std::int64_t p)
  {
    while (parent[static_cast<std::size_t>(p)] != p)
    {
      parent[static_cast<std::size_t>(p)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(p)])];
      p = parent[static_cast<std::size_t>(p)];
    }
    return p;
  };
  for (const CellList& list : cells.Lists)
  {
    for (std::int64_t c = 0; c < list.NumberOfCells(); ++c)
    {
      const std::int64_t begin = list.Offsets[c], end = list.Offsets[c + 1];
      for (std::int64_t k = begin + 1; k < end; ++k)
      {
        std::int64_t a = find(list.Connectivity[begin]), b = find(list.Connectivity[k]);
        if (a != b)
        {
          if (size[static_cast<std::size_t>(a)] < size[static_cast<std::size_t>(b)])
          {
            std::swap(a, b);
          }
          parent[static_cast<std::size_t>(b)] = a;
          size[static_cast<std::size_t>(a)] += size[static_cast<std::size_t>(b)];
        }
      }
    }
  }
  std::vector<std::int32_t> labels(parent.size());
  std::vector<std::int32_t> rootLabel(parent.size(), -1);
  std::int32_t next = 0;
  for (std::int64_t p = 0; p < numberOfPoints; ++p)
  {
    std::int32_t& label = rootLabel[static_cast<std::size_t>(find(p))];
    if (label < 0)
    {
      label = next++;
    }
    labels[static_cast<std::size_t>(p)] = label;
  }
  return labels;
}

namespace
{

/// An object as seen across the whole sequence.
struct UniqueObject
{
  Topology Shape;                 // its cells in its own point numbering
  std::int64_t Points = 0;
  std::vector<double> Reference;  // coordinates in its first frame
  std::vector<double> Last;       // coordinates in the last frame it was seen
  double MaxDeviation = 0.0;      // from Reference, over all its frames
  std::int64_t ClaimedInBlock = -1;
};

/// A connected component of the open block.
struct Component
{
  std::vector<std::int64_t> Points; // ascending
  std::int32_t Unique = -1;
  double CentroidSum[3] = { 0.0, 0.0, 0.0 };
};

double Distance2(const double* a, const double* b)
{
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

} // namespace

struct Segmenter::State
{
  SegmentationOptions Options;
  SegmentationResult Result;
  std::vector<UniqueObject> Uniques;
  std::vector<std::vector<std::vector<std::int32_t>>> ObjectParts; // per block, per object: unique ids
  std::int64_t Frames = 0;

  bool Open = false;
  Topology Cells;
  std::int64_t Points = 0;
  std::vector<std::int32_t> Labels;     // component of each point
  std::vector<std::int64_t> LocalIndex; // index of each point within its component
  std::vector<Component> Components;
  std::vector<double> LastFrame;

  void OpenBlock(std::int64_t n, const double* xyz, const Topology& cells);
  void Track(const double* xyz, const std::vector<Topology>& shapes);
  void AddToBlock(const double* xyz);
  void CloseBlock();
};

void Segmenter::State::OpenBlock(std::int64_t n, const double* xyz, const Topology& cells)
{
  cells.Validate(n);
  Open = true;
  Cells = cells;
  Points = n;
  Labels = ConnectedComponents(n, cells);
  const std::int32_t count = Labels.empty() ? 0 : *std::max_element(Labels.begin(), Labels.end()) + 1;
  Components.assign(static_cast<std::size_t>(count), {});
  LocalIndex.resize(static_cast<std::size_t>(n));
  for (std::int64_t p = 0; p < n; ++p)
  {
    auto& members = Components[static_cast<std::size_t>(Labels[static_cast<std::size_t>(p)])].Points;
    LocalIndex[static_cast<std::size_t>(p)] = static_cast<std::int64_t>(members.size());
    members.push_back(p);
  }

  SegmentedBlock block;
  block.FirstFrame = block.LastFrame = Frames;
  block.NumberOfPoints = n;
  block.NumberOfCells = cells.NumberOfCells();
  block.NumberOfComponents = count;
  block.PointObject = Labels;
  // Each component's cells in its own numbering: the shape tracking compares.
  std::vector<Topology> shapes(static_cast<std::size_t>(count));
  for (Topology& shape : shapes)
  {
    shape.Kind = cells.Kind;
    shape.Lists.resize(cells.Lists.size());
  }
  std::int64_t cellIndex = 0;
  for (std::size_t l = 0; l < cells.Lists.size(); ++l)
  {
    const CellList& list = cells.Lists[l];
    for (std::int64_t c = 0; c < list.NumberOfCells(); ++c, ++cellIndex)
    {
      const std::int64_t begin = list.Offsets[c], end = list.Offsets[c + 1];
      if (begin == end)
      {
        block.CellObject.push_back(-1); // a cell without points belongs to no object
        continue;
      }
      const std::int32_t component = Labels[static_cast<std::size_t>(list.Connectivity[begin])];
      block.CellObject.push_back(component);
      Topology& shape = shapes[static_cast<std::size_t>(component)];
      CellList& local = shape.Lists[l];
      for (std::int64_t k = begin; k < end; ++k)
      {
        local.Connectivity.push_back(LocalIndex[static_cast<std::size_t>(list.Connectivity[k])]);
      }
      local.Offsets.push_back(static_cast<std::int64_t>(local.Connectivity.size()));
      if (!cells.CellTypes.empty())
      {
        shape.CellTypes.push_back(cells.CellTypes[static_cast<std::size_t>(cellIndex)]);
      }
    }
  }
  Result.Blocks.push_back(std::move(block));
  Track(xyz, shapes);
}

void Segmenter::State::Track(const double* xyz, const std::vector<Topology>& shapes)
{
  // Candidate pairs (component, earlier object of the same shape), nearest
  // first by the RMS distance between the component's first frame and the
  // object's last one; each side is matched at most once.
  const std::int64_t blockIndex = static_cast<std::int64_t>(Result.Blocks.size()) - 1;
  std::vector<std::tuple<double, std::int32_t, std::int32_t>> pairs;
  for (std::size_t c = 0; c < Components.size(); ++c)
  {
    const Component& component = Components[c];
    for (std::size_t u = 0; u < Uniques.size(); ++u)
    {
      const UniqueObject& unique = Uniques[u];
      if (unique.Points != static_cast<std::int64_t>(component.Points.size()) || !(unique.Shape == shapes[c]))
      {
        continue;
      }
      double sum = 0.0;
      for (std::size_t k = 0; k < component.Points.size(); ++k)
      {
        sum += Distance2(xyz + 3 * component.Points[k], &unique.Last[3 * k]);
      }
      pairs.emplace_back(std::sqrt(sum / static_cast<double>(component.Points.size())), static_cast<std::int32_t>(c),
        static_cast<std::int32_t>(u));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  for (const auto& [distance, c, u] : pairs)
  {
    Component& component = Components[static_cast<std::size_t>(c)];
    UniqueObject& unique = Uniques[static_cast<std::size_t>(u)];
    if (component.Unique < 0 && unique.ClaimedInBlock != blockIndex)
    {
      component.Unique = u;
      unique.ClaimedInBlock = blockIndex;
    }
  }
  for (std::size_t c = 0; c < Components.size(); ++c)
  {
    Component& component = Components[c];
    if (component.Unique >= 0)
    {
      continue;
    }
    UniqueObject unique;
    unique.Shape = shapes[c];
    unique.Points = static_cast<std::int64_t>(component.Points.size());
    for (std::int64_t p : component.Points)
    {
      unique.Reference.insert(unique.Reference.end(), xyz + 3 * p, xyz + 3 * p + 3);
    }
    unique.Last = unique.Reference;
    unique.ClaimedInBlock = blockIndex;
    component.Unique = static_cast<std::int32_t>(Uniques.size());
    Uniques.push_back(std::move(unique));
  }
}

void Segmenter::State::AddToBlock(const double* xyz)
{
  for (std::int64_t p = 0; p < Points; ++p)
  {
    Component& component = Components[static_cast<std::size_t>(Labels[static_cast<std::size_t>(p)])];
    UniqueObject& unique = Uniques[static_cast<std::size_t>(component.Unique)];
    const double* reference = &unique.Reference[3 * static_cast<std::size_t>(LocalIndex[static_cast<std::size_t>(p)])];
    unique.MaxDeviation = std::max(unique.MaxDeviation, std::sqrt(Distance2(xyz + 3 * p, reference)));
    const double weight = 1.0 / static_cast<double>(component.Points.size());
    for (int k = 0; k < 3; ++k)
    {
      component.CentroidSum[k] += weight * xyz[3 * p + k];
    }
  }
  LastFrame.assign(xyz, xyz + 3 * Points);
  Result.Blocks.back().LastFrame = Frames;
  Result.FrameBlock.push_back(static_cast<std::int32_t>(Result.Blocks.size() - 1));
}

void Segmenter::State::CloseBlock()
{
  if (!Open)
  {
    return;
  }
  Open = false;
  SegmentedBlock& block = Result.Blocks.back();
  for (Component& component : Components)
  {
    UniqueObject& unique = Uniques[static_cast<std::size_t>(component.Unique)];
    for (std::size_t k = 0; k < component.Points.size(); ++k)
    {
      std::copy_n(&LastFrame[3 * static_cast<std::size_t>(component.Points[k])], 3, &unique.Last[3 * k]);
    }
  }
  // Small components join the nearest component that is not small.
  const std::size_t count = Components.size();
  std::vector<std::int32_t> target(count);
  std::iota(target.begin(), target.end(), 0);
  const auto small = [this](const Component& c)
  { return static_cast<std::int64_t>(c.Points.size()) < Options.MinimumObjectPoints; };
  for (std::size_t c = 0; c < count; ++c)
  {
    if (!small(Components[c]))
    {
      continue;
    }
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t o = 0; o < count; ++o)
    {
      if (!small(Components[o]))
      {
        const double d = Distance2(Components[c].CentroidSum, Components[o].CentroidSum);
        if (d < best)
        {
          best = d;
          target[c] = static_cast<std::int32_t>(o);
        }
      }
    }
  }
  // Objects numbered by their smallest point index; components already are,
  // so an object's number follows its first component's.
  std::vector<std::int32_t> objectOfTarget(count, -1), objectOfComponent(count);
  std::vector<std::vector<std::int32_t>> parts;
  for (std::size_t c = 0; c < count; ++c)
  {
    std::int32_t& object = objectOfTarget[static_cast<std::size_t>(target[c])];
    if (object < 0)
    {
      object = static_cast<std::int32_t>(parts.size());
      parts.emplace_back();
      block.UniqueObject.push_back(Components[static_cast<std::size_t>(target[c])].Unique);
    }
    objectOfComponent[c] = object;
    parts[static_cast<std::size_t>(object)].push_back(Components[c].Unique);
  }
  for (std::int32_t& o : block.PointObject)
  {
    o = objectOfComponent[static_cast<std::size_t>(o)];
  }
  for (std::int32_t& o : block.CellObject)
  {
    if (o >= 0)
    {
      o = objectOfComponent[static_cast<std::size_t>(o)];
    }
  }
  ObjectParts.push_back(std::move(parts));
}

Segmenter::Segmenter(SegmentationOptions options)
  : Impl(std::make_unique<State>())
{
  if (!(options.StaticTolerance >= 0.0) || options.MinimumObjectPoints < 0)
  {
    throw InputError("StaticTolerance and MinimumObjectPoints must not be negative");
  }
  Impl->Options = options;
}

Segmenter::~Segmenter() = default;
Segmenter::Segmenter(Segmenter&&) noexcept = default;
Segmenter& Segmenter::operator=(Segmenter&&) noexcept = default;

void Segmenter::AddFrame(std::int64_t numberOfPoints, const double* xyz, const Topology& cells)
{
  State& s = *Impl;
  if (numberOfPoints < 0 || (numberOfPoints > 0 && xyz == nullptr))
  {
    throw InputError("frame " + std::to_string(s.Frames) + " has no coordinates");
  }
  for (std::int64_t i = 0; i < 3 * numberOfPoints; ++i)
  {
    if (!std::isfinite(xyz[i]))
    {
      throw InputError("frame " + std::to_string(s.Frames) + " has a non-finite coordinate at point " +
        std::to_string(i / 3));
    }
  }
  if (!s.Open || !ContinuesBlock(s.Points, s.Cells, numberOfPoints, cells))
  {
    s.CloseBlock();
    s.OpenBlock(numberOfPoints, xyz, cells);
  }
  s.AddToBlock(xyz);
  ++s.Frames;
}

SegmentationResult Segmenter::Finish()
{
  State& s = *Impl;
  s.CloseBlock();
  for (std::size_t b = 0; b < s.Result.Blocks.size(); ++b)
  {
    SegmentedBlock& block = s.Result.Blocks[b];
    for (const std::vector<std::int32_t>& parts : s.ObjectParts[b])
    {
      block.Static.push_back(std::all_of(parts.begin(), parts.end(), [&s](std::int32_t u)
        { return s.Uniques[static_cast<std::size_t>(u)].MaxDeviation <= s.Options.StaticTolerance; }));
    }
  }
  s.Result.NumberOfUniqueObjects = static_cast<std::int32_t>(s.Uniques.size());
  return std::move(s.Result);
}

std::vector<int> ObjectLabels(const Sequence& sequence, std::int64_t minimumObjectPoints)
{
  SegmentationOptions options;
  options.MinimumObjectPoints = minimumObjectPoints;
  Segmenter segmenter(options);
  std::vector<double> xyz(static_cast<std::size_t>(3 * sequence.NumberOfPoints));
  for (std::int64_t f = 0; f < sequence.NumberOfFrames(); ++f)
  {
    for (std::int64_t i = 0; i < sequence.NumberOfPoints; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        xyz[static_cast<std::size_t>(3 * i + k)] = sequence.Trajectories(i, 3 * f + k);
      }
    }
    segmenter.AddFrame(sequence.NumberOfPoints, xyz.data(), sequence.Cells);
  }
  const SegmentationResult r = segmenter.Finish();
  return std::vector<int>(r.Blocks.front().PointObject.begin(), r.Blocks.front().PointObject.end());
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
  else if (!ContinuesBlock(Points, Cells, numberOfPoints, cells))
  {
    throw InputError("the piece's points or cells change at time step " + std::to_string(Frames) +
      " (a parallel run segments isomorphic sequences only)");
  }
  for (std::int64_t p = 0; p < numberOfPoints; ++p)
  {
    const double* a = xyz + 3 * p;
    const double* b = &First[static_cast<std::size_t>(3 * p)];
    const double d = std::sqrt(Distance2(a, b));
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

} // namespace animgc
