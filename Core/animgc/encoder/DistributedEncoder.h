// The encoder of a sequence whose points are distributed over processes
// (ParaView's MPI ranks): the parallel counterpart of SequenceEncoder, with
// the same method dispatch. The sums each method needs are reduced across
// processes, each process fits or codes its own points, and rank 0
// assembles the one file (PieceAssembly) that a serial run would write, up
// to the rounding of sums taken in another order.
#pragma once

#include "animgc/encoder/RateControl.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/parallel/Communicator.h"
#include "animgc/parallel/PieceAssembly.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace animgc
{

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

inline std::uint64_t FileSize(const DistributedEncoding& encoded) { return encoded.FileBytes; }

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

  /// corrections are read on rank 0: the whole file's (ComputeCorrections with a share).
  DistributedEncoding Encode(const Rate& rate, const VertexCorrections* corrections = nullptr) const;
  /// As SequenceEncoder's, on every process.
  bool PredictsByLeastSquares() const;
  DistributedEncoding EncodeWithPrediction(
    const Rate& rate, CoefficientPrediction coefficients, const VertexCorrections* corrections = nullptr) const;
  /// What every encoding shares: the sizes and this piece's file rows.
  const DistributedEncoding& Layout() const;
  /// SequenceEncoder::ComponentsAt's figure, the same on every process.
  std::vector<std::int64_t> ComponentsAt(const Rate& rate) const;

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
  const Rate& rate, bool reorder, Communicator& comm, const ProgressCallback& progress = {});

/// The figures of an encoding's file, on every process.
FileFigures FiguresOf(const DistributedEncoding& encoded);

/// Collective: EncodeToTarget for the sequence the pieces make up, for a
/// bpvf or KG target (else at the options' rate): the serial search
/// (SearchRate), each trial's file broadcast and its KG error measured on
/// every process's decoded points (DecodedPiece). MaxVertexError: each
/// process corrects its stored points, rank 0 codes the corrections.
DistributedEncoding EncodeDistributedToTarget(const SequencePiece& piece, const EncoderOptions& options,
  const RateTarget& target, bool reorder, Communicator& comm, const ProgressCallback& progress = {});

} // namespace animgc
