// Compression of a sequence whose points are distributed over processes
// (ParaView's MPI ranks): the sums PCA needs are reduced across processes,
// each process fits its own points' coefficients, and rank 0 assembles the
// one file from the pieces' cells, arrays and quantized coefficients.
#pragma once

#include "animgc/Bytes.h"
#include "animgc/Codec.h"
#include "animgc/Communicator.h"
#include "animgc/Metrics.h"
#include "animgc/RateControl.h"
#include "animgc/Segmentation.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace animgc
{

/// Throws InputError on every process when any process reports an error
/// (the first in rank order), so that no process waits in a collective
/// operation another has left.
void AgreeOnErrors(Communicator& comm, const std::string& localError);

/// Ownership of the points a process holds, each owned by one process: of
/// the points it owns that may be owned elsewhere too (shared: on the
/// boundary of its piece), it keeps those no process of lower rank owns.
/// Collective; returns the new owned flags.
std::vector<std::uint8_t> OwnOnce(const std::vector<std::int64_t>& globalIds, std::vector<std::uint8_t> owned,
  const std::vector<std::uint8_t>& shared, Communicator& comm);

/// SummarizeErrors (KG, RMS, maximum) of the whole sequence, from each
/// process's trajectory rows and the flags of the rows it counts.
/// Collective.
ErrorSummary SummarizeErrors(const Eigen::MatrixXd& original, const Eigen::MatrixXd& reconstructed,
  const std::vector<std::uint8_t>& counted, Communicator& comm);

/// The Segmenter of a parallel run, over a piece of an isomorphic
/// sequence: its objects are the whole mesh's connected components, merged
/// through the points the pieces share (same global id) and numbered by
/// their smallest global point index, as a serial run numbers them; an
/// object is static when no point of it on any piece moves farther than the
/// tolerance. One block only (the connectivity may not change), no merging
/// of small objects.
class PieceSegmenter
{
public:
  explicit PieceSegmenter(double staticTolerance);
  /// Throws InputError when the piece's points or cells change.
  void AddFrame(std::int64_t numberOfPoints, const double* xyz, const Topology& cells);
  /// Collective. globalIds: of the piece's points; ghostCells: nonzero for
  /// the cells another piece owns (not counted), or empty. The block's
  /// point and cell labels are the piece's, its counts the whole mesh's.
  SegmentationResult Finish(
    const std::vector<std::int64_t>& globalIds, const std::vector<std::uint8_t>& ghostCells, Communicator& comm);

private:
  double Tolerance;
  std::int64_t Frames = 0;
  std::int64_t Points = 0;
  Topology Cells;
  std::vector<double> First;        // the first frame
  std::vector<double> MaxDeviation; // of each point from it
};

/// One process's piece of an isomorphic sequence distributed by points.
/// Points shared by pieces (on their boundaries) are stored by the first
/// piece in rank order that holds them.
struct SequencePiece
{
  Sequence Local; // the piece's points, its cells over them, its arrays
  /// Index of each local point in the whole sequence (0 .. N-1 over all pieces).
  std::vector<std::int64_t> GlobalPoints;
  /// Index of each local cell in the whole sequence; empty: the cells are
  /// numbered piece after piece, in rank order.
  std::vector<std::int64_t> GlobalCells;
  /// Nonzero for a cell another piece owns (a ghost cell, left out); empty: none.
  std::vector<std::uint8_t> GhostCells;
};

struct DistributedEncoding
{
  EncodedFile File;                 // the bytes on rank 0 only; the figures on every process
  std::uint64_t FileBytes = 0;      // the file's size, on every process
  std::int64_t NumberOfPoints = 0;  // of the whole sequence
  std::int64_t NumberOfFrames = 0;
  /// For each local point, its row in the file, and whether this piece
  /// stores it (the first piece in rank order that holds the point does).
  std::vector<std::int64_t> FileRows;
  std::vector<std::uint8_t> Stored;
  /// The rate encoded at: chosen by EncodeDistributedToTarget, else the one given.
  RateChoice Rate;
};

/// The parallel counterpart of SequenceEncoder: the constructor (collective)
/// assembles the file's side data on rank 0 and analyses the sequence the
/// pieces make up (the reduced spectrum, the clusters or the SVD spectrum and
/// layers); Encode (collective) makes the file at a rate. piece must outlive
/// the encoder. Throws InputError on every process when any piece is unusable.
class DistributedEncoder
{
public:
  DistributedEncoder(const SequencePiece& piece, const EncoderOptions& options, bool reorder, Communicator& comm,
    const ProgressCallback& progress = {});
  ~DistributedEncoder();
  DistributedEncoder(const DistributedEncoder&) = delete;
  DistributedEncoder& operator=(const DistributedEncoder&) = delete;

  /// rate.Corrections is read on rank 0: the whole file's (ComputeCorrections with a share).
  DistributedEncoding Encode(const RateSettings& rate) const;
  /// What every encoding shares: the sizes and this piece's file rows.
  const DistributedEncoding& Layout() const;

private:
  struct Analysis;
  std::unique_ptr<Analysis> State;
};

/// Collective: the file of the sequence the pieces make up, compressed with
/// PCA, CPCA, S-CPCA or SVD at the given rate. reorder: points and cells in the connectivity
/// coder's order (as ReorderToCoderOrder), else in global order. The file
/// equals a serial encoding of the whole sequence but for the rounding of
/// sums taken in another order. Throws InputError on every process when any
/// piece is unusable.
DistributedEncoding EncodeDistributed(const SequencePiece& piece, const EncoderOptions& options,
  const RateSettings& rate, bool reorder, Communicator& comm, const ProgressCallback& progress = {});

/// Collective: EncodeToTarget for the sequence the pieces make up, for a
/// bpvf or KG target (else at the options' rate): the serial search
/// (SearchRate), each trial's file broadcast and its KG error measured on
/// every process's decoded points (DecodedPiece). MaxVertexError: each
/// process corrects its stored points, rank 0 codes the corrections.
DistributedEncoding EncodeDistributedToTarget(const SequencePiece& piece, const EncoderOptions& options,
  const RateTarget& target, bool reorder, Communicator& comm, const ProgressCallback& progress = {});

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
