// Arrays under an error bound (chunk BARY): every decoded value within its
// bound of the original, checked value by value; NaN, Inf and the arrays the
// coder cannot take stored exactly.
#include "TestSupport.h"

#include "animgc/Errors.h"
#include "animgc/methods/ArrayBounds.h"
#include "animgc/encoder/RateControl.h"
#include "animgc/format/Container.h"
#include "animgc/file/FileReader.h"
#include "animgc/methods/ArrayCodec.h"
#include "animgc/methods/MeshTraversal.h"
#include "animgc/methods/PredictiveArrayCodec.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

using namespace animgc;

namespace
{
double Get(const ArrayValues& v, ScalarType type, std::size_t k)
{
  if (type == ScalarType::Float)
  {
    float x;
    std::memcpy(&x, v.Values.data() + 4 * k, 4);
    return x;
  }
  double x;
  std::memcpy(&x, v.Values.data() + 8 * k, 8);
  return x;
}

void Set(ArrayValues& v, ScalarType type, std::size_t k, double value)
{
  if (type == ScalarType::Float)
  {
    const float x = static_cast<float>(value);
    std::memcpy(v.Values.data() + 4 * k, &x, 4);
  }
  else
  {
    std::memcpy(v.Values.data() + 8 * k, &value, 8);
  }
}

/// A smooth field over tuples and frames with a little noise: low rank in
/// time, as a simulation's fields are, but not exactly.
ArrayTrack Field(const std::string& name, ScalarType type, std::int64_t tuples, int components, int frames,
  double scale = 1.0, double offset = 0.0, unsigned seed = 1)
{
  ArrayTrack track;
  track.Info.Name = name;
  track.Info.Type = type;
  track.Info.Components = components;
  track.Info.Where = Association::Point;
  track.Constant = false;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1e-3);
  for (int f = 0; f < frames; ++f)
  {
    ArrayValues v;
    v.Tuples = tuples;
    v.Values.resize(static_cast<std::size_t>(tuples * components * ScalarSize(type)));
    for (std::int64_t i = 0; i < tuples; ++i)
    {
      for (int c = 0; c < components; ++c)
      {
        const double value = std::sin(0.05 * i + 0.2 * f + c) * std::cos(0.013 * i * (c + 1) - 0.1 * f) + noise(rng);
        Set(v, type, static_cast<std::size_t>(i * components + c), offset + scale * value);
      }
    }
    track.Frames.push_back(std::move(v));
  }
  return track;
}

/// Round trip of track through the chunk of an ArrayCoder (BARY unless
/// told); checks every value against the bound (a track constant in time,
/// in each of frames frames) and returns the largest error and the
/// payload's size.
std::pair<double, std::size_t> RoundTrip(const ArrayTrack& track, double bound,
  const char* chunkType = chunk::BoundedArray, std::int64_t frames = 0, const BlockMesh* mesh = nullptr)
{
  const ArrayCoder& coder = *ArrayCoderOfChunk(chunkType);
  const std::optional<Bytes> payload = coder.Encode(track, bound, mesh);
  EXPECT_TRUE(payload.has_value()) << track.Info.Name;
  if (!payload)
  {
    return { 0.0, 0 };
  }
  ByteReader r(payload->data(), payload->size(), "test");
  const std::int64_t tuples = track.Frames.front().Tuples;
  frames = frames > 0 ? frames : static_cast<std::int64_t>(track.Frames.size());
  const std::shared_ptr<const DecodedArray> decoded = coder.Decode(r, track.Info, tuples, frames, mesh);
  EXPECT_TRUE(r.AtEnd());
  EXPECT_EQ(decoded->Constant, track.Constant);
  double largest = 0.0;
  const std::size_t n = static_cast<std::size_t>(tuples * track.Info.Components);
  for (std::int64_t f = 0; f < frames; ++f)
  {
    const ArrayValues& original = track.Frames[track.Constant ? 0 : static_cast<std::size_t>(f)];
    const ArrayValues values = decoded->Frame(f);
    EXPECT_EQ(values.Values.size(), original.Values.size());
    for (std::size_t k = 0; k < n; ++k)
    {
      const double was = Get(original, track.Info.Type, k);
      const double restored = Get(values, track.Info.Type, k);
      if (!std::isfinite(was))
      {
        EXPECT_TRUE(std::isnan(was) ? std::isnan(restored) : restored == was) << "frame " << f << " value " << k;
        continue;
      }
      const double error = std::abs(restored - was);
      EXPECT_LE(error, bound) << track.Info.Name << " frame " << f << " value " << k;
      largest = std::max(largest, error);
    }
  }
  return { largest, payload->size() };
}
} // namespace

