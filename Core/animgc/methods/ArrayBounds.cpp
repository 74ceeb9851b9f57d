#include "animgc/methods/ArrayBounds.h"

#include "animgc/Errors.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace animgc
{

void ArrayErrorSettings::Validate() const
{
  if (!(Relative >= 0.0 && Relative <= MaximumRelative))
  {
    throw InputError("the relative array error bound must be between 0 and " + std::to_string(MaximumRelative) +
      ", not " + std::to_string(Relative));
  }
  for (const auto& [name, bound] : Absolute)
  {
    if (!(bound > 0.0) || !std::isfinite(bound))
    {
      throw InputError("the error bound of array '" + name + "' must be a positive number");
    }
  }
}

ArrayRanges::ArrayRanges(const ArrayErrorSettings& settings)
  : Settings(settings)
{
  settings.Validate();
}

void ArrayRanges::Add(const Sequence& block)
{
  for (const ArrayTrack& track : block.Arrays)
  {
    if (!MayBeBounded(track) || Settings.Lossless.count(track.Info.Name))
    {
      continue;
    }
    Range& range = Ranges[{ track.Info.Where, track.Info.Name }];
    for (const ArrayValues& v : track.Frames)
    {
      const std::size_t n = v.Values.size() / static_cast<std::size_t>(ScalarSize(track.Info.Type));
      for (std::size_t k = 0; k < n; ++k)
      {
        const double x = NumericValue(track.Info.Type, v.Values, k);
        if (std::isfinite(x))
        {
          range.Lowest = std::min(range.Lowest, x);
          range.Highest = std::max(range.Highest, x);
        }
      }
    }
  }
}

ArrayBounds ArrayRanges::Bounds() const
{
  ArrayBounds bounds;
  for (const auto& [key, range] : Ranges)
  {
    const auto absolute = Settings.Absolute.find(key.second);
    const double bound = absolute != Settings.Absolute.end() ? absolute->second
                                                             : Settings.Relative * (range.Highest - range.Lowest);
    if (bound > 0.0 && std::isfinite(bound))
    {
      bounds[key] = bound;
    }
  }
  return bounds;
}

ArrayBounds ResolveArrayBounds(const std::vector<const Sequence*>& blocks, const ArrayErrorSettings& settings)
{
  ArrayRanges ranges(settings);
  for (const Sequence* block : blocks)
  {
    ranges.Add(*block);
  }
  return ranges.Bounds();
}

ArrayBounds ResolveArrayBounds(const std::vector<Sequence>& blocks, const ArrayErrorSettings& settings)
{
  std::vector<const Sequence*> pointers;
  for (const Sequence& b : blocks)
  {
    pointers.push_back(&b);
  }
  return ResolveArrayBounds(pointers, settings);
}

} // namespace animgc
