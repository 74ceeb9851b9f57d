// What the fuzzer does with each input, shared with the regression test
// that replays the inputs it once crashed on (Testing/Fuzz/regressions).
#pragma once

#include "animgc/file/FileReader.h"
#include "animgc/Errors.h"
#include "animgc/methods/SpatialLayers.h"

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

namespace animgc::fuzz
{
/// Decodes a file and does with it what a reader does: frames, arrays, SVD layers.
inline void Exercise(const CompressedFile& file)
{
  for (const CompressedSequence& block : file.Blocks)
  {
    const std::int64_t n = block.Header.NumberOfPoints;
    std::vector<double> xyz(static_cast<std::size_t>(3 * n));
    for (std::int64_t f : { std::int64_t(0), block.NumberOfFrames() - 1 })
    {
      if (block.HasFullGeometry() && n > 0)
      {
        block.FramePoints(f, xyz.data());
      }
      for (std::size_t a = 0; a < block.Arrays.size(); ++a)
      {
        (void)block.ArrayAt(a, f);
      }
    }
    if (block.Scalable)
    {
      const ScalableGeometry& g = *block.Scalable;
      const std::vector<std::int64_t> base = g.Decomposition().PointsUpTo(1);
      std::vector<double> coarse(3 * base.size());
      g.Points(base, 0, coarse.data());
      (void)LayerTopology(block.Cells(), g.Decomposition(), 1, base);
    }
  }
}

/// True if the bytes decode; false if they are refused with a FormatError.
/// Anything else (another exception, a crash) is a bug.
inline bool DecodeAndExercise(const std::uint8_t* data, std::size_t size)
{
  bool decoded = true;
  try
  {
    Exercise(CompressedFile::FromBytes(Bytes(data, data + size)));
  }
  catch (const FormatError&)
  {
    decoded = false;
  }
  // The reader's way: opened with the later blocks' geometry deferred, each
  // decoded when asked for; it must refuse what the above refused, no other way.
  try
  {
    CompressedFile opened = CompressedFile::Open(std::make_shared<const Bytes>(data, data + size));
    for (std::size_t b = 0; b < opened.Blocks.size(); ++b)
    {
      opened.DecodeBlock(b);
    }
    Exercise(opened);
    if (!decoded)
    {
      throw std::logic_error("a file refused whole decodes block by block");
    }
  }
  catch (const FormatError&)
  {
    if (decoded)
    {
      throw std::logic_error("a file decoded whole is refused block by block");
    }
  }
  return decoded;
}
} // namespace animgc::fuzz
