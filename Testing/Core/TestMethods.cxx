// The geometry-method seam (methods/GeometryMethod.h): the method list is
// the Core's, and the lists the XML, the Bridge and Python show are tied to
// it; a method added outside the built-in table (a toy, here in the test
// only) is reached by the encoders and the reader through one registration.
#include "TestSupport.h"

#include "animgc/Errors.h"
#include "animgc/encoder/RateControl.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/file/FileReader.h"
#include "animgc/methods/ArrayCoder.h"
#include "animgc/methods/GeometryMethod.h"
#include "animgc/methods/MethodTable.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

using namespace animgc;

namespace
{
std::string SourceText(const std::string& path)
{
  std::ifstream in(std::string(ANIMGC_SOURCE_DIR) + "/" + path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_FALSE(text.str().empty()) << path;
  return text.str();
}

std::map<int, std::string> BuiltInNames()
{
  std::map<int, std::string> names;
  for (const auto& m : BuiltInMethods())
  {
    names[static_cast<int>(m->Id())] = m->Name();
  }
  return names;
}

/// The text between the first match of begin and the next end after it.
std::string Between(const std::string& text, const std::string& begin, const std::string& end)
{
  const std::size_t a = text.find(begin);
  EXPECT_NE(a, std::string::npos) << begin;
  const std::size_t b = text.find(end, a);
  return a == std::string::npos || b == std::string::npos ? std::string() : text.substr(a, b - a);
}
}

TEST(Methods, TheXmlListsTheCoreMethods)
{
  const std::string domain =
    Between(SourceText("ParaViewPlugin.xml"), "<IntVectorProperty name=\"Method\"", "</EnumerationDomain>");
  std::map<int, std::string> xml;
  const std::regex entry("<Entry value=\"([0-9]+)\" text=\"([^\"]+)\"");
  for (std::sregex_iterator i(domain.begin(), domain.end(), entry), e; i != e; ++i)
  {
    xml[std::stoi((*i)[1])] = (*i)[2];
  }
  EXPECT_EQ(xml, BuiltInNames());
}

TEST(Methods, PythonListsTheCoreMethodsInOrder)
{
  const std::string tuple = Between(SourceText("Python/animgc/compression.py"), "METHODS = (", ")");
  std::vector<std::string> python;
  const std::regex quoted("\"([^\"]+)\"");
  for (std::sregex_iterator i(tuple.begin(), tuple.end(), quoted), e; i != e; ++i)
  {
    python.push_back((*i)[1]);
  }
  std::vector<std::string> core;
  for (const auto& [number, name] : BuiltInNames())
  {
    core.push_back(name);
  }
  EXPECT_EQ(python, core);
}

TEST(Methods, TheBridgeEnumHasTheCoreNumbers)
{
  // The Bridge's identifiers are the Core's names without the hyphen.
  const std::string body = Between(SourceText("Bridge/vtkAnimGCCompressionSettings.h"), "enum Methods", "};");
  std::map<int, std::string> bridge;
  const std::regex value("([A-Z]+) = ([0-9]+)");
  for (std::sregex_iterator i(body.begin(), body.end(), value), e; i != e; ++i)
  {
    bridge[std::stoi((*i)[2])] = (*i)[1];
  }
  std::map<int, std::string> core = BuiltInNames();
  for (auto& [number, name] : core)
  {
    name.erase(std::remove(name.begin(), name.end(), '-'), name.end());
  }
  EXPECT_EQ(bridge, core);
}

TEST(Methods, TheRegistryAnswersForEveryBuiltInMethod)
{
  for (const auto& [number, name] : BuiltInNames())
  {
    const Method id = static_cast<Method>(number);
    ASSERT_NE(FindMethod(id), nullptr) << name;
    EXPECT_EQ(MethodName(id), name);
    EXPECT_EQ(&MethodOf(id), FindMethod(id));
  }
  EXPECT_EQ(FindMethod(static_cast<Method>(0)), nullptr);
  EXPECT_STREQ(MethodName(static_cast<Method>(0)), "unknown");
  EXPECT_THROW(MethodOf(static_cast<Method>(0)), InputError);
}

namespace
{
/// A toy method: B itself, as doubles, in one chunk TOYB. It decodes as a
/// PCA geometry of zero mean, identity basis and B as the coefficients, so
/// a file of it must give back B exactly.
constexpr Method ToyId = static_cast<Method>(200);
constexpr const char* ToyChunk = "TOYB";

class ToyAnalysis final : public BlockAnalysis
{
public:
  explicit ToyAnalysis(const Sequence& sequence)
    : Source(sequence)
  {
  }
  std::vector<std::int64_t> ComponentsAt(const Rate&) const override { return {}; }
  Coded Encode(const Rate&, const GeometryPrediction&, ClusterTrials*) const override
  {
    const Eigen::MatrixXd b = Source.Trajectories.ToDouble();
    ByteWriter w;
    for (Eigen::Index i = 0; i < b.rows(); ++i)
    {
      for (Eigen::Index j = 0; j < b.cols(); ++j)
      {
        w.F64(b(i, j));
      }
    }
    Coded out;
    out.Geometry.Codec = ToyId;
    out.Geometry.Chunks.push_back({ ToyChunk, std::move(w.Data) });
    out.Geometry.Components = b.cols();
    return out;
  }

private:
  const Sequence& Source;
};

class ToyDecoder final : public BlockDecoder
{
public:
  bool Read(const Chunk& c, std::uint64_t, const FileHeader& header, const Topology*, DecodedGeometry& out) override
  {
    if (c.Type != ToyChunk)
    {
      return false;
    }
    ByteReader r = c.Reader();
    const Eigen::Index columns = 3 * header.NumberOfFrames();
    PcaGeometry g;
    g.Mean = Eigen::RowVectorXd::Zero(columns);
    g.Basis = Eigen::MatrixXd::Identity(columns, columns);
    g.Coefficients.resize(header.NumberOfPoints, columns);
    for (Eigen::Index i = 0; i < g.Coefficients.rows(); ++i)
    {
      for (Eigen::Index j = 0; j < columns; ++j)
      {
        g.Coefficients(i, j) = r.F64();
      }
    }
    out.Geometry = ClusteredGeometry::FromPca(std::move(g));
    out.Present = true;
    out.Bytes += c.Size + ChunkOverhead;
    return true;
  }
};

class ToyMethod final : public GeometryMethod
{
public:
  explicit ToyMethod(Method id = ToyId)
    : Number(id)
  {
  }
  Method Id() const override { return Number; }
  const char* Name() const override { return "Toy"; }
  MethodTraits Traits() const override { return {}; }
  std::vector<std::string> ChunkTypes() const override { return { ToyChunk }; }
  std::unique_ptr<BlockAnalysis> Analyse(const Sequence& sequence, const EncoderOptions&, const ProgressCallback&) const override
  {
    return std::make_unique<ToyAnalysis>(sequence);
  }
  std::unique_ptr<BlockDecoder> Decoder() const override { return std::make_unique<ToyDecoder>(); }

private:
  Method Number;
};

Sequence DoubleSheet()
{
  return test::WavingGridBlocks(7, 6, 5, 1.0, test::GridTriangles(7, 6)).front();
}
}

TEST(Methods, AToyMethodIsReachedThroughOneRegistration)
{
  const Sequence sheet = DoubleSheet();
  ASSERT_EQ(sheet.PointType, ScalarType::Double);
  EncoderOptions options;
  options.Codec = ToyId;
  EXPECT_THROW(EncodeSequence(sheet, options), InputError);
  EXPECT_THROW(RegisterMethod(std::make_unique<ToyMethod>(Method::PCA)), InputError); // a number taken

  RegisterMethod(std::make_unique<ToyMethod>()); // the one line a new method needs

  EXPECT_STREQ(MethodName(ToyId), "Toy");
  const Bytes file = EncodeSequence(sheet, options).File;
  const CompressedSequence decoded = CompressedSequence::FromBytes(file);
  EXPECT_EQ(decoded.Header.Codec, ToyId);
  EXPECT_EQ(decoded.Trajectories(), sheet.Trajectories.ToDouble());
  // Rate control and the block file reach it too.
  const RateOutcome outcome = EncodeBlocksToTarget({ sheet }, options, {});
  const CompressedFile whole = CompressedFile::FromBytes(outcome.File.File);
  ASSERT_EQ(whole.Blocks.size(), 1u);
  EXPECT_EQ(whole.Blocks.front().Trajectories(), sheet.Trajectories.ToDouble());
}

namespace
{
/// A toy array coder: an array whose every value is within the bound of 0
/// codes as nothing (chunk TOYA, an empty payload) and decodes as zeros.
constexpr const char* ToyArrayChunk = "TOYA";

class Zeros final : public DecodedArray
{
public:
  Zeros(const ArrayInfo& info, std::int64_t tuples)
    : Tuples(tuples)
  {
    Info = info;
  }
  ArrayValues Frame(std::int64_t) const override
  {
    ArrayValues v;
    v.Tuples = Tuples;
    v.Values.assign(static_cast<std::size_t>(Tuples * Info.Components * ScalarSize(Info.Type)), 0);
    return v;
  }

private:
  std::int64_t Tuples;
};

class ToyArrayCoder final : public ArrayCoder
{
public:
  const char* Name() const override { return "Zeros"; }
  const char* ChunkType() const override { return ToyArrayChunk; }
  std::optional<Bytes> Encode(const ArrayTrack& track, double bound, const BlockMesh*) const override
  {
    for (const ArrayValues& frame : track.Frames)
    {
      for (std::size_t k = 0; k < static_cast<std::size_t>(frame.Tuples * track.Info.Components); ++k)
      {
        if (!(std::abs(NumericValue(track.Info.Type, frame.Values, k)) <= bound))
        {
          return std::nullopt;
        }
      }
    }
    return Bytes{};
  }
  std::shared_ptr<const DecodedArray> Decode(
    ByteReader&, const ArrayInfo& info, std::int64_t tuples, std::int64_t, const BlockMesh*) const override
  {
    return std::make_shared<Zeros>(info, tuples);
  }
};

/// The sheet with a point array of small values (within 1e-3 of 0) that change in time.
Sequence SheetWithSmallArray()
{
  Sequence s = DoubleSheet();
  ArrayTrack track;
  track.Info.Name = "Small";
  track.Info.Type = ScalarType::Double;
  track.Constant = false;
  for (std::int64_t f = 0; f < s.NumberOfFrames(); ++f)
  {
    ArrayValues v;
    v.Tuples = s.NumberOfPoints;
    v.Values.resize(static_cast<std::size_t>(8 * s.NumberOfPoints));
    for (std::int64_t i = 0; i < s.NumberOfPoints; ++i)
    {
      SetFloatingValue(ScalarType::Double, v.Values, static_cast<std::size_t>(i), 1e-3 * std::sin(0.7 * i + f));
    }
    track.Frames.push_back(std::move(v));
  }
  s.Arrays.push_back(std::move(track));
  return s;
}

}

TEST(ArrayCoders, AToyCoderIsChosenWhenSmallerThroughOneRegistration)
{
  const Sequence sheet = SheetWithSmallArray();
  EncoderOptions options;
  options.ArrayErrors.Absolute["Small"] = 2e-3;
  const CompressedSequence before = CompressedSequence::FromBytes(EncodeSequence(sheet, options).File);
  EXPECT_TRUE(test::HasChunk(before, chunk::BoundedArray) || test::HasChunk(before, chunk::PredictedArray));
  EXPECT_FALSE(test::HasChunk(before, ToyArrayChunk));

  RegisterArrayCoder(std::make_unique<ToyArrayCoder>()); // the one line a new coder needs
  EXPECT_THROW(RegisterArrayCoder(std::make_unique<ToyArrayCoder>()), InputError); // its chunk is taken

  const Bytes file = EncodeSequence(sheet, options).File;
  const CompressedSequence after = CompressedSequence::FromBytes(file);
  EXPECT_TRUE(test::HasChunk(after, ToyArrayChunk));
  EXPECT_FALSE(test::HasChunk(after, chunk::BoundedArray));
  EXPECT_FALSE(test::HasChunk(after, chunk::PredictedArray));
  EXPECT_LT(after.ArrayBytes[0], before.ArrayBytes[0]);
  for (std::int64_t f = 0; f < sheet.NumberOfFrames(); ++f)
  {
    const ArrayValues decoded = after.ArrayAt(0, f);
    const ArrayValues& original = sheet.Arrays[0].Frames[static_cast<std::size_t>(f)];
    for (std::size_t k = 0; k < static_cast<std::size_t>(sheet.NumberOfPoints); ++k)
    {
      EXPECT_LE(std::abs(NumericValue(ScalarType::Double, decoded.Values, k) -
                  NumericValue(ScalarType::Double, original.Values, k)),
        2e-3);
    }
  }
}
