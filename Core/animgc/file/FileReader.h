// Reading .agc files: the chunks of each block parsed and checked, the
// geometry payloads decoded by their methods' decoders, M-OPCA's objects
// placed; frames reconstructed on demand. Every corruption is a FormatError
// that names the chunk and its offset.
#pragma once

#include "animgc/Sequence.h"
#include "animgc/format/Container.h"
#include "animgc/format/FileHeader.h"
#include "animgc/methods/ArrayCodec.h"
#include "animgc/methods/ClusteredCodec.h"
#include "animgc/methods/Corrections.h"
#include "animgc/methods/GeometryMethod.h"
#include "animgc/methods/SvdCodec.h"

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace animgc
{

struct ChunkSummary
{
  std::string Type;
  std::uint64_t Offset = 0;
  std::uint64_t Size = 0; // payload bytes
};

struct ObjectGeometry;

/// M-OPCA: where the points of one connected component of a block are.
struct ObjectPlacement
{
  std::int32_t Object = 0;   // coded object (OBJS entry)
  std::int64_t FirstRow = 0; // of the component's first point among the object's points
};

/// The coefficient prediction's mesh of a block's cells, kept for the
/// blocks after it that refer to the same cells (TPRV, a window of the
/// same mesh): a window of 10^6 points then skips the mesh's 0.3 s.
struct KeptPredictionMesh
{
  std::shared_ptr<const Topology> Cells; // the CompressedSequence::SharedCells it was built for
  std::shared_ptr<const PredictionMesh> Mesh;
};

/// A decoded .agc file: everything but the per-frame geometry is expanded at
/// load time; frames are reconstructed on demand from the decoded basis.
class CompressedSequence
{
public:
  /// Throws FormatError naming the chunk and offset on any corruption, and
  /// for a file of several blocks (read those with CompressedFile).
  /// previous: the block before this one's in a file of blocks (a
  /// windowed encoder's single-block file may refer to its cells, TPRV).
  static CompressedSequence FromBytes(const Bytes& file, const CompressedSequence* previous = nullptr);
  static CompressedSequence FromFile(const std::string& path);

  FileHeader Header;
  /// The block's cells, shared with the blocks after it that refer to them (TPRV).
  const Topology& Cells() const { return *SharedCells; }
  std::shared_ptr<const Topology> SharedCells = std::make_shared<const Topology>();
  bool CellsOfPreviousBlock = false; // TPRV: the previous block's cells
  /// TREE: the dataset tree the mesh was flattened from (DataTree.h), or null.
  std::shared_ptr<const TreeNode> Structure;
  std::vector<ArrayTrack> Arrays; // in the file's order; an array under a bound has no Frames here
  std::vector<std::shared_ptr<const DecodedArray>> Bounded; // per array: its decoder, or null when exact
  std::vector<std::uint64_t> ArrayBytes;                    // per array: its chunk with the framing
  /// PREF: the points are this reference plus array ReferenceArray's values
  /// (a displacement), or the reference alone in every frame when it names
  /// no array (static points); the block has no geometry chunk.
  std::shared_ptr<const PointReference> Reference;
  std::size_t ReferenceArray = 0;
  /// Reference + displacement of frame f for the given points (all when
  /// points is null), 3 per point, before corrections and rounding.
  void ReferencePoints(std::int64_t f, const std::vector<std::int64_t>* points, double* xyz) const;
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
  /// A block of a file opened with its geometry deferred (CompressedFile::
  /// Open): its geometry chunks, decoded by DecodeGeometry. Until then the
  /// geometry methods throw std::logic_error.
  struct DeferredGeometry
  {
    std::shared_ptr<const Bytes> Source; // the file the chunks point into
    std::vector<Chunk> Chunks;           // the method's (PRED, GPCA or CPCA)
    std::vector<std::uint64_t> BytesToEnd; // of the block from each chunk on
    std::vector<bool> WithCells;           // whether each came after the block's TOPO
    std::string Where;
  };
  std::shared_ptr<const DeferredGeometry> Deferred;
  bool GeometryDeferred() const { return Deferred != nullptr; }
  /// Decodes the deferred geometry chunks (nothing when none are); throws
  /// FormatError naming the chunk on corruption. kept: the prediction mesh
  /// of an earlier block, used when it is of these cells, and replaced by
  /// the one this block used.
  /// key: the decoded geometry of the block CoefficientsBlock, when it is set.
  /// labels: the cluster labels of the block LabelsBlock, when it is set.
  void DecodeGeometry(KeptPredictionMesh* kept = nullptr, const ClusteredGeometry* key = nullptr,
    const std::vector<int>* labels = nullptr);
  /// GPCS: the block of the file whose coefficients this one takes (a key
  /// block, decoded first by CompressedFile::DecodeBlock); else -1 (also
  /// when the key is the block before a single-block file, FromBytes's previous).
  std::int64_t CoefficientsBlock = -1;
  /// CPCA that takes the previous block's cluster labels (1.10): the
  /// nearest block before it that codes them, whose labels CompressedFile::
  /// DecodeBlock hands over (decoding them alone when that block waits); else -1.
  std::int64_t LabelsBlock = -1;
  /// The cluster labels of this block while its geometry waits, decoded
  /// alone from its CPCA chunk (which must code them).
  std::vector<int> WaitingClusterLabels() const;

  std::int64_t NumberOfFrames() const { return Header.NumberOfFrames(); }
  /// Positions of frame f as 3 * N_v doubles, rounded to the stored point
  /// type: exactly what a reader outputs.
  void FramePoints(std::int64_t f, double* xyz) const;
  /// The same as float32 values (a float32 file's output, written once).
  void FramePoints(std::int64_t f, float* xyz) const;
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
  /// The decoded geometry before the vertex corrections and the rounding to
  /// the point type (what ComputeCorrections corrects); not for M-OPCA blocks.
  Eigen::MatrixXd UncorrectedTrajectories() const;
  /// Values of array a at frame f (decoded now for an array under a bound).
  ArrayValues ArrayAt(std::size_t a, std::int64_t f) const;
  /// The largest error of array a's values; 0 when they are exact.
  double ArrayBound(std::size_t a) const { return Bounded[a] ? Bounded[a]->Bound : 0.0; }
};

/// Rounds count decoded coordinates to the stored point type (float32
/// files output float values), as CompressedSequence::FramePoints does.
void RoundToPointType(ScalarType type, double* xyz, std::int64_t count);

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
  /// previous: as CompressedSequence::FromBytes's, for the first block.
  static CompressedFile FromBytes(const Bytes& file, const CompressedSequence* previous = nullptr);
  static CompressedFile FromFile(const std::string& path);
  /// As FromBytes, but only the first block's geometry is decoded: the
  /// others' (PCA coefficient methods; SVD and M-OPCA are decoded whole)
  /// wait for DecodeBlock, so that opening costs what the first frame
  /// needs. Everything else (the container, every CRC, the cells, the
  /// arrays' headers) is checked at once.
  static CompressedFile Open(std::shared_ptr<const Bytes> file);
  static CompressedFile OpenFile(const std::string& path);
  /// Block b's geometry decoded, if it was deferred (Open).
  void DecodeBlock(std::size_t b);

  std::vector<CompressedSequence> Blocks;
  std::vector<std::int64_t> FirstFrame; // of each block
  std::vector<double> Times;            // of all frames
  std::vector<ChunkSummary> Chunks;
  std::uint64_t FileBytes = 0;
  std::uint64_t GeometryBytes = 0;
  std::int64_t VertexFrames = 0;        // sum over frames of their point count, for bpvf
  /// Empty, or why the file holds less than it was written with: an SVD
  /// file cut inside or after its enhancement layers, or a file cut inside
  /// a block after the first (its writer stopped while appending it; the
  /// blocks before it are read).
  std::string Truncation;
  /// The last prediction mesh decoded with, while later blocks refer to its cells.
  KeptPredictionMesh KeptMesh;

  std::int64_t NumberOfFrames() const { return static_cast<std::int64_t>(Times.size()); }
  /// The block of frame f and f's index within it.
  std::pair<std::size_t, std::int64_t> Locate(std::int64_t f) const;

private:
  /// Frees KeptMesh once no block still to be decoded has its cells.
  void ReleaseMeshIfDone();
  /// deferFrom: Open's file (file is *deferFrom), or null to decode every block.
  static CompressedFile Parse(const Bytes& file, const CompressedSequence* previous, std::shared_ptr<const Bytes> deferFrom);
};

/// The points of a piece decoded from a file every process holds: their
/// rows gathered once, so that each frame is one product per cluster.
class DecodedPiece
{
public:
  /// fileRows: the row in the file of each of the piece's points
  /// (DistributedEncoding::FileRows). block must outlive this.
  DecodedPiece(const CompressedSequence& block, const std::vector<std::int64_t>& fileRows);
  /// Positions (3 per point) of the piece's points at frame f, in the piece's order.
  void FramePoints(std::int64_t f, double* xyz) const;
  /// Their trajectory matrix (a row per point of the piece).
  Eigen::MatrixXd Trajectories() const;
  std::size_t NumberOfPoints() const { return Position.size(); }

private:
  const CompressedSequence* Block;
  CompressedSequence::GatheredPoints Gathered;
  std::vector<std::size_t> Position; // of each point among Gathered.Points
};

} // namespace animgc
