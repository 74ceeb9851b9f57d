// The pipeline mechanics of AnimGC's filters: visiting every time step of
// an input (ParaView 5.11 has no vtkTemporalAlgorithm), answering requested
// times from a cache, and their outputs. Not wrapped.
#ifndef vtkAnimGCPipeline_h
#define vtkAnimGCPipeline_h

#include "AnimGCBridgeModule.h"

#include <cstddef>
#include <vector>

class vtkDataObject;
class vtkInformation;
class vtkInformationVector;
class vtkMultiProcessController;

namespace animgc
{
namespace bridge
{

/// Index of the time step a dataset holds (its DATA_TIME_STEP), 0 when untimed.
ANIMGCBRIDGE_EXPORT std::size_t DataTimeIndex(vtkDataObject* data, const std::vector<double>& times);

/// RequestDataObject of the filters: output 0 of the input's type, the
/// other outputs vtkTables. Returns false without an input.
ANIMGCBRIDGE_EXPORT bool CreateDataSetAndTableOutputs(vtkInformationVector** inputVector, vtkInformationVector* outputVector);

/// Drives an algorithm through every time step of its input(s) with the
/// pipeline's CONTINUE_EXECUTING loop (ParaView 5.11 has no
/// vtkTemporalAlgorithm): Reset in RequestInformation, RequestCurrent in
/// RequestUpdateExtent, Advance after each step's RequestData.
class ANIMGCBRIDGE_EXPORT TimeStepSweep
{
public:
  /// times: the input's TIME_STEPS; empty for an untimed input (one step).
  void Reset(std::vector<double> times);
  const std::vector<double>& Times() const { return StepTimes; }
  std::size_t NumberOfSteps() const { return StepTimes.empty() ? 1 : StepTimes.size(); }
  std::size_t Index() const { return Current; }
  double Time() const { return StepTimes.empty() ? 0.0 : StepTimes[Current]; }
  /// Sets UPDATE_TIME_STEP of an input to the step being visited.
  void RequestCurrent(vtkInformation* inputInfo) const;
  /// Moves to the next step; returns true, with CONTINUE_EXECUTING set,
  /// while steps remain.
  bool Advance(vtkInformation* request);
  /// After the last step: returns true, with CONTINUE_EXECUTING set, when the
  /// downstream request was for another step, so that one more pass brings
  /// the input at the requested time.
  bool ContinueForRequestedTime(vtkInformation* request, vtkInformation* outputInfo) const;
  /// Ends the loop: clears CONTINUE_EXECUTING and rewinds.
  void Stop(vtkInformation* request);
  /// After the last step: the sweep starts over at the first step (CONTINUE_EXECUTING set).
  void Rewind(vtkInformation* request);
  /// Asks for the current step again by way of a neighbouring one (with
  /// CONTINUE_EXECUTING set): a file series reader re-executed on the same
  /// file without reading its information again gives an empty output
  /// (ParaView 5.11's over vtkAVSucdReader), and moving to another file
  /// and back makes it read. False when the step was retried already or
  /// there is no other step.
  bool Retry(vtkInformation* request);
  /// Whether this pass brings the neighbouring step of a retry (its data is not the sweep's).
  bool OnDetour() const { return Detour; }
  /// After the neighbouring step's pass: the current step once more (CONTINUE_EXECUTING set).
  void EndDetour(vtkInformation* request);
  /// Whether the current step is being visited a second time.
  bool Retried() const { return RetriedStep == Current; }

private:
  std::vector<double> StepTimes;
  std::size_t Current = 0;
  bool Detour = false;
  std::size_t RetriedStep = static_cast<std::size_t>(-1);
};

/// Sets UPDATE_TIME_STEP of an input to the time requested downstream, if any.
ANIMGCBRIDGE_EXPORT void ForwardRequestedTime(vtkInformation* outputInfo, vtkInformation* inputInfo);

/// Time values an input publishes (TIME_STEPS), or an empty list.
ANIMGCBRIDGE_EXPORT std::vector<double> InputTimeSteps(vtkInformation* inputInfo);

/// Index of the time step for a requested time: the last step at or before
/// it (ParaView's convention), clamped to the range.
ANIMGCBRIDGE_EXPORT std::size_t TimeIndex(const std::vector<double>& times, double requested);

/// What the filters that visit every time step once and then answer each
/// time from what they cached share: the sweep over the input's steps and,
/// in a parallel run, the process controller.
struct ANIMGCBRIDGE_EXPORT TemporalCache
{
  TimeStepSweep Sweep;
  vtkMultiProcessController* Controller = nullptr; // a parallel run's; nullptr in a serial one
  /// RequestInformation: start over with the input's time steps.
  void Restart(vtkInformationVector** inputVector);
  /// RequestUpdateExtent: the step being visited, or, once cached, the time
  /// requested downstream.
  void RequestUpdate(bool cached, vtkInformationVector** inputVector, vtkInformationVector* outputVector) const;
};

} // namespace bridge
} // namespace animgc

#endif