TEST(ArrayCodec, EveryValueWithinTheBoundAndSmallerThanRaw)
{
  for (const ScalarType type : { ScalarType::Float, ScalarType::Double })
  {
    const ArrayTrack track = Field("Temperature", type, 800, 1, 40);
    const std::size_t raw = 800 * 40 * static_cast<std::size_t>(ScalarSize(type));
    for (const double relative : { 1e-2, 1e-3, 1e-4 })
    {
      const double bound = relative * 2.0; // the field spans about [-1, 1]
      const auto [largest, bytes] = RoundTrip(track, bound);
      EXPECT_GT(largest, 0.1 * bound) << "a lossy coder uses its bound";
      EXPECT_LT(bytes, raw / 2) << "relative " << relative;
    }
  }
}

TEST(ArrayCodec, VectorsAndTensors)
{
  RoundTrip(Field("Velocity", ScalarType::Float, 500, 3, 30), 1e-3);
  RoundTrip(Field("Stress", ScalarType::Double, 300, 9, 20, 1e5), 10.0);
}

TEST(ArrayCodec, FloatRoundingNeverExceedsTheBound)
{
  // Values near 300 with a range of 2e-3: float32's spacing there (3e-5) is
  // close to the bound, so some values can only be kept exactly.
  const ArrayTrack track = Field("Kelvin", ScalarType::Float, 400, 1, 30, 1e-3, 300.0);
  RoundTrip(track, 2e-5);
}

TEST(ArrayCodec, NonFiniteValuesSurviveExactly)
{
  ArrayTrack track = Field("Pressure", ScalarType::Double, 300, 2, 12);
  const double specials[] = { std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity() };
  for (std::size_t f = 0; f < track.Frames.size(); ++f)
  {
    for (std::size_t k = f; k < 600; k += 37)
    {
      Set(track.Frames[f], ScalarType::Double, k, specials[k % 3]);
    }
  }
  RoundTrip(track, 1e-3);
}

TEST(ArrayCodec, HugeDoublesWithinTheBound)
{
  const ArrayTrack track = Field("Huge", ScalarType::Double, 200, 1, 10, 1e300);
  RoundTrip(track, 1e296);
}

TEST(ArrayCodec, WhatTheCoderDoesNotTake)
{
  ArrayTrack nan = Field("AllNaN", ScalarType::Float, 100, 1, 5);
  for (ArrayValues& v : nan.Frames)
  {
    for (std::size_t k = 0; k < 100; ++k)
    {
      Set(v, ScalarType::Float, k, std::numeric_limits<double>::quiet_NaN());
    }
  }
  EXPECT_FALSE(EncodeBoundedArray(nan, 1e-3).has_value());
  const ArrayTrack tooLarge = Field("Overflow", ScalarType::Double, 100, 1, 5, 1.7e308);
  EXPECT_FALSE(EncodeBoundedArray(tooLarge, 1.0).has_value()) << "a range beyond double";
  EXPECT_FALSE(EncodeBoundedArray(Field("Fine", ScalarType::Float, 100, 1, 5), 1e-12).has_value())
    << "a bound finer than the levels reach";
  ArrayTrack ids = Field("GlobalIds", ScalarType::Double, 100, 1, 5);
  EXPECT_FALSE(MayBeBounded(ids));
  ArrayTrack field = Field("Energy", ScalarType::Double, 1, 1, 5);
  field.Info.Where = Association::Field;
  EXPECT_FALSE(MayBeBounded(field));
}

