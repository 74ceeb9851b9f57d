#include "animgc/file/FileAppender.h"

#include "animgc/file/FileWriter.h"
#include "animgc/format/Container.h"

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <unistd.h>

namespace animgc
{

BlockFileAppender::BlockFileAppender(std::string path)
  : Target(std::move(path))
{
}

namespace
{
/// The end chunk every file ends with: its type, a zero length and its CRC.
std::array<std::uint8_t, ChunkOverhead> EndChunk()
{
  ContainerWriter empty(false);
  const Bytes end = empty.Finish();
  std::array<std::uint8_t, ChunkOverhead> bytes{};
  std::memcpy(bytes.data(), end.data(), ChunkOverhead);
  return bytes;
}
}

void BlockFileAppender::Append(const Bytes& singleBlockFile)
{
  if (Appended == 0)
  {
    WriteFileAtomically(Target, singleBlockFile);
    Size = singleBlockFile.size();
    ++Appended;
    return;
  }
  const Bytes tail = AppendedBlock(singleBlockFile);
  std::FILE* file = std::fopen(Target.c_str(), "r+b");
  if (!file)
  {
    throw std::runtime_error("cannot open '" + Target + "' to append a block: " + std::strerror(errno));
  }
  const auto fail = [&](const std::string& what)
  {
    const std::string reason = errno ? std::string(": ") + std::strerror(errno) : std::string();
    std::fclose(file);
    throw std::runtime_error("cannot append a block to '" + Target + "': " + what + reason);
  };
  errno = 0;
  const long endOffset = static_cast<long>(Size - ChunkOverhead);
  std::array<std::uint8_t, ChunkOverhead> end{};
  if (std::fseek(file, 0, SEEK_END) != 0 || std::ftell(file) != static_cast<long>(Size) ||
    std::fseek(file, endOffset, SEEK_SET) != 0 || std::fread(end.data(), 1, end.size(), file) != end.size() ||
    end != EndChunk())
  {
    errno = 0;
    fail("the file is not the one written before (another program changed it)");
  }
  if (std::fseek(file, endOffset, SEEK_SET) != 0 || std::fwrite(tail.data(), 1, tail.size(), file) != tail.size() ||
    std::fflush(file) != 0 || ::fsync(::fileno(file)) != 0)
  {
    fail("write failed");
  }
  if (std::fclose(file) != 0)
  {
    throw std::runtime_error("cannot append a block to '" + Target + "': " + std::strerror(errno));
  }
  Size = Size - ChunkOverhead + tail.size();
  ++Appended;
}

} // namespace animgc
