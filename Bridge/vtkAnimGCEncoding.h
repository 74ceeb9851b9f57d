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

/// The figure getters of a VTK class that keeps the last file's
/// animgc::FileFigures in Internal->Figures (the writer, the compression
/// filter): each property answered from that struct, not from a copy.
#define ANIMGC_DEFINE_FIGURE_GETTERS(Class)                                                                   \
  double Class::GetSelectedEnergyThreshold() { return this->Internal->Figures.SelectedEnergyThreshold; }   \
  int Class::GetSelectedQuantizationBits() { return this->Internal->Figures.SelectedQuantizationBits; }    \
  vtkIdType Class::GetCorrectedVertices() { return static_cast<vtkIdType>(this->Internal->Figures.CorrectedVertices); } \
  int Class::GetTargetMet() { return this->Internal->Figures.TargetMet ? 1 : 0; }                          \
  vtkTypeUInt64 Class::GetCompressedBytes() { return this->Internal->Figures.CompressedBytes; }             \
  double Class::GetBitsPerVertexFrame() { return this->Internal->Figures.BitsPerVertexFrame; }             \
  double Class::GetGeometryBitsPerVertexFrame() { return this->Internal->Figures.GeometryBitsPerVertexFrame; } \
  double Class::GetCompressionRatio() { return this->Internal->Figures.CompressionRatio; }                 \
  int Class::GetNumberOfComponentsUsed() { return this->Internal->Figures.NumberOfComponents; }

/// The error getters of a VTK class that keeps the errors of its last file
/// against its input, as the encoder measured them on the decoded file, in
/// Internal->Errors (an animgc::ErrorSummary).
#define ANIMGC_DEFINE_ERROR_GETTERS(Class)                                                                    \
  double Class::GetKGError() { return this->Internal->Errors.KGError; }                                    \
  double Class::GetKGErrorTemporalMean() { return this->Internal->Errors.KGErrorTemporalMean; }            \
  double Class::GetMaxError() { return this->Internal->Errors.MaxError; }                                  \
  double Class::GetRMSError() { return this->Internal->Errors.RMS; }

#endif
