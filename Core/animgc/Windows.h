// Windows of frames (issue 32): how many frames of a block a writer holds
// before it encodes them as a block of the file, so that its memory is a
// window's, whatever the sequence's length.
#pragma once

#include <cstdint>

namespace animgc
{

struct WindowSettings
{
  /// > 0: a block of more frames is coded as windows of this many frames.
  std::int64_t FramesPerWindow = 0;
  /// With FramesPerWindow 0: the MiB a window and its encode may take (0:
  /// half the machine's memory); a sequence that fits is one window.
  double MemoryBudget = 0.0;
  /// PCA, a writer that can read its input twice: a first sweep sketches
  /// the sequence and the windows share the first one's coefficients
  /// (CoefficientSketch, BlockStreamEncoder::ShareCoefficients).
  bool ShareCoefficients = false;
  static constexpr std::int64_t MaximumFramesPerWindow = 1 << 30;
  static constexpr double MaximumMemoryBudget = 1 << 30; // MiB
};

/// The bytes a window costs per frame held, as multiples of the frame's own
/// raw bytes: the writer's peak above its pipeline measured 3.7-6.8x the
/// raw float32 points (BENCHMARKS "Encoder memory", the writer's table),
/// rounded up.
constexpr double WindowBytesPerFrameBytes = 7.0;

/// The machine's physical memory in bytes (0 when it cannot be told).
std::uint64_t PhysicalMemoryBytes();

/// The bytes a writer may take: MemoryBudget, else half the machine's
/// memory (0 when neither can be told).
double BudgetBytes(const WindowSettings& settings);

/// The frames of the next window of a block whose frames take
/// bytesPerFrame each, remainingFrames of the sequence left: FramesPerWindow
/// when set, else the most frames the budget holds (at least 1); never more
/// than remainingFrames.
std::int64_t WindowFrames(const WindowSettings& settings, std::uint64_t bytesPerFrame, std::int64_t remainingFrames);

} // namespace animgc
