// Uniform scalar quantization of a range [minimum, maximum] into 2^bits levels.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace animgc
{

/// The largest level of a quantizer of the given bits.
inline std::uint32_t MaxLevelOf(int bits)
{
  return (std::uint32_t(1) << bits) - 1;
}

struct UniformQuantizer
{
  double Minimum = 0.0;
  double Maximum = 0.0;
  int Bits = 12;

  static UniformQuantizer ForValues(const double* values, std::size_t count, int bits);

  std::uint32_t MaxLevel() const { return MaxLevelOf(Bits); }
  double Step() const { return MaxLevel() > 0 ? (Maximum - Minimum) / MaxLevel() : 0.0; }
  /// Largest reconstruction error of a value inside the range: half a step.
  double ErrorBound() const { return 0.5 * Step(); }

  std::uint32_t Quantize(double value) const
  {
    const double step = Step();
    if (!(step > 0.0))
    {
      return 0;
    }
    const double level = std::round((value - Minimum) / step);
    if (level <= 0.0)
    {
      return 0;
    }
    return level >= MaxLevel() ? MaxLevel() : static_cast<std::uint32_t>(level);
  }
  double Dequantize(std::uint32_t level) const { return Minimum + Step() * level; }
};

} // namespace animgc
