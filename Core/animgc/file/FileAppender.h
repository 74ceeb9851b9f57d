// A file written block by block while its frames still come (in situ,
// issue 32): after each block the file on disk is a complete .agc file, and
// a writer stopped while it appends a block leaves the blocks before it
// (the reader reads them and says the file is incomplete).
#pragma once

#include "animgc/Bytes.h"

#include <cstdint>
#include <string>

namespace animgc
{

class BlockFileAppender
{
public:
  explicit BlockFileAppender(std::string path);
  /// A single-block file (one window): the first writes the file anew, as
  /// WriteFileAtomically; each further one takes the place of the file's end
  /// chunk (AppendedBlock), flushed to the disk before it returns. Throws
  /// std::runtime_error when the file on disk is no longer the one written.
  void Append(const Bytes& singleBlockFile);
  std::size_t Blocks() const { return Appended; }
  std::uint64_t FileBytes() const { return Size; }
  const std::string& Path() const { return Target; }

private:
  std::string Target;
  std::size_t Appended = 0;
  std::uint64_t Size = 0; // of the file on disk after the last append
};

} // namespace animgc
