// From the settings sub-proxy that the writer and the compression filter
// share to the Core's encoder: the options and targets it chooses, and the
// encodings of a serial and of a parallel run. Not wrapped.
#ifndef vtkAnimGCEncoding_h
#define vtkAnimGCEncoding_h

#include "AnimGCBridgeModule.h"

#include "vtkAnimGCParallel.h"
#include "vtkAnimGCStructure.h"

#include "animgc/encoder/DistributedEncoder.h"
#include "animgc/encoder/RateControl.h"
#include "animgc/encoder/SharedCoefficients.h"
#include "animgc/file/FileAppender.h"

#include <optional>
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

/// The frames a time sweep collects for the encoder, as the writer and the
/// compression filter do: a serial run's blocks, or a parallel run's piece
/// whose first error waits for the end of the sweep (every process must
/// visit every step, or the others would wait for it in a collective).
class ANIMGCBRIDGE_EXPORT FrameCollector
{
public:
  /// At the sweep's first step: float32 points held as float32 when the
  /// settings' method reads them so. Serial, with the settings' windows
  /// (none for M-OPCA and G-PCA, which code every block together): a
  /// sequence that does not fit one window is encoded window by window
  /// while the sweep goes on (Streaming); progress then tells the share of
  /// the work done, half the steps read, half the steps encoded.
  void Start(std::int64_t steps, vtkAnimGCCompressionSettings* settings, bool parallel,
    const ProgressCallback& progress = {});
  /// Two passes (the settings' ShareCoefficients, with PCA and a KG target
  /// or none): whether a serial writer sweeps the steps once first,
  /// StartSketch to FinishSketch, before the sweep that encodes.
  static bool SketchesFirst(vtkAnimGCCompressionSettings* settings, std::int64_t steps);
  /// The first sweep: its frames (Add) cut into the windows the second
  /// will cut, in the order it will store, and sketched (CoefficientSketch).
  void StartSketch(std::int64_t steps, vtkAnimGCCompressionSettings* settings);
  /// After the first sweep: the next Start's windows share the first
  /// one's coefficients (BlockStreamEncoder::ShareCoefficients), when they can.
  void FinishSketch();
  /// In situ: the frames keep coming until Compress. Each window of the
  /// settings' FramesPerWindow is encoded when full and appended to the file
  /// at path, complete on disk after each window (BlockFileAppender). Throws
  /// InputError for M-OPCA and G-PCA (they code every block together) and
  /// without FramesPerWindow.
  void StartAppending(vtkAnimGCCompressionSettings* settings, const std::string& path);
  /// Whether StartAppending started this collection.
  bool Appending() const { return Appender.has_value(); }
  /// The windows appended to the file so far.
  std::size_t WindowsAppended() const { return Appender ? Appender->Blocks() : 0; }
  /// Whether the frames are encoded window by window as they come (serial or parallel).
  bool Streaming() const { return (Builder && Builder->Streaming()) || Windows; }
  /// Adds the next frame (a parallel run after an error: nothing); throws what is wrong with it.
  void Add(const FlatInput& frame, double time, const ArrayExclusions& excluded);
  /// A parallel run keeps its first error until the sweep's end.
  void KeepError(const std::string& error);
  /// Serial: the blocks collected, encoded (Compress); the frames are freed
  /// first. Appending: the last window appended, and the file on disk
  /// checked against the blocks encoded.
  RateOutcome Compress(vtkAnimGCCompressionSettings* settings, const ProgressCallback& progress,
    std::vector<std::vector<std::int64_t>>& pointFromFile);
  /// Parallel, collective: the pieces encoded (CompressPieces), the kept error agreed on first.
  /// With windows (StartPieceWindows): the last window encoded, then the
  /// windows joined on rank 0 (TPRV where a window's cells are the one
  /// before's); the figures are the whole file's.
  DistributedEncoding CompressPieces(vtkAnimGCCompressionSettings* settings, Communicator& comm,
    const ProgressCallback& progress, SequencePiece* finished = nullptr);
  /// Parallel, at the sweep's first step, instead of Start: with the
  /// settings' FramesPerWindow below the step count, each process holds a
  /// window of its piece; every process calls PieceStepDone after each step
  /// (whatever the step gave), which encodes a full window (collective) and
  /// keeps its bytes on rank 0. Without FramesPerWindow: Start's one piece
  /// (the MemoryBudget is not applied: it would choose per process).
  void StartPieceWindows(std::int64_t steps, vtkAnimGCCompressionSettings* settings, Communicator& comm,
    const ProgressCallback& progress = {});
  /// Collective with windows (see StartPieceWindows); otherwise nothing.
  void PieceStepDone();
  void Reset();
  std::vector<std::string> Skipped; // arrays that cannot be stored (AddFrame's)
  bool StructureFlattened = false;  // a parallel run kept a tree's leaves as one mesh

private:
  std::optional<BlockSequenceBuilder> Builder;
  /// The builder of a serial run with windows: full windows go to Stream (and to Appender).
  void StartStream(vtkAnimGCCompressionSettings* settings, std::int64_t steps);
  std::optional<BlockStreamEncoder> Stream; // serial with windows
  std::optional<CoefficientSketch> Sketch;  // the first of two sweeps
  std::shared_ptr<const SequenceDirections> SketchedDirections; // for the next Start
  std::optional<BlockFileAppender> Appender; // in situ
  std::vector<std::vector<std::int64_t>> StreamedPointOrder; // per streamed block, as Compress's pointFromFile
  ProgressCallback StreamProgress;
  std::int64_t Steps = 0, StepsRead = 0;
  double EncodedShare = 0.0; // of the steps, streaming
  void ReportStreaming() const;
  std::optional<PieceCollector> Piece;
  std::string Error;
  /// A parallel run's windows (StartPieceWindows).
  struct PieceWindows
  {
    Communicator* Comm = nullptr;
    vtkAnimGCCompressionSettings* Settings = nullptr;
    std::int64_t Frames = 0;        // per window
    std::vector<Bytes> Files;       // rank 0: each window's file, TPRV swapped in
    Bytes PreviousTopology;         // rank 0: the TOPO payload of the window before
    DistributedEncoding Total;      // the figures of the windows so far
    std::string Failed;             // the agreed error of a window's encode: the later ones are skipped
  };
  std::optional<PieceWindows> Windows;
  void EncodePieceWindow();
};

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
