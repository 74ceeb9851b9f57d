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

ArrayBounds ResolveArrayBounds(const std::vector<const Sequence*>& blocks, const ArrayErrorSettings& settings)
{
  settings.Validate();
  struct Range
  {
    double Lowest = std::numeric_limits<double>::infinity();
    double Highest = -std::numeric_limits<double>::infinity();
  };
  std::map<std::pair<Association, std::string>, Range> ranges;
  for (const Sequence* block : blocks)
  {
    for (const ArrayTrack& track : block->Arrays)
    {
      if (!MayBeBounded(track) || settings.Lossless.count(track.Info.Name))
      {
        continue;
      }
      Range& range = ranges[{ track.Info.Where, track.Info.Name }];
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
  ArrayBounds bounds;
  for (const auto& [key, range] : ranges)
  {
    const auto absolute = settings.Absolute.find(key.second);
    const double bound = absolute != settings.Absolute.end() ? absolute->second
                                                             : settings.Relative * (range.Highest - range.Lowest);
    if (bound > 0.0 && std::isfinite(bound))
    {
      bounds[key] = bound;
    }
  }
  return bounds;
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
