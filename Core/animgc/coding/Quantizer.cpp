#include "animgc/coding/Quantizer.h"

#include <algorithm>

namespace animgc
{

UniformQuantizer UniformQuantizer::ForValues(const double* values, std::size_t count, int bits)
{
  UniformQuantizer q;
  q.Bits = bits;
  if (count > 0)
  {
    const auto range = std::minmax_element(values, values + count);
    q.Minimum = *range.first;
    q.Maximum = *range.second;
  }
  return q;
}

} // namespace animgc
