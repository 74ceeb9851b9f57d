/**
 * @class vtkAnimGCCompressionSettings
 * @brief The compression properties shared by vtkAnimGCWriter and
 * vtkAnimationCompression (one ParaView sub-proxy, exposed by both).
 */
#ifndef vtkAnimGCCompressionSettings_h
#define vtkAnimGCCompressionSettings_h

#include "AnimGCBridgeModule.h"

#include <vtkObject.h>

#include <map>
#include <set>
#include <string>

#ifndef __VTK_WRAP__
namespace animgc
{
struct EncoderOptions;
struct RateTarget;
}
#endif

class ANIMGCBRIDGE_EXPORT vtkAnimGCCompressionSettings : public vtkObject
{
public:
  static vtkAnimGCCompressionSettings* New();
  vtkTypeMacro(vtkAnimGCCompressionSettings, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The Core's methods (methods/MethodTable.cpp) by number, named without
  /// the hyphen (Core.Methods.TheBridgeEnumHasTheCoreNumbers ties them).
  enum Methods
  {
    PCA = 1,
    CPCA = 2,
    SCPCA = 3,
    OPCA = 4,
    MOPCA = 5,
    GPCA = 6,
    SVD = 7
  };
  ///@{
  /// Geometry codec: PCA, CPCA, S-CPCA (the default), OPCA (PCA per object)
  /// M-OPCA (objects tracked across blocks, each coded once) or G-PCA (one
  /// PCA over zero-padded blocks, the thesis's baseline) or SVD (the
  /// spatio-temporally scalable SVD of chapter 3).
  vtkSetClampMacro(Method, int, PCA, SVD);
  vtkGetMacro(Method, int);
  ///@}

  ///@{
  /// Percent of the eigenvalue energy the kept components must hold (used when Components is 0).
  vtkSetClampMacro(EnergyThreshold, double, 0.0, 100.0);
  vtkGetMacro(EnergyThreshold, double);
  ///@}

  ///@{
  /// Fixed number of principal components (per cluster); 0 chooses by EnergyThreshold.
  vtkSetClampMacro(Components, int, 0, VTK_INT_MAX);
  vtkGetMacro(Components, int);
  ///@}

  ///@{
  /// Bits of the quantizer (the strongest component's, with non-uniform
  /// allocation), clamped to the Core's range (animgc/Rate.h).
  virtual void SetQuantizationBits(int bits);
  vtkGetMacro(QuantizationBits, int);
  ///@}

  ///@{
  /// Number of clusters K of CPCA and S-CPCA.
  vtkSetClampMacro(NumberOfClusters, int, 1, 255);
  vtkGetMacro(NumberOfClusters, int);
  ///@}

  ///@{
  /// Bits per component: 0 uniform, 1 non-uniform by eigenvalue (eq. 2.15). CPCA and S-CPCA.
  vtkSetClampMacro(BitAllocation, int, 0, 1);
  vtkGetMacro(BitAllocation, int);
  ///@}

  ///@{
  /// How the PCA coefficients are coded: 0 none, 1 parallelogram, 2
  /// least-squares prediction along the mesh (animgc::CoefficientPrediction).
  /// PCA, CPCA, S-CPCA, OPCA.
  virtual void SetCoefficientPrediction(int prediction);
  vtkGetMacro(CoefficientPrediction, int);
  ///@}

  ///@{
  /// Seed of CPCA's random initial centres.
  vtkSetClampMacro(RandomSeed, int, 0, VTK_INT_MAX);
  vtkGetMacro(RandomSeed, int);
  ///@}

  ///@{
  /// S-CPCA's subtractive clustering radius r_a (r_b = 1.414 r_a).
  vtkSetClampMacro(SubtractiveRadius, double, 1e-6, 100.0);
  vtkGetMacro(SubtractiveRadius, double);
  ///@}

  ///@{
  /// Rate control (0 = off): the best file of at most TargetBitsPerVertexFrame
  /// (whole file), or the smallest file of at most TargetKGError (percent);
  /// both search EnergyThreshold and QuantizationBits, overriding them and
  /// Components. MaxVertexError bounds the distance of every decoded vertex
  /// from its original (corrections are stored for the vertices beyond it).
  vtkSetClampMacro(TargetBitsPerVertexFrame, double, 0.0, 1e6);
  vtkGetMacro(TargetBitsPerVertexFrame, double);
  vtkSetClampMacro(TargetKGError, double, 0.0, 1e6);
  vtkGetMacro(TargetKGError, double);
  vtkSetClampMacro(MaxVertexError, double, 0.0, 1e300);
  vtkGetMacro(MaxVertexError, double);
  ///@}

  ///@{
  /// OPCA: objects (connected components) with fewer points join their
  /// nearest object (0: every component is an object).
  vtkSetClampMacro(MinimumObjectPoints, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(MinimumObjectPoints, vtkIdType);
  ///@}

  ///@{
  /// M-OPCA: objects that never move farther than this are stored as one frame.
  vtkSetClampMacro(StaticTolerance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(StaticTolerance, double);
  ///@}

  ///@{
  /// On (default): the file keeps the input's point and cell order. Off:
  /// points and triangles are stored in the order of the connectivity coder,
  /// which needs no permutation (several times smaller connectivity); the
  /// reader then outputs that order. Only triangle meshes are reordered.
  vtkSetClampMacro(PreservePointOrder, int, 0, 1);
  vtkGetMacro(PreservePointOrder, int);
  vtkBooleanMacro(PreservePointOrder, int);
  ///@}

  ///@{
  /// SVD: the number of spatial layers (patch decimation passes + 1) and of
  /// dyadic temporal layers the file holds; the reader can show any prefix.
  vtkSetClampMacro(SpatialLayers, int, 1, 16);
  vtkGetMacro(SpatialLayers, int);
  vtkSetClampMacro(TemporalLayers, int, 1, 16);
  vtkGetMacro(TemporalLayers, int);
  /// SVD: refinement bit planes after the layers, each halving every value's
  /// quantization step (a file cut between them decodes at a coarser quality).
  vtkSetClampMacro(QualityLayers, int, 0, 16);
  vtkGetMacro(QualityLayers, int);
  ///@}

  ///@{
  /// Threads of the encoder (0: one per core), clamped to
  /// 0..animgc::MaximumThreads; the file does not depend on it.
  virtual void SetThreads(int threads);
  vtkGetMacro(Threads, int);
  ///@}

  ///@{
  /// Windows (animgc::WindowSettings): FramesPerWindow > 0 codes a block
  /// of more frames as windows of that many frames, each a block of the
  /// file; 0 takes the most frames that fit MemoryBudget (MiB; 0: half the
  /// machine's memory), the whole sequence when it fits. A serial write of
  /// several windows is encoded window by window during the time sweep.
  /// Both clamped to the Core's ranges (0..WindowSettings's maxima).
  virtual void SetFramesPerWindow(vtkIdType frames);
  vtkGetMacro(FramesPerWindow, vtkIdType);
  virtual void SetMemoryBudget(double mebibytes);
  vtkGetMacro(MemoryBudget, double);
  /// PCA with several windows: the writer reads the input twice and the
  /// windows after the first code no coefficients of their own.
  vtkSetMacro(ShareCoefficients, int);
  vtkGetMacro(ShareCoefficients, int);
  ///@}

  ///@{
  /// The point and cell arrays' errors: ArrayErrorBound is the largest error
  /// of any value as a fraction of its array's range over the sequence (0:
  /// every array exact); LosslessArrays are stored exactly; an absolute
  /// bound given to an array by name replaces the relative one.
  /// Clamped to 0..animgc::ArrayErrorSettings::MaximumRelative.
  virtual void SetArrayErrorBound(double fraction);
  vtkGetMacro(ArrayErrorBound, double);
  void AddLosslessArray(const char* name);
  void ClearLosslessArrays();
  void AddArrayAbsoluteError(const char* name, double bound);
  void ClearArrayAbsoluteErrors();
#ifndef __VTK_WRAP__
  /// The encoder's options and (when target is given) the rate target
  /// these settings make.
  animgc::EncoderOptions Options(animgc::RateTarget* target = nullptr);
  /// The names and bounds as the Core's encoder takes them.
  const std::set<std::string>& GetLosslessArrays() const { return this->LosslessArrays; }
  const std::map<std::string, double>& GetArrayAbsoluteErrors() const { return this->ArrayAbsoluteErrors; }
#endif
  ///@}

protected:
  vtkAnimGCCompressionSettings();
  ~vtkAnimGCCompressionSettings() override = default;

  // Set from animgc::UserOptions() and animgc::RateTarget{} in the constructor.
  int Method;
  double EnergyThreshold;
  int Components;
  int QuantizationBits;
  int NumberOfClusters;
  int BitAllocation;
  int CoefficientPrediction;
  int RandomSeed;
  double SubtractiveRadius;
  double TargetBitsPerVertexFrame;
  double TargetKGError;
  double MaxVertexError;
  int PreservePointOrder = 1; // the writer's and the filter's (vtkAnimGCEncoding's Compress)
  int Threads;
  vtkIdType FramesPerWindow;
  double MemoryBudget;
  int ShareCoefficients;
  vtkIdType MinimumObjectPoints;
  double StaticTolerance;
  int SpatialLayers;
  int TemporalLayers;
  int QualityLayers;
  double ArrayErrorBound;
  std::set<std::string> LosslessArrays;
  std::map<std::string, double> ArrayAbsoluteErrors;

private:
#ifndef __VTK_WRAP__
  /// visit(member, field) for each property and its field of the Core's options or target.
  template <typename Visit>
  void ForEachOption(Visit&& visit, animgc::EncoderOptions& o, animgc::RateTarget& t);
#endif
  vtkAnimGCCompressionSettings(const vtkAnimGCCompressionSettings&) = delete;
  void operator=(const vtkAnimGCCompressionSettings&) = delete;
};

#endif
