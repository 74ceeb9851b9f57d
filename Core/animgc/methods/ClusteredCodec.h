// Clustered PCA geometry (chunk CPCA): CPCA (Sattler et al., thesis 2.3),
// S-CPCA (thesis 2.4) and OPCA (thesis 4.4, the objects as fixed clusters)
// share this payload; they differ in how the clusters are found. Non-uniform bits per component (eq. 2.13-2.15) and block
// arithmetic coding of levels grouped by equal bits (section 2.4).
#pragma once

#include "animgc/analysis/Clustering.h"
#include "animgc/analysis/Pca.h"
#include "animgc/methods/CoefficientPrediction.h"
#include "animgc/methods/PcaCodec.h"
#include "animgc/metrics/KGError.h"

#include <Eigen/Core>

#include <functional>
#include <map>
#include <mutex>
#include <tuple>
#include <optional>
#include <vector>

namespace animgc
{

enum class Clusterer : std::uint8_t
{
  ReconstructionError = 0, // CPCA: random centres, assignment by eq. 2.8
  Subtractive = 1,         // S-CPCA: subtractive centres, then K-means
  Fixed = 2,               // OPCA: the clusters are given (the objects)
};

enum class BitAllocation : std::uint8_t
{
  Uniform = 0,
  NonUniform = 1,
};

struct ClusteredSettings
{
  Clusterer Method = Clusterer::Subtractive;
  int Clusters = 5;                // K
  SubtractiveOptions Subtractive;  // S-CPCA
  std::uint64_t RandomSeed = 1;    // CPCA
  int MaxIterations = 30;
  double Tolerance = 1e-3;         // CPCA: relative change of the mean reconstruction error
  std::vector<int> Labels;         // Fixed: the cluster of each vertex, 0 .. K-1 (K is then ignored)
  // Subtractive, serial: a previous clustering of the same points (the
  // window before, of the same mesh) that K-means starts from, in place of
  // subtractive centres; ignored unless it labels every row with 0 .. K-1
  // and leaves no cluster empty.
  std::vector<int> SeedLabels;
  // The rates the analysis will be encoded at, so that each cluster keeps
  // only the basis vectors they can select: those that reach KeptEnergy
  // percent, and at least KeptComponents. The default keeps them all (an
  // analysis encoded at any rate, as in a rate sweep).
  double KeptEnergy = 100.0;
  int KeptComponents = 0;
};

/// The part of a spectrum those rates can select (KeptEnergy, KeptComponents):
/// what the clusters' spectra, and PCA's of the whole sequence, resolve.
inline SpectrumNeed SelectableSpectrum(const ClusteredSettings& s)
{
  return SpectrumNeed{ s.KeptEnergy, s.KeptComponents };
}

/// The rate-independent part of the encoder: clusters and their spectra.
struct ClusterModel
{
  struct Cluster
  {
    std::vector<std::int64_t> Members;
    Eigen::RowVectorXd Mean;   // the members' mean trajectory (of all processes' members)
    PrincipalTrajectories Pca; // of the members' trajectories around their mean
  };
  std::vector<int> Labels;
  std::vector<Cluster> Clusters;
  int Iterations = 0;
};

/// With a share (a parallel run; collective): trajectories are this
/// process's rows, the labels (given or found) and members its own, the
/// spectra the whole sequence's clusters'.
/// Stored: Eigen::MatrixXd or Eigen::MatrixXf (a float32 trajectory matrix, read as doubles).
template <typename Stored>
ClusterModel AnalyzeClusters(const Stored& trajectories, const ClusteredSettings& settings,
  const ProgressCallback& progress = {}, const RowShare* share = nullptr);

/// Bits per component by eq. 2.15 for descending eigenvalues; components
/// that would get fewer than MinimumQuantizationBits are dropped (the result is shorter).
std::vector<int> AllocateBits(const Eigen::VectorXd& eigenvalues, int referenceBits, BitAllocation allocation);

struct ClusteredEncoding
{
  Bytes Payload;
  std::vector<int> ComponentsPerCluster;
  /// With ClusterTrials: the clusters' errors, added in cluster order
  /// (SquaredError and MaxError; the spreads are the caller's).
  ErrorSummary Errors;
};

/// Decoded clustered geometry; plain PCA decodes to one cluster of all vertices.
struct ClusteredGeometry
{
  std::vector<int> Labels;
  std::vector<std::vector<std::int64_t>> Members;
  std::vector<PcaGeometry> Clusters;
  Eigen::Index NumberOfPoints = 0;
  Eigen::Index NumberOfFrames = 0;

