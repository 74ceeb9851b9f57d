#include "animgc/format/Container.h"

#include "animgc/Errors.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>

#include <unistd.h>

namespace animgc
{

namespace
{
std::array<std::uint32_t, 256> MakeCrcTable()
{
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t n = 0; n < 256; ++n)
  {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k)
    {
      c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    }
    table[n] = c;
  }
  return table;
}

bool IsChunkType(const std::uint8_t* p)
{
  for (int i = 0; i < 4; ++i)
  {
    const bool letter = (p[i] >= 'A' && p[i] <= 'Z') || (p[i] >= 'a' && p[i] <= 'z') || p[i] == ' ';
    if (!letter)
    {
      return false;
    }
  }
  return true;
}
}

std::uint32_t Crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc)
{
  static const std::array<std::uint32_t, 256> table = MakeCrcTable();
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i)
  {
    crc = table[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
  }
  return ~crc;
}

ContainerWriter::ContainerWriter(bool withPreamble)
  : Preamble(withPreamble)
{
  if (!withPreamble)
  {
    return;
  }
  ByteWriter w;
  w.Raw(FileMagic.data(), FileMagic.size());
  w.U16(FormatMajorVersion);
  w.U16(FormatMinorVersion);
  File = std::move(w.Data);
}

void ContainerWriter::Add(const char* type, const Bytes& payload)
{
  ByteWriter w;
  w.Raw(type, 4);
  w.U64(payload.size());
  w.Raw(payload.data(), payload.size());
  // The first chunk's CRC also covers the preamble (magic and versions).
  const std::uint32_t preambleCrc = Preamble && File.size() == FilePreambleSize ? Crc32(File.data(), FilePreambleSize) : 0;
  w.U32(Crc32(w.Data.data(), w.Data.size(), preambleCrc));
  File.insert(File.end(), w.Data.begin(), w.Data.end());
}

Bytes ContainerWriter::Finish()
{
  Add(chunk::End, {});
  return std::move(File);
}

std::vector<Chunk> ParseContainer(const Bytes& file, std::uint64_t* truncatedAt)
{
  ByteReader preamble(file.data(), file.size(), "file preamble");
  const std::uint8_t* magic = preamble.Take(FileMagic.size());
  if (std::memcmp(magic, FileMagic.data(), FileMagic.size()) != 0)
  {
    throw FormatError("not an AnimGC file: bad magic at offset 0");
  }
  const std::uint16_t major = preamble.U16();
  const std::uint16_t minor = preamble.U16();
  if (major != FormatMajorVersion)
  {
    throw FormatError("unsupported format version " + std::to_string(major) + "." + std::to_string(minor) +
      " at offset 8 (this reader handles " + std::to_string(FormatMajorVersion) + ".x)");
  }
  std::vector<Chunk> chunks;
  std::uint64_t offset = FilePreambleSize;
  bool ended = false;
  while (offset < file.size())
  {
    const std::string where = " at offset " + std::to_string(offset);
    if (file.size() - offset < ChunkOverhead && truncatedAt)
    {
      break;
    }
    if (file.size() - offset < ChunkOverhead)
    {
      throw FormatError("truncated chunk" + where + ": " + std::to_string(file.size() - offset) + " bytes left");
    }
    const std::uint8_t* p = file.data() + offset;
    if (!IsChunkType(p))
    {
      throw FormatError("corrupt chunk type" + where);
    }
    Chunk c;
    c.Type.assign(reinterpret_cast<const char*>(p), 4);
    ByteReader lengthReader(p + 4, 8, "chunk " + c.Type, offset + 4);
    c.Size = lengthReader.U64();
    if (c.Size > file.size() - offset - ChunkOverhead && truncatedAt)
    {
      break;
    }
    if (c.Size > file.size() - offset - ChunkOverhead)
    {
      throw FormatError("chunk " + c.Type + where + " claims " + std::to_string(c.Size) +
        " bytes but the file ends first (truncated or corrupt)");
    }
    c.Offset = offset;
    c.Payload = p + 12;
    const std::uint32_t stored = ByteReader(p + 12 + c.Size, 4, "chunk " + c.Type, offset + 12 + c.Size).U32();
    const std::uint32_t preambleCrc = offset == FilePreambleSize ? Crc32(file.data(), FilePreambleSize) : 0;
    // Fuzzing builds skip the check so that mutated payloads reach the decoders.
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
    if (Crc32(p, 12 + c.Size, preambleCrc) != stored)
#else
    if (false && stored != Crc32(p, 12 + c.Size, preambleCrc))
#endif
    {
      throw FormatError("chunk " + c.Type + where + ": CRC mismatch (corrupt data)");
    }
    offset += ChunkOverhead + c.Size;
    if (c.Type == chunk::End)
    {
      ended = true;
      break;
    }
    chunks.push_back(c);
  }
  if (!ended && truncatedAt)
  {
    *truncatedAt = offset;
    return chunks;
  }
  if (truncatedAt)
  {
    *truncatedAt = 0;
  }
  if (!ended)
  {
    throw FormatError("truncated file: no end chunk after offset " + std::to_string(offset));
  }
  if (offset != file.size())
  {
    throw FormatError("unexpected data after the end chunk at offset " + std::to_string(offset));
  }
  return chunks;
}

void WriteFileAtomically(const std::string& path, const Bytes& data)
{
  std::random_device device;
  const std::string temporary = path + ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(device());
  std::FILE* out = std::fopen(temporary.c_str(), "wb");
  if (!out)
  {
    throw std::runtime_error("cannot create '" + temporary + "': " + std::strerror(errno));
  }
  const bool written = std::fwrite(data.data(), 1, data.size(), out) == data.size();
  const bool flushed = std::fflush(out) == 0 && ::fsync(::fileno(out)) == 0;
  const bool closed = std::fclose(out) == 0;
  if (!written || !flushed || !closed)
  {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot write '" + temporary + "': " + reason);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
  {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot rename the written file to '" + path + "': " + reason);
  }
}

Bytes ReadWholeFile(const std::string& path)
{
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in)
  {
    throw std::runtime_error("cannot open '" + path + "'");
  }
  const std::streamoff size = in.tellg();
  if (size < 0)
  {
    throw std::runtime_error("cannot read '" + path + "'");
  }
  Bytes data(static_cast<std::size_t>(size));
  in.seekg(0);
  if (size > 0 && !in.read(reinterpret_cast<char*>(data.data()), size))
  {
    throw std::runtime_error("cannot read '" + path + "'");
  }
  return data;
}

} // namespace animgc
