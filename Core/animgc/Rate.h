// The rate settings every geometry method shares (thesis 2.2-2.4, 3.3):
// the eigenvalue energy to keep, or a fixed component count, and the bits
// of the quantizer (q_ref of eq. 2.15). Declared and range-checked here only.
#pragma once

#include <string>

namespace animgc
{

/// Fewest and most bits a quantized value may have (a component, the
/// reference, a basis or mean value).
constexpr int MinimumQuantizationBits = 2;
constexpr int MaximumQuantizationBits = 24;

struct Rate
{
  double EnergyThreshold = 99.9; // percent of the eigenvalue energy to keep
  int Components = 0;            // > 0: fixed count, overrides the threshold
  int QuantizationBits = 12;

  /// Throws InputError naming the setting outside its range; method names
  /// the geometry method in the message.
  void Validate(const std::string& method) const;
};

} // namespace animgc
