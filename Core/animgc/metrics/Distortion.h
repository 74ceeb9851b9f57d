// Distortion metrics of chapter 5: non-perceptual (KG, ARMS, MSE, SNR, ...),
// STED (Vasa & Skala), DMPD (Torkhani et al.) and AISTED (the thesis's
// affine-invariant metric), globally, per frame and per vertex. See
// docs/METRICS.md for every definition and where the thesis is ambiguous.
#pragma once

#include "animgc/analysis/MeshGraph.h"
#include "animgc/methods/PcaCodec.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace animgc
{

struct DistortionOptions
{
  // Metric groups to compute; a group left out reports zeros.
  bool ComputeSTED = true;
  bool ComputeAISTED = true;
  bool ComputeDMPD = true;
  bool ComputeAHD = false; // eq. 5.2-5.4; off by default: a nearest-vertex search per vertex and frame
  // STED (section 5.3.3 a)
  int TopologicalDistance = 1;       // d
  int TemporalWindow = 5;            // w
  double TemporalEdgeOffset = 3e-4;  // d_t
  double TemporalWeight = 9.144e-5;  // c, the value the thesis quotes from the STED paper
  // AISTED (eq. 5.62): w < 0 means N_e / (N_e + N_v) (eq. 5.63)
  double AistedWeight = -1.0;
  // DMPD (section 5.3.3 b), Torkhani et al.'s constants
  double RoughnessConstant = 0.002;  // C_r
  double SpeedConstant = 0.002;      // C_s
  double AngleConstant = 3.14159265358979323846 / 32.0; // C_a
  double SpeedThreshold1 = 0.01;     // Th_1
  double SpeedThreshold2 = 0.05;     // Th_2
  double SlowSpeedWeight = 1.0;      // w_1^s
  double FastSpeedWeight = 0.3;      // w_2^s
  double FramePoolingExponent = 10.0; // pw
  double RoughnessWeight = 0.4;      // w_1
  double SpeedWeight = 0.5;          // w_2
  double AngleWeight = 0.1;          // w_3
};

struct DistortionReport
{
  // Global values.
  double KGError = 0, KGErrorTemporalMean = 0, ARMS = 0, RMS = 0, MaxError = 0, MSE = 0, SNR = 0;
  double STED = 0, STEDSpatial = 0, STEDTemporal = 0;
  double AISTED = 0, MEESpatial = 0, MEETemporal = 0, AistedWeight = 0;
  double DMPD = 0, SWSPD = 0, SPPD = 0, APD = 0;
  double AHD = 0; // when ComputeAHD

  // Per frame (N_f entries).
  Eigen::VectorXd FrameRMS;               // sqrt(mean_i |p - p~|^2), the terms of ARMS
  Eigen::VectorXd FrameSTEDSpatial;       // mean_i dev(i, f, d)
  Eigen::VectorXd FrameSTEDTemporal;      // mean_i ted(i, f, w); 0 in the last frame
  Eigen::VectorXd FrameSpatialEdgeError;  // se_err(f), eq. 5.57
  Eigen::VectorXd FrameTemporalEdgeError; // te_err(f), eq. 5.60; 0 in the first frame
  Eigen::VectorXd FrameRoughness;         // delta r_s^t(f), eq. 5.30
  Eigen::VectorXd FrameSpeed;             // delta s^t(f), eq. 5.34
  Eigen::VectorXd FrameAngle;             // delta a^t(f), eq. 5.37
  Eigen::VectorXd FrameHausdorff;         // symmetric vertex Hausdorff distance, eq. 5.2-5.4 (ComputeAHD)

  // Per vertex and frame (N_v x N_f).
  Eigen::MatrixXd VertexError;            // |p - p~|
  Eigen::MatrixXd STEDSpatialField;       // dev(i, f, d), eq. 5.17
  Eigen::MatrixXd STEDTemporalField;      // ted(i, f, w), eq. 5.21
  Eigen::MatrixXd AISTEDSpatialField;     // mean relative length error of the incident edges, aligned
  Eigen::MatrixXd AISTEDTemporalField;    // |el_t - el~_t| / (el_t + el~_t), aligned
  Eigen::MatrixXd DMPDRoughnessField;     // delta r_s(i, f), eq. 5.29
  Eigen::MatrixXd DMPDSpeedField;         // delta s(i, f), eq. 5.33
  Eigen::MatrixXd DMPDAngleField;         // delta a(i, f), eq. 5.36
};

class Communicator;

/// A process's share of a mesh distributed over the processes of a parallel
/// run. Each owned vertex must have its whole neighbourhood on this process
/// (ghost cells: at least TopologicalDistance layers); the other vertices
/// only complete neighbourhoods. Global values count the owned vertices and
/// the edges whose endpoint of smaller global id is owned, over all processes.
struct DistortionPiece
{
  Communicator* Comm = nullptr;
  std::vector<std::int64_t> GlobalIds; // of each local vertex
  std::vector<std::uint8_t> Owned;     // nonzero: this process counts the vertex
};

/// original, reconstructed: trajectory matrices B (N_v x 3N_f) of the same
/// size. With a piece: collective over its communicator; per-vertex fields
/// are this piece's, global and per-frame values the whole mesh's.
DistortionReport ComputeDistortion(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed,
  const MeshGraph& graph, const DistortionOptions& options, const ProgressCallback& progress = {},
  const DistortionPiece* piece = nullptr);

/// Largest distance between two rows of points (N x 3), exactly, pruned by
/// the triangle inequality around the bounding-box centre.
double PointSetDiameter(const Eigen::MatrixXd& points);

/// Largest distance from a point of `from` to its nearest point of `to`
/// (rows N x 3; eq. 5.3-5.4 on vertices), with a uniform grid over `to`.
double DirectedHausdorff(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to);

/// A similarity transform y = s R x + t.
struct Similarity
{
  double Scale = 1.0;
  Eigen::Matrix3d Rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d Translation = Eigen::Vector3d::Zero();
};
/// The (s, R, t) minimizing sum |to_i - (s R from_i + t)|^2 over the rows
/// (N x 3) (Umeyama's solution; thesis eq. 5.44-5.53). Identity when `from`
/// has no spread.
Similarity FitSimilarity(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to);

} // namespace animgc
