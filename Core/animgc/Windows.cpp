#include "animgc/Windows.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace animgc
{

std::uint64_t PhysicalMemoryBytes()
{
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long pageSize = sysconf(_SC_PAGESIZE);
  return pages > 0 && pageSize > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize) : 0;
}

double BudgetBytes(const WindowSettings& settings)
{
  return settings.MemoryBudget > 0.0 ? settings.MemoryBudget * 1024.0 * 1024.0
                                     : 0.5 * static_cast<double>(PhysicalMemoryBytes());
}

std::int64_t WindowFrames(const WindowSettings& settings, std::uint64_t bytesPerFrame, std::int64_t remainingFrames)
{
  if (settings.FramesPerWindow > 0)
  {
    return std::min(settings.FramesPerWindow, remainingFrames);
  }
  const double budget = BudgetBytes(settings);
  if (budget <= 0.0 || bytesPerFrame == 0)
  {
    return remainingFrames;
  }
  const double fits = std::floor(budget / (WindowBytesPerFrameBytes * static_cast<double>(bytesPerFrame)));
  return fits >= static_cast<double>(remainingFrames) ? remainingFrames : std::max<std::int64_t>(1, static_cast<std::int64_t>(fits));
}

} // namespace animgc
