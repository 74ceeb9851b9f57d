// How long work reports how far it has come.
#pragma once

#include <functional>

namespace animgc
{

/// Called with fractions in [0, 1], increasing.
using ProgressCallback = std::function<void(double)>;

/// Calls progress with value, if there is a callback.
inline void ReportProgress(const ProgressCallback& progress, double value)
{
  if (progress)
  {
    progress(value);
  }
}

} // namespace animgc
