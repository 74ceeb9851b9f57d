#include "animgc/methods/PredictiveArrayCodec.h"

#include "animgc/Errors.h"
#include "animgc/coding/RangeCoder.h"
#include "animgc/format/Container.h"
#include "animgc/methods/ArrayCodec.h"
#include "animgc/methods/ArrayLevels.h"
#include "animgc/methods/MeshTraversal.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace animgc
{

namespace
{
using namespace levels;

constexpr std::uint64_t MaxValues = std::uint64_t(1) << 34; // per array and block

/// How a frame's levels of one component are predicted, with L the
/// array's lag: the tuple L before is the likeliest neighbour (1 in most
/// files; a mesh cut into cells of one pattern, as a box into six
/// tetrahedra per hexahedron, lists like cells L apart).
enum class Prediction : std::uint32_t
{
  PreviousTuple = 0, // x[i-L]
  Linear = 1,        // 2 x[i-L] - x[i-2L]
  PreviousFrame = 2, // y[i]
  FrameAndTuple = 3, // y[i] + x[i-L] - y[i-L]
  SmoothSlope = 4,   // x[i-L] + (x[i-L] - x[i-(S+1)L]) / S: a slope below a step, learnt over S tuples
  // Along the mesh (MeshTraversal.h), in its visiting order; m(x): the mean
  // of x over the neighbours of i visited before it.
  MeshMean = 5,      // m(x)
  FrameAndMesh = 6,  // y[i] + m(x - y)
  MeshLinear = 7,    // the mean over the neighbours p of 2 x[p] - x[d(p)], d(p): the tuple before p on its shortest path
  Coincident = 8,    // x[c], c: the first point visited at the same coordinates; else m(x)
};
constexpr std::uint32_t Predictions = 9;

/// Whether a prediction needs the previous frame.
constexpr bool UsesPreviousFrame(Prediction mode)
{
  return mode == Prediction::PreviousFrame || mode == Prediction::FrameAndTuple || mode == Prediction::FrameAndMesh;
}

/// Whether a prediction visits the tuples along the mesh.
constexpr bool AlongMesh(Prediction mode)
{
  return mode == Prediction::MeshMean || mode == Prediction::FrameAndMesh || mode == Prediction::MeshLinear ||
    mode == Prediction::Coincident;
}

/// Whether the traversal t allows the prediction: along the mesh, a mesh;
/// from coincident points, some.
inline bool Allowed(Prediction mode, const MeshTraversal* t)
{
  return !AlongMesh(mode) || (t && (mode != Prediction::Coincident || !t->Partner.empty()));
}

// The flags of the array's first byte.
constexpr std::uint8_t ConstantFlag = 1; // one frame coded, the same in every frame
constexpr std::uint8_t MeshFlag = 2;     // some prediction runs along the mesh: the reader builds its traversal

constexpr std::int64_t SlopeTuples = 8; // S: longer windows follow the decoded values too slowly (measured on a ramp)

/// a / SlopeTuples rounded to nearest, halves away from zero: exact integers on both sides.
inline std::int64_t SlopeRounded(std::int64_t a)
{
  return a >= 0 ? (a + SlopeTuples / 2) / SlopeTuples : -((-a + SlopeTuples / 2) / SlopeTuples);
}
constexpr std::int64_t Lags[] = { 1, 2, 3, 4, 5, 6, 8, 12, 16, 24 };
constexpr std::uint32_t MaxLag = 1u << 16;

/// a / n rounded to nearest, halves away from zero (n > 0).
inline std::int64_t RoundedQuotient(std::int64_t a, std::int64_t n)
{
  return a >= 0 ? (a + n / 2) / n : -((-a + n / 2) / n);
}

/// The prediction of the k-th tuple the mesh visits, from the levels of x
/// visited before it and from y (the previous frame's, or null). A tuple
/// that starts a part of the mesh is predicted from the one visited before.
inline std::int64_t PredictAlongMesh(
  Prediction mode, const std::int64_t* x, const std::int64_t* y, const MeshTraversal& t, std::int64_t k)
{
  const std::int64_t i = t.Order[static_cast<std::size_t>(k)];
  if (mode == Prediction::Coincident && t.Partner[static_cast<std::size_t>(i)] >= 0)
  {
    return x[t.Partner[static_cast<std::size_t>(i)]];
  }
  const std::int64_t begin = t.ParentOffsets[static_cast<std::size_t>(k)];
  const std::int64_t end = t.ParentOffsets[static_cast<std::size_t>(k + 1)];
  const bool withFrame = mode == Prediction::FrameAndMesh;
  if (begin == end)
  {
    return withFrame ? y[i] : k > 0 ? x[t.Order[static_cast<std::size_t>(k - 1)]] : 0;
  }
  std::int64_t sum = 0;
  for (std::int64_t e = begin; e < end; ++e)
  {
    const std::int64_t p = t.Parents[static_cast<std::size_t>(e)];
    if (mode == Prediction::MeshLinear)
    {
      const std::int64_t d = t.Discoverer[static_cast<std::size_t>(p)];
      sum += d >= 0 ? 2 * x[p] - x[d] : x[p];
    }
    else
    {
      sum += withFrame ? x[p] - y[p] : x[p];
    }
  }
  const std::int64_t mean = RoundedQuotient(sum, end - begin);
  return withFrame ? y[i] + mean : mean;
}

/// The prediction of level i of x (this frame's component) from the levels
/// before it and from y (the previous frame's, or null in a group's first frame).
inline std::int64_t Predict(Prediction mode, const std::int64_t* x, const std::int64_t* y, std::int64_t i, std::int64_t lag)
{
  switch (mode)
  {
    case Prediction::PreviousTuple:
      return i >= lag ? x[i - lag] : i > 0 ? x[i - 1] : 0;
    case Prediction::Linear:
      return i >= 2 * lag ? 2 * x[i - lag] - x[i - 2 * lag] : i > 0 ? x[i - 1] : 0;
    case Prediction::PreviousFrame:
      return y[i];
    case Prediction::FrameAndTuple:
      return i >= lag ? y[i] + x[i - lag] - y[i - lag] : y[i];
    case Prediction::SmoothSlope:
      return i >= (SlopeTuples + 1) * lag ? x[i - lag] + SlopeRounded(x[i - lag] - x[i - (SlopeTuples + 1) * lag])
        : i > 0                          ? x[i - 1]
                                         : 0;
    case Prediction::MeshMean:
    case Prediction::FrameAndMesh:
    case Prediction::MeshLinear:
    case Prediction::Coincident:
      break; // PredictAlongMesh
  }
  return 0;
}

/// The level of the k-th tuple coded: in the file's order, or along the mesh.
inline std::int64_t VisitedTuple(Prediction mode, const MeshTraversal* t, std::int64_t k)
{
  return AlongMesh(mode) ? t->Order[static_cast<std::size_t>(k)] : k;
}

inline std::int64_t PredictVisited(Prediction mode, const std::int64_t* x, const std::int64_t* y,
  const MeshTraversal* t, std::int64_t k, std::int64_t lag)
{
  return AlongMesh(mode) ? PredictAlongMesh(mode, x, y, *t, k) : Predict(mode, x, y, k, lag);
}

// Levels count units of step / FineUnits. The predictions are exact
// integers on both sides, and a prediction between two steps is kept as it
// is (closed loop on the decoded values, as SZ predicts): with the smooth
// slope's fractional steps, a field that changes by a fraction of the step
// per tuple costs almost nothing, where levels rounded to whole steps would
// alternate.
constexpr std::int64_t FineUnits = 64;
constexpr double LargestFineLevel = 0x1p50; // a corrupt prediction stops here, far from overflow

/// The values the levels stand for: lowest + level x fine step, in the
/// array's type. One function for the encoder and the decoder, so that
/// both round alike.
struct Lattice
{
  double Lowest = 0.0;
  double FineStep = 0.0;
  double At(std::int64_t level) const { return Lowest + static_cast<double>(level) * FineStep; }
};

/// One component of one frame coded with one prediction: the residuals (in
/// steps), the levels the decoder rebuilds, the values stored exactly
/// (their position: the tuple) and the residuals' estimated bits.
struct CodedComponent
{
  std::vector<std::int64_t> Levels;
  std::vector<std::int32_t> Residuals;
  std::vector<Escape> Escapes;
  double Bits = 0.0;
};

CodedComponent CodeComponent(const std::vector<double>& values, const std::int64_t* y, Prediction mode,
  std::int64_t lag, const MeshTraversal* mesh, const Lattice& lattice, double bound, ScalarType type)
{
  const std::int64_t tuples = static_cast<std::int64_t>(values.size());
  CodedComponent out;
  out.Levels.resize(values.size());
  out.Residuals.resize(values.size());
  std::int64_t* x = out.Levels.data();
  LevelCost cost;
  for (std::int64_t k = 0; k < tuples; ++k)
  {
    const std::int64_t i = VisitedTuple(mode, mesh, k);
    const double v = values[static_cast<std::size_t>(i)];
    const std::int64_t p = PredictVisited(mode, x, y, mesh, k, lag);
    std::int64_t r = 0;
    bool held = false;
    if (std::isfinite(v))
    {
      const double e = ((v - lattice.Lowest) / lattice.FineStep - static_cast<double>(p)) / FineUnits;
      if (std::abs(e) < LargestLevel)
      {
        r = std::llround(e);
        held = std::abs(Rounded(lattice.At(p + r * FineUnits), type) - v) <= bound;
      }
    }
    if (!held)
    {
      r = 0;
      out.Escapes.push_back({ i, v });
    }
    x[i] = p + r * FineUnits;
    out.Residuals[static_cast<std::size_t>(k)] = static_cast<std::int32_t>(r);
    cost.Add(r);
  }
  if (AlongMesh(mode))
  {
    std::sort(out.Escapes.begin(), out.Escapes.end(),
      [](const Escape& a, const Escape& b) { return a.Position < b.Position; });
  }
  out.Bits = cost.Bits();
  return out;
}

/// Component comp of frame f as doubles.
std::vector<double> ComponentValues(const ArrayTrack& track, std::int64_t f, int comp, std::int64_t tuples)
{
  const int c = track.Info.Components;
  const Bytes& bytes = track.Frames[static_cast<std::size_t>(f)].Values;
  std::vector<double> values(static_cast<std::size_t>(tuples));
  for (std::int64_t i = 0; i < tuples; ++i)
  {
    values[static_cast<std::size_t>(i)] = NumericValue(track.Info.Type, bytes, static_cast<std::size_t>(i * c + comp));
  }
  return values;
}

/// The cheapest prediction of a component (y: the previous frame's levels,
/// or null in a group's first frame; mesh: null when the block has none), coded.
std::pair<Prediction, CodedComponent> CheapestPrediction(const std::vector<double>& values, const std::int64_t* y,
  std::int64_t lag, const MeshTraversal* mesh, const Lattice& lattice, double bound, ScalarType type)
{
  std::pair<Prediction, CodedComponent> best{ Prediction::PreviousTuple,
    CodeComponent(values, y, Prediction::PreviousTuple, lag, mesh, lattice, bound, type) };
  for (std::uint32_t m = 1; m < Predictions; ++m)
  {
    const Prediction mode = static_cast<Prediction>(m);
    if ((!y && UsesPreviousFrame(mode)) || !Allowed(mode, mesh))
    {
      continue;
    }
    CodedComponent candidate = CodeComponent(values, y, mode, lag, mesh, lattice, bound, type);
    if (candidate.Bits < best.second.Bits)
    {
      best = { static_cast<Prediction>(m), std::move(candidate) };
    }
  }
  return best;
}

/// The lag whose prediction of the first frame costs least (of the
/// predictions in the file's order: the mesh's do not depend on it).
std::int64_t CheapestLag(const ArrayTrack& track, std::int64_t tuples, const Lattice& lattice, double bound)
{
  std::vector<std::vector<double>> first;
  for (int comp = 0; comp < track.Info.Components; ++comp)
  {
    first.push_back(ComponentValues(track, 0, comp, tuples));
  }
  std::int64_t best = 1;
  double bestBits = std::numeric_limits<double>::infinity();
  for (std::int64_t lag : Lags)
  {
    if (lag >= tuples && lag > 1)
    {
      break;
    }
    double bits = 0.0;
    for (const std::vector<double>& values : first)
    {
      bits += CheapestPrediction(values, nullptr, lag, nullptr, lattice, bound, track.Info.Type).second.Bits;
    }
    if (bits < bestBits)
    {
      bestBits = bits;
      best = lag;
    }
  }
  return best;
}

class PredictedArray final : public DecodedArray
{
public:
  static std::shared_ptr<const PredictedArray> Parse(
    ByteReader& r, const ArrayInfo& info, std::int64_t tuples, std::int64_t frames, const BlockMesh* mesh);
  ArrayValues Frame(std::int64_t f) const override;

private:
  std::int64_t Tuples = 0;
  std::int64_t Frames = 0; // coded: 1 when constant in time
  Lattice Levels;
  std::int64_t FramesPerStream = 1;
  std::int64_t Lag = 1;
  std::shared_ptr<const MeshTraversal> Mesh; // when a prediction runs along it
  std::vector<Bytes> Streams;
  std::vector<std::uint32_t> StreamEscapes;
};

std::shared_ptr<const PredictedArray> PredictedArray::Parse(
  ByteReader& r, const ArrayInfo& info, std::int64_t tuples, std::int64_t frames, const BlockMesh* mesh)
{
  auto a = std::make_shared<PredictedArray>();
  a->Info = info;
  a->Tuples = tuples;
  const int c = info.Components;
  if (info.Type != ScalarType::Float && info.Type != ScalarType::Double)
  {
    r.Fail("bounded array '" + info.Name + "' is not of a floating-point type");
  }
  const std::uint8_t flags = r.U8();
  if (flags & ~(ConstantFlag | MeshFlag))
  {
    r.Fail("bounded array '" + info.Name + "' has unknown flags " + std::to_string(flags));
  }
  a->Constant = (flags & ConstantFlag) != 0;
  a->Frames = a->Constant ? 1 : frames;
  if (tuples <= 0 || frames <= 0 ||
    static_cast<std::uint64_t>(a->Frames * c) > MaxValues / static_cast<std::uint64_t>(tuples))
  {
    r.Fail("bounded array '" + info.Name + "' has an implausible size");
  }
  a->Bound = r.F64();
  const double step = r.F64();
  a->Levels = { r.F64(), step / FineUnits };
  if (!(a->Bound > 0.0) || !std::isfinite(a->Bound) || !(step > 0.0) || step > 2.0 * a->Bound ||
    !std::isfinite(a->Levels.Lowest))
  {
    r.Fail("bounded array '" + info.Name + "' has invalid steps");
  }
  const std::uint32_t group = r.U32();
  if (group < 1 || group > MaxFramesPerStream)
  {
    r.Fail("bounded array '" + info.Name + "' has " + std::to_string(group) + " frames per stream");
  }
  a->FramesPerStream = static_cast<std::int64_t>(group);
  const std::uint32_t lag = r.U32();
  if (lag < 1 || lag > MaxLag)
  {
    r.Fail("bounded array '" + info.Name + "' has a prediction lag of " + std::to_string(lag));
  }
  a->Lag = static_cast<std::int64_t>(lag);
  if (flags & MeshFlag)
  {
    a->Mesh = mesh ? mesh->Traversal(info.Where, tuples) : nullptr;
    if (!a->Mesh)
    {
      r.Fail("bounded array '" + info.Name + "' is predicted along a mesh its block does not have");
    }
  }
  const std::size_t elementSize = static_cast<std::size_t>(ScalarSize(info.Type));
  for (std::int64_t first = 0; first < a->Frames; first += a->FramesPerStream)
  {
    const std::uint64_t framesInGroup = static_cast<std::uint64_t>(std::min(a->Frames - first, a->FramesPerStream));
    const std::uint32_t escapes = r.U32();
    Bytes stream = r.Blob();
    const std::uint64_t values = static_cast<std::uint64_t>(tuples) * c * framesInGroup;
    if (escapes > values || stream.size() < escapes * elementSize ||
      values > (stream.size() - escapes * elementSize) * MaxSymbolsPerByte(1) + 64)
    {
      r.Fail("bounded array '" + info.Name + "' frame " + std::to_string(first) + " cannot hold its values");
    }
    a->StreamEscapes.push_back(escapes);
    a->Streams.push_back(std::move(stream));
  }
  return a;
}

ArrayValues PredictedArray::Frame(std::int64_t f) const
{
  if (Constant)
  {
    f = 0;
  }
  const int c = Info.Components;
  const ScalarType type = Info.Type;
  const std::size_t elementSize = static_cast<std::size_t>(ScalarSize(type));
  const std::size_t g = static_cast<std::size_t>(f / FramesPerStream);
  EscapeReader exact(Streams[g], StreamEscapes[g], type);
  const std::string context = "bounded array '" + Info.Name + "' frame " + std::to_string(f);
  RangeDecoder decoder(Streams[g].data(), exact.RangeBytes(), context);
  LevelCoder coder;
  IntegerModel modes;
  std::vector<std::int64_t> levels(static_cast<std::size_t>(Tuples * c)), previous;
  ArrayValues out;
  out.Tuples = Tuples;
  const std::int64_t first = static_cast<std::int64_t>(g) * FramesPerStream;
  for (std::int64_t frame = first; frame <= f; ++frame)
  {
    for (int comp = 0; comp < c; ++comp)
    {
      const std::uint32_t mode = modes.Decode(decoder);
      const Prediction prediction = static_cast<Prediction>(mode);
      if (mode >= Predictions || (frame == first && UsesPreviousFrame(prediction)) || !Allowed(prediction, Mesh.get()))
      {
        throw FormatError(context + ": unknown prediction " + std::to_string(mode));
      }
      std::int64_t* x = levels.data() + comp * Tuples;
      const std::int64_t* y = frame == first ? nullptr : previous.data() + comp * Tuples;
      for (std::int64_t k = 0; k < Tuples; ++k)
      {
        const std::int64_t i = VisitedTuple(prediction, Mesh.get(), k);
        x[i] = PredictVisited(prediction, x, y, Mesh.get(), k, Lag) + FineUnits * coder.Decode(decoder);
        if (std::abs(static_cast<double>(x[i])) > LargestFineLevel)
        {
          throw FormatError(context + ": a level is out of range");
        }
      }
    }
    const bool wanted = frame == f;
    if (wanted)
    {
      out.Values.resize(static_cast<std::size_t>(Tuples * c) * elementSize);
      for (int comp = 0; comp < c; ++comp)
      {
        for (std::int64_t i = 0; i < Tuples; ++i)
        {
          SetFloatingValue(type, out.Values, static_cast<std::size_t>(i * c + comp),
            Levels.At(levels[static_cast<std::size_t>(comp * Tuples + i)]));
        }
      }
    }
    exact.Frame(decoder, Tuples, c, wanted ? &out.Values : nullptr, context);
    previous.swap(levels);
    levels.resize(previous.size());
  }
  return out;
}

class PredictiveArrayCoder final : public ArrayCoder
{
public:
  const char* Name() const override { return "Prediction"; }
  const char* ChunkType() const override { return chunk::PredictedArray; }
  std::optional<Bytes> Encode(const ArrayTrack& track, double bound, const BlockMesh* mesh) const override
  {
    const std::int64_t tuples = track.Frames.empty() ? 0 : track.Frames.front().Tuples;
    return EncodePredictedArray(track, bound, mesh ? mesh->Traversal(track.Info.Where, tuples).get() : nullptr);
  }
  std::shared_ptr<const DecodedArray> Decode(ByteReader& reader, const ArrayInfo& info, std::int64_t tuples,
    std::int64_t frames, const BlockMesh* mesh) const override
  {
    return PredictedArray::Parse(reader, info, tuples, frames, mesh);
  }
};
} // namespace

std::optional<Bytes> EncodePredictedArray(const ArrayTrack& track, double bound, const MeshTraversal* mesh)
{
  if (!(bound > 0.0) || !std::isfinite(bound) || !MayBeBounded(track))
  {
    return std::nullopt;
  }
  const ScalarType type = track.Info.Type;
  const int c = track.Info.Components;
  const std::int64_t frames = static_cast<std::int64_t>(track.Frames.size());
  const std::int64_t tuples = track.Frames.front().Tuples;
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
  for (const ArrayValues& v : track.Frames)
  {
    if (v.Tuples != tuples)
    {
      return std::nullopt;
    }
    const std::size_t n = static_cast<std::size_t>(tuples * c);
    for (std::size_t k = 0; k < n; ++k)
    {
      const double x = NumericValue(type, v.Values, k);
      if (std::isfinite(x))
      {
        lowest = std::min(lowest, x);
        highest = std::max(highest, x);
      }
    }
  }
  const double range = highest - lowest;
  if (tuples <= 0 || !(lowest <= highest) || !std::isfinite(range) || range * FinestRelativeBound > bound)
  {
    return std::nullopt; // no finite value, or a bound the levels cannot reach
  }
  const double step = 2.0 * bound * StepShrink;
  const Lattice lattice{ lowest, step / FineUnits };
  const std::int64_t lag = CheapestLag(track, tuples, lattice, bound);
  if (mesh && mesh->Tuples() != tuples)
  {
    mesh = nullptr;
  }

  ByteWriter streams; // after the header, whose flags say whether the mesh was used
  bool usedMesh = false;
  const int elementSize = ScalarSize(type);
  for (std::int64_t first = 0; first < frames; first += FramesPerStream)
  {
    RangeEncoder encoder;
    LevelCoder coder;
    IntegerModel modes;
    EscapeWriter exact(type);
    std::vector<std::vector<std::int64_t>> previous(static_cast<std::size_t>(c));
    for (std::int64_t f = first; f < std::min<std::int64_t>(frames, first + FramesPerStream); ++f)
    {
      std::vector<Escape> frameEscapes;
      for (int comp = 0; comp < c; ++comp)
      {
        const std::int64_t* y = f == first ? nullptr : previous[static_cast<std::size_t>(comp)].data();
        auto [mode, coded] = CheapestPrediction(ComponentValues(track, f, comp, tuples), y, lag, mesh, lattice, bound, type);
        usedMesh = usedMesh || AlongMesh(mode);
        modes.Encode(encoder, static_cast<std::uint32_t>(mode));
        for (std::int32_t r : coded.Residuals)
        {
          coder.Encode(encoder, r);
        }
        for (const Escape& e : coded.Escapes)
        {
          frameEscapes.push_back({ comp * tuples + e.Position, e.Value });
        }
        previous[static_cast<std::size_t>(comp)] = std::move(coded.Levels);
      }
      exact.Frame(encoder, frameEscapes);
    }
    streams.U32(exact.Stored());
    streams.Blob(exact.Finish(encoder.Finish()));
  }
  ByteWriter w;
  w.U8(static_cast<std::uint8_t>((track.Constant ? ConstantFlag : 0) | (usedMesh ? MeshFlag : 0)));
  w.F64(bound);
  w.F64(step);
  w.F64(lowest);
  w.U32(static_cast<std::uint32_t>(FramesPerStream));
  w.U32(static_cast<std::uint32_t>(lag));
  w.Data.insert(w.Data.end(), streams.Data.begin(), streams.Data.end());
  const std::uint64_t rawBytes = static_cast<std::uint64_t>(tuples * c * frames * elementSize);
  if (w.Data.size() >= rawBytes)
  {
    return std::nullopt;
  }
  return std::move(w.Data);
}

std::unique_ptr<ArrayCoder> MakePredictiveArrayCoder()
{
  return std::make_unique<PredictiveArrayCoder>();
}

} // namespace animgc
