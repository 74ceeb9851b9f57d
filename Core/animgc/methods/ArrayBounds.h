// Which arrays are coded under an error bound, and how large it is: the
// user's relative bound (a fraction of each array's value range over the
// whole sequence), absolute bounds by name, and the arrays kept exact,
// resolved over all the blocks of a sequence.
#pragma once

#include "animgc/Sequence.h"
#include "animgc/methods/ArrayCodec.h"

#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace animgc
{

struct ArrayErrorSettings
{
  /// Default relative bound: 1e-4 of the range keeps any array's colour
  /// map and its contours indistinguishable and stays far above float32's
  /// resolution (docs/DECISIONS.md). 0: every array exact.
  static constexpr double DefaultRelative = 1e-4;
  static constexpr double MaximumRelative = 1.0; // the whole range: coarser says nothing more
  double Relative = DefaultRelative;
  std::map<std::string, double> Absolute; // by array name; overrides Relative
  std::set<std::string> Lossless;         // by array name: stored exactly
  /// Throws InputError for a relative bound outside 0..MaximumRelative or
  /// an absolute one that is not a positive number.
  void Validate() const;
};

/// The bound of every array of blocks that may be coded under one
/// (MayBeBounded in some block): the absolute bound its name has, else
/// Relative times the range of its finite values over all blocks. Arrays
/// named Lossless, without finite values or of range 0 (with no absolute
/// bound) are left out, so stored exactly.
ArrayBounds ResolveArrayBounds(const std::vector<const Sequence*>& blocks, const ArrayErrorSettings& settings);

/// The range of the finite values of each array that may be bounded, by
/// association and name, over the blocks added so far: a stream of windows
/// resolves each window's bounds over the frames up to its end.
class ArrayRanges
{
public:
  /// Validates settings (ArrayErrorSettings::Validate).
  explicit ArrayRanges(const ArrayErrorSettings& settings);
  void Add(const Sequence& block);
  /// ResolveArrayBounds over the blocks added.
  ArrayBounds Bounds() const;

private:
  struct Range
  {
    double Lowest = std::numeric_limits<double>::infinity();
    double Highest = -std::numeric_limits<double>::infinity();
  };
  ArrayErrorSettings Settings;
  std::map<std::pair<Association, std::string>, Range> Ranges;
};
ArrayBounds ResolveArrayBounds(const std::vector<Sequence>& blocks, const ArrayErrorSettings& settings);

} // namespace animgc
