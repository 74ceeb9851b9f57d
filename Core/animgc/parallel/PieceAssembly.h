// The pieces of a sequence distributed over processes by points (ParaView's
// MPI ranks), and the one file's side data assembled from them on rank 0:
// each piece sends its cells, arrays and times over global point indices
// (without its ghost cells), rank 0 joins them in the file's order and tells
// each piece the file row of its points and which of them it stores.
#pragma once

#include "animgc/Sequence.h"
#include "animgc/parallel/Communicator.h"

#include <cstdint>
#include <vector>

namespace animgc
{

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

/// The whole sequence's side data (rank 0) and this piece's rows in it.
struct AssembledPieces
{
  Sequence Side; // rank 0: everything but the geometry (Trajectories has no columns)
  /// For each local point, its row in the file, and whether this piece
  /// stores it (the first piece in rank order that holds the point does).
  std::vector<std::int64_t> FileRows;
  std::vector<std::uint8_t> Stored;
  std::int64_t NumberOfPoints = 0; // of the whole sequence, on every process
};

/// Collective. reorder: points and cells in the connectivity coder's order
/// (as ReorderToCoderOrder), else in global order. Throws InputError on
/// every process when the pieces do not make one sequence.
AssembledPieces AssemblePieces(const SequencePiece& piece, bool reorder, Communicator& comm);

} // namespace animgc
