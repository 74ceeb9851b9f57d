#include "animgc/Sequence.h"

#include "animgc/DataTree.h"

#include "animgc/Errors.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace animgc
{

int ScalarSize(ScalarType type)
{
  switch (type)
  {
    case ScalarType::Char:
    case ScalarType::SignedChar:
    case ScalarType::UnsignedChar:
      return 1;
    case ScalarType::Short:
    case ScalarType::UnsignedShort:
      return 2;
    case ScalarType::Int:
    case ScalarType::UnsignedInt:
    case ScalarType::Float:
      return 4;
    case ScalarType::Long:
    case ScalarType::UnsignedLong:
    case ScalarType::LongLong:
    case ScalarType::UnsignedLongLong:
    case ScalarType::Double:
    case ScalarType::IdType:
      return 8;
    case ScalarType::String:
      return 0;
  }
  return 0;
}

namespace
{
template <typename T>
double Read(const Bytes& values, std::size_t k)
{
  T v;
  std::memcpy(&v, values.data() + k * sizeof(T), sizeof(T));
  return static_cast<double>(v);
}
}

double NumericValue(ScalarType type, const Bytes& values, std::size_t k)
{
  switch (type)
  {
    case ScalarType::Char:
    case ScalarType::SignedChar:
      return Read<std::int8_t>(values, k);
    case ScalarType::UnsignedChar:
      return Read<std::uint8_t>(values, k);
    case ScalarType::Short:
      return Read<std::int16_t>(values, k);
    case ScalarType::UnsignedShort:
      return Read<std::uint16_t>(values, k);
    case ScalarType::Int:
      return Read<std::int32_t>(values, k);
    case ScalarType::UnsignedInt:
      return Read<std::uint32_t>(values, k);
    case ScalarType::Float:
      return Read<float>(values, k);
    case ScalarType::Long:
    case ScalarType::LongLong:
    case ScalarType::IdType:
      return Read<std::int64_t>(values, k);
    case ScalarType::UnsignedLong:
    case ScalarType::UnsignedLongLong:
      return Read<std::uint64_t>(values, k);
    case ScalarType::Double:
      return Read<double>(values, k);
    case ScalarType::String:
      break;
  }
  return 0.0;
}

void SetFloatingValue(ScalarType type, Bytes& values, std::size_t k, double value)
{
  if (type == ScalarType::Float)
  {
    const float v = static_cast<float>(value);
    std::memcpy(values.data() + 4 * k, &v, 4);
  }
  else
  {
    std::memcpy(values.data() + 8 * k, &value, 8);
  }
}

namespace
{
/// Block j of source (blockBytes each) to block destination[j] of target.
void ScatterBlocks(const void* source, void* target, std::size_t blockBytes, const std::vector<std::int64_t>& destination)
{
  const auto* from = static_cast<const std::uint8_t*>(source);
  auto* to = static_cast<std::uint8_t*>(target);
  for (std::size_t j = 0; j < destination.size(); ++j)
  {
    std::memcpy(to + static_cast<std::size_t>(destination[j]) * blockBytes, from + j * blockBytes, blockBytes);
  }
}
}

ArrayValues ScatterTuples(int components, ScalarType type, const ArrayValues& values,
  const std::vector<std::int64_t>& destination)
{
  ArrayValues out;
  out.Tuples = values.Tuples;
  out.Values.resize(values.Values.size());
  ScatterBlocks(values.Values.data(), out.Values.data(), static_cast<std::size_t>(components * ScalarSize(type)),
    destination);
  return out;
}

std::vector<double> ScatterPoints(const std::vector<double>& xyz, const std::vector<std::int64_t>& destination)
{
  std::vector<double> out(xyz.size());
  ScatterBlocks(xyz.data(), out.data(), 3 * sizeof(double), destination);
  return out;
}

ArrayValues SelectTuples(const ArrayInfo& info, const ArrayValues& values, const std::vector<std::int64_t>& tuples)
{
  ArrayValues out;
  out.Tuples = static_cast<std::int64_t>(tuples.size());
  const std::size_t components = static_cast<std::size_t>(info.Components);
  if (info.Type == ScalarType::String)
  {
    for (std::int64_t t : tuples)
    {
      const auto first = values.Strings.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(t) * components);
      out.Strings.insert(out.Strings.end(), first, first + static_cast<std::ptrdiff_t>(components));
    }
    return out;
  }
  const std::size_t tupleBytes = components * static_cast<std::size_t>(ScalarSize(info.Type));
  out.Values.reserve(tuples.size() * tupleBytes);
  for (std::int64_t t : tuples)
  {
    const auto first = values.Values.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(t) * tupleBytes);
    out.Values.insert(out.Values.end(), first, first + static_cast<std::ptrdiff_t>(tupleBytes));
  }
  return out;
}

