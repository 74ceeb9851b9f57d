// A static mesh (the same points in every frame, a solver's fixed mesh with
// time-varying fields) is stored once, exactly: the points decode bit for
// bit whatever the coefficient method, the geometry costs at most one
// frame's raw coordinates, and the errors are zero, not infinite.
#include "TestSupport.h"

#include "animgc/DataTree.h"
#include "animgc/encoder/RateControl.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/file/FileReader.h"
#include "animgc/format/Container.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace animgc;

namespace
{
/// The waving sheet's first frame in every frame, held as the builder holds it.
Sequence StaticSheet(ScalarType type, int frames, bool moveOnePoint = false)
{
  const int nx = 9, ny = 7;
  const Eigen::MatrixXd b = test::WavingSheet(nx, ny, 1);
  BlockSequenceBuilder builder(frames);
  for (int f = 0; f < frames; ++f)
  {
    std::vector<double> xyz(static_cast<std::size_t>(3 * nx * ny));
    for (int i = 0; i < nx * ny; ++i)
    {
      for (int c = 0; c < 3; ++c)
      {
        xyz[static_cast<std::size_t>(3 * i + c)] =
          type == ScalarType::Float ? static_cast<float>(b(i, c)) : b(i, c);
      }
    }
    if (moveOnePoint && f == frames - 1)
    {
      xyz[4] += 1e-3;
    }
    builder.AddFrame(0.25 * f, xyz.data(), nx * ny, type, test::GridTriangles(nx, ny), {});
  }
  return builder.Finish().front();
}
}

TEST(StaticPoints, AreStoredOnceAndDecodeBitForBit)
{
  for (ScalarType type : { ScalarType::Float, ScalarType::Double })
  {
    const Sequence sheet = StaticSheet(type, 12);
    for (Method m : { Method::PCA, Method::CPCA, Method::SCPCA, Method::OPCA, Method::SVD })
    {
      SCOPED_TRACE(std::string(MethodName(m)) + (type == ScalarType::Float ? " float" : " double"));
      EncoderOptions options;
      options.Codec = m;
      options.Clustered.Clusters = 2;
      const EncodedFile file = EncodeSequence(sheet, options);
      const CompressedSequence decoded = CompressedSequence::FromBytes(file.File);
      EXPECT_TRUE(test::HasChunk(decoded, chunk::PointReference));
      EXPECT_FALSE(test::HasChunk(decoded, chunk::PcaGeometry) || test::HasChunk(decoded, chunk::ClusteredGeometry));
      EXPECT_TRUE((decoded.Trajectories().array() == sheet.Trajectories.ToDouble().array()).all());
      // At most one frame's raw coordinates and the chunk's framing and name.
      const std::uint64_t oneFrame = static_cast<std::uint64_t>(3 * sheet.NumberOfPoints * ScalarSize(type));
      EXPECT_LE(file.GeometryBytes, oneFrame + ChunkOverhead + 32);
    }
  }
}

TEST(StaticPoints, HaveZeroErrorsUnderATarget)
{
  const Sequence sheet = StaticSheet(ScalarType::Float, 10);
  EncoderOptions options;
  options.Codec = Method::SCPCA;
  RateTarget target;
  target.KGError = 0.05;
  const RateOutcome outcome = EncodeBlocksToTarget({ sheet }, options, target);
  EXPECT_TRUE(outcome.Met);
  EXPECT_EQ(outcome.Errors.KGError, 0.0);
  EXPECT_EQ(outcome.Errors.KGErrorTemporalMean, 0.0); // a static mesh's temporal spread is 0: 0, not inf
  EXPECT_EQ(outcome.Errors.MaxError, 0.0);
}

TEST(StaticPoints, APointThatMovesOrASingleFrameIsCodedAsBefore)
{
  EncoderOptions options;
  options.Codec = Method::PCA;
  const CompressedSequence moving =
    CompressedSequence::FromBytes(EncodeSequence(StaticSheet(ScalarType::Float, 12, true), options).File);
  EXPECT_FALSE(test::HasChunk(moving, chunk::PointReference));
  EXPECT_TRUE(test::HasChunk(moving, chunk::PcaGeometry));
  const CompressedSequence single =
    CompressedSequence::FromBytes(EncodeSequence(StaticSheet(ScalarType::Float, 1), options).File);
  EXPECT_FALSE(test::HasChunk(single, chunk::PointReference));
}

