// animgc_inspect FILE.agc: what a file holds, as JSON on stdout, for the
// `animgc info` command. Exit codes: 0 ok, 1 not a readable AnimGC file
// (the message on stderr), 2 internal error.
#include "animgc/DataTree.h"
#include "animgc/Figures.h"
#include "animgc/file/FileReader.h"
#include "animgc/Errors.h"
#include "animgc/methods/SvdCodec.h"

#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace
{

std::string Quoted(const std::string& s)
{
  std::string out = "\"";
  for (char c : s)
  {
    if (c == '"' || c == '\\')
    {
      out += '\\';
      out += c;
    }
    else if (static_cast<unsigned char>(c) < 0x20)
    {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", c);
      out += escaped;
    }
    else
    {
      out += c;
    }
  }
  return out + "\"";
}

const char* AssociationName(animgc::Association a)
{
  return a == animgc::Association::Point ? "point" : (a == animgc::Association::Cell ? "cell" : "field");
}

void Tree(std::ostream& o, const animgc::TreeNode& node)
{
  o << "{\"type\": " << Quoted(animgc::ClassName(node.Kind)) << ", \"name\": " << (node.Named ? Quoted(node.Name) : "null");
  if (animgc::IsComposite(node.Kind))
  {
    o << ", \"children\": [";
    for (std::size_t c = 0; c < node.Children.size(); ++c)
    {
      o << (c ? ", " : "");
      Tree(o, node.Children[c]);
    }
    o << "]";
  }
  else if (node.Kind != animgc::TreeKind::Empty)
  {
    o << ", \"points\": " << node.Points << ", \"cells\": " << node.Cells;
  }
  o << "}";
}

void Block(std::ostream& o, const animgc::CompressedSequence& b, std::int64_t firstFrame)
{
  const animgc::FileHeader& h = b.Header;
  o << "{\"first_frame\": " << firstFrame << ", \"frames\": " << h.NumberOfFrames() << ", \"points\": "
    << h.NumberOfPoints << ", \"cells\": " << h.NumberOfCells << ", \"method\": " << Quoted(animgc::MethodName(h.Codec))
    << ", \"dataset\": " << Quoted(h.Kind == animgc::DatasetKind::PolyData ? "vtkPolyData" : "vtkUnstructuredGrid")
    << ", \"quantization_bits\": " << h.Written.QuantizationBits << ", \"energy_threshold\": " << h.Written.EnergyThreshold
    << ", \"geometry_bytes\": " << b.GeometryBytes << ", \"components_per_cluster\": [";
  for (std::size_t c = 0; c < b.Geometry.Clusters.size(); ++c)
  {
    o << (c ? ", " : "") << b.Geometry.Clusters[c].Coefficients.cols();
  }
  o << "], \"arrays\": [";
  for (std::size_t a = 0; a < b.Arrays.size(); ++a)
  {
    const animgc::ArrayInfo& info = b.Arrays[a].Info;
    o << (a ? ", " : "") << "{\"name\": " << Quoted(info.Name) << ", \"association\": \"" << AssociationName(info.Where)
      << "\", \"components\": " << info.Components << ", \"constant\": " << (b.Arrays[a].Constant ? "true" : "false")
      << ", \"coding\": \"" << (b.Bounded[a] ? "bounded" : "exact") << "\", \"error_bound\": " << b.ArrayBound(a)
      << ", \"basis_vectors\": " << (b.Bounded[a] ? b.Bounded[a]->BasisVectors() : 0) << ", \"bytes\": " << b.ArrayBytes[a]
      << "}";
  }
  o << "], \"point_reference\": " << (b.Reference ? Quoted(b.Reference->Array) : std::string("null"))
    << ", \"point_bound\": " << (b.Reference ? b.Reference->Bound : 0.0)
    << ", \"points_implied\": " << (b.Reference && b.Reference->Implied ? "true" : "false");
  o << ", \"tree\": ";
  if (b.Structure)
  {
    Tree(o, *b.Structure);
  }
  else
  {
    o << "null";
  }
  if (b.Scalable)
  {
    const animgc::ScalableGeometry& s = *b.Scalable;
    o << ", \"layers\": {\"spatial\": " << s.SpatialLayerCount() << ", \"temporal\": " << s.TemporalLayerCount()
      << ", \"quality\": " << s.QualityLayerCount() << ", \"decoded_spatial\": " << s.DecodedSpatialLayers()
      << ", \"decoded_temporal\": " << s.DecodedTemporalLayers() << ", \"decoded_quality\": " << s.DecodedQualityLayers()
      << "}";
  }
  o << "}";
}

} // namespace

int main(int argc, char** argv)
{
  if (argc != 2)
  {
    std::cerr << "usage: animgc_inspect FILE.agc\n";
    return 1;
  }
  if (!std::ifstream(argv[1], std::ios::binary))
  {
    std::cerr << "animgc: cannot open '" << argv[1] << "'\n";
    return 1;
  }
  try
  {
    const animgc::CompressedFile f = animgc::CompressedFile::FromFile(argv[1]);
    std::ostringstream o;
    o.precision(17);
    o << "{\"file\": " << Quoted(argv[1]) << ", \"file_bytes\": " << f.FileBytes << ", \"geometry_bytes\": "
      << f.GeometryBytes << ", \"frames\": " << f.NumberOfFrames() << ", \"vertex_frames\": " << f.VertexFrames
      << ", \"bits_per_vertex_frame\": "
      << animgc::BitsPerVertexFrame(f.FileBytes, f.VertexFrames)
      << ", \"encoder\": " << Quoted(f.Blocks.empty() ? "" : f.Blocks.front().EncoderVersion)
      << ", \"truncation\": " << Quoted(f.Truncation) << ", \"times\": [";
    for (std::size_t t = 0; t < f.Times.size(); ++t)
    {
      o << (t ? ", " : "") << f.Times[t];
    }
    o << "], \"blocks\": [";
    for (std::size_t b = 0; b < f.Blocks.size(); ++b)
    {
      o << (b ? ", " : "");
      Block(o, f.Blocks[b], f.FirstFrame[b]);
    }
    std::size_t objects = 0, staticObjects = 0;
    for (const animgc::CompressedSequence& b : f.Blocks)
    {
      if (b.Objects)
      {
        objects = b.Objects->Objects.size();
        staticObjects = 0;
        for (const animgc::CodedObject& c : b.Objects->Objects)
        {
          staticObjects += c.Static ? 1 : 0;
        }
        break; // every block shares the file's objects
      }
    }
    o << "], \"objects\": " << objects << ", \"static_objects\": " << staticObjects << ", \"chunks\": [";
    for (std::size_t c = 0; c < f.Chunks.size(); ++c)
    {
      o << (c ? ", " : "") << "{\"type\": " << Quoted(f.Chunks[c].Type) << ", \"offset\": " << f.Chunks[c].Offset
        << ", \"bytes\": " << f.Chunks[c].Size << "}";
    }
    o << "]}\n";
    std::cout << o.str();
    return 0;
  }
  catch (const animgc::FormatError& e)
  {
    std::cerr << "animgc: " << argv[1] << ": " << e.what() << "\n";
    return 1;
  }
  catch (const std::exception& e)
  {
    std::cerr << "animgc: internal error: " << e.what() << "\n";
    return 2;
  }
}
