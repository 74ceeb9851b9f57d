// From the settings sub-proxy that the writer and the compression filter
// share to the Core's encoder: the options and targets it chooses, and the
// encodings of a serial and of a parallel run. Not wrapped.
#ifndef vtkAnimGCEncoding_h
#define vtkAnimGCEncoding_h

#include "AnimGCBridgeModule.h"

#include "vtkAnimGCParallel.h"

#include "animgc/encoder/DistributedEncoder.h"
#include "animgc/encoder/RateControl.h"

#include <string>
#include <vector>

class vtkAnimGCCompressionSettings;

namespace animgc
{
namespace bridge
{

/// Encodes the blocks of a sequence (one block when it is isomorphic) with
/// the settings' method and rate (targets included). With
/// PreservePointOrder off, each block is first reordered in place to the
/// connectivity coder's order and pointFromFile[b] receives the original
/// index of each point block b stores; otherwise pointFromFile[b] is empty.
ANIMGCBRIDGE_EXPORT RateOutcome Compress(std::vector<Sequence>& blocks, vtkAnimGCCompressionSettings* settings,
  const ProgressCallback& progress, std::vector<std::vector<std::int64_t>>& pointFromFile);

/// The encoder options the settings choose (method and rate settings).
ANIMGCBRIDGE_EXPORT EncoderOptions OptionsOf(vtkAnimGCCompressionSettings* settings);
/// The rate and error targets the settings set.
ANIMGCBRIDGE_EXPORT RateTarget TargetOf(vtkAnimGCCompressionSettings* settings);

/// Collective: the pieces the processes collected (their collection errors,
/// if any, agreed on first) encoded together with the settings' method and
/// rate or targets (EncodeDistributedToTarget).
/// finished, if given, receives this process's piece.
ANIMGCBRIDGE_EXPORT DistributedEncoding CompressPieces(PieceCollector& collected, const std::string& collectionError,
  vtkAnimGCCompressionSettings* settings, Communicator& comm, const ProgressCallback& progress,
  SequencePiece* finished = nullptr);

} // namespace bridge
} // namespace animgc

#endif
