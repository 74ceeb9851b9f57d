// The error of a decoded array against its original: per tuple (what the
// <Name>Error arrays show) and over frames (the Distortion tables, compare).
#pragma once

#include "animgc/Sequence.h"
#include "animgc/metrics/DistortionReport.h"

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace animgc
{

/// Absolute error of each tuple of decoded against original (same layout):
/// the largest over its components, the measure the error bound holds.
/// A NaN restored as NaN and an infinity restored exactly count 0; any other
/// change of a non-finite value counts infinity.
std::vector<double> TupleErrors(const ArrayInfo& info, const ArrayValues& original, const ArrayValues& decoded);

struct ArrayErrorSummary
{
  std::int64_t Values = 0;
  double MaxAbsolute = 0.0;
  double Range = 0.0;       // of the original's finite values
  double MaxRelative = 0.0; // MaxAbsolute / Range (0 when the range is 0)
  double RMS = 0.0;         // over the finite values
  double PSNR = std::numeric_limits<double>::infinity(); // 20 log10(Range / RMS), in dB
};

/// Sums the errors of frames of one array (a frame at a time).
class ArrayErrorAccumulator
{
public:
  void Add(const ArrayInfo& info, const ArrayValues& original, const ArrayValues& decoded);
  ArrayErrorSummary Summary() const;

private:
  std::int64_t Count = 0;
  double SquaredSum = 0.0;
  double Largest = 0.0;
  double Lowest = std::numeric_limits<double>::infinity();
  double Highest = -std::numeric_limits<double>::infinity();
};

/// The arrays two time series both carry (same association, name, type,
/// components and tuples in every frame), compared frame by frame.
class ArrayComparison
{
public:
  using Arrays = std::vector<std::pair<ArrayInfo, ArrayValues>>;
  /// The next frame of both series; an array missing from one frame, or
  /// changing its layout, leaves the comparison.
  void AddFrame(const Arrays& original, const Arrays& decoded);

  struct Compared
  {
    ArrayInfo Info;
    ArrayErrorAccumulator Whole;
    std::vector<ArrayErrorAccumulator> Frames;
    std::vector<std::vector<double>> TupleErrorsPerFrame; // TupleErrors of each frame
    /// Frame f's summary, relative figures against the whole sequence's range.
    ArrayErrorSummary FrameSummary(std::size_t f) const;
  };
  /// The arrays compared in every frame added.
  std::vector<const Compared*> Results() const;

private:
  std::vector<Compared> Entries;
  std::vector<bool> Dropped;
  std::size_t FramesAdded = 0;
};

/// An array's figures by name (<Name>MaxError, ...), in the order of the outputs.
inline std::vector<NamedFigure> ArrayFigures(const std::string& array, const ArrayErrorSummary& s)
{
  return { { array + "MaxError", s.MaxAbsolute }, { array + "MaxRelativeError", s.MaxRelative },
    { array + "RMS", s.RMS }, { array + "PSNR", s.PSNR } };
}

} // namespace animgc
