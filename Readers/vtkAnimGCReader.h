/**
 * @class vtkAnimGCReader
 * @brief Reads an AnimGC .agc file as a time series of vtkPolyData or
 * vtkUnstructuredGrid.
 *
 * RequestInformation publishes the original time values as TIME_STEPS.
 * The file is decoded once (basis, connectivity, arrays) and cached until
 * the file name or the file changes; each RequestData reconstructs only the
 * requested frame. The output has the input's data type, point order,
 * connectivity and arrays.
 */
#ifndef vtkAnimGCReader_h
#define vtkAnimGCReader_h

#include "AnimGCIOModule.h"

#include <vtkDataObjectAlgorithm.h>

#include <memory>

class ANIMGCIO_EXPORT vtkAnimGCReader : public vtkDataObjectAlgorithm
{
public:
  static vtkAnimGCReader* New();
  vtkTypeMacro(vtkAnimGCReader, vtkDataObjectAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);

  /// Whether the file looks like an AnimGC file (magic bytes); for ParaView's reader factory.
  static int CanReadFile(const char* fileName);

  ///@{
  /// Figures of the loaded file (valid after UpdateInformation); points and
  /// cells are those of its first block.
  vtkIdType GetNumberOfPoints();
  vtkIdType GetNumberOfCells();
  int GetNumberOfTimeSteps();
  /// Isomorphic blocks of the file (1 unless its connectivity changes).
  int GetNumberOfBlocks();
  double GetBitsPerVertexFrame();
  double GetGeometryBitsPerVertexFrame();
  vtkTypeUInt64 GetFileSize();
  ///@}

protected:
  vtkAnimGCReader();
  ~vtkAnimGCReader() override;

  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* FileName = nullptr;

private:
  vtkAnimGCReader(const vtkAnimGCReader&) = delete;
  void operator=(const vtkAnimGCReader&) = delete;

  /// Loads and decodes the file unless the cached copy is current.
  bool Load();

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
