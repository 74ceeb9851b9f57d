// Whole-file encoding and decoding of a Sequence to and from .agc bytes.
#pragma once

#include "animgc/ClusteredCodec.h"
#include "animgc/Container.h"
#include "animgc/Corrections.h"
#include "animgc/PcaCodec.h"
#include "animgc/Sequence.h"
#include "animgc/SvdCodec.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace animgc
{

/// Geometry codecs. The numbering is part of the file format; later codecs
/// (CPCA, S-CPCA, SVD, OPCA...) take the next numbers.
enum class Method : std::uint8_t
{
  PCA = 1,
  CPCA = 2,
  SCPCA = 3,
  OPCA = 4, // PCA per object (connected component), chunk CPCA with the objects as clusters
  MOPCA = 5, // objects tracked across blocks, each coded once (chunks OMAP per block, OBJS once)
  GPCA = 6,  // one PCA over zero-padded blocks (the same chunks, one object)
  SVD = 7,   // scalable SVD of B (chunks SVDB, SVDS per spatial and SVDT per temporal layer, last)
};

const char* MethodName(Method method);

/// Methods whose geometry spans blocks (chunks OMAP and OBJS).
inline bool UsesObjects(Method m)
{
  return m == Method::MOPCA || m == Method::GPCA;
}

/// Sanity limits checked before anything is allocated from header values.
constexpr std::int64_t MaxPoints = std::int64_t(1) << 31;
constexpr std::int64_t MaxFrames = std::int64_t(1) << 24;
/// N_v x N_f of one block: 2^36 is 768 GiB of float32 coordinates.
constexpr std::int64_t MaxVertexFrames = std::int64_t(1) << 36;
constexpr std::uint64_t MaxLosslessBytes = std::uint64_t(1) << 36;

struct EncoderOptions
{
  Method Codec = Method::PCA;
  PcaSettings Pca; // energy, components and bits: every method's rate settings
  ClusteredSettings Clustered;
  BitAllocation Allocation = BitAllocation::NonUniform; // CPCA, S-CPCA, OPCA
  std::int64_t MinimumObjectPoints = 0; // OPCA, M-OPCA: smaller objects join their nearest object
  double StaticTolerance = 0.0;          // M-OPCA: objects that move less are stored once
  bool OmitGeometry = false;             // M-OPCA's blocks: their geometry is in OBJS
  SvdLayerSettings Svd;                  // SVD: spatial and temporal layers
};

struct FileHeader
{
  Method Codec = Method::PCA;
  DatasetKind Kind = DatasetKind::PolyData;
  ScalarType PointType = ScalarType::Float;
  std::int64_t NumberOfPoints = 0;
  std::int64_t NumberOfCells = 0;
  std::vector<double> Times;
  std::array<double, 6> Bounds{}; // xmin xmax ymin ymax zmin zmax over all frames
  int QuantizationBits = 12;
  double EnergyThreshold = 99.9;
  int RequestedComponents = 0;
  std::int64_t NumberOfFrames() const { return static_cast<std::int64_t>(Times.size()); }
};

struct ChunkSummary
{
  std::string Type;
  std::uint64_t Offset = 0;
  std::uint64_t Size = 0; // payload bytes
};

struct EncodedFile
{
  Bytes File;
  std::uint64_t GeometryBytes = 0; // the geometry chunk with its framing
  std::uint64_t CorrectionBytes = 0; // the vertex-correction chunk, if any
  std::int64_t CorrectedVertices = 0;
  Eigen::Index Components = 0;                  // in all clusters together
  std::vector<int> ComponentsPerCluster;         // CPCA and S-CPCA
  double RetainedEnergyPercent = 100.0;          // PCA
};

EncodedFile EncodeSequence(
  const Sequence& sequence, const EncoderOptions& options, const ProgressCallback& progress = {});

/// The settings that change the rate of a file once its sequence is analysed.
struct RateSettings
{
  double EnergyThreshold = 99.9;
  int Components = 0;
  int QuantizationBits = 12;
  const VertexCorrections* Corrections = nullptr;
};

/// Encodes one sequence at many rates: the side data is serialized and the
/// sequence analysed (PCA spectrum or clusters) once, in the constructor.
class SequenceEncoder
{
public:
  SequenceEncoder(const Sequence& sequence, const EncoderOptions& options, const ProgressCallback& progress = {});
  EncodedFile Encode(const RateSettings& rate) const;
  const Sequence& Input() const { return Source; }
  const EncoderOptions& Options() const { return Settings; }

private:
  const Sequence& Source;
  EncoderOptions Settings;
  std::vector<Bytes> SideChunks; // TOPO, then one ARAY per array
  PrincipalTrajectories Spectrum; // PCA
  ClusterModel Clusters;          // CPCA, S-CPCA
  SvdModel Svd;                   // SVD
};

/// A single-block PCA file from a sequence's side data (cells, arrays and
/// times; its Trajectories are not read), the bounds of its geometry and a
/// GPCA payload: the file a distributed encoding assembles.
EncodedFile AssemblePcaFile(
  const Sequence& side, const std::array<double, 6>& bounds, const RateSettings& rate, const PcaEncoding& geometry);
/// The same for a CPCA or S-CPCA payload (chunk CPCA).
EncodedFile AssembleClusteredFile(const Sequence& side, const std::array<double, 6>& bounds, const RateSettings& rate,
  Method codec, const ClusteredEncoding& geometry);
/// SVD layers: the file of a distributed SVD encoding.
EncodedFile AssembleSvdFile(
  const Sequence& side, const std::array<double, 6>& bounds, const RateSettings& rate, const SvdEncoding& geometry);

struct ObjectGeometry;

/// M-OPCA: where the points of one connected component of a block are.
struct ObjectPlacement
{
  std::int32_t Object = 0;   // coded object (OBJS entry)
  std::int64_t FirstRow = 0; // of the component's first point among the object's points
};

/// A decoded .agc file: everything but the per-frame geometry is expanded at
/// load time; frames are reconstructed on demand from the decoded basis.
class CompressedSequence
{
public:
  /// Throws FormatError naming the chunk and offset on any corruption, and
  /// for a file of several blocks (read those with CompressedFile).
  static CompressedSequence FromBytes(const Bytes& file);
  static CompressedSequence FromFile(const std::string& path);

  FileHeader Header;
  Topology Cells;
  std::vector<ArrayTrack> Arrays;
  ClusteredGeometry Geometry; // PCA decodes to a single cluster
  VertexCorrections Corrections; // empty unless the file bounds the vertex error
  std::vector<ChunkSummary> Chunks;
  std::uint64_t FileBytes = 0;
  std::uint64_t GeometryBytes = 0;
  std::string EncoderVersion;
  // M-OPCA: the block's points live in the file's coded objects.
  std::shared_ptr<const ObjectGeometry> Objects;
  std::vector<std::int32_t> PointObject; // coded object of each point
  std::vector<std::int64_t> PointRow;    // its row in that object
  std::int64_t FirstFrame = 0;           // the block's first frame in the file
  Bytes ObjectMap;                       // the OMAP payload, resolved by CompressedFile
  // SVD: the decoded layers. A truncated file may hold only the lower ones;
  // then Geometry is empty and frames come from Scalable alone.
  std::shared_ptr<ScalableGeometry> Scalable;
  /// Whether full-resolution frames can be reconstructed (FramePoints, Trajectories).
  bool HasFullGeometry() const { return !Scalable || Scalable->Complete(); }

  std::int64_t NumberOfFrames() const { return Header.NumberOfFrames(); }
  /// Positions of frame f as 3 * N_v doubles, rounded to the stored point
  /// type: exactly what a reader outputs.
  void FramePoints(std::int64_t f, double* xyz) const;
  /// The same for the given points only (ascending, in range; 3 values per
  /// point): a piece of a distributed dataset decodes its own rows.
  void FramePoints(std::int64_t f, const std::vector<std::int64_t>& points, double* xyz) const;
  /// Some points with their rows of the geometry gathered once, for a piece
  /// read frame after frame (FramePoints with it is one product per cluster).
  struct GatheredPoints
  {
    std::vector<std::int64_t> Points; // ascending
    ClusteredGeometry Geometry;       // of Points alone; unused for M-OPCA blocks
  };
  GatheredPoints Gather(std::vector<std::int64_t> ascending) const;
  void FramePoints(std::int64_t f, const GatheredPoints& gathered, double* xyz) const;
  /// The trajectory matrix of all reconstructed frames, rounded likewise.
  Eigen::MatrixXd Trajectories() const;
  /// Values of array a at frame f.
  const ArrayValues& ArrayAt(std::size_t a, std::int64_t f) const
  {
    const ArrayTrack& t = Arrays[a];
    return t.Constant ? t.Frames.front() : t.Frames[static_cast<std::size_t>(f)];
  }
};

/// M-OPCA's objects: each coded once over the frames it is present in.
struct CodedObject
{
  bool Static = false;               // one frame stored for all
  std::vector<std::int64_t> Frames;  // the file's frames it is present in, ascending
  CompressedSequence Geometry;       // a single-block file of its points (one frame if static)
  /// Frame of Geometry for file frame f (which must be one of Frames).
  std::int64_t LocalFrame(std::int64_t f) const;
};

struct ObjectGeometry
{
  std::vector<CodedObject> Objects;
};

/// A decoded file of one or more isomorphic blocks (a block-isomorphic
/// sequence: the block's HEAD is BLCK for every block after the first).
struct CompressedFile
{
  /// Throws FormatError naming the chunk and offset on any corruption.
  static CompressedFile FromBytes(const Bytes& file);
  static CompressedFile FromFile(const std::string& path);

  std::vector<CompressedSequence> Blocks;
  std::vector<std::int64_t> FirstFrame; // of each block
  std::vector<double> Times;            // of all frames
  std::vector<ChunkSummary> Chunks;
  std::uint64_t FileBytes = 0;
  std::uint64_t GeometryBytes = 0;
  std::int64_t VertexFrames = 0;        // sum over frames of their point count, for bpvf
  /// Empty, or why the file holds fewer layers than it was written with
  /// (an SVD file cut inside or after its enhancement layers).
  std::string Truncation;

  std::int64_t NumberOfFrames() const { return static_cast<std::int64_t>(Times.size()); }
  /// The block of frame f and f's index within it.
  std::pair<std::size_t, std::int64_t> Locate(std::int64_t f) const;
};

/// One file of the blocks' single-block files, in time order.
Bytes JoinBlockFiles(const std::vector<Bytes>& files);

/// The general cell-list coder's stream (cell sizes and index deltas), which
/// TOPO uses for lists the triangle coder does not take; for benchmarks.
Bytes GeneralCellListStream(const CellList& list);

/// Rate in bits per vertex per frame (thesis eq. 1.12).
double BitsPerVertexFrame(std::uint64_t bytes, std::int64_t numberOfPoints, std::int64_t numberOfFrames);

} // namespace animgc
