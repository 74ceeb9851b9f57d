/**
 * @class vtkAnimationCompression
 * @brief Compresses a whole time series and outputs the reconstruction
 * decoded from the real bitstream, with its error.
 *
 * On the first update the filter visits every input time step (the
 * pipeline loops with CONTINUE_EXECUTING), encodes the sequence exactly as
 * the .agc writer would, decodes the bytes again and caches the decoded
 * sequence. Later time requests are answered from the cache. The cache is
 * dropped when the input or a property changes.
 *
 * A vtkMultiBlockDataSet input is compressed as one mesh of its blocks
 * (each an object, numbered by the point and cell array BlockIndex); the
 * output is then that appended mesh.
 *
 * Output: the input at the requested time with its points replaced by the
 * reconstruction, a point array ReconstructionError (distance to the
 * original vertex) and field data BitsPerVertexFrame,
 * GeometryBitsPerVertexFrame, CompressedBytes, CompressionRatio, KGError,
 * KGErrorTemporalMean, MaxError, RMSError, NumberOfComponents and, for rate
 * control, SelectedEnergyThreshold, SelectedQuantizationBits,
 * CorrectedVertices and TargetMet. Each point or cell array coded under an
 * error bound (ArrayErrorBound) shows its decoded values, beside an array
 * <Name>Error: per tuple, the largest absolute error of its components
 * (serial runs; a parallel run shows the input's arrays).
 */
#ifndef vtkAnimationCompression_h
#define vtkAnimationCompression_h

#include "AnimGCFiltersModule.h"

#include <vtkPointSetAlgorithm.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace animgc
{
class CompressedSequence;
}

class vtkAnimGCCompressionSettings;

class ANIMGCFILTERS_EXPORT vtkAnimationCompression : public vtkPointSetAlgorithm
{
public:
  static vtkAnimationCompression* New();
  vtkTypeMacro(vtkAnimationCompression, vtkPointSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The compression properties (method, rate, rate control); never null.
  vtkGetObjectMacro(Settings, vtkAnimGCCompressionSettings);
  void SetSettings(vtkAnimGCCompressionSettings* settings);
  ///@}

  /// Includes the settings' modification time.
  vtkMTimeType GetMTime() override;

  ///@{
  /// What rate control chose and achieved in the last compression.
  double GetSelectedEnergyThreshold();
  int GetSelectedQuantizationBits();
  vtkIdType GetCorrectedVertices();
  int GetTargetMet();
  ///@}

  ///@{
  /// Figures of the last compression (valid after an update).
  vtkTypeUInt64 GetCompressedBytes();
  double GetBitsPerVertexFrame();
  double GetGeometryBitsPerVertexFrame();
  double GetCompressionRatio();
  double GetKGError();
  double GetKGErrorTemporalMean();
  double GetMaxError();
  double GetRMSError();
  int GetNumberOfComponentsUsed();
  ///@}

protected:
  vtkAnimationCompression();
  ~vtkAnimationCompression() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int ExecuteInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int ComputeInputUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  vtkAnimGCCompressionSettings* Settings = nullptr;

private:
  vtkAnimationCompression(const vtkAnimationCompression&) = delete;
  void operator=(const vtkAnimationCompression&) = delete;

  /// Encodes, decodes and measures the collected sequence.
  bool CompressCollected();
  /// CompressCollected of a parallel run: the pieces encoded together, the
  /// file shared, each process reconstructing its own points.
  bool CompressPiece();
  /// The arrays decoded under a bound, in place of the input's, each with
  /// <Name>Error (per tuple, the largest absolute error of its components).
  void AddDecodedArrays(const animgc::CompressedSequence& decoded, std::int64_t frame,
    const std::vector<std::int64_t>& pointFromFile, vtkPointSet* input, vtkPointSet* output);

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