TEST(StaticPoints, PointsThatMoveWithinTheVertexBoundAreStatic)
{
  // One point moves by 1e-3 in the last frame: static under MaxVertexError
  // 2e-3 (every decoded point within it, no corrections), an animation
  // under 5e-4 or with a KG target beside it.
  const Sequence sheet = StaticSheet(ScalarType::Float, 12, true);
  EncoderOptions options;
  options.Codec = Method::SCPCA;
  RateTarget loose;
  loose.MaxVertexError = 2e-3;
  const RateOutcome outcome = EncodeBlocksToTarget({ sheet }, options, loose);
  const CompressedSequence decoded = CompressedSequence::FromBytes(outcome.File.File);
  EXPECT_TRUE(test::HasChunk(decoded, chunk::PointReference));
  EXPECT_EQ(outcome.File.CorrectedVertices, 0);
  const Eigen::MatrixXd b = sheet.Trajectories.ToDouble(), d = decoded.Trajectories();
  double worst = 0.0;
  for (Eigen::Index f = 0; f < sheet.NumberOfFrames(); ++f)
  {
    worst = std::max(worst, (d.middleCols(3 * f, 3) - b.middleCols(3 * f, 3)).rowwise().norm().maxCoeff());
    EXPECT_TRUE((d.middleCols(3 * f, 3).array() == b.leftCols(3).array()).all()); // the first frame, exactly
  }
  EXPECT_GT(worst, 0.0);
  EXPECT_LE(worst, loose.MaxVertexError);
  EXPECT_LE(outcome.Errors.MaxError, loose.MaxVertexError);
  RateTarget tight;
  tight.MaxVertexError = 5e-4;
  EXPECT_FALSE(test::HasChunk(CompressedSequence::FromBytes(EncodeBlocksToTarget({ sheet }, options, tight).File.File),
    chunk::PointReference));
  RateTarget withKG = loose;
  withKG.KGError = 0.01;
  EXPECT_FALSE(test::HasChunk(CompressedSequence::FromBytes(EncodeBlocksToTarget({ sheet }, options, withKG).File.File),
    chunk::PointReference));
}

TEST(StaticPoints, AOneFrameBlockIsCodedByPredictionWithinTheVertexBound)
{
  // One frame of the sheet (a remeshed or AMR step): under MaxVertexError
  // alone its points are coded once by prediction (PBND), every point within
  // the bound and the measured error the decoded file's; a bound finer than
  // the levels reach keeps them exact (PREF); with a KG target, the
  // geometry method codes them as before.
  const Sequence single = StaticSheet(ScalarType::Double, 1);
  const double diagonal = (single.Trajectories.ToDouble().colwise().maxCoeff() -
    single.Trajectories.ToDouble().colwise().minCoeff()).leftCols(3).norm();
  EncoderOptions options;
  options.Codec = Method::SCPCA;
  RateTarget bound;
  bound.MaxVertexError = 1e-3 * diagonal;
  const RateOutcome outcome = EncodeBlocksToTarget({ single }, options, bound);
  const CompressedSequence decoded = CompressedSequence::FromBytes(outcome.File.File);
  EXPECT_TRUE(test::HasChunk(decoded, chunk::BoundedPoints));
  EXPECT_FALSE(test::HasChunk(decoded, chunk::ClusteredGeometry));
  const double worst =
    (decoded.Trajectories() - single.Trajectories.ToDouble()).leftCols(3).rowwise().norm().maxCoeff();
  EXPECT_GT(worst, 0.0);
  EXPECT_LE(worst, bound.MaxVertexError);
  EXPECT_DOUBLE_EQ(outcome.Errors.MaxError, worst);
  EXPECT_LT(outcome.File.GeometryBytes, static_cast<std::uint64_t>(3 * single.NumberOfPoints * 8 / 4));
  bound.MaxVertexError = 1e-12 * diagonal;
  const CompressedSequence exact = CompressedSequence::FromBytes(EncodeBlocksToTarget({ single }, options, bound).File.File);
  EXPECT_TRUE(test::HasChunk(exact, chunk::PointReference));
  EXPECT_TRUE((exact.Trajectories().array() == single.Trajectories.ToDouble().array()).all());
  RateTarget kg;
  kg.KGError = 0.5;
  const CompressedSequence searched = CompressedSequence::FromBytes(EncodeBlocksToTarget({ single }, options, kg).File.File);
  EXPECT_FALSE(test::HasChunk(searched, chunk::BoundedPoints));
}