bool IsKnownScalarType(std::uint8_t code)
{
  return code >= static_cast<std::uint8_t>(ScalarType::Char) &&
    code <= static_cast<std::uint8_t>(ScalarType::String);
}

bool AnyCellJoinsPoints(const Topology& cells)
{
  for (const CellList& list : cells.Lists)
  {
    for (std::size_t c = 1; c < list.Offsets.size(); ++c)
    {
      if (list.Offsets[c] - list.Offsets[c - 1] >= 2)
      {
        return true;
      }
    }
  }
  return false;
}

std::int64_t Topology::NumberOfCells() const
{
  std::int64_t n = 0;
  for (const auto& list : Lists)
  {
    n += list.NumberOfCells();
  }
  return n;
}

void Topology::Validate(std::int64_t numberOfPoints) const
{
  for (const auto& list : Lists)
  {
    if (list.Offsets.empty() || list.Offsets.front() != 0 ||
      list.Offsets.back() != static_cast<std::int64_t>(list.Connectivity.size()))
    {
      throw InputError("cell offsets do not match the connectivity");
    }
    for (std::size_t i = 1; i < list.Offsets.size(); ++i)
    {
      if (list.Offsets[i] < list.Offsets[i - 1])
      {
        throw InputError("cell offsets decrease at cell " + std::to_string(i - 1));
      }
    }
    for (std::int64_t id : list.Connectivity)
    {
      if (id < 0 || id >= numberOfPoints)
      {
        throw InputError("cell refers to point " + std::to_string(id) + " of " + std::to_string(numberOfPoints));
      }
    }
  }
  if (Kind == DatasetKind::UnstructuredGrid && Lists.size() == 1 &&
    static_cast<std::int64_t>(CellTypes.size()) != Lists[0].NumberOfCells())
  {
    throw InputError("cell types do not match the number of cells");
  }
}

Eigen::MatrixXd FrameMatrix(const Eigen::MatrixXd& trajectories)
{
  const Eigen::Index nv = trajectories.rows();
  const Eigen::Index nf = trajectories.cols() / 3;
  Eigen::MatrixXd frames(3 * nv, nf);
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      frames.block(k * nv, f, nv, 1) = trajectories.col(3 * f + k);
    }
  }
  return frames;
}

Eigen::MatrixXd TrajectoriesOfFrames(const Eigen::MatrixXd& frames)
{
  const Eigen::Index nv = frames.rows() / 3;
  const Eigen::Index nf = frames.cols();
  Eigen::MatrixXd trajectories(nv, 3 * nf);
  for (Eigen::Index f = 0; f < nf; ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      trajectories.col(3 * f + k) = frames.block(k * nv, f, nv, 1);
    }
  }
  return trajectories;
}

SequenceBuilder::SequenceBuilder(std::int64_t numberOfFrames, bool allowNoPoints, bool singleWhenFloat)
  : Expected(numberOfFrames)
  , AllowNoPoints(allowNoPoints)
  , SingleWhenFloat(singleWhenFloat)
{
  if (numberOfFrames < 1)
  {
    throw InputError("the sequence has no time step");
  }
  Result.Times.reserve(numberOfFrames);
}

void SequenceBuilder::AddFrame(double time, const double* points, std::int64_t numberOfPoints,
  ScalarType pointType, Topology&& topology, std::vector<std::pair<ArrayInfo, ArrayValues>>&& arrays)
{
  Add(time, points, numberOfPoints, pointType, &topology, std::move(arrays));
}

void SequenceBuilder::AddFrameOnSameCells(double time, const double* points, std::int64_t numberOfPoints,
  ScalarType pointType, std::vector<std::pair<ArrayInfo, ArrayValues>>&& arrays)
{
  if (Added == 0)
  {
    throw std::logic_error("AddFrameOnSameCells before the first frame");
  }
  Add(time, points, numberOfPoints, pointType, nullptr, std::move(arrays));
}

