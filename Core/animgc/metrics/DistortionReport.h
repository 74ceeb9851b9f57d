// The settings and the results of the distortion metrics of chapter 5
// (globally, per frame and per vertex); each metric family fills its part.
// See docs/METRICS.md for every definition and where the thesis is ambiguous.
#pragma once

#include <Eigen/Core>

#include <string>
#include <utility>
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

/// A figure by the name the outputs give it (a column of the Metrics
/// table, a field-data array, a CLI line).
struct NamedFigure
{
  std::string Name;
  double Value = 0.0;
};

/// The report's global figures, in the order of the outputs (AHD when it was computed).
inline std::vector<NamedFigure> GlobalFigures(const DistortionReport& r, bool withAHD)
{
  std::vector<NamedFigure> figures{ { "KGError", r.KGError }, { "KGErrorTemporalMean", r.KGErrorTemporalMean },
    { "ARMS", r.ARMS }, { "RMS", r.RMS }, { "MaxError", r.MaxError }, { "MSE", r.MSE }, { "SNR", r.SNR },
    { "STED", r.STED }, { "STEDSpatial", r.STEDSpatial }, { "STEDTemporal", r.STEDTemporal },
    { "AISTED", r.AISTED }, { "MEESpatial", r.MEESpatial }, { "MEETemporal", r.MEETemporal },
    { "AISTEDWeight", r.AistedWeight }, { "DMPD", r.DMPD }, { "SWSPD", r.SWSPD }, { "SPPD", r.SPPD },
    { "APD", r.APD } };
  if (withAHD)
  {
    figures.push_back({ "AHD", r.AHD });
  }
  return figures;
}

/// The report's per-frame columns (N_f values each), in the order of the
/// PerFrame table after its Time column.
inline std::vector<std::pair<const char*, const Eigen::VectorXd*>> FrameColumns(const DistortionReport& r, bool withAHD)
{
  std::vector<std::pair<const char*, const Eigen::VectorXd*>> columns{ { "RMS", &r.FrameRMS },
    { "STEDSpatial", &r.FrameSTEDSpatial }, { "STEDTemporal", &r.FrameSTEDTemporal },
    { "SpatialEdgeError", &r.FrameSpatialEdgeError }, { "TemporalEdgeError", &r.FrameTemporalEdgeError },
    { "DMPDRoughness", &r.FrameRoughness }, { "DMPDSpeed", &r.FrameSpeed }, { "DMPDAngle", &r.FrameAngle } };
  if (withAHD)
  {
    columns.emplace_back("HausdorffDistance", &r.FrameHausdorff);
  }
  return columns;
}

/// The report's per-vertex fields (N_v x N_f), by their point-array names.
inline std::vector<std::pair<const char*, const Eigen::MatrixXd*>> VertexFields(const DistortionReport& r)
{
  return { { "VertexError", &r.VertexError }, { "STEDSpatial", &r.STEDSpatialField },
    { "STEDTemporal", &r.STEDTemporalField }, { "AISTEDSpatial", &r.AISTEDSpatialField },
    { "AISTEDTemporal", &r.AISTEDTemporalField }, { "DMPDRoughness", &r.DMPDRoughnessField },
    { "DMPDSpeed", &r.DMPDSpeedField }, { "DMPDAngle", &r.DMPDAngleField } };
}

} // namespace animgc