namespace
{
/// An image of 5 x 4 x 3 points (extent starting at 2 along x) over frames,
/// its points computed as origin + index x spacing, its voxels as cells;
/// with perturb, one coordinate a float's step away from the grid's in every frame.
std::vector<Sequence> StaticImage(int frames, bool perturb)
{
  TreeNode image;
  image.Kind = TreeKind::ImageData;
  image.Extent = { 2, 6, 0, 3, 0, 2 };
  image.Origin = { 0.5, -0.25, 0.0 };
  image.Spacing = { 0.1, 0.08, 0.075 };
  image.Points = 5 * 4 * 3;
  image.Cells = 4 * 3 * 2;
  const auto at = [](int i, int j, int k) { return i + 5 * (j + 4 * k); };
  BlockSequenceBuilder builder(frames);
  for (int f = 0; f < frames; ++f)
  {
    std::vector<double> xyz;
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 5; ++i)
        {
          xyz.push_back(static_cast<float>(0.5 + (i + 2) * 0.1));
          xyz.push_back(static_cast<float>(-0.25 + j * 0.08));
          xyz.push_back(static_cast<float>(k * 0.075));
        }
    if (perturb)
    {
      xyz[7] = std::nextafter(static_cast<float>(xyz[7]), 1.0f);
    }
    Topology voxels;
    voxels.Kind = DatasetKind::UnstructuredGrid;
    voxels.Lists.resize(1);
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 4; ++i)
        {
          for (int corner = 0; corner < 8; ++corner)
          {
            voxels.Lists[0].Connectivity.push_back(at(i + (corner & 1), j + ((corner >> 1) & 1), k + ((corner >> 2) & 1)));
          }
          voxels.Lists[0].Offsets.push_back(static_cast<std::int64_t>(voxels.Lists[0].Connectivity.size()));
          voxels.CellTypes.push_back(11);
        }
    builder.AddFrame(0.5 * f, xyz.data(), 60, ScalarType::Float, std::move(voxels), {},
      std::make_shared<const TreeNode>(image));
  }
  return builder.Finish();
}
} // namespace

TEST(StaticPoints, AnImagesPointsComeFromItsTree)
{
  // The TREE holds the image's extent, origin and spacing: its static points
  // are not stored (PGRD), and decode as the input's, bit for bit. A point
  // that differs from the grid's keeps them stored (PREF).
  const std::vector<Sequence> image = StaticImage(4, false);
  const CompressedSequence decoded =
    CompressedFile::FromBytes(EncodeBlocksToTarget(image, EncoderOptions{}, {}).File.File).Blocks.front();
  EXPECT_TRUE(test::HasChunk(decoded, chunk::TreePoints));
  EXPECT_FALSE(test::HasChunk(decoded, chunk::PointReference));
  EXPECT_TRUE((decoded.Trajectories().array() == image.front().Trajectories.ToDouble().array()).all());
  const std::vector<Sequence> moved = StaticImage(4, true);
  const CompressedSequence stored =
    CompressedFile::FromBytes(EncodeBlocksToTarget(moved, EncoderOptions{}, {}).File.File).Blocks.front();
  EXPECT_FALSE(test::HasChunk(stored, chunk::TreePoints));
  EXPECT_TRUE(test::HasChunk(stored, chunk::PointReference));
  EXPECT_TRUE((stored.Trajectories().array() == moved.front().Trajectories.ToDouble().array()).all());
}
