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
 *
 * SVD files are scalable: SpatialLayer and TemporalLayer (0 = all) choose a
 * coarser level of detail, reconstructed from the cached decoded layers.
 * At a lower spatial layer the output is that layer's points (with their
 * point arrays and a point array OriginalPointId) on its simplified
 * triangles; cell arrays are left out, the triangles being new. At a lower
 * temporal layer TIME_STEPS lists only that layer's frames. A file cut
 * inside or after its enhancement layers shows the layers it holds, with a
 * warning.
 *
 * In a parallel run (pvbatch, pvserver with MPI) the reader honours piece
 * requests: piece k of N holds the k-th contiguous range of cells (VTK's
 * piece extraction, with the ghost levels asked for) and only the points of
 * those cells are reconstructed, with OriginalPointId giving each one's
 * index in the whole mesh. The file is still read whole on every process.
 * A coarse spatial layer is shown whole by the first process.
 */
#ifndef vtkAnimGCReader_h
#define vtkAnimGCReader_h

#include "AnimGCIOModule.h"

#include <vtkDataObjectAlgorithm.h>

#include <memory>
#include <vector>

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
  /// SVD files: the level of detail to output, 1 (coarsest) up to the file's
  /// layer count; 0 (default) or more than the file holds gives all it holds.
  /// Other methods ignore them.
  vtkSetClampMacro(SpatialLayer, int, 0, 255);
  vtkGetMacro(SpatialLayer, int);
  vtkSetClampMacro(TemporalLayer, int, 0, 255);
  vtkGetMacro(TemporalLayer, int);
  ///@}

  ///@{
  /// Layers of the loaded file's SVD geometry (first block; 1 for other methods).
  int GetNumberOfSpatialLayers();
  int GetNumberOfTemporalLayers();
  ///@}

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
  int SpatialLayer = 0;
  int TemporalLayer = 0;

private:
  vtkAnimGCReader(const vtkAnimGCReader&) = delete;
  void operator=(const vtkAnimGCReader&) = delete;

  /// Loads and decodes the file unless the cached copy is current.
  bool Load();
  /// The frames (file indices) of the chosen temporal layer.
  std::vector<std::int64_t> VisibleFrames() const;
  /// The spatial layer block b is shown at, or 0 for its full geometry.
  int ShownSpatialLayer(std::size_t b) const;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
