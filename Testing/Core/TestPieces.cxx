// A piece of the points decodes to exactly the rows of the whole frame, for
// every method and with vertex corrections (the reader's piece requests).
#include "TestSupport.h"

#include "animgc/file/FileReader.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/encoder/RateControl.h"

#include <gtest/gtest.h>

using namespace animgc;

TEST(Pieces, EveryMethodDecodesAnyAscendingSubsetLikeTheWholeFrame)
{
  const Method methods[] = { Method::PCA, Method::CPCA, Method::SCPCA, Method::OPCA, Method::MOPCA, Method::GlobalPCA,
    Method::SVD };
  std::mt19937 rng(5);
  for (Method m : methods)
  {
    for (double bound : { 0.0, 0.002 })
    {
      SCOPED_TRACE(std::string(MethodName(m)) + (bound > 0 ? " with corrections" : ""));
      const std::vector<Sequence> blocks = test::WavingGridBlocks(9, 7, 6, 1.0, test::GridTriangles(9, 7));
      EncoderOptions o;
      o.Codec = m;
      o.Rate.QuantizationBits = 8; // coarse, so that corrections are needed
      o.Svd = { 3, 2, 0 };
      RateTarget target;
      target.MaxVertexError = bound;
      const CompressedFile file = CompressedFile::FromBytes(EncodeBlocksToTarget(blocks, o, target).File.File);
      const CompressedSequence& s = file.Blocks.front();
      const std::int64_t n = s.Header.NumberOfPoints;
      std::vector<std::int64_t> piece;
      for (std::int64_t p = 0; p < n; ++p)
      {
        if (rng() % 3 == 0)
        {
          piece.push_back(p);
        }
      }
      std::vector<double> whole(static_cast<std::size_t>(3 * n)), part(3 * piece.size());
      for (std::int64_t f = 0; f < s.NumberOfFrames(); ++f)
      {
        s.FramePoints(f, whole.data());
        s.FramePoints(f, piece, part.data());
        for (std::size_t k = 0; k < piece.size(); ++k)
        {
          for (int c = 0; c < 3; ++c)
          {
            ASSERT_EQ(part[3 * k + c], whole[static_cast<std::size_t>(3 * piece[k] + c)]) << "frame " << f;
          }
        }
      }
      if (bound > 0.0 && m != Method::MOPCA && m != Method::GlobalPCA)
      {
        EXPECT_GT(s.Corrections.Count(), 0) << "the test should exercise corrections";
      }
    }
  }
}
