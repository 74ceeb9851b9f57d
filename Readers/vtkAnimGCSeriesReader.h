/**
 * @class vtkAnimGCSeriesReader
 * @brief A time series of VTK XML files (.vtp, .vtu, .vti, ...) read ahead on every core.
 *
 * Gives the file of the requested time step, as ParaView's PVD reader does
 * for a one-part collection; the files after it are read at the same time,
 * one XML reader per thread, while a sweep (the AnimGC writer's) moves
 * forward. It holds at most two files per thread. The `animgc` command line
 * uses it for a .pvd whose files are VTK XML files, where reading was most
 * of the time.
 */
#ifndef vtkAnimGCSeriesReader_h
#define vtkAnimGCSeriesReader_h

#include "AnimGCIOModule.h"

#include <vtkDataObjectAlgorithm.h>

#include <memory>

class ANIMGCIO_EXPORT vtkAnimGCSeriesReader : public vtkDataObjectAlgorithm
{
public:
  static vtkAnimGCSeriesReader* New();
  vtkTypeMacro(vtkAnimGCSeriesReader, vtkDataObjectAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The files in time order, one per step.
  void AddFileName(const char* fileName);
  void RemoveAllFileNames();
  /// Their time values, strictly increasing; without them the steps are 0, 1, ...
  void AddTimeValue(double time);
  void RemoveAllTimeValues();

  /// Reading threads; 0: one per core (clamped to the Core's MaximumThreads).
  void SetThreads(int threads);
  vtkGetMacro(Threads, int);

  /// How many files were read so far (for tests: each once in a forward sweep).
  vtkIdType GetNumberOfFilesRead();

protected:
  vtkAnimGCSeriesReader();
  ~vtkAnimGCSeriesReader() override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Threads = 0;

private:
  vtkAnimGCSeriesReader(const vtkAnimGCSeriesReader&) = delete;
  void operator=(const vtkAnimGCSeriesReader&) = delete;
  /// Reads the steps from first on that the window lacks, on the threads; false with an error.
  bool ReadAhead(std::size_t first);
  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
