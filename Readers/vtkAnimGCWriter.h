/**
 * @class vtkAnimGCWriter
 * @brief Compresses every time step of a vtkPolyData or vtkUnstructuredGrid
 * input into one AnimGC .agc file.
 *
 * The writer asks its input for each time step in turn (the pipeline loops
 * with CONTINUE_EXECUTING), collects the sequence, encodes it with the chosen
 * geometry method and writes the file atomically (temporary file, then
 * rename). Connectivity, time values and every other array are stored
 * losslessly unless excluded by name.
 *
 * In a parallel run (pvbatch or pvserver with several processes) each
 * process keeps its own piece; the pieces are encoded together with PCA,
 * CPCA, S-CPCA, OPCA or SVD (their sums reduced across processes; M-OPCA
 * and G-PCA are refused) and process 0 writes the one file.
 */
#ifndef vtkAnimGCWriter_h
#define vtkAnimGCWriter_h

#include "AnimGCIOModule.h"

#include <vtkWriter.h>

#include <memory>

class vtkAnimGCCompressionSettings;
class vtkMultiProcessController;

class ANIMGCIO_EXPORT vtkAnimGCWriter : public vtkWriter
{
public:
  static vtkAnimGCWriter* New();
  vtkTypeMacro(vtkAnimGCWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);

  ///@{
  /// The compression properties (method, rate, rate control); never null.
  vtkGetObjectMacro(Settings, vtkAnimGCCompressionSettings);
  void SetSettings(vtkAnimGCCompressionSettings* settings);
  ///@}

  ///@{
  /// In situ (off by default): each write adds the input's current step
  /// instead of visiting every time step; each window of the settings'
  /// FramesPerWindow steps is encoded and appended to the file when full,
  /// and the file is complete on disk after each window. FinishAppending
  /// (or the writer's deletion) appends the last, partial window. Serial.
  vtkSetMacro(AppendSteps, vtkTypeBool);
  vtkGetMacro(AppendSteps, vtkTypeBool);
  vtkBooleanMacro(AppendSteps, vtkTypeBool);
  void FinishAppending();
  /// The windows appended to the file since appending started.
  int GetNumberOfWindowsAppended();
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
  /// Names of point, cell and field arrays to leave out of the file (all are kept by default).
  void AddExcludedPointArray(const char* name);
  void ClearExcludedPointArrays();
  void AddExcludedCellArray(const char* name);
  void ClearExcludedCellArrays();
  void AddExcludedFieldArray(const char* name);
  void ClearExcludedFieldArrays();
  ///@}

  ///@{
  /// Figures of the last file written.
  vtkTypeUInt64 GetCompressedBytes();
  double GetBitsPerVertexFrame();
  double GetGeometryBitsPerVertexFrame();
  double GetCompressionRatio();
  int GetNumberOfComponentsUsed();
  ///@}

  ///@{
  /// Errors of the last file written against its input, measured by the
  /// encoder on the decoded file (KG in percent, the others in the data's
  /// units); NaN after a parallel write, which does not decode its file.
  double GetKGError();
  double GetKGErrorTemporalMean();
  double GetMaxError();
  double GetRMSError();
  ///@}

protected:
  vtkAnimGCWriter();
  ~vtkAnimGCWriter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  vtkTypeBool ProcessRequest(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*);
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*);
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  void WriteData() override {}
  /// RequestData of a parallel run: collects this process's piece and,
  /// after the last step, encodes the pieces together (EncodeDistributed).
  /// After the sweep: the collected frames encoded and written (serial), or
  /// the processes' pieces (collective).
  bool WriteCollected();
  /// After a serial sweep: false, with an error, when a step the input gave
  /// empty (asked twice) lies between steps with points; warns about the
  /// steps that came only when asked again.
  bool CheckNoStepLost();
  bool WritePieces(vtkMultiProcessController* controller);
  void WarnAboutLeftOutArrays();
  /// RequestData with AppendSteps: the input's current step added (its
  /// data time, else the requested time, else its index as time).
  bool AppendCurrentStep(vtkInformationVector** inputVector);

  char* FileName = nullptr;
  vtkTypeBool AppendSteps = 0;
  vtkAnimGCCompressionSettings* Settings = nullptr;

private:
  vtkAnimGCWriter(const vtkAnimGCWriter&) = delete;
  void operator=(const vtkAnimGCWriter&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
