/**
 * @class vtkAnimationDistortion
 * @brief Measures how a reconstructed mesh animation differs from the
 * original: KG error, ARMS, MSE, SNR, STED, AISTED and DMPD, globally, per
 * frame and as per-vertex fields (thesis chapter 5, docs/METRICS.md).
 *
 * Input 0 is the original, input 1 the reconstruction: two time series with
 * the same points, connectivity and time steps. The first update visits every
 * time step of both; the results are cached and later time requests only
 * attach the requested frame's fields.
 *
 * Output 0: the original at the requested time with the point arrays
 * VertexError, STEDSpatial, STEDTemporal, AISTEDSpatial, AISTEDTemporal,
 * DMPDRoughness, DMPDSpeed and DMPDAngle, and the global metrics as field
 * data. Output 1: a one-row vtkTable of the global metrics. Output 2: a
 * vtkTable with one row per frame.
 *
 * Every numeric point or cell array both inputs carry in every frame is
 * compared too (serial runs): the array <Name>Error (per tuple, the largest
 * absolute error of its components) on output 0, and <Name>MaxError,
 * <Name>MaxRelativeError (to the original's range over the sequence),
 * <Name>RMS and <Name>PSNR over the sequence (output 1) and per frame
 * (output 2).
 */
#ifndef vtkAnimationDistortion_h
#define vtkAnimationDistortion_h

#include "AnimGCFiltersModule.h"

#include <vtkDataObjectAlgorithm.h>

#include <memory>

#ifndef __VTK_WRAP__
namespace animgc
{
struct DistortionOptions;
}
#endif

class ANIMGCFILTERS_EXPORT vtkAnimationDistortion : public vtkDataObjectAlgorithm
{
public:
  static vtkAnimationDistortion* New();
  vtkTypeMacro(vtkAnimationDistortion, vtkDataObjectAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// STED parameters: topological distance d, temporal window w, temporal
  /// edge offset d_t and temporal weight c (eq. 5.16-5.23).
  vtkSetClampMacro(TopologicalDistance, int, 1, 10);
  vtkGetMacro(TopologicalDistance, int);
  vtkSetClampMacro(TemporalWindow, int, 1, 1000);
  vtkGetMacro(TemporalWindow, int);
  vtkSetClampMacro(TemporalEdgeOffset, double, 1e-12, 1.0);
  vtkGetMacro(TemporalEdgeOffset, double);
  vtkSetClampMacro(TemporalWeight, double, 0.0, 1e6);
  vtkGetMacro(TemporalWeight, double);
  ///@}

  ///@{
  /// Also compute the average Hausdorff distance AHD (eq. 5.2-5.4, between
  /// vertex sets, with a grid search); off by default.
  vtkSetMacro(ComputeAHD, vtkTypeBool);
  vtkGetMacro(ComputeAHD, vtkTypeBool);
  vtkBooleanMacro(ComputeAHD, vtkTypeBool);
  ///@}

  ///@{
  /// AISTED spatial weight w (eq. 5.62); negative: N_e / (N_e + N_v) (eq. 5.63).
  vtkSetClampMacro(AISTEDWeight, double, -1.0, 1.0);
  vtkGetMacro(AISTEDWeight, double);
  ///@}

  ///@{
  /// DMPD constants (section 5.3.3 b).
  vtkSetClampMacro(RoughnessConstant, double, 0.0, 1e6);
  vtkGetMacro(RoughnessConstant, double);
  vtkSetClampMacro(SpeedConstant, double, 0.0, 1e6);
  vtkGetMacro(SpeedConstant, double);
  vtkSetClampMacro(AngleConstant, double, 0.0, 10.0);
  vtkGetMacro(AngleConstant, double);
  vtkSetClampMacro(SpeedThreshold1, double, 0.0, 1e6);
  vtkGetMacro(SpeedThreshold1, double);
  vtkSetClampMacro(SpeedThreshold2, double, 0.0, 1e6);
  vtkGetMacro(SpeedThreshold2, double);
  vtkSetClampMacro(SlowSpeedWeight, double, 0.0, 1e6);
  vtkGetMacro(SlowSpeedWeight, double);
  vtkSetClampMacro(FastSpeedWeight, double, 0.0, 1e6);
  vtkGetMacro(FastSpeedWeight, double);
  vtkSetClampMacro(FramePoolingExponent, double, 0.0, 1000.0);
  vtkGetMacro(FramePoolingExponent, double);
  vtkSetClampMacro(RoughnessWeight, double, 0.0, 1.0);
  vtkGetMacro(RoughnessWeight, double);
  vtkSetClampMacro(SpeedWeight, double, 0.0, 1.0);
  vtkGetMacro(SpeedWeight, double);
  vtkSetClampMacro(AngleWeight, double, 0.0, 1.0);
  vtkGetMacro(AngleWeight, double);
  ///@}

protected:
  vtkAnimationDistortion();
  ~vtkAnimationDistortion() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  // Set from animgc::DistortionOptions{} in the constructor.
  int TopologicalDistance;
  int TemporalWindow;
  double TemporalEdgeOffset;
  double TemporalWeight;
  double AISTEDWeight;
  vtkTypeBool ComputeAHD;
  double RoughnessConstant;
  double SpeedConstant;
  double AngleConstant;
  double SpeedThreshold1;
  double SpeedThreshold2;
  double SlowSpeedWeight;
  double FastSpeedWeight;
  double FramePoolingExponent;
  double RoughnessWeight;
  double SpeedWeight;
  double AngleWeight;

private:
  vtkAnimationDistortion(const vtkAnimationDistortion&) = delete;
  void operator=(const vtkAnimationDistortion&) = delete;

  bool Measure();
#ifndef __VTK_WRAP__
  /// visit(member, field) for each property and its animgc::DistortionOptions field.
  template <typename Visit>
  void ForEachOption(Visit&& visit, animgc::DistortionOptions& o);
  animgc::DistortionOptions Options();
#endif

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
