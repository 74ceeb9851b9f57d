#include "animgc/parallel/Threads.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace animgc
{

namespace
{
thread_local int ThreadsOfThisThread = 1;
thread_local bool InsidePiece = false; // a ScopedThreads there keeps the count at 1
thread_local int Scopes = 0;           // the ScopedThreads alive on this thread
}

int ResolveThreads(int requested)
{
  if (requested <= 0)
  {
    requested = static_cast<int>(std::thread::hardware_concurrency());
  }
  return std::clamp(requested, 1, MaximumThreads);
}

ScopedThreads::ScopedThreads(int requested)
  : Previous(ThreadsOfThisThread)
{
  ThreadsOfThisThread = InsidePiece ? 1 : ResolveThreads(requested);
  ++Scopes;
}

ScopedThreads::~ScopedThreads()
{
  ThreadsOfThisThread = Previous;
  --Scopes;
}

int CurrentThreads()
{
  return ThreadsOfThisThread;
}

int DecoderThreads()
{
  return Scopes > 0 || InsidePiece ? ThreadsOfThisThread : ResolveThreads(0);
}

void ForEachPiece(std::int64_t pieces, const std::function<void(std::int64_t)>& work,
  const std::function<void(double)>& progress)
{
  const int threads = static_cast<int>(std::min<std::int64_t>(ThreadsOfThisThread, pieces));
  if (threads <= 1)
  {
    for (std::int64_t p = 0; p < pieces; ++p)
    {
      work(p);
      if (progress)
      {
        progress(static_cast<double>(p + 1) / static_cast<double>(pieces));
      }
    }
    return;
  }
  std::atomic<std::int64_t> next{ 0 }, done{ 0 };
  std::int64_t reported = 0; // by the calling thread
  std::exception_ptr failure;
  std::mutex failureLock;
  const auto run = [&](bool caller)
  {
    const ScopedThreads serialInside(1);
    const bool outerPiece = InsidePiece;
    InsidePiece = true;
    for (std::int64_t p = next++; p < pieces; p = next++)
    {
      try
      {
        work(p);
      }
      catch (...)
      {
        const std::lock_guard<std::mutex> lock(failureLock);
        if (!failure)
        {
          failure = std::current_exception();
        }
      }
      const std::int64_t finished = ++done;
      if (caller && progress)
      {
        reported = finished;
        progress(static_cast<double>(finished) / static_cast<double>(pieces));
      }
    }
    InsidePiece = outerPiece;
  };
  std::vector<std::thread> helpers;
  helpers.reserve(static_cast<std::size_t>(threads - 1));
  for (int t = 1; t < threads; ++t)
  {
    helpers.emplace_back(run, false);
  }
  run(true);
  for (std::thread& helper : helpers)
  {
    helper.join();
  }
  if (progress && reported < pieces)
  {
    progress(1.0); // the helpers finished the last pieces
  }
  if (failure)
  {
    std::rethrow_exception(failure);
  }
}

void ForEachRange(std::int64_t count, std::int64_t pieceSize,
  const std::function<void(std::int64_t first, std::int64_t size)>& work, const std::function<void(double)>& progress)
{
  pieceSize = std::max<std::int64_t>(1, pieceSize);
  const std::int64_t pieces = (count + pieceSize - 1) / pieceSize;
  ForEachPiece(pieces,
    [&](std::int64_t p)
    {
      const std::int64_t first = p * pieceSize;
      work(first, std::min(pieceSize, count - first));
    },
    progress);
}

void ReleaseFreedMemory()
{
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

} // namespace animgc
