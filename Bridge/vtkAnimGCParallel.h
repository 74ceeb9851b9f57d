// A parallel run in ParaView as the Core sees it: the process controller as
// its Communicator, a piece's global ids and ghost cells, a piece collected
// time step after time step, and the pieces the reader hands each process.
// Not wrapped.
#ifndef vtkAnimGCParallel_h
#define vtkAnimGCParallel_h

#include "AnimGCBridgeModule.h"

#include "vtkAnimGCConversion.h"

#include "animgc/encoder/DistributedEncoder.h"
#include "animgc/parallel/Communicator.h"

#include <vtkSmartPointer.h>

#include <cstdint>
#include <string>
#include <vector>

class vtkMultiProcessController;
class vtkPointSet;
class vtkPoints;

namespace animgc
{
namespace bridge
{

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
ANIMGCBRIDGE_EXPORT Piece ExtractPiece(
  vtkPointSet* topology, std::int64_t numberOfPoints, int piece, int pieces, int ghostLevels);

/// The decoded geometry of frame f at a piece's points, from their rows
/// gathered once (block.Gather(piece.Ascending)).
ANIMGCBRIDGE_EXPORT vtkSmartPointer<vtkPoints> PiecePoints(const CompressedSequence& block,
  const CompressedSequence::GatheredPoints& gathered, const Piece& piece, std::int64_t f);

/// ParaView's processes as the Core's communicator.
class ANIMGCBRIDGE_EXPORT ControllerCommunicator final : public Communicator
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
ANIMGCBRIDGE_EXPORT std::vector<std::int64_t> GlobalPointIds(vtkPointSet* data, std::string* name = nullptr);
/// The same for cells (GlobalIds, vtkOriginalCellIds, OriginalCellId).
ANIMGCBRIDGE_EXPORT std::vector<std::int64_t> GlobalCellIds(vtkPointSet* data, std::string* name = nullptr);
/// 1 for each cell VTK's ghost array marks as another piece's (DUPLICATECELL),
/// else 0; empty without a ghost array.
ANIMGCBRIDGE_EXPORT std::vector<std::uint8_t> GhostCells(vtkPointSet* data);

/// Why a parallel run refuses a piece without global point ids.
constexpr const char* MissingGlobalIds =
  "a parallel run needs each piece's global point ids: a GlobalIds point attribute, or an array "
  "vtkOriginalPointIds or OriginalPointId (apply Generate Global Ids to data without them)";

/// One process's piece of a distributed dataset, collected time step after
/// time step for EncodeDistributed. The point ids in the whole dataset come
/// from GlobalPointIds, the cells' from GlobalCellIds (optional). Cells marked
/// DUPLICATECELL in vtkGhostType are another piece's. The id and ghost
/// arrays describe the partition and are not stored.
class ANIMGCBRIDGE_EXPORT PieceCollector
{
public:
  explicit PieceCollector(std::int64_t numberOfFrames);
  /// Throws InputError for a piece whose ids or ghost cells change between
  /// time steps. A piece without global point ids is numbered from 0
  /// (ImpliedIds): right only when it is the one piece with points.
  void AddFrame(vtkPointSet* data, double time, ArrayExclusions excluded, std::vector<std::string>& skipped);
  SequencePiece Finish();
  /// Whether the piece had points and no global ids (a reader that is not
  /// parallel gives all to the first process: its indices are the ids).
  bool ImpliedIds() const { return Implied; }
  bool HasPoints() const { return Held; }

private:
  SequenceBuilder Builder;
  SequencePiece Piece;
  bool Implied = false;
  bool Held = false; // some frame had points
};

} // namespace bridge
} // namespace animgc

#endif
