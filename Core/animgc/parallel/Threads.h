// Threads for the encoder's data-parallel passes (blocks of rows, columns,
// clusters). Work is cut into pieces that do not depend on the number of
// threads and each piece is computed alike by whichever thread takes it, so
// a file is the same bytes whatever the thread count.
#pragma once

#include <cstdint>
#include <functional>

namespace animgc
{

/// Threads for a Threads setting: 0 means every core, and the result is at
/// least 1 (and at most MaximumThreads).
int ResolveThreads(int requested);
constexpr int MaximumThreads = 256;

/// The calling thread's thread count for ForEachPiece while it lives
/// (nested scopes restore the outer count). The encoder sets it from its
/// options; code below reads it instead of passing it through every call.
class ScopedThreads
{
public:
  explicit ScopedThreads(int requested);
  ~ScopedThreads();
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;

private:
  int Previous;
};

/// The calling thread's current count (1 outside any ScopedThreads).
int CurrentThreads();

/// For a decoder, which has no Threads setting: the calling thread's count
/// when a ScopedThreads chose one (an encoder measuring its own file, a
/// piece of a parallel loop: 1), else every core.
int DecoderThreads();

/// Calls work(piece) once for every piece in [0, pieces), on up to
/// CurrentThreads() threads; returns when all are done. The first exception
/// thrown by a piece is rethrown here (the other pieces still finish).
/// work must only write what its piece owns. Inside work, CurrentThreads()
/// is 1, even under a ScopedThreads there: nested loops run serially.
/// progress, if given, is called on the calling thread only (a GUI's
/// progress bar), with the share of pieces done.
void ForEachPiece(std::int64_t pieces, const std::function<void(std::int64_t)>& work,
  const std::function<void(double)>& progress = {});

/// ForEachPiece over [0, count) cut into pieces of pieceSize (the last one
/// shorter): work(first, size).
void ForEachRange(std::int64_t count, std::int64_t pieceSize,
  const std::function<void(std::int64_t first, std::int64_t size)>& work,
  const std::function<void(double)>& progress = {});

/// Hands the free pages of every heap arena back to the system (glibc's
/// malloc_trim; nothing on other C libraries). Each thread's arena, and the
/// main heap below its top, keep what was freed resident, so the peaks of
/// the encoder's stages would add up in its resident size: it calls this
/// between them.
void ReleaseFreedMemory();

} // namespace animgc