TEST(ArrayCodec, ResolvedBoundsFollowTheRangeOverAllBlocks)
{
  Sequence first, second;
  first.Arrays.push_back(Field("T", ScalarType::Float, 50, 1, 4, 1.0, 0.0));
  second.Arrays.push_back(Field("T", ScalarType::Float, 50, 1, 4, 1.0, 10.0)); // the range spans both blocks
  ArrayTrack flat = Field("Flat", ScalarType::Float, 50, 1, 4, 0.0, 7.0);
  first.Arrays.push_back(flat);
  ArrayErrorSettings settings;
  settings.Relative = 1e-3;
  ArrayBounds bounds = ResolveArrayBounds(std::vector<const Sequence*>{ &first, &second }, settings);
  double lowest = 1e300, highest = -1e300;
  for (const Sequence* s : { &first, &second })
  {
    for (const ArrayValues& v : s->Arrays[0].Frames)
    {
      for (std::size_t k = 0; k < 50; ++k)
      {
        lowest = std::min(lowest, Get(v, ScalarType::Float, k));
        highest = std::max(highest, Get(v, ScalarType::Float, k));
      }
    }
  }
  ASSERT_EQ(bounds.count({ Association::Point, "T" }), 1u);
  EXPECT_DOUBLE_EQ((bounds[{ Association::Point, "T" }]), 1e-3 * (highest - lowest));
  EXPECT_EQ(bounds.count({ Association::Point, "Flat" }), 0u) << "range 0: exact";
  settings.Absolute["Flat"] = 0.5;
  settings.Lossless.insert("T");
  bounds = ResolveArrayBounds(std::vector<const Sequence*>{ &first, &second }, settings);
  EXPECT_EQ(bounds.count({ Association::Point, "T" }), 0u);
  EXPECT_EQ((bounds[{ Association::Point, "Flat" }]), 0.5);
  settings.Absolute["Flat"] = -1.0;
  EXPECT_THROW(ResolveArrayBounds(std::vector<const Sequence*>{ &first }, settings), InputError);
}

TEST(ArrayCodec, FileRoundTripKeepsExactArraysExact)
{
  const int nx = 12, ny = 10, frames = 16;
  std::vector<Sequence> blocks = test::WavingGridBlocks(nx, ny, frames, 1.0, test::GridTriangles(nx, ny));
  Sequence& s = blocks.front();
  ArrayTrack temperature = Field("Temperature", ScalarType::Float, nx * ny, 1, frames);
  ArrayTrack ids;
  ids.Info.Name = "Label";
  ids.Info.Type = ScalarType::Int;
  ids.Constant = false;
  ArrayTrack kept = Field("Kept", ScalarType::Double, nx * ny, 2, frames);
  for (int f = 0; f < frames; ++f)
  {
    ArrayValues v;
    v.Tuples = nx * ny;
    v.Values.resize(static_cast<std::size_t>(4 * nx * ny));
    for (int i = 0; i < nx * ny; ++i)
    {
      const std::int32_t label = i * f;
      std::memcpy(v.Values.data() + 4 * i, &label, 4);
    }
    ids.Frames.push_back(v);
  }
  s.Arrays = { temperature, ids, kept };
  EncoderOptions options;
  options.ArrayErrors.Relative = 1e-3;
  options.ArrayErrors.Lossless = { "Kept" };
  const RateOutcome outcome = EncodeBlocksToTarget(blocks, options, {});
  const CompressedFile file = CompressedFile::FromBytes(outcome.File.File);
  const CompressedSequence& d = file.Blocks.front();
  ASSERT_EQ(d.Arrays.size(), 3u);
  int bary = 0;
  for (const ChunkSummary& c : file.Chunks)
  {
    bary += c.Type == chunk::BoundedArray || c.Type == chunk::PredictedArray;
  }
  EXPECT_EQ(bary, 1) << "only Temperature is coded under a bound";
  EXPECT_GT(outcome.File.BoundedArrayBytes, 0u);
  double lowest = 1e300, highest = -1e300;
  for (const ArrayValues& v : temperature.Frames)
  {
    for (int k = 0; k < nx * ny; ++k)
    {
      lowest = std::min(lowest, Get(v, ScalarType::Float, static_cast<std::size_t>(k)));
      highest = std::max(highest, Get(v, ScalarType::Float, static_cast<std::size_t>(k)));
    }
  }
  const double bound = 1e-3 * (highest - lowest);
  EXPECT_DOUBLE_EQ(d.ArrayBound(0), bound);
  EXPECT_EQ(d.ArrayBound(1), 0.0);
  for (int f = 0; f < frames; ++f)
  {
    const ArrayValues t = d.ArrayAt(0, f);
    for (int k = 0; k < nx * ny; ++k)
    {
      EXPECT_LE(std::abs(Get(t, ScalarType::Float, static_cast<std::size_t>(k)) -
                  Get(temperature.Frames[static_cast<std::size_t>(f)], ScalarType::Float, static_cast<std::size_t>(k))),
        bound);
    }
    EXPECT_TRUE(d.ArrayAt(1, f) == ids.Frames[static_cast<std::size_t>(f)]);
    EXPECT_TRUE(d.ArrayAt(2, f) == kept.Frames[static_cast<std::size_t>(f)]);
  }
}