void SequenceBuilder::Add(double time, const double* points, std::int64_t numberOfPoints, ScalarType pointType,
  Topology* topology, std::vector<std::pair<ArrayInfo, ArrayValues>>&& arrays)
{
  const std::int64_t f = Added;
  const std::string step = "time step " + std::to_string(f) + " (t = " + std::to_string(time) + ")";
  if (f >= Expected)
  {
    throw InputError("more frames than announced at " + step);
  }
  if (!std::isfinite(time))
  {
    throw InputError("non-finite time value at " + step);
  }
  if (f > 0 && !(time > Result.Times.back()))
  {
    throw InputError("time values must increase: " + step + " follows t = " + std::to_string(Result.Times.back()));
  }
  if (f == 0)
  {
    if (numberOfPoints < (AllowNoPoints ? 0 : 1))
    {
      throw InputError("the first time step has no points");
    }
    topology->Validate(numberOfPoints);
    Result.NumberOfPoints = numberOfPoints;
    Result.PointType = pointType;
    Result.Cells = std::move(*topology);
    Result.Trajectories.Resize(numberOfPoints, 3 * Expected, SingleWhenFloat && pointType == ScalarType::Float);
  }
  else
  {
    if (numberOfPoints != Result.NumberOfPoints)
    {
      throw InputError("the number of points changes at " + step + ": " + std::to_string(Result.NumberOfPoints) +
        " before, " + std::to_string(numberOfPoints) + " now");
    }
    if (topology && !(*topology == Result.Cells))
    {
      throw InputError("the connectivity changes at " + step);
    }
  }
  Result.Trajectories.Visit(
    [&](auto& b)
    {
      using Scalar = typename std::decay_t<decltype(b)>::Scalar;
      for (std::int64_t i = 0; i < numberOfPoints; ++i)
      {
        for (int k = 0; k < 3; ++k)
        {
          const double v = points[3 * i + k];
          if (!std::isfinite(v))
          {
            throw InputError("non-finite coordinate at " + step + ", point " + std::to_string(i));
          }
          if (std::is_same_v<Scalar, float> && std::abs(v) > std::numeric_limits<float>::max())
          {
            throw InputError("a coordinate outside float's range at " + step + ", point " + std::to_string(i));
          }
          b(i, 3 * f + k) = static_cast<Scalar>(v);
        }
      }
    });

  // Arrays: the set present in the first frame is the set of the sequence.
  if (f == 0)
  {
    for (auto& entry : arrays)
    {
      ArrayTrack track;
      track.Info = std::move(entry.first);
      track.Frames.push_back(std::move(entry.second));
      Result.Arrays.push_back(std::move(track));
    }
  }
  else
  {
    if (arrays.size() != Result.Arrays.size())
    {
      throw InputError("the set of data arrays changes at " + step);
    }
    for (std::size_t a = 0; a < arrays.size(); ++a)
    {
      ArrayTrack& track = Result.Arrays[a];
      if (!arrays[a].first.SameLayout(track.Info))
      {
        throw InputError("array '" + track.Info.Name + "' changes name, type or components at " + step);
      }
      ArrayValues& values = arrays[a].second;
      if (track.Constant && values == track.Frames.front())
      {
        continue;
      }
      if (track.Constant)
      {
        // First change: materialize the earlier, identical frames.
        track.Constant = false;
        const ArrayValues first = track.Frames.front();
        track.Frames.assign(f, first);
      }
      track.Frames.push_back(std::move(values));
    }
  }
  Result.Times.push_back(time);
  ++Added;
}

namespace
{
/// The same dataset tree (both null for a plain mesh).
bool SameStructure(const TreeNode* a, const TreeNode* b)
{
  return a == b || (a && b && *a == *b);
}
}

bool SequenceBuilder::ContinuesStructure(const TreeNode* structure) const
{
  return Added == 0 || SameStructure(Result.Structure.get(), structure);
}

Sequence SequenceBuilder::FinishEarly()
{
  Result.Trajectories.KeepColumns(3 * Added);
  Expected = Added;
  return Finish();
}

namespace
{
template <typename T>
void Digest(std::uint64_t& h, const std::vector<T>& values)
{
  const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
  const std::size_t n = values.size() * sizeof(T);
  for (std::size_t i = 0; i < n; ++i)
  {
    h = (h ^ bytes[i]) * 1099511628211ull;
  }
  h = (h ^ n) * 1099511628211ull; // the length: lists of other sizes differ
}
}