  static ClusteredGeometry FromPca(PcaGeometry pca);
  /// roundToFloat: as PcaGeometry::FramePointsOf's.
  void FramePoints(Eigen::Index f, double* xyz, bool roundToFloat = false) const;
  /// The same rounded to float32 and written as such (a float32 file's output).
  void FramePoints(Eigen::Index f, float* xyz) const;
  /// The geometry of the given points (ascending) alone: their coefficient
  /// rows gathered, so that a frame of them is one product per cluster.
  ClusteredGeometry Restricted(const std::vector<std::int64_t>& points) const;
  Eigen::MatrixXd Trajectories() const;
  int TotalComponents() const;
};

/// The clusters a rate search coded, kept for its later trials. A
/// cluster's part of the payload, and so its decoded geometry, depends on
/// the rate's reference bits and the cluster's bits per component alone:
/// a trial that gives it the same ones copies its bytes and errors instead
/// of fitting, coding and measuring it again (a bisection's late steps
/// change the components of a few clusters). For one trajectory matrix,
/// model, allocation and prediction; it may be used from several threads.
class ClusterTrials
{
public:
  /// The errors of a cluster's decoded geometry, whose rows are the given
  /// members of the sequence (SquaredError and MaxError are read).
  using Measure =
    std::function<ErrorSummary(const PcaGeometry& decoded, const std::vector<std::int64_t>& members)>;
  struct Coded
  {
    Bytes Payload;
    ErrorSummary Errors;
  };
  explicit ClusterTrials(Measure measure)
    : MeasureCluster(std::move(measure))
  {
  }
  /// What an earlier trial coded for the cluster at these bits, or null.
  const Coded* Find(std::size_t cluster, int referenceBits, const std::vector<int>& bits) const;
  ErrorSummary MeasureOf(const PcaGeometry& decoded, const std::vector<std::int64_t>& members) const
  {
    return MeasureCluster(decoded, members);
  }
  /// Measures a cluster just coded and keeps it; its errors.
  ErrorSummary Add(std::size_t cluster, int referenceBits, const std::vector<int>& bits, Bytes payload,
    const PcaGeometry& decoded, const std::vector<std::int64_t>& members);

private:
  using Key = std::tuple<std::size_t, int, std::vector<int>>;
  Measure MeasureCluster;
  mutable std::mutex Lock;
  std::map<Key, Coded> Made; // node-based: a found entry stays valid while others are added
};

/// With a share (collective): the model of AnalyzeClusters with the same
/// share; the payload is rank 0's (the whole sequence's, rows in the order
/// of the whole), the other processes' is not a payload. With a prediction
/// (its mesh the whole connectivity's, needed on rank 0 only), the levels
/// are residuals of it (the file then holds PRED). trials, if given
/// (without a share), reuses and keeps the clusters of the calls before
/// and measures each cluster on the geometry a reader decodes from its
/// part of the payload (Errors).
/// Stored: as AnalyzeClusters's.
template <typename Stored>
ClusteredEncoding EncodeClusteredGeometry(const Stored& trajectories, const ClusterModel& model,
  const Rate& rate, BitAllocation allocation, const RowShare* share = nullptr, const GeometryPrediction& prediction = {},
  ClusterTrials* trials = nullptr);

/// prediction: what the block's PRED says. previousLabels: the cluster
/// labels of the block before (decoded), for a payload that takes them
/// (TakesPreviousClusterLabels); a FormatError when it takes them and there
/// are none, or they do not fit its points and clusters.
ClusteredGeometry DecodeClusteredGeometry(ByteReader& reader, Eigen::Index numberOfPoints, Eigen::Index numberOfFrames,
  const GeometryPrediction& prediction = {}, const std::vector<int>* previousLabels = nullptr);

/// Whether a CPCA payload takes the previous block's cluster labels (1.10:
/// a label stream of no bytes; a coded stream has at least five).
bool TakesPreviousClusterLabels(ByteReader reader);
/// A CPCA payload's cluster labels alone (one that codes them).
std::vector<int> DecodeClusterLabels(ByteReader reader, Eigen::Index numberOfPoints);
/// payload with its label stream left out when previous (the CPCA payload
/// of the block before, of as many points) codes the same K and label
/// stream; else nothing.
std::optional<Bytes> WithPreviousClusterLabels(const Bytes& payload, const Bytes& previous);

} // namespace animgc
