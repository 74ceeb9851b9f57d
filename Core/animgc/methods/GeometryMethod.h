// The one seam between the encoders, the file reader and the geometry
// methods. A method is a class (PcaMethod.cpp, ClusteredMethod.cpp,
// SvdMethod.cpp, ObjectMethods.cpp) registered in the table of
// GeometryMethod.cpp: its number and name, what the rest of the Core asks
// of it (Traits), its analysis of a block (serial, and over the pieces of
// a parallel run) coded at any rate, and the decoder of its chunks.
// docs/ARCHITECTURE.md, "How to add a method".
#pragma once

#include "animgc/Bytes.h"
#include "animgc/Progress.h"
#include "animgc/Rate.h"
#include "animgc/Sequence.h"
#include "animgc/format/Container.h"
#include "animgc/format/FileHeader.h"
#include "animgc/methods/ClusteredCodec.h"
#include "animgc/methods/EncoderOptions.h"
#include "animgc/methods/SvdCodec.h"
#include "animgc/parallel/Communicator.h"

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace animgc
{

/// One chunk of a block's geometry.
struct GeometryChunk
{
  const char* Type = nullptr;
  Bytes Payload;
};

/// A block's geometry as a method's coder produced it.
struct BlockGeometry
{
  Method Codec = Method::PCA;
  std::vector<GeometryChunk> Chunks;     // after the side chunks (PRED, then GPCA or CPCA)
  std::vector<GeometryChunk> LastChunks; // after the encoder information: the SVD layers, so that a cut keeps the lower ones
  Eigen::Index Components = 0;           // in all clusters together
  std::vector<int> ComponentsPerCluster; // CPCA, S-CPCA, OPCA
  double RetainedEnergyPercent = 100.0;  // PCA, SVD
};

/// What a method's analysis of one block keeps: everything the rate does
/// not change, so that a rate search codes it many times.
class BlockAnalysis
{
public:
  virtual ~BlockAnalysis() = default;
  /// The components a rate keeps, per cluster (PCA: one): two rates that
  /// keep the same ones at the same bits make the same geometry. Empty
  /// where that is not known (SVD).
  virtual std::vector<std::int64_t> ComponentsAt(const Rate& rate) const = 0;
  /// The points' clusters for a coefficient prediction's plan (PCA: one
  /// cluster of all points); only asked of methods that PredictsCoefficients.
  virtual std::vector<int> PointClusters(int& clusters) const;
  struct Coded
  {
    BlockGeometry Geometry; // in a parallel run, the payloads are rank 0's
    /// With trials (serial runs of the methods that PredictsCoefficients):
    /// the SquaredError and MaxError of what a reader decodes, measured
    /// with the trials' Measure (SequenceEncoder::Measured).
    std::optional<ErrorSummary> Errors;
  };
  /// The block's geometry at rate, its coefficients predicted as given.
  virtual Coded Encode(const Rate& rate, const GeometryPrediction& prediction, ClusterTrials* trials) const = 0;
};

/// What a parallel run's analysis reads: the piece, the whole side data
/// (rank 0's), the file rows of the piece's points and the reduced mean.
struct PieceInput
{
  const Sequence& Local;
  const Sequence& Side; // rank 0 only: the file's cells
  Communicator& Comm;
  const EncoderOptions& Options;
  const std::vector<Eigen::Index>& Owned;      // local points this piece stores
  const std::vector<std::int64_t>& FileRows;   // of every local point
  std::int64_t NumberOfPoints = 0;             // of the file
  std::int64_t NumberOfFrames = 0;
  const Eigen::VectorXd& Mean;                 // the file's mean trajectory, on every process
  ProgressCallback Progress;
};

/// The rows of B a piece stores (PieceInput::Owned) and their rows in the file.
struct OwnedRows
{
  Eigen::MatrixXd Rows;
  RowShare Share;
};
OwnedRows GatherOwnedRows(const PieceInput& input);

/// A block's geometry chunks decoded: the decoder of the block's method
/// sets these.
struct DecodedGeometry
{
  ClusteredGeometry Geometry;               // PCA decodes to a single cluster
  std::shared_ptr<ScalableGeometry> Scalable; // SVD's layers
  bool Present = false;                     // a geometry was decoded
  std::uint64_t Bytes = 0;                  // the chunks read, with their framing
};

/// Reads one block's geometry chunks, in file order.
class BlockDecoder
{
public:
  virtual ~BlockDecoder() = default;
  /// Decodes c when it is one of this method's chunks (false otherwise).
  /// cells: the block's, or null before its TOPO; bytesToEnd: the block's
  /// bytes from c on, framing included.
  virtual bool Read(const Chunk& c, std::uint64_t bytesToEnd, const FileHeader& header, const Topology* cells,
    DecodedGeometry& out) = 0;
  /// After the block's last chunk (truncated: the file was cut short).
  virtual void Finish(bool truncated, const std::string& where, DecodedGeometry& out);
  /// A coefficient prediction's mesh of this block's cells, built for an
  /// earlier block of the same cells (TPRV): used instead of building one.
  virtual void ReuseMesh(std::shared_ptr<const PredictionMesh>) {}
  /// The prediction mesh it built or reused, else null.
  virtual std::shared_ptr<const PredictionMesh> MeshUsed() const { return nullptr; }
  /// The decoded geometry of the block blocksBack blocks before this one,
  /// for a chunk that takes an earlier block's coefficients (GPCS); throws
  /// FormatError when there is no such block.
  using EarlierGeometry = std::function<const ClusteredGeometry&(std::uint32_t blocksBack)>;
  virtual void TakeCoefficientsFrom(EarlierGeometry) {}
  /// The cluster labels of the block before (decoded; they outlive the
  /// decoder), for a chunk that takes them (1.10), or null.
  virtual void TakeLabelsFrom(const std::vector<int>*) {}
};

/// Whether a geometry chunk codes no coefficients of its own but takes an
/// earlier block's (a key block's; GPCS).
bool TakesEarlierCoefficients(const std::string& chunkType);

/// The decoder of a method that PredictsCoefficients: an optional PRED,
/// then its one geometry chunk, decoded with PRED's prediction (and the
/// previous block's cluster labels, TakeLabelsFrom's, or null).
using CoefficientDecode = ClusteredGeometry (*)(ByteReader& reader, Eigen::Index numberOfPoints,
  Eigen::Index numberOfFrames, const GeometryPrediction& prediction, const std::vector<int>* previousLabels);
/// A chunk that takes a key block's coefficients, read after its blocks-back field.
using SharedCoefficientDecode = ClusteredGeometry (*)(ByteReader& reader, Eigen::Index numberOfPoints,
  Eigen::Index numberOfFrames, const GeometryPrediction& prediction, const ClusteredGeometry& key);
/// sharedChunk, if given: the method's chunk in place of geometryChunk that
/// takes an earlier block's coefficients (TakeCoefficientsFrom).
std::unique_ptr<BlockDecoder> CoefficientDecoder(const char* geometryChunk, CoefficientDecode decode,
  const char* sharedChunk = nullptr, SharedCoefficientDecode sharedDecode = nullptr);

/// What the encoders and the reader ask of a method.
struct MethodTraits
{
  /// The geometry spans blocks (chunks OMAP and OBJS): the blocks carry no
  /// geometry of their own, a block-sequence encoder codes it.
  bool SpansBlocks = false;
  /// The geometry is PCA coefficients per point (a mean, a basis): the
  /// coefficients may be predicted (PRED), the points may be a reference
  /// plus a displacement array (PREF).
  bool PredictsCoefficients = false;
  /// The analysis reads a float32 trajectory matrix as it is held
  /// (TrajectoryMatrix); otherwise a writer collects doubles for it.
  bool ReadsSinglePrecision = false;
  /// A parallel run may use it (AnalysePieces).
  bool RunsInPieces = false;
};

/// The traits of a method whose geometry is PCA coefficients per point
/// (PCA, CPCA, S-CPCA, OPCA): predicted, float32-read, parallel.
inline MethodTraits CoefficientMethodTraits()
{
  MethodTraits t;
  t.PredictsCoefficients = true;
  t.ReadsSinglePrecision = true;
  t.RunsInPieces = true;
  return t;
}

class GeometryMethod
{
public:
  virtual ~GeometryMethod() = default;
  /// The number in the file's header (part of the format).
  virtual Method Id() const = 0;
  /// The name users see: the XML's enumeration, Python's, the CLI's.
  virtual const char* Name() const = 0;
  virtual MethodTraits Traits() const = 0;
  /// The chunks its decoder reads.
  virtual std::vector<std::string> ChunkTypes() const = 0;
  /// The analysis of a block with points and geometry to code.
  virtual std::unique_ptr<BlockAnalysis> Analyse(
    const Sequence& sequence, const EncoderOptions& options, const ProgressCallback& progress) const = 0;
  /// Why a parallel run cannot use it with these options ("" when it can).
  virtual std::string RefusesPieces(const EncoderOptions& options) const;
  /// The collective analysis over the pieces of a parallel run (every
  /// process calls it); only when RefusesPieces is "".
  virtual std::unique_ptr<BlockAnalysis> AnalysePieces(const PieceInput& input) const;
  virtual std::unique_ptr<BlockDecoder> Decoder() const = 0;
};

/// The registered methods, by number.
std::vector<const GeometryMethod*> Methods();
/// The method with that number, or null.
const GeometryMethod* FindMethod(Method id);
/// The method with that number; throws InputError when there is none.
const GeometryMethod& MethodOf(Method id);
/// Adds a method (a test's, or a plugin's); throws InputError when its
/// number or name is taken.
void RegisterMethod(std::unique_ptr<GeometryMethod> method);
/// Whether a header's method number is a registered method.
bool IsRegisteredMethod(Method id);

/// The method's name ("unknown" for an unregistered number).
const char* MethodName(Method method);
/// Methods whose geometry spans blocks (chunks OMAP and OBJS).
bool UsesObjects(Method m);
/// Methods whose encoder reads a float32 trajectory matrix as it is held.
bool ReadsSinglePrecision(Method m);
/// Methods whose blocks store a static mesh once, exactly (PREF without an
/// array: StaticPoints): all but those whose geometry spans blocks.
bool StoresStaticPoints(Method m);

} // namespace animgc
