// Error-bounded coding of a point or cell array by prediction (chunk BPRD),
// the coder of arrays the trajectory PCA has too few frames to learn from:
// arrays constant in time (coded once), one-frame blocks (remeshing, AMR)
// and short runs (docs/DECISIONS.md, "Arrays by prediction").
//
//   level(i, f, c) = round((value(i, f, c) - lowest) / step),  step < 2 bound
//
// Each frame's levels of a component are predicted from a tuple before
// (mesh files list neighbours together; the lag, chosen per array, says how
// far back), linearly from two, by a slope learnt over eight, from the
// previous frame, from the previous frame plus the change along the
// tuples, or, visiting the tuples along the block's mesh (MeshTraversal.h),
// from the mean of the neighbours visited before or the previous frame
// plus their mean change, whichever costs least, and the prediction
// errors are range-coded. Levels are exact integers, so the encoder and
// the decoder predict alike; no decoded value is farther than the bound
// from its original. Values the bound cannot hold (NaN, Inf, a float32
// rounding that would exceed it) are stored exactly.
#pragma once

#include "animgc/Bytes.h"
#include "animgc/Sequence.h"
#include "animgc/methods/ArrayCoder.h"

#include <memory>
#include <optional>

namespace animgc
{

struct MeshTraversal;

/// The BPRD payload of track (MayBeBounded, constant in time or not) with
/// no value farther than bound (> 0) from its original, or nothing when it
/// is better stored exactly. mesh: the traversal of the track's points or
/// cells, or null.
std::optional<Bytes> EncodePredictedArray(const ArrayTrack& track, double bound, const MeshTraversal* mesh = nullptr);

/// The predictive coder as an ArrayCoder (chunk BPRD).
std::unique_ptr<ArrayCoder> MakePredictiveArrayCoder();

} // namespace animgc
