#include "animgc/Rate.h"

#include "animgc/Errors.h"

#include <cmath>

namespace animgc
{

void Rate::Validate(const std::string& method) const
{
  if (QuantizationBits < MinimumQuantizationBits || QuantizationBits > MaximumQuantizationBits)
  {
    throw InputError("QuantizationBits must be within " + std::to_string(MinimumQuantizationBits) + ".." +
      std::to_string(MaximumQuantizationBits) + " for " + method + ", got " + std::to_string(QuantizationBits));
  }
  if (!(EnergyThreshold >= 0.0 && EnergyThreshold <= 100.0))
  {
    throw InputError("EnergyThreshold must be within 0..100 percent for " + method);
  }
  if (Components < 0)
  {
    throw InputError("Components must not be negative for " + method);
  }
}

} // namespace animgc