std::uint64_t CellsDigest(const Topology& cells)
{
  std::uint64_t h = 1469598103934665603ull ^ static_cast<std::uint64_t>(cells.Kind);
  for (const CellList& list : cells.Lists)
  {
    Digest(h, list.Offsets);
    Digest(h, list.Connectivity);
  }
  Digest(h, cells.CellTypes);
  Digest(h, cells.Faces);
  Digest(h, cells.FaceLocations);
  return h;
}

std::uint64_t FrameBytes(std::int64_t numberOfPoints, ScalarType pointType,
  const std::vector<std::pair<ArrayInfo, ArrayValues>>& arrays)
{
  std::uint64_t bytes = static_cast<std::uint64_t>(numberOfPoints) * 3 * static_cast<std::uint64_t>(ScalarSize(pointType));
  for (const auto& entry : arrays)
  {
    bytes += entry.second.Values.size();
    for (const std::string& s : entry.second.Strings)
    {
      bytes += s.size();
    }
  }
  return bytes;
}

BlockSequenceBuilder::BlockSequenceBuilder(
  std::int64_t numberOfFrames, bool singleWhenFloat, std::optional<WindowSettings> windows, BlockSink sink)
  : Expected(numberOfFrames)
  , SingleWhenFloat(singleWhenFloat)
  , Windows(windows)
  , Sink(std::move(sink))
{
  if (numberOfFrames == OpenEnded && (!windows || !Sink))
  {
    throw std::logic_error("an open-ended sequence needs windows and a sink");
  }
  if (numberOfFrames < 1 && numberOfFrames != OpenEnded)
  {
    throw InputError("the sequence has no time step");
  }
}

namespace
{
/// Runs add, a block builder's step; its errors count from the block's
/// start, so they get the sequence's step appended.
template <typename Add>
void NamingSequenceStep(std::int64_t step, const Add& add)
{
  try
  {
    add();
  }
  catch (const InputError& e)
  {
    throw InputError(std::string(e.what()) + " (time step " + std::to_string(step) + " of the sequence)");
  }
}
}

void BlockSequenceBuilder::CheckSameType(DatasetKind kind, const TreeNode* structure) const
{
  if (!Ended)
  {
    return;
  }
  const auto typeOf = [](DatasetKind k, const TreeNode* tree) {
    return std::string(tree ? ClassName(tree->Kind) : k == DatasetKind::PolyData ? "vtkPolyData" : "vtkUnstructuredGrid");
  };
  const TreeNode* before = PreviousStructure.get();
  if (PreviousKind != kind || !before != !structure || (before && before->Kind != structure->Kind))
  {
    throw InputError("the data type changes at time step " + std::to_string(Added) + ", from " +
      typeOf(PreviousKind, before) + " to " + typeOf(kind, structure) +
      "; a file holds one type (split the series, or make every step the same type)");
  }
}

void BlockSequenceBuilder::CheckNext(double time) const
{
  if (Expected != OpenEnded && Added >= Expected)
  {
    throw InputError("more frames than announced at time step " + std::to_string(Added));
  }
  if (Added > 0 && !(time > LastTime))
  {
    throw InputError("time values must increase: time step " + std::to_string(Added) + " (t = " +
      std::to_string(time) + ") follows t = " + std::to_string(LastTime));
  }
}

void BlockSequenceBuilder::EndBlock()
{
  Sequence block = Current->FinishEarly();
  block.ContinuesPreviousCells = WindowContinues;
  WindowContinues = false;
  Current.reset();
  Ended = true;
  PreviousKind = block.Cells.Kind;
  PreviousStructure = block.Structure;
  AnyPoints = AnyPoints || block.NumberOfPoints > 0;
  if (Streams && Sink)
  {
    Sink(block);
  }
  else
  {
    Blocks.push_back(std::move(block));
  }
}

void BlockSequenceBuilder::StartBlock(std::int64_t numberOfPoints, ScalarType pointType,
  const std::vector<std::pair<ArrayInfo, ArrayValues>>& arrays, std::shared_ptr<const TreeNode> structure)
{
  const bool openEnded = Expected == OpenEnded;
  // Open-ended: as many as come (the file's limit is the stream encoder's check).
  const std::int64_t remaining = openEnded ? std::numeric_limits<std::int64_t>::max() : Expected - Added;
  WindowLength = remaining;
  if (Windows && (Added == 0 || Streams))
  {
    WindowLength = WindowFrames(*Windows, FrameBytes(numberOfPoints, pointType, arrays), remaining);
    Streams = Streams || openEnded || WindowLength < remaining;
  }
  Current = std::make_unique<SequenceBuilder>(WindowLength, true, SingleWhenFloat);
  Current->SetStructure(std::move(structure));
}