TEST(ArrayCodec, CorruptPayloadsAreFormatErrors)
{
  const ArrayTrack track = Field("Temperature", ScalarType::Float, 200, 1, 8);
  const Bytes payload = *EncodeBoundedArray(track, 1e-3);
  std::mt19937 rng(7);
  int failures = 0;
  for (int trial = 0; trial < 300; ++trial)
  {
    Bytes bad = payload;
    if (trial % 3 == 0)
    {
      bad.resize(rng() % bad.size());
    }
    else
    {
      bad[rng() % bad.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    }
    try
    {
      ByteReader r(bad.data(), bad.size(), "test");
      const BoundedArray a = BoundedArray::Parse(r, track.Info, 200, 8);
      for (std::int64_t f = 0; f < 8; ++f)
      {
        (void)a.Frame(f);
      }
    }
    catch (const FormatError&)
    {
      ++failures;
    }
  }
  EXPECT_GT(failures, 50); // and none of the others crashed (the sanitizer run checks their reads)
}

namespace
{
/// A grid waving over frames whose point array Displacement is the points
/// minus their first-frame positions, both rounded to float as a solver's
/// file has them; Velocity is a 3-component array that is not.
std::vector<Sequence> SolverOutput(int nx, int ny, int frames, double perturbation = 0.0)
{
  BlockSequenceBuilder builder(frames);
  for (int f = 0; f < frames; ++f)
  {
    std::vector<double> xyz(static_cast<std::size_t>(3 * nx * ny));
    ArrayValues displacement, velocity;
    displacement.Tuples = velocity.Tuples = nx * ny;
    displacement.Values.resize(static_cast<std::size_t>(12 * nx * ny));
    velocity.Values.resize(displacement.Values.size());
    for (int i = 0; i < nx * ny; ++i)
    {
      const double x = i % nx, y = i / nx;
      const double u[3] = { 0.01 * std::sin(0.3 * f + y), 0.02 * std::sin(0.2 * f) * x / nx,
        0.05 * std::sin(0.4 * f + 0.5 * x) * std::cos(0.3 * y) };
      const double rest[3] = { x, y, 0.0 };
      for (int c = 0; c < 3; ++c)
      {
        const float stored = static_cast<float>(u[c]);
        // perturbation: a point that moves without its displacement.
        const double moved = c == 2 && i == 7 && f == 3 ? perturbation : 0.0;
        xyz[static_cast<std::size_t>(3 * i + c)] = static_cast<float>(rest[c] + stored + moved);
        SetFloatingValue(ScalarType::Float, displacement.Values, static_cast<std::size_t>(3 * i + c), stored);
        SetFloatingValue(ScalarType::Float, velocity.Values, static_cast<std::size_t>(3 * i + c), std::cos(0.3 * f + c + x));
      }
    }
    std::vector<std::pair<ArrayInfo, ArrayValues>> arrays;
    arrays.emplace_back(ArrayInfo{ "Velocity", Association::Point, ScalarType::Float, 3, {} }, velocity);
    arrays.emplace_back(ArrayInfo{ "Displacement", Association::Point, ScalarType::Float, 3, {} }, displacement);
    builder.AddFrame(0.1 * f, xyz.data(), nx * ny, ScalarType::Float, test::GridTriangles(nx, ny), std::move(arrays));
  }
  return builder.Finish();
}
} // namespace

TEST(ArrayCodec, ADisplacementIsNotStoredTwice)
{
  const int nx = 14, ny = 9, frames = 20;
  const std::vector<Sequence> blocks = SolverOutput(nx, ny, frames);
  const Sequence& s = blocks.front();
  const RateOutcome outcome = EncodeBlocksToTarget(blocks, EncoderOptions{}, {});
  const CompressedFile file = CompressedFile::FromBytes(outcome.File.File);
  std::vector<std::string> types;
  for (const ChunkSummary& c : file.Chunks)
  {
    types.push_back(c.Type);
  }
  EXPECT_EQ(std::count(types.begin(), types.end(), std::string(chunk::PointReference)), 1);
  EXPECT_EQ(std::count(types.begin(), types.end(), std::string(chunk::ClusteredGeometry)), 0) << "no geometry coded";
  const CompressedSequence& d = file.Blocks.front();
  ASSERT_TRUE(d.Reference);
  EXPECT_EQ(d.Reference->Array, "Displacement");
  const double bound = d.ArrayBound(d.ReferenceArray);
  ASSERT_GT(bound, 0.0);
  std::vector<double> xyz(static_cast<std::size_t>(3 * nx * ny));
  for (int f = 0; f < frames; ++f)
  {
    d.FramePoints(f, xyz.data());
    const ArrayValues u = d.ArrayAt(d.ReferenceArray, f);
    for (int i = 0; i < nx * ny; ++i)
    {
      const double rest[3] = { double(i % nx), double(i / nx), 0.0 };
      for (int c = 0; c < 3; ++c)
      {
        const std::size_t k = static_cast<std::size_t>(3 * i + c);
        const double decodedU = NumericValue(ScalarType::Float, u.Values, k);
        // The decoded points and the decoded array agree to float precision...
        EXPECT_LE(std::abs(xyz[k] - decodedU - rest[c]), 4e-7 * std::max(1.0, std::abs(rest[c]))) << f << " " << k;
        // ...and the points are within the displacement's bound of the original.
        EXPECT_LE(std::abs(xyz[k] - s.Trajectories(i, 3 * f + c)), bound + 4e-7 * std::max(1.0, std::abs(rest[c])));
      }
    }
  }
  EXPECT_LT(outcome.Errors.KGError, 0.01);

  // With a bound on every vertex finer than the displacement's: corrections on top.
  RateTarget fine;
  fine.MaxVertexError = 0.7 * bound;
  const RateOutcome corrected = EncodeBlocksToTarget(blocks, EncoderOptions{}, fine);
  EXPECT_TRUE(corrected.Met) << corrected.Note;
  EXPECT_LE(corrected.Errors.MaxError, fine.MaxVertexError);
  EXPECT_GT(corrected.File.CorrectedVertices, 0);

  // Off, or not a displacement: the points are coded as geometry.
  EncoderOptions off;
  off.PointsFromDisplacement = false;
  const CompressedFile coded = CompressedFile::FromBytes(EncodeBlocksToTarget(blocks, off, {}).File.File);
  EXPECT_FALSE(coded.Blocks.front().Reference);
  const std::vector<Sequence> moved = SolverOutput(nx, ny, frames, 1e-3);
  EXPECT_FALSE(FindPointReference(moved.front(), ResolveArrayBounds(moved, ArrayErrorSettings{})).has_value());
}

// ---- BPRD: arrays by prediction (methods/PredictiveArrayCodec) -------------

namespace
{
/// track reduced to its first frame, constant in time.
ArrayTrack FirstFrameOnly(ArrayTrack track)
{
  track.Frames.resize(1);
  track.Constant = true;
  return track;
}

/// A cell array of a box cut into six tetrahedra per hexahedron, listed
/// hexahedron by hexahedron: each value is its hexahedron's smooth value
/// plus the offset of its tetrahedron's place (period 6).
ArrayTrack SixPerHexahedron(std::int64_t hexahedra)
{
  ArrayTrack track = Field("Pressure", ScalarType::Double, 6 * hexahedra, 1, 1);
  track.Info.Where = Association::Cell;
  track.Constant = true;
  const double place[6] = { 0.0, 3.1, -2.2, 5.3, 1.7, -4.4 };
  for (std::int64_t c = 0; c < 6 * hexahedra; ++c)
  {
    Set(track.Frames[0], ScalarType::Double, static_cast<std::size_t>(c), std::sin(0.01 * (c / 6)) + place[c % 6]);
  }
  return track;
}
} // namespace

TEST(PredictiveArrayCodec, EveryValueWithinTheBoundInOneShortAndLongBlocks)
{
  for (const ScalarType type : { ScalarType::Float, ScalarType::Double })
  {
    for (const int frames : { 1, 3, 20 }) // 20 spans two groups of frames
    {
      const ArrayTrack track = Field("Temperature", type, 800, 2, frames);
      const std::size_t raw = 800 * 2 * frames * static_cast<std::size_t>(ScalarSize(type));
      for (const double relative : { 1e-2, 1e-4 })
      {
        const double bound = relative * 2.0;
        const auto [largest, bytes] = RoundTrip(track, bound, chunk::PredictedArray);
        EXPECT_GT(largest, 0.1 * bound) << "a lossy coder uses its bound";
        EXPECT_LT(bytes, raw / 2) << frames << " frames, relative " << relative;
      }
    }
  }
}

TEST(PredictiveArrayCodec, AnArrayConstantInTimeIsCodedOnce)
{
  const ArrayTrack once = FirstFrameOnly(Field("Material", ScalarType::Float, 600, 1, 1));
  const auto [largest, bytes] = RoundTrip(once, 1e-3, chunk::PredictedArray, 25);
  EXPECT_GT(largest, 0.0);
  // Coded once: no larger than the same values coded as one frame of a block.
  ArrayTrack oneFrame = once;
  oneFrame.Constant = false;
  EXPECT_EQ(bytes, EncodePredictedArray(oneFrame, 1e-3)->size());
  EXPECT_FALSE(EncodeBoundedArray(once, 1e-3).has_value()) << "the trajectory coder codes frames";
}

TEST(PredictiveArrayCodec, SpecialValuesSurviveExactly)
{
  ArrayTrack track = Field("Pressure", ScalarType::Double, 300, 2, 12);
  const double specials[] = { std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity() };
  for (std::size_t f = 0; f < track.Frames.size(); ++f)
  {
    for (std::size_t k = f; k < 600; k += 37)
    {
      Set(track.Frames[f], ScalarType::Double, k, specials[k % 3]);
    }
  }
  RoundTrip(track, 1e-3, chunk::PredictedArray);
  RoundTrip(Field("Kelvin", ScalarType::Float, 400, 1, 5, 1e-3, 300.0), 2e-5, chunk::PredictedArray);
  RoundTrip(Field("Huge", ScalarType::Double, 200, 1, 3, 1e300), 1e296, chunk::PredictedArray);
}

TEST(PredictiveArrayCodec, AFieldChangingByAFractionOfTheStepCostsAlmostNothing)
{
  // A ramp rising 0.3 steps per tuple: levels rounded to whole steps rise
  // by 0 or 1 (0.88 bits each, the entropy of 0.3); predicted in closed loop
  // by the slope learnt over eight decoded values, a fraction of a step, the
  // rises are mostly predicted.
  const std::int64_t tuples = 20000;
  const double bound = 1e-3, step = 2.0 * bound;
  ArrayTrack ramp = Field("Ramp", ScalarType::Double, tuples, 1, 1);
  ramp.Constant = true;
  for (std::int64_t i = 0; i < tuples; ++i)
  {
    Set(ramp.Frames[0], ScalarType::Double, static_cast<std::size_t>(i), 0.3 * step * static_cast<double>(i));
  }
  const auto [largest, bytes] = RoundTrip(ramp, bound, chunk::PredictedArray);
  EXPECT_LT(bytes, static_cast<std::size_t>(tuples / 16)) << "under 1/2 bit per value";
}

TEST(PredictiveArrayCodec, CellsListedInAPatternArePredictedFromTheirLikeCell)
{
  // The tetrahedra six apart share their place in the hexahedron; the tuple
  // before differs by the places' offsets (thousands of steps). Predicted
  // from six before, each value costs a small fraction of the ~11 bits the
  // offsets' jumps need.
  const std::int64_t hexahedra = 4000;
  const auto [largest, bytes] = RoundTrip(SixPerHexahedron(hexahedra), 1e-3, chunk::PredictedArray);
  EXPECT_LT(bytes, static_cast<std::size_t>(6 * hexahedra / 4)) << "under 2 bits per value";
}

TEST(PredictiveArrayCodec, CorruptPayloadsAreFormatErrors)
{
  const ArrayTrack track = Field("Temperature", ScalarType::Float, 200, 2, 18);
  const ArrayCoder& coder = *ArrayCoderOfChunk(chunk::PredictedArray);
  const Bytes payload = *coder.Encode(track, 1e-3, nullptr);
  std::mt19937 rng(11);
  int failures = 0;
  for (int trial = 0; trial < 400; ++trial)
  {
    Bytes bad = payload;
    if (trial % 3 == 0)
    {
      bad.resize(rng() % bad.size());
    }
    else
    {
      bad[rng() % bad.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    }
    try
    {
      ByteReader r(bad.data(), bad.size(), "test");
      const std::shared_ptr<const DecodedArray> a = coder.Decode(r, track.Info, 200, 18, nullptr);
      for (std::int64_t f = 0; f < 18; ++f)
      {
        (void)a->Frame(f);
      }
    }
    catch (const FormatError&)
    {
      ++failures;
    }
  }
  EXPECT_GT(failures, 50); // and none of the others crashed (the sanitizer run checks their reads)
}

TEST(PredictiveArrayCodec, AFileKeepsAConstantArrayConstantAndWithinItsBound)
{
  const int nx = 12, ny = 10, frames = 6;
  std::vector<Sequence> blocks = test::WavingGridBlocks(nx, ny, frames, 1.0, test::GridTriangles(nx, ny));
  const ArrayTrack material = FirstFrameOnly(Field("Conductivity", ScalarType::Double, nx * ny, 1, 1, 5.0));
  blocks.front().Arrays = { material };
  EncoderOptions options;
  options.ArrayErrors.Relative = 1e-3;
  const RateOutcome outcome = EncodeBlocksToTarget(blocks, options, {});
  const CompressedSequence d = CompressedFile::FromBytes(outcome.File.File).Blocks.front();
  EXPECT_TRUE(test::HasChunk(d, chunk::PredictedArray));
  ASSERT_EQ(d.Arrays.size(), 1u);
  EXPECT_TRUE(d.Arrays[0].Constant);
  const double bound = d.ArrayBound(0);
  EXPECT_GT(bound, 0.0);
  for (int f = 0; f < frames; ++f)
  {
    const ArrayValues v = d.ArrayAt(0, f);
    for (int k = 0; k < nx * ny; ++k)
    {
      EXPECT_LE(std::abs(Get(v, ScalarType::Double, static_cast<std::size_t>(k)) -
                  Get(material.Frames[0], ScalarType::Double, static_cast<std::size_t>(k))),
        bound);
    }
  }
}
