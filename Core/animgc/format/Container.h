// The chunked .agc container (docs/FORMAT.md): magic, version, then chunks
// of (type, length, payload, CRC-32).
#pragma once

#include "animgc/Bytes.h"

#include <array>
#include <string>
#include <vector>

namespace animgc
{

constexpr std::array<std::uint8_t, 8> FileMagic{ 0x89, 'A', 'G', 'C', 0x0D, 0x0A, 0x1A, 0x0A };
constexpr std::uint16_t FormatMajorVersion = 1;
constexpr std::uint16_t FormatMinorVersion = 11;
/// Bytes before the first chunk: magic and two version numbers.
constexpr std::size_t FilePreambleSize = 12;
/// Bytes around a payload: type (4), length (8) and CRC (4).
constexpr std::size_t ChunkOverhead = 16;

/// Chunk type codes, four ASCII letters. An upper-case first letter marks a
/// critical chunk (a reader that does not know it must refuse the file); a
/// lower-case one may be skipped.
namespace chunk
{
constexpr const char* Header = "HEAD";
constexpr const char* Block = "BLCK"; // the header of each further block
constexpr const char* Topology = "TOPO";
constexpr const char* PreviousTopology = "TPRV"; // in place of TOPO: the previous block's cells (format 1.6)
constexpr const char* Tree = "TREE"; // the composite or structured dataset the mesh was flattened from
constexpr const char* Array = "ARAY";
constexpr const char* BoundedArray = "BARY"; // an array coded under an error bound (trajectory PCA)
constexpr const char* PredictedArray = "BPRD"; // an array coded under an error bound (prediction)
constexpr const char* PointReference = "PREF"; // the points are this reference plus a displacement array
constexpr const char* BoundedPoints = "PBND"; // a one-frame block's points under the vertex bound (format 1.4)
constexpr const char* TreePoints = "PGRD"; // static points the TREE's grids imply: none stored (format 1.4)
constexpr const char* PcaGeometry = "GPCA";
constexpr const char* ClusteredGeometry = "CPCA";
constexpr const char* SharedPcaGeometry = "GPCS"; // GPCA without coefficients: a key block's before it (format 1.8)
constexpr const char* Prediction = "PRED"; // the geometry chunk's levels are residuals of a prediction (mesh, time)
constexpr const char* Corrections = "VCOR";
constexpr const char* ObjectMap = "OMAP"; // M-OPCA: a block's components in the coded objects
constexpr const char* Objects = "OBJS";   // M-OPCA: the coded objects, once, last
constexpr const char* SvdBase = "SVDB";     // SVD: singular values and the base layers
constexpr const char* SvdSpatial = "SVDS";  // SVD: one spatial enhancement layer
constexpr const char* SvdTemporal = "SVDT"; // SVD: one temporal enhancement layer
constexpr const char* SvdQuality = "SVDQ";  // SVD: one refinement bit plane
constexpr const char* End = "AEND";
constexpr const char* EncoderInfo = "info";
}

std::uint32_t Crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);

struct Chunk
{
  std::string Type;
  std::uint64_t Offset = 0; // of the chunk's type field in the file
  const std::uint8_t* Payload = nullptr;
  std::uint64_t Size = 0;
  /// A reader over the payload whose errors name this chunk and its offsets.
  ByteReader Reader() const { return ByteReader(Payload, Size, "chunk " + Type, Offset + 12); }
};

class ContainerWriter
{
public:
  /// withPreamble false: chunks that continue a file already begun (no
  /// magic, versions or preamble CRC), as an appended block's.
  explicit ContainerWriter(bool withPreamble = true);
  void Add(const char* type, const Bytes& payload);
  /// Appends the end chunk and returns the file.
  Bytes Finish();

private:
  Bytes File;
  bool Preamble = true;
};

/// Checks magic, version, every CRC and the end chunk. The chunks point into file.
/// With truncatedAt, a file that ends early (inside a chunk or before the end
/// chunk) is no error: the complete chunks before that are returned and
/// *truncatedAt is the offset of the first missing byte (0 if complete).
std::vector<Chunk> ParseContainer(const Bytes& file, std::uint64_t* truncatedAt = nullptr);

/// Writes to path via a temporary file and a rename, so a failure never leaves
/// a partial file under the target name. Throws std::runtime_error.
void WriteFileAtomically(const std::string& path, const Bytes& data);
Bytes ReadWholeFile(const std::string& path);

} // namespace animgc