bool BlockSequenceBuilder::ContinuesStructure(const TreeNode* structure) const
{
  if (Current)
  {
    return Current->ContinuesStructure(structure);
  }
  return !Held || SameStructure(Held->Structure.get(), structure);
}

const Topology* BlockSequenceBuilder::CurrentCells() const
{
  return Current ? Current->CurrentCells() : Held ? &Held->Cells : nullptr;
}

std::int64_t BlockSequenceBuilder::CurrentPoints() const
{
  return Current ? Current->CurrentPoints() : Held ? Held->Points : 0;
}

void BlockSequenceBuilder::EndFullWindow()
{
  if (WindowFull())
  {
    Held = WindowMesh{ *Current->CurrentCells(), Current->CurrentPoints(), Current->CurrentStructure() };
    EndBlock();
  }
}

void BlockSequenceBuilder::AddFrameOnSameCells(double time, const double* points, std::int64_t numberOfPoints,
  ScalarType pointType, std::vector<std::pair<ArrayInfo, ArrayValues>>&& arrays)
{
  CheckNext(time);
  if (numberOfPoints != CurrentPoints() || (!Current && !Held))
  {
    throw std::logic_error("AddFrameOnSameCells for a frame that does not continue the block");
  }
  if (!Current)
  {
    // The next window of the same mesh: a block of its own.
    WindowMesh mesh = std::move(*Held);
    Held.reset();
    StartBlock(numberOfPoints, pointType, arrays, std::move(mesh.Structure));
    WindowContinues = true;
    NamingSequenceStep(Added,
      [&]() { Current->AddFrame(time, points, numberOfPoints, pointType, std::move(mesh.Cells), std::move(arrays)); });
  }
  else
  {
    NamingSequenceStep(Added,
      [&]() { Current->AddFrameOnSameCells(time, points, numberOfPoints, pointType, std::move(arrays)); });
  }
  LastTime = time;
  ++Added;
  EndFullWindow();
}

void BlockSequenceBuilder::AddFrame(double time, const double* points, std::int64_t numberOfPoints,
  ScalarType pointType, Topology&& topology, std::vector<std::pair<ArrayInfo, ArrayValues>>&& arrays,
  std::shared_ptr<const TreeNode> structure)
{
  CheckNext(time);
  bool continues = false;
  if (Current)
  {
    continues = Current->Continues(numberOfPoints, topology) && Current->ContinuesStructure(structure.get());
    if (!continues)
    {
      EndBlock();
    }
  }
  else if (Held)
  {
    continues = ContinuesBlock(Held->Points, Held->Cells, numberOfPoints, topology) &&
      SameStructure(Held->Structure.get(), structure.get());
    Held.reset();
  }
  if (!Current)
  {
    CheckSameType(topology.Kind, structure.get());
    StartBlock(numberOfPoints, pointType, arrays, std::move(structure));
    WindowContinues = continues;
  }
  NamingSequenceStep(Added,
    [&]() { Current->AddFrame(time, points, numberOfPoints, pointType, std::move(topology), std::move(arrays)); });
  LastTime = time;
  ++Added;
  EndFullWindow();
}

std::vector<Sequence> BlockSequenceBuilder::Finish()
{
  if (Expected == OpenEnded && Added == 0)
  {
    throw InputError("the sequence has no time step");
  }
  if (Expected != OpenEnded && Added != Expected)
  {
    throw InputError("expected " + std::to_string(Expected) + " time steps, got " + std::to_string(Added));
  }
  if (Current)
  {
    EndBlock();
  }
  Held.reset();
  if (!AnyPoints)
  {
    throw InputError("no time step has points");
  }
  return std::move(Blocks);
}

Sequence SequenceBuilder::Finish()
{
  if (Added != Expected)
  {
    throw InputError("expected " + std::to_string(Expected) + " time steps, got " + std::to_string(Added));
  }
  return std::move(Result);
}

} // namespace animgc
