// Conversions between VTK datasets and AnimGC Core types, shared by the
// writer and the filters. Not wrapped: it speaks Core types.
#ifndef vtkAnimGCBridge_h
#define vtkAnimGCBridge_h

#include "AnimGCIOModule.h"

#include "animgc/Figures.h"
#include "animgc/format/FileReader.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/encoder/DistributedEncoder.h"
#include "animgc/encoder/RateControl.h"

#include <vtkSmartPointer.h>

#include <set>
#include <string>
#include <vector>

class vtkAbstractArray;
class vtkAnimGCCompressionSettings;
class vtkDataObject;
class vtkDataSetAttributes;
class vtkInformation;
class vtkInformationVector;
class vtkMultiProcessController;
class vtkPointSet;
class vtkPoints;

namespace animgc
{
namespace bridge
{

/// Names of arrays the user chose to leave out of the file.
struct ArrayExclusions
{
  std::set<std::string> Point;
  std::set<std::string> Cell;
  std::set<std::string> Field;
};

/// Cells of a vtkPolyData or vtkUnstructuredGrid; throws InputError otherwise.
ANIMGCIO_EXPORT Topology ToTopology(vtkPointSet* data);

/// The points of data as 3 * N doubles.
ANIMGCIO_EXPORT std::vector<double> PointCoordinates(vtkPointSet* data);

/// Adds data as the next frame of builder. Arrays that cannot be stored
/// (bit arrays, variant arrays) are reported in skipped.
ANIMGCIO_EXPORT void AddFrame(SequenceBuilder& builder, vtkPointSet* data, double time,
  const ArrayExclusions& excluded, std::vector<std::string>& skipped);
ANIMGCIO_EXPORT void AddFrame(BlockSequenceBuilder& builder, vtkPointSet* data, double time,
  const ArrayExclusions& excluded, std::vector<std::string>& skipped);

/// Adds data's points and cells as the next frame of builder, without arrays.
ANIMGCIO_EXPORT void AddGeometryFrame(SequenceBuilder& builder, vtkPointSet* data, double time);

/// A VTK array holding values with the layout in info.
ANIMGCIO_EXPORT vtkSmartPointer<vtkAbstractArray> ToVTKArray(const ArrayInfo& info, const ArrayValues& values);

/// An empty dataset of the stored kind with the stored connectivity.
ANIMGCIO_EXPORT vtkSmartPointer<vtkPointSet> NewDataSetWithTopology(const CompressedSequence& sequence);
ANIMGCIO_EXPORT vtkSmartPointer<vtkPointSet> NewDataSetWithTopology(const Topology& cells);

/// The decoded geometry of frame f of a file, with what the reader attaches.
ANIMGCIO_EXPORT vtkSmartPointer<vtkPoints> FramePoints(const CompressedSequence& block, std::int64_t f);
/// The same for some points of an SVD block (a spatial layer's), from its decoded layers.
ANIMGCIO_EXPORT vtkSmartPointer<vtkPoints> LayerPoints(
  const CompressedSequence& block, const std::vector<std::int64_t>& points, std::int64_t f);

/// One piece of a distributed dataset: its cells (with VTK's ghost arrays)
/// and, for each of its points and cells, the index in the whole dataset.
struct Piece
{
  vtkSmartPointer<vtkPointSet> Cells;
  std::vector<std::int64_t> Points;
  std::vector<std::int64_t> CellIds;
  // Points in ascending order (what the Core decodes) and where each goes.
  std::vector<std::int64_t> Ascending;
  std::vector<std::size_t> Position;
};

/// Piece piece of pieces of a topology (a dataset of cells over
/// numberOfPoints points it does not hold), by VTK's
/// own piece extraction (vtkExtractPolyDataPiece, or
/// vtkExtractUnstructuredGridPiece: contiguous cell ranges, shared points
/// owned by one piece and ghost on the others), with ghostLevels layers of
/// ghost cells.
ANIMGCIO_EXPORT Piece ExtractPiece(
  vtkPointSet* topology, std::int64_t numberOfPoints, int piece, int pieces, int ghostLevels);

/// The decoded geometry of frame f at a piece's points, from their rows
/// gathered once (block.Gather(piece.Ascending)).
ANIMGCIO_EXPORT vtkSmartPointer<vtkPoints> PiecePoints(const CompressedSequence& block,
  const CompressedSequence::GatheredPoints& gathered, const Piece& piece, std::int64_t f);

/// Attaches array as the given attribute role (ArrayInfo::Role) or plain array.
ANIMGCIO_EXPORT void AttachArray(vtkDataSetAttributes* attributes, vtkAbstractArray* array, std::uint8_t role);

/// Index of the time step a dataset holds (its DATA_TIME_STEP), 0 when untimed.
ANIMGCIO_EXPORT std::size_t DataTimeIndex(vtkDataObject* data, const std::vector<double>& times);

/// RequestDataObject of the filters: output 0 of the input's type, the
/// other outputs vtkTables. Returns false without an input.
ANIMGCIO_EXPORT bool CreateDataSetAndTableOutputs(vtkInformationVector** inputVector, vtkInformationVector* outputVector);

/// A composite input's leaves (vtkPolyData or vtkUnstructuredGrid, each an
/// object) appended into one dataset, vtkPolyData when every leaf is one,
/// with point and cell arrays BlockIndex (the leaf's number in traversal
/// order); arrays not on every leaf are named in dropped. A vtkPointSet
/// comes back as it is. Throws InputError for other leaves.
ANIMGCIO_EXPORT vtkSmartPointer<vtkPointSet> FlattenInput(vtkDataObject* input, std::vector<std::string>& dropped);

/// Restricts an input port to vtkPolyData, vtkUnstructuredGrid and
/// vtkMultiBlockDataSet (flattened with FlattenInput).
ANIMGCIO_EXPORT void RequireMeshOrComposite(vtkInformation* portInfo);

/// Restricts an input port to vtkPolyData and vtkUnstructuredGrid.
ANIMGCIO_EXPORT void RequirePolyDataOrUnstructuredGrid(vtkInformation* portInfo);

/// Encodes the blocks of a sequence (one block when it is isomorphic) with
/// the settings' method and rate (targets included). With
/// PreservePointOrder off, each block is first reordered in place to the
/// connectivity coder's order and pointFromFile[b] receives the original
/// index of each point block b stores; otherwise pointFromFile[b] is empty.
ANIMGCIO_EXPORT RateOutcome Compress(std::vector<Sequence>& blocks, vtkAnimGCCompressionSettings* settings,
  const ProgressCallback& progress, std::vector<std::vector<std::int64_t>>& pointFromFile);

/// The encoder options the settings choose (method and rate settings).
ANIMGCIO_EXPORT EncoderOptions OptionsOf(vtkAnimGCCompressionSettings* settings);
/// The rate and error targets the settings set.
ANIMGCIO_EXPORT RateTarget TargetOf(vtkAnimGCCompressionSettings* settings);

/// ParaView's processes as the Core's communicator.
class ANIMGCIO_EXPORT ControllerCommunicator final : public Communicator
{
public:
  explicit ControllerCommunicator(vtkMultiProcessController* controller)
    : Controller(controller)
  {
  }
  int Rank() const override;
  int Size() const override;
  std::vector<Bytes> AllGather(const Bytes& mine) override;
  void Sum(double* values, std::size_t count) override;
  void Minimum(double* values, std::size_t count) override;
  void Maximum(double* values, std::size_t count) override;
  void Broadcast(Bytes& bytes) override;
  std::vector<Bytes> Gather(const Bytes& mine) override;
  Bytes Scatter(const std::vector<Bytes>& parts) override;

private:
  vtkMultiProcessController* Controller;
};

/// A piece's global point ids: the point GlobalIds attribute, else an
/// array vtkOriginalPointIds (VTK's extraction filters) or OriginalPointId
/// (the AnimGC reader's pieces); empty without. name receives the array's.
ANIMGCIO_EXPORT std::vector<std::int64_t> GlobalPointIds(vtkPointSet* data, std::string* name = nullptr);
/// The same for cells (GlobalIds, vtkOriginalCellIds, OriginalCellId).
ANIMGCIO_EXPORT std::vector<std::int64_t> GlobalCellIds(vtkPointSet* data, std::string* name = nullptr);
/// 1 for each cell VTK's ghost array marks as another piece's (DUPLICATECELL),
/// else 0; empty without a ghost array.
ANIMGCIO_EXPORT std::vector<std::uint8_t> GhostCells(vtkPointSet* data);

/// Why a parallel run refuses a piece without global point ids.
constexpr const char* MissingGlobalIds =
  "a parallel run needs each piece's global point ids: a GlobalIds point attribute, or an array "
  "vtkOriginalPointIds or OriginalPointId (apply Generate Global Ids to data without them)";

/// One process's piece of a distributed dataset, collected time step after
/// time step for EncodeDistributed. The point ids in the whole dataset come
/// from GlobalPointIds, the cells' from GlobalCellIds (optional). Cells marked
/// DUPLICATECELL in vtkGhostType are another piece's. The id and ghost
/// arrays describe the partition and are not stored.
class ANIMGCIO_EXPORT PieceCollector
{
public:
  explicit PieceCollector(std::int64_t numberOfFrames);
  /// Throws InputError for a piece without global point ids, or whose ids
  /// or ghost cells change between time steps.
  void AddFrame(vtkPointSet* data, double time, ArrayExclusions excluded, std::vector<std::string>& skipped);
  SequencePiece Finish();

private:
  SequenceBuilder Builder;
  SequencePiece Piece;
};

/// Collective: the pieces the processes collected (their collection errors,
/// if any, agreed on first) encoded together with the settings' method and
/// rate or targets (EncodeDistributedToTarget).
/// finished, if given, receives this process's piece.
ANIMGCIO_EXPORT DistributedEncoding CompressPieces(PieceCollector& collected, const std::string& collectionError,
  vtkAnimGCCompressionSettings* settings, Communicator& comm, const ProgressCallback& progress,
  SequencePiece* finished = nullptr);

/// Bits per vertex per frame of a file of bytes over these blocks.
ANIMGCIO_EXPORT double BitsPerVertexFrame(std::uint64_t bytes, const std::vector<Sequence>& blocks);

/// Drives an algorithm through every time step of its input(s) with the
/// pipeline's CONTINUE_EXECUTING loop (ParaView 5.11 has no
/// vtkTemporalAlgorithm): Reset in RequestInformation, RequestCurrent in
/// RequestUpdateExtent, Advance after each step's RequestData.
class ANIMGCIO_EXPORT TimeStepSweep
{
public:
  /// times: the input's TIME_STEPS; empty for an untimed input (one step).
  void Reset(std::vector<double> times);
  const std::vector<double>& Times() const { return StepTimes; }
  std::size_t NumberOfSteps() const { return StepTimes.empty() ? 1 : StepTimes.size(); }
  std::size_t Index() const { return Current; }
  double Time() const { return StepTimes.empty() ? 0.0 : StepTimes[Current]; }
  /// Sets UPDATE_TIME_STEP of an input to the step being visited.
  void RequestCurrent(vtkInformation* inputInfo) const;
  /// Moves to the next step; returns true, with CONTINUE_EXECUTING set,
  /// while steps remain.
  bool Advance(vtkInformation* request);
  /// After the last step: returns true, with CONTINUE_EXECUTING set, when the
  /// downstream request was for another step, so that one more pass brings
  /// the input at the requested time.
  bool ContinueForRequestedTime(vtkInformation* request, vtkInformation* outputInfo) const;
  /// Ends the loop: clears CONTINUE_EXECUTING and rewinds.
  void Stop(vtkInformation* request);

private:
  std::vector<double> StepTimes;
  std::size_t Current = 0;
};

/// Sets UPDATE_TIME_STEP of an input to the time requested downstream, if any.
ANIMGCIO_EXPORT void ForwardRequestedTime(vtkInformation* outputInfo, vtkInformation* inputInfo);

/// Time values an input publishes (TIME_STEPS), or an empty list.
ANIMGCIO_EXPORT std::vector<double> InputTimeSteps(vtkInformation* inputInfo);

/// Index of the time step for a requested time: the last step at or before
/// it (ParaView's convention), clamped to the range.
ANIMGCIO_EXPORT std::size_t TimeIndex(const std::vector<double>& times, double requested);

} // namespace bridge
} // namespace animgc

#endif
