// Error-bounded coding of a time-varying point or cell array (chunk BARY):
// the thesis's trajectory PCA (section 2.2) applied to the array's
// trajectory matrix (a row per tuple, c values per frame), with the
// residual quantized uniformly so that no decoded value is farther than the
// bound from its original (docs/DECISIONS.md, "Arrays under an error bound").
//
//   value(i, f, c) = mean(f, c) + sum_j C(i, j) B(f c, j) + q(i, f, c) * step
//
// The mean, the basis B and the coefficients C are quantized and
// range-coded (coefficients and residual levels as differences from the
// previous tuple when that is cheaper: mesh files list neighbours
// together). The residual levels of each group of 16 frames are a stream
// of their own, so that any frame decodes with at most 15 others. Values
// the bound cannot hold (NaN, Inf, a float32 rounding that would exceed it)
// are stored exactly.
#pragma once

#include "animgc/Sequence.h"
#include "animgc/Bytes.h"
#include "animgc/methods/ArrayCoder.h"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace animgc
{

/// The largest error allowed on each value of an array coded under a bound,
/// by association and name; arrays it does not name are stored exactly.
using ArrayBounds = std::map<std::pair<Association, std::string>, double>;

/// Whether an array may be coded under an error bound at all: floating
/// point, per point or per cell, and not an id array.
bool MayBeBounded(const ArrayTrack& track);

/// The BARY payload of track (changing in time) with no value farther than
/// bound (> 0) from its original, or nothing when the array is better
/// stored losslessly (constant in time: BPRD codes it once; no
/// finite value, a bound too fine for the values' range, or a payload no
/// smaller than the raw values).
std::optional<Bytes> EncodeBoundedArray(const ArrayTrack& track, double bound);

/// A displacement array: the points are this reference, constant in time,
/// plus the array (chunk PREF). The file then stores the reference once
/// and the array under its bound, and no geometry of its own.
struct PointReference
{
  std::string Array;                // the point array the points add to the reference; empty: none (static points)
  std::vector<double> Points;       // 3 per point
  double Bound = 0.0;               // chunk PBND: no point farther than this from its original; 0: exact
  bool Implied = false;             // chunk PGRD: computed from the block's TREE, none stored
  bool Static() const { return Array.empty(); }
};

/// A static mesh's points: when every frame (two or more) holds the same
/// points, bit for bit as held (within: no point of any frame farther than
/// this from its first-frame position), the first frame's as a reference
/// with no array. The file then stores them once, exactly, and no geometry.
std::optional<PointReference> StaticPoints(const Sequence& sequence, double within = 0.0);
/// The first frame's points as a static reference.
PointReference FirstFramePoints(const Sequence& sequence);

/// Array a of sequence is a displacement when it is a bounded (bounds names
/// it) float or double point array of 3 components and the points minus it
/// are the same in every frame, to the rounding of the stored values. Returns
/// the first such array's reference (the difference in the first frame).
std::optional<PointReference> FindPointReference(const Sequence& sequence, const ArrayBounds& bounds);

/// A decoded BARY chunk; frames are reconstructed on demand.
/// The trajectory coder as an ArrayCoder (chunk BARY): EncodeBoundedArray and BoundedArray::Parse.
std::unique_ptr<ArrayCoder> MakeTrajectoryArrayCoder();

class BoundedArray final : public DecodedArray
{
public:
  /// tuples: the block's points or cells for the array's association.
  /// Throws FormatError on any inconsistency.
  /// info: the array's name, type and components, read before the payload.
  static BoundedArray Parse(ByteReader& reader, const ArrayInfo& info, std::int64_t tuples, std::int64_t frames);

  int Components = 0;        // basis vectors of the trajectory PCA
  bool PredictsResidual = false; // residual levels coded as differences along the tuples
  ArrayValues Frame(std::int64_t f) const override;
  int BasisVectors() const override { return Components; }

private:
  std::int64_t Tuples = 0;
  std::int64_t Frames = 0;
  double Step = 0.0;
  std::vector<double> Mean;         // per column (f * c + component)
  std::vector<double> Basis;        // columns x Components, row-major
  std::vector<double> Coefficients; // Tuples x Components, row-major
  std::int64_t FramesPerStream = 1;
  std::vector<Bytes> Streams;               // per group of frames: residual levels and exact values' places, then their bytes
  std::vector<std::uint32_t> StreamEscapes; // exact values per group
};

} // namespace animgc
