#include "animgc/metrics/ArrayErrors.h"

#include <algorithm>
#include <cmath>

namespace animgc
{

namespace
{
/// |decoded - original| with the non-finite rule of TupleErrors.
double ValueError(double original, double decoded)
{
  if (std::isfinite(original))
  {
    return std::isfinite(decoded) ? std::abs(decoded - original) : std::numeric_limits<double>::infinity();
  }
  const bool same = std::isnan(original) ? std::isnan(decoded) : decoded == original;
  return same ? 0.0 : std::numeric_limits<double>::infinity();
}
}

std::vector<double> TupleErrors(const ArrayInfo& info, const ArrayValues& original, const ArrayValues& decoded)
{
  const std::size_t c = static_cast<std::size_t>(info.Components);
  std::vector<double> errors(static_cast<std::size_t>(original.Tuples), 0.0);
  for (std::size_t i = 0; i < errors.size(); ++i)
  {
    for (std::size_t k = i * c; k < (i + 1) * c; ++k)
    {
      errors[i] = std::max(errors[i],
        ValueError(NumericValue(info.Type, original.Values, k), NumericValue(info.Type, decoded.Values, k)));
    }
  }
  return errors;
}

void ArrayErrorAccumulator::Add(const ArrayInfo& info, const ArrayValues& original, const ArrayValues& decoded)
{
  const std::size_t n = static_cast<std::size_t>(original.Tuples * info.Components);
  for (std::size_t k = 0; k < n; ++k)
  {
    const double a = NumericValue(info.Type, original.Values, k);
    const double e = ValueError(a, NumericValue(info.Type, decoded.Values, k));
    Largest = std::max(Largest, e);
    if (std::isfinite(a))
    {
      Lowest = std::min(Lowest, a);
      Highest = std::max(Highest, a);
      if (std::isfinite(e))
      {
        SquaredSum += e * e;
        ++Count;
      }
    }
  }
}

ArrayErrorSummary ArrayErrorAccumulator::Summary() const
{
  ArrayErrorSummary s;
  s.Values = Count;
  s.MaxAbsolute = Largest;
  s.Range = Highest >= Lowest ? Highest - Lowest : 0.0;
  s.MaxRelative = s.Range > 0.0 ? Largest / s.Range : 0.0;
  s.RMS = Count ? std::sqrt(SquaredSum / static_cast<double>(Count)) : 0.0;
  if (s.RMS > 0.0)
  {
    s.PSNR = 20.0 * std::log10(s.Range / s.RMS);
  }
  return s;
}

void ArrayComparison::AddFrame(const Arrays& original, const Arrays& decoded)
{
  auto numeric = [](const ArrayInfo& info) { return info.Type != ScalarType::String && info.Where != Association::Field; };
  std::vector<bool> seen(Entries.size(), false);
  for (const auto& pair : original)
  {
    const ArrayInfo& info = pair.first; // named, not bound: C++17 lambdas cannot capture bindings
    const ArrayValues& values = pair.second;
    if (!numeric(info))
    {
      continue;
    }
    const auto other = std::find_if(decoded.begin(), decoded.end(), [&](const auto& d) {
      return d.first.Where == info.Where && d.first.Name == info.Name && d.first.Type == info.Type &&
        d.first.Components == info.Components && d.second.Tuples == values.Tuples;
    });
    auto entry = std::find_if(Entries.begin(), Entries.end(),
      [&](const Compared& c) { return c.Info.Where == info.Where && c.Info.Name == info.Name; });
    if (entry == Entries.end())
    {
      if (FramesAdded > 0 || other == decoded.end())
      {
        continue; // compared from the first frame on, or not at all
      }
      Entries.push_back({ info, {}, {}, {} });
      Dropped.push_back(false);
      seen.push_back(false);
      entry = Entries.end() - 1;
    }
    const std::size_t e = static_cast<std::size_t>(entry - Entries.begin());
    if (Dropped[e] || other == decoded.end() || entry->Info.Type != info.Type ||
      entry->Info.Components != info.Components ||
      (!entry->TupleErrorsPerFrame.empty() && entry->TupleErrorsPerFrame.front().size() != static_cast<std::size_t>(values.Tuples)))
    {
      continue;
    }
    seen[e] = true;
    entry->Whole.Add(info, values, other->second);
    entry->Frames.emplace_back();
    entry->Frames.back().Add(info, values, other->second);
    entry->TupleErrorsPerFrame.push_back(TupleErrors(info, values, other->second));
  }
  for (std::size_t e = 0; e < Entries.size(); ++e)
  {
    if (!seen[e])
    {
      Dropped[e] = true;
      Entries[e].TupleErrorsPerFrame.clear();
    }
  }
  ++FramesAdded;
}

ArrayErrorSummary ArrayComparison::Compared::FrameSummary(std::size_t f) const
{
  ArrayErrorSummary s = Frames[f].Summary();
  s.Range = Whole.Summary().Range;
  s.MaxRelative = s.Range > 0.0 ? s.MaxAbsolute / s.Range : 0.0;
  s.PSNR = s.RMS > 0.0 ? 20.0 * std::log10(s.Range / s.RMS) : std::numeric_limits<double>::infinity();
  return s;
}

std::vector<const ArrayComparison::Compared*> ArrayComparison::Results() const
{
  std::vector<const Compared*> results;
  for (std::size_t e = 0; e < Entries.size(); ++e)
  {
    if (!Dropped[e])
    {
      results.push_back(&Entries[e]);
    }
  }
  return results;
}

} // namespace animgc
