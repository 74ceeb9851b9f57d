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
 * CorrectedVertices and TargetMet.
 */
#ifndef vtkAnimationCompression_h
#define vtkAnimationCompression_h

#include "AnimGCFiltersModule.h"

#include <vtkPointSetAlgorithm.h>

#include <memory>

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
  vtkGetMacro(SelectedEnergyThreshold, double);
  vtkGetMacro(SelectedQuantizationBits, int);
  vtkGetMacro(CorrectedVertices, vtkIdType);
  vtkGetMacro(TargetMet, int);
  ///@}

  ///@{
  /// Figures of the last compression (valid after an update).
  vtkGetMacro(CompressedBytes, vtkTypeUInt64);
  vtkGetMacro(BitsPerVertexFrame, double);
  vtkGetMacro(GeometryBitsPerVertexFrame, double);
  vtkGetMacro(CompressionRatio, double);
  vtkGetMacro(KGError, double);
  vtkGetMacro(KGErrorTemporalMean, double);
  vtkGetMacro(MaxError, double);
  vtkGetMacro(RMSError, double);
  vtkGetMacro(NumberOfComponentsUsed, int);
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
  double SelectedEnergyThreshold = 0.0;
  int SelectedQuantizationBits = 0;
  vtkIdType CorrectedVertices = 0;
  int TargetMet = 1;

  vtkTypeUInt64 CompressedBytes = 0;
  double BitsPerVertexFrame = 0.0;
  double GeometryBitsPerVertexFrame = 0.0;
  double CompressionRatio = 0.0;
  double KGError = 0.0;
  double KGErrorTemporalMean = 0.0;
  double MaxError = 0.0;
  double RMSError = 0.0;
  int NumberOfComponentsUsed = 0;

private:
  vtkAnimationCompression(const vtkAnimationCompression&) = delete;
  void operator=(const vtkAnimationCompression&) = delete;

  /// Encodes, decodes and measures the collected sequence.
  bool CompressCollected();
  /// CompressCollected of a parallel run: the pieces encoded together, the
  /// file shared, each process reconstructing its own points.
  bool CompressPiece();

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
