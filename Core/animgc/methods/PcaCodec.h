// The PCA geometry payload (chunk GPCA): quantized mean trajectory,
// eigen-trajectories and coefficients, each entropy coded.
#pragma once

#include "animgc/Progress.h"
#include "animgc/Rate.h"
#include "animgc/Bytes.h"
#include "animgc/analysis/Pca.h"
#include "animgc/coding/Quantizer.h"
#include "animgc/methods/CoefficientPrediction.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace animgc
{

/// What the decoder reconstructs from: B~ = 1 * Mean + Coefficients * Basis^T.
struct PcaGeometry
{
  Eigen::RowVectorXd Mean;      // 1 x 3N_f
  Eigen::MatrixXd Basis;        // 3N_f x c
  Eigen::MatrixXd Coefficients; // N_v x c

  Eigen::Index NumberOfPoints() const { return Coefficients.rows(); }
  Eigen::Index NumberOfFrames() const { return Mean.size() / 3; }
  /// Writes the N_v x 3 positions of frame f, row-major (x0 y0 z0 x1 ...).
  void FramePoints(Eigen::Index f, double* xyz) const;
  /// Points [first, first + count) alone, on the calling thread: a piece of
  /// a frame that several geometries (a file's clusters) share out; point
  /// v at xyz + 3 * destination[v], or at its own row when destination is null.
  /// roundToFloat: each coordinate rounded to float32 as it is written (a
  /// float32 file's output, without a second pass over the frame); float
  /// output (Coordinate = float) is rounded so.
  template <typename Coordinate>
  void FramePointsOf(Eigen::Index f, Eigen::Index first, Eigen::Index count, Coordinate* xyz,
    const std::int64_t* destination, bool roundToFloat = false) const;
  /// Points per piece when a frame is shared out over threads: big enough
  /// that a piece outweighs a thread's start (about 0.1 ms of products).
  static constexpr Eigen::Index PiecePoints = 1 << 14;
  Eigen::MatrixXd Trajectories() const;
};

struct PcaEncoding
{
  Bytes Payload;
  Eigen::Index Components = 0;
  double RetainedEnergyPercent = 100.0;
};

/// The spectrum the PCA codec selects components from: the principal
/// trajectories of B around its (unquantized) mean trajectory, all of them
/// or the leading ones need asks for (SpectrumNeed).
/// Stored: Eigen::MatrixXd or Eigen::MatrixXf (a float32 trajectory matrix, read as doubles).
template <typename Stored>
PrincipalTrajectories PcaSpectrum(const Stored& trajectories, const SpectrumNeed& need = {});

/// trajectories: B, N_v x 3N_f. The progress callback gets values in [0, 1].
/// spectrum: PcaSpectrum(trajectories) when already computed (rate control
/// encodes many times); the file is the same either way. With a
/// prediction, the levels are residuals of it (the file holds PRED).
/// decoded, if given, is set to the geometry a reader decodes from the
/// payload: the dequantized mean, basis and coefficients, value for value.
template <typename Stored>
PcaEncoding EncodePcaGeometry(const Stored& trajectories, const Rate& rate,
  const ProgressCallback& progress = {}, const PrincipalTrajectories* spectrum = nullptr,
  const GeometryPrediction& prediction = {}, PcaGeometry* decoded = nullptr);

/// The part of a GPCA payload that does not depend on the points: the
/// quantized mean and eigen-trajectories. Coefficients fitted to it
/// (FitPcaCoefficients) and coded with WriteQuantizedColumns complete it.
struct PcaModel
{
  ByteWriter Prefix;     // quantization bits, mean, component count, basis
  Eigen::VectorXd Mean;  // dequantized, 3N_f
  Eigen::MatrixXd Basis; // dequantized, 3N_f x c
  Eigen::Index Components = 0;
  double RetainedEnergyPercent = 100.0;
};

/// mean: the exact mean trajectory; spectrum: the principal trajectories
/// around it; predictInTime: PRED's temporal prediction of their levels.
PcaModel EncodePcaModel(
  const Eigen::VectorXd& mean, const PrincipalTrajectories& spectrum, const Rate& rate, bool predictInTime);

/// Coefficients of some rows of B for the model's dequantized mean and basis.
template <typename Stored>
Eigen::MatrixXd FitPcaCoefficients(const Stored& trajectories, const PcaModel& model);

/// Levels of each column of m for its quantizer, column after column; m is
/// replaced by the dequantized values.
std::vector<std::uint32_t> QuantizeColumns(Eigen::MatrixXd& m, const std::vector<UniformQuantizer>& quantizers);

/// Appends the columns' ranges and their levels (column-major), coded as
/// the coding says.
void WriteQuantizedColumns(const std::vector<UniformQuantizer>& quantizers, const std::vector<std::uint32_t>& levels,
  int bits, ByteWriter& out, const LevelCoding& coding);

/// Windows sharing the first block's coefficients (two passes; DECISIONS
/// "Windows sharing the first block's coefficients").
/// The key block: its coefficients are the given columns (N_v x c: the
/// whole sequence's leading directions, from a sketch), quantized first
/// and coded as prediction says; its mean and eigen-trajectories are
/// fitted to them (closed loop). A GPCA payload, read by DecodePcaGeometry.
/// coefficientBits: the coefficients' own bits (they serve every window
/// of the sequence; 0: the rate's, as GPCA's other matrices').
template <typename Stored>
PcaEncoding EncodePcaKeyGeometry(const Stored& trajectories, const Eigen::MatrixXd& columns, const Rate& rate,
  int coefficientBits = 0, const GeometryPrediction& prediction = {}, PcaGeometry* decoded = nullptr);

/// The columns as EncodePcaKeyGeometry codes them at these bits, dequantized.
Eigen::MatrixXd QuantizedCoefficients(const Eigen::MatrixXd& columns, int bits);

/// A block that takes the decoded coefficients of the key block blocksBack
/// blocks before it: its GPCS payload holds that count, then GPCA's bits,
/// mean, component count and eigen-trajectories (fitted to key's
/// coefficients, closed loop), no coefficients.
template <typename Stored>
PcaEncoding EncodePcaSharedGeometry(const Stored& trajectories, const PcaGeometry& key, std::uint32_t blocksBack,
  const Rate& rate, const GeometryPrediction& prediction = {}, PcaGeometry* decoded = nullptr);

/// The least squared error of B fitted to these coefficients (N_v x c)
/// with its own mean and eigen-trajectories, unquantized: what a block
/// sharing them leaves whatever its bits (projected off the centred
/// coefficients, whose near-dependent directions count once).
template <typename Stored>
double ResidualOffCoefficients(const Stored& trajectories, const Eigen::MatrixXd& coefficients);

/// A GPCS payload's first field: how many blocks before its own the key
/// block is (at least 1; FormatError otherwise).
std::uint32_t SharedCoefficientsBlocksBack(ByteReader& reader);

/// The rest of a GPCS payload, for key's decoded geometry (of as many
/// points, with at least the payload's components).
PcaGeometry DecodePcaSharedGeometry(ByteReader& reader, Eigen::Index numberOfPoints, Eigen::Index numberOfFrames,
  const GeometryPrediction& prediction, const PcaGeometry& key);

/// Decodes a GPCA payload for a sequence of the given size; prediction:
/// what the block's PRED says.
PcaGeometry DecodePcaGeometry(ByteReader& reader, Eigen::Index numberOfPoints, Eigen::Index numberOfFrames,
  const GeometryPrediction& prediction = {});

} // namespace animgc
