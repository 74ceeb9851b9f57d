// How long work reports how far it has come.
#pragma once

#include <functional>

namespace animgc
{

/// Called with fractions in [0, 1], increasing.
using ProgressCallback = std::function<void(double)>;

} // namespace animgc
