/**
 * @class vtkAnimationSegmentation
 * @brief Cuts a block-isomorphic time series into isomorphic blocks and
 * finds, tracks and flags the objects in them (thesis chapter 4).
 *
 * On the first update the filter visits every input time step. A new block
 * starts whenever the point count, the cell count or the connectivity
 * changes (compared exactly). Objects are the connected components of each
 * block; they are tracked across blocks by shape (same points, cells and
 * connectivity in their own numbering) and nearness (RMS distance between
 * the last frame an object was seen in and the new block's first frame), so
 * an object that leaves and comes back keeps its identity. Objects smaller
 * than MinimumObjectPoints join the nearest larger object of their block;
 * objects that never move farther than StaticTolerance are static.
 *
 * Output 0: the input at the requested time with point arrays ObjectId
 * (within the block), UniqueObjectId (tracked) and StaticObject (1 on
 * static objects), cell array ObjectId (-1 for cells without points) and
 * field data BlockId. Output 1: a table with one row per block: BlockId,
 * FirstTimeIndex, LastTimeIndex, NumberOfPoints, NumberOfCells,
 * NumberOfObjects.
 *
 * In a parallel run each process segments its piece (global point ids
 * needed): the objects are the whole mesh's connected components, merged
 * across pieces and numbered as in a serial run; the connectivity must not
 * change and MinimumObjectPoints must be 0. The table is on the first process.
 */
#ifndef vtkAnimationSegmentation_h
#define vtkAnimationSegmentation_h

#include "AnimGCFiltersModule.h"

#include <vtkPointSetAlgorithm.h>

#include <memory>

class vtkPointSet;

class ANIMGCFILTERS_EXPORT vtkAnimationSegmentation : public vtkPointSetAlgorithm
{
public:
  static vtkAnimationSegmentation* New();
  vtkTypeMacro(vtkAnimationSegmentation, vtkPointSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// An object is static when none of its points moves farther than this
  /// from where it was in the object's first frame (default 0: exactly still).
  vtkSetClampMacro(StaticTolerance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(StaticTolerance, double);
  ///@}

  ///@{
  /// Objects with fewer points join the nearest object with at least this
  /// many (default 0: every connected component is an object).
  vtkSetClampMacro(MinimumObjectPoints, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(MinimumObjectPoints, vtkIdType);
  ///@}

protected:
  vtkAnimationSegmentation();
  ~vtkAnimationSegmentation() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int ExecuteInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int ComputeInputUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double StaticTolerance = 0.0;
  vtkIdType MinimumObjectPoints = 0;

  /// RequestData of a parallel run until the segmentation is done: collects
  /// the piece's frames, then segments the pieces together (PieceSegmenter).
  bool SegmentPiece(vtkPointSet* input, vtkInformation* request);

private:
  vtkAnimationSegmentation(const vtkAnimationSegmentation&) = delete;
  void operator=(const vtkAnimationSegmentation&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
