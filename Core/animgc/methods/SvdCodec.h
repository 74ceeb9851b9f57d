// The spatio-temporally scalable SVD geometry (thesis chapter 3): B = U S W^T
// truncated to k singular triplets by energy; U's rows split into spatial
// layers (SpatialLayers) and predicted from the 1-ring below (eq. 3.19-3.20);
// W's rows split into dyadic temporal layers (eq. 3.21-3.23) and predicted
// bidirectionally (eq. 3.25). Chunk SVDB holds the base layer, one chunk
// SVDS per spatial and SVDT per temporal enhancement layer follows, in that
// order, so a file cut after any of them decodes to the layers it holds.
// Optional SVDQ chunks last refine every value by one bit each (quality
// scalability): a prefix gives a coarser quality at full resolution.
#pragma once

#include "animgc/Bytes.h"
#include "animgc/methods/ClusteredCodec.h"
#include "animgc/analysis/Pca.h"
#include "animgc/methods/SpatialLayers.h"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace animgc
{

struct SvdLayerSettings
{
  int SpatialLayers = 8;  // S
  int TemporalLayers = 4; // T
  int QualityLayers = 0;  // refinement bit planes after the layers (thesis future work v)
};

/// Temporal layer (1..T) of frame f (0-based): base frames are the
/// multiples of 2^(T-1), layer l adds the odd multiples of 2^(T-l).
int TemporalLayerOfFrame(std::int64_t f, int temporalLayers);
/// The frames of temporal layers 1..t, ascending.
std::vector<std::int64_t> FramesUpTo(std::int64_t numberOfFrames, int temporalLayers, int t);

/// Rate-independent part of the encoder: the spectrum of B (not centred,
/// eq. 3.1) and the spatial decomposition of the cells.
struct SvdModel
{
  PrincipalTrajectories Spectrum; // eigenvalues of B^T B = sigma^2; W in Basis
  SpatialLayers Spatial;
  int TemporalLayers = 4;
  int QualityLayers = 0;
};

/// With a share (a parallel run; collective): trajectories are this
/// process's rows and the spectrum is all processes' rows'; cells are not
/// read and Spatial is left to the caller (rank 0 decomposes the whole mesh).
SvdModel AnalyzeSvd(const Eigen::MatrixXd& trajectories, const Topology& cells, const SvdLayerSettings& layers,
  const RowShare* share = nullptr);

struct SvdEncoding
{
  Bytes Base;                  // SVDB
  std::vector<Bytes> Spatial;  // SVDS for layers 2..S
  std::vector<Bytes> Temporal; // SVDT for layers 2..T
  std::vector<Bytes> Quality;  // SVDQ for bit planes 1..Q
  Eigen::Index Components = 0;
  double RetainedEnergyPercent = 100.0;
  /// Per enhancement layer, how many residual levels are not zero (prediction quality).
  std::vector<std::int64_t> NonZeroSpatialResiduals;
  std::vector<std::int64_t> NonZeroTemporalResiduals;
};

/// With a share (collective): the model of AnalyzeSvd with the same share;
/// the layers are rank 0's, the other processes' are not a file's.
SvdEncoding EncodeSvdGeometry(
  const Eigen::MatrixXd& trajectories, const SvdModel& model, const Rate& rate, BitAllocation allocation, const RowShare* share = nullptr);

/// Decoded layers; rows of U and W of layers not (yet) decoded are zero.
class ScalableGeometry
{
public:
  /// Parses SVDB; spatial: the decomposition of the block's decoded cells.
  ScalableGeometry(ByteReader& base, SpatialLayers spatial, std::int64_t numberOfFrames);
  /// Adds the next spatial (SVDS) or temporal (SVDT) layer; they must come in order.
  void AddSpatialLayer(ByteReader& r);
  void AddTemporalLayer(ByteReader& r);
  /// Adds the next refinement bit plane (SVDQ), after every spatial and temporal layer.
  void AddQualityLayer(ByteReader& r);

  int SpatialLayerCount() const { return Spatial.Count; }
  int TemporalLayerCount() const { return TemporalLayers; }
  int DecodedSpatialLayers() const { return SpatialDecoded; }
  int DecodedTemporalLayers() const { return TemporalDecoded; }
  int QualityLayerCount() const { return QualityLayers; }
  int DecodedQualityLayers() const { return QualityDecoded; }
  /// Every spatial and temporal layer is decoded (refinement planes may be missing).
  bool Complete() const { return SpatialDecoded == Spatial.Count && TemporalDecoded == TemporalLayers; }
  const SpatialLayers& Decomposition() const { return Spatial; }
  std::int64_t NumberOfFrames() const { return Frames; }
  Eigen::Index Components() const { return Sigma.size(); }

  /// Positions (3 per point) of the given points at frame f; both must lie in
  /// decoded layers.
  void Points(const std::vector<std::int64_t>& points, std::int64_t f, double* xyz) const;
  /// The full reconstruction B~ = U S W^T as a PCA geometry with a zero mean.
  PcaGeometry Full() const;

private:
  Eigen::VectorXd ReadSigma(ByteReader& r, Eigen::Index k) const;

  SpatialLayers Spatial;
  int TemporalLayers = 1;
  std::int64_t Frames = 0;
  std::vector<int> Bits;
  std::vector<double> StepU, StepW, CentreU, CentreW;
  double SigmaMax = 0.0, SigmaStep = 0.0;
  Eigen::VectorXd Sigma;
  Eigen::MatrixXd U; // N_v x k
  Eigen::MatrixXd W; // 3N_f x k
  int QualityLayers = 0;
  int SpatialDecoded = 1;
  int TemporalDecoded = 1;
  int QualityDecoded = 0;
};

} // namespace animgc
