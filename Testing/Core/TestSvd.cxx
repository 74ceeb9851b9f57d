// The scalable SVD codec (thesis chapter 3): spatial layer decomposition,
// temporal layers, prediction, layered and truncated files.
#include "TestSupport.h"

#include "animgc/file/FileReader.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/format/Container.h"
#include "animgc/Errors.h"
#include "animgc/metrics/KGError.h"
#include "animgc/encoder/RateControl.h"
#include "animgc/methods/SpatialLayers.h"
#include "animgc/methods/SvdCodec.h"

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include <map>
#include <set>

using namespace animgc;

namespace
{
/// An nx x ny grid closed into a torus: a closed manifold, every valence 6.
Topology TorusTriangles(int nx, int ny)
{
  Topology t;
  t.Kind = DatasetKind::PolyData;
  t.Lists.resize(4);
  CellList& polys = t.Lists[2];
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      const auto at = [nx, ny](int a, int b) { return static_cast<std::int64_t>((b % ny) * nx + (a % nx)); };
      for (std::int64_t v : { at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1) })
      {
        polys.Connectivity.push_back(v);
      }
      polys.Offsets.push_back(polys.Offsets.back() + 3);
      polys.Offsets.push_back(polys.Offsets.back() + 3);
    }
  }
  return t;
}

/// Every directed edge once and its reverse once: a closed, consistently
/// oriented 2-manifold (without degenerate triangles).
void ExpectClosedManifold(const std::vector<Triangle>& triangles)
{
  std::map<std::pair<std::int64_t, std::int64_t>, int> directed;
  for (const Triangle& t : triangles)
  {
    ASSERT_TRUE(t[0] != t[1] && t[1] != t[2] && t[2] != t[0]);
    for (int k = 0; k < 3; ++k)
    {
      ++directed[{ t[k], t[(k + 1) % 3] }];
    }
  }
  for (const auto& [edge, count] : directed)
  {
    ASSERT_EQ(count, 1);
    ASSERT_EQ(directed.count({ edge.second, edge.first }), 1u);
  }
}

std::set<std::int64_t> Vertices(const std::vector<Triangle>& triangles)
{
  std::set<std::int64_t> v;
  for (const Triangle& t : triangles)
  {
    v.insert(t.begin(), t.end());
  }
  return v;
}

Sequence MakeSequence(const Eigen::MatrixXd& b, Topology cells)
{
  Sequence s;
  s.NumberOfPoints = b.rows();
  s.PointType = ScalarType::Double;
  s.Cells = std::move(cells);
  s.Trajectories = b;
  for (Eigen::Index f = 0; f < b.cols() / 3; ++f)
  {
    s.Times.push_back(static_cast<double>(f));
  }
  return s;
}

EncoderOptions SvdOptions(int spatial, int temporal, int bits, double energy)
{
  EncoderOptions o;
  o.Codec = Method::SVD;
  o.Svd.SpatialLayers = spatial;
  o.Svd.TemporalLayers = temporal;
  o.Rate.QuantizationBits = bits;
  o.Rate.EnergyThreshold = energy;
  return o;
}

/// A torus of major radius 3 waving over nf frames.
Eigen::MatrixXd WavingTorus(int nx, int ny, int nf)
{
  Eigen::MatrixXd b(nx * ny, 3 * nf);
  for (int f = 0; f < nf; ++f)
  {
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i)
      {
        const double a = 2 * M_PI * i / nx, c = 2 * M_PI * j / ny, t = 0.2 * f;
        const double r = 1.0 + 0.1 * std::sin(2 * a + t);
        b(j * nx + i, 3 * f) = (3 + r * std::cos(a)) * std::cos(c);
        b(j * nx + i, 3 * f + 1) = (3 + r * std::cos(a)) * std::sin(c) + 0.2 * std::sin(t);
        b(j * nx + i, 3 * f + 2) = r * std::sin(a);
      }
    }
  }
  return b;
}
}

TEST(SpatialLayers, TorusLayersAreClosedManifoldsWithRingsBelow)
{
  const int nx = 24, ny = 16, layers = 8;
  const SpatialLayers d = DecomposeSpatialLayers(TorusTriangles(nx, ny), nx * ny, layers);
  ASSERT_EQ(d.Count, layers);
  std::int64_t previous = nx * ny;
  for (int l = layers; l >= 1; --l)
  {
    const std::vector<Triangle>& mesh = d.Triangles[static_cast<std::size_t>(l - 1)];
    ExpectClosedManifold(mesh);
    const std::vector<std::int64_t> points = d.PointsUpTo(l);
    // The mesh of layer l spans exactly V_l.
    EXPECT_EQ(Vertices(mesh), std::set<std::int64_t>(points.begin(), points.end())) << "layer " << l;
    // A torus keeps Euler characteristic 0: V - E + F = 0, with E = 3F / 2.
    EXPECT_EQ(2 * static_cast<std::int64_t>(points.size()) - static_cast<std::int64_t>(mesh.size()), 0) << "layer " << l;
    EXPECT_LE(static_cast<std::int64_t>(points.size()), previous);
    previous = static_cast<std::int64_t>(points.size());
  }
  EXPECT_LT(d.PointsUpTo(1).size(), static_cast<std::size_t>(nx * ny / 4)) << "seven passes should decimate well";
  for (std::int64_t v = 0; v < nx * ny; ++v)
  {
    const int layer = d.Layer[static_cast<std::size_t>(v)];
    const std::int64_t ringSize = d.RingOffsets[v + 1] - d.RingOffsets[v];
    if (layer == 1)
    {
      EXPECT_EQ(ringSize, 0);
      continue;
    }
    EXPECT_GE(ringSize, 3);
    EXPECT_LE(ringSize, 6);
    for (std::int64_t k = d.RingOffsets[v]; k < d.RingOffsets[v + 1]; ++k)
    {
      EXPECT_LT(d.Layer[static_cast<std::size_t>(d.Rings[static_cast<std::size_t>(k)])], layer);
    }
  }
}

TEST(SpatialLayers, BoundaryNonManifoldAndOtherCellsStayInTheBase)
{
  // An open grid with a fin: a third triangle on an inner edge, and a quad.
  Topology t = test::GridTriangles(9, 9);
  CellList& polys = t.Lists[2];
  const std::int64_t fin = 81, quadStart = 82;
  for (std::int64_t v : { std::int64_t(40), std::int64_t(41), fin })
  {
    polys.Connectivity.push_back(v);
  }
  polys.Offsets.push_back(polys.Offsets.back() + 3);
  for (std::int64_t v : { std::int64_t(10), quadStart, quadStart + 1, quadStart + 2 })
  {
    polys.Connectivity.push_back(v);
  }
  polys.Offsets.push_back(polys.Offsets.back() + 4);
  const SpatialLayers d = DecomposeSpatialLayers(t, 85, 4);
  for (int i = 0; i < 9; ++i)
  {
    for (std::int64_t boundary : { std::int64_t(i), std::int64_t(72 + i), std::int64_t(9 * i), std::int64_t(9 * i + 8) })
    {
      EXPECT_EQ(d.Layer[static_cast<std::size_t>(boundary)], 1) << boundary;
    }
  }
  for (std::int64_t v : { std::int64_t(40), std::int64_t(41), fin, std::int64_t(10), quadStart })
  {
    EXPECT_EQ(d.Layer[static_cast<std::size_t>(v)], 1) << v;
  }
  EXPECT_LT(d.PointsUpTo(1).size(), std::size_t(85)) << "the interior decimates";
}

TEST(SvdLayers, TemporalLayerFrameCountsFollowDyadicSampling)
{
  // Eq. 3.21-3.22: layers 1..t hold the multiples of 2^(T-t), ceil(N_f / 2^(T-t)) frames.
  for (std::int64_t nf : { 1, 2, 7, 8, 9, 17, 20, 204 })
  {
    for (int layers = 1; layers <= 5; ++layers)
    {
      for (int t = 1; t <= layers; ++t)
      {
        const std::int64_t stride = std::int64_t(1) << (layers - t);
        const std::vector<std::int64_t> frames = FramesUpTo(nf, layers, t);
        ASSERT_EQ(static_cast<std::int64_t>(frames.size()), (nf + stride - 1) / stride);
        for (std::size_t i = 0; i < frames.size(); ++i)
        {
          EXPECT_EQ(frames[i], static_cast<std::int64_t>(i) * stride);
        }
      }
    }
  }
}

TEST(SvdCodec, ExactRankReconstructsToQuantizationAtFullLayers)
{
  // Rank 4 without centring: k = 4 and the error is the quantizer's alone.
  const int nx = 20, ny = 12, nf = 37;
  const Eigen::MatrixXd b = test::ExactRankTrajectories(nx * ny, nf, 3, 11); // mean + 3: rank 4
  const Sequence s = MakeSequence(b, TorusTriangles(nx, ny));
  const EncodedFile e = EncodeSequence(s, SvdOptions(8, 4, 20, 99.99999999));
  EXPECT_EQ(e.Components, 4);
  const CompressedSequence d = CompressedSequence::FromBytes(e.File);
  ASSERT_TRUE(d.Scalable && d.Scalable->Complete());
  const double error = (d.Trajectories() - b).cwiseAbs().maxCoeff();
  EXPECT_LT(error, 1e-4 * b.cwiseAbs().maxCoeff());
  EXPECT_GT(error, 0.0);
}

TEST(SvdCodec, LinearInputHasZeroPredictionResiduals)
{
  // Values that are the mean of their ring (spatially) and linear in time:
  // every enhancement layer's residual levels are 0, so each layer codes to
  // the same size as an all-zero layer of its length.
  const int nx = 24, ny = 16, nf = 17, layers = 4; // 17 = 2^(4-1) * 2 + 1: every prediction is bidirectional
  const Topology cells = TorusTriangles(nx, ny);
  const SpatialLayers d = DecomposeSpatialLayers(cells, nx * ny, 6);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(1.0, 2.0);
  Eigen::VectorXd u(nx * ny);
  for (int l = 1; l <= d.Count; ++l)
  {
    for (std::int64_t v : d.PointsOf(l))
    {
      if (l == 1)
      {
        u[v] = uniform(rng);
        continue;
      }
      double sum = 0.0;
      for (std::int64_t k = d.RingOffsets[v]; k < d.RingOffsets[v + 1]; ++k)
      {
        sum += u[d.Rings[static_cast<std::size_t>(k)]];
      }
      u[v] = sum / static_cast<double>(d.RingOffsets[v + 1] - d.RingOffsets[v]);
    }
  }
  Eigen::RowVectorXd w(3 * nf);
  for (int f = 0; f < nf; ++f)
  {
    w.segment(3 * f, 3) << 1.0 + 0.25 * f, 2.0 - 0.125 * f, 0.5;
  }
  const Eigen::MatrixXd b = u * w; // rank 1
  SvdModel model = AnalyzeSvd(b, cells, { 6, layers });
  Rate rate;
  rate.QuantizationBits = 12;
  rate.EnergyThreshold = 99.999;
  const SvdEncoding e = EncodeSvdGeometry(b, model, rate, BitAllocation::NonUniform);
  ASSERT_EQ(e.Components, 1);
  ASSERT_EQ(e.NonZeroSpatialResiduals.size(), 5u);
  ASSERT_EQ(e.NonZeroTemporalResiduals.size(), 3u);
  for (std::int64_t n : e.NonZeroSpatialResiduals)
  {
    EXPECT_EQ(n, 0);
  }
  for (std::int64_t n : e.NonZeroTemporalResiduals)
  {
    EXPECT_EQ(n, 0);
  }
  // The same input with noise has residuals: the check can fail.
  Eigen::MatrixXd noisy = b;
  noisy(5, 0) += 0.3;
  noisy(100, 3 * 3 + 1) += 0.3;
  const SvdEncoding n = EncodeSvdGeometry(noisy, AnalyzeSvd(noisy, cells, { 6, layers }), rate, BitAllocation::NonUniform);
  std::int64_t nonZero = 0;
  for (std::int64_t c : n.NonZeroSpatialResiduals)
  {
    nonZero += c;
  }
  for (std::int64_t c : n.NonZeroTemporalResiduals)
  {
    nonZero += c;
  }
  EXPECT_GT(nonZero, 0);
}

TEST(SvdCodec, EveryLayerDecodesAndFilesCutAtLayerBoundariesHoldThoseLayers)
{
  const int nx = 24, ny = 16, nf = 20, spatial = 5, temporal = 3; // 20 frames: not a multiple of 4
  const Eigen::MatrixXd b = WavingTorus(nx, ny, nf);
  const Sequence s = MakeSequence(b, TorusTriangles(nx, ny));
  const EncodedFile e = EncodeSequence(s, SvdOptions(spatial, temporal, 12, 99.99));
  const CompressedFile full = CompressedFile::FromBytes(e.File);
  ASSERT_TRUE(full.Truncation.empty());
  const ScalableGeometry& g = *full.Blocks[0].Scalable;
  ASSERT_TRUE(g.Complete());
  // Full layers: the best rank-k approximation (Eigen's SVD) plus the quantization error.
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(b, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::Index k = e.Components;
  const Eigen::MatrixXd best = svd.matrixU().leftCols(k) * svd.singularValues().head(k).asDiagonal() *
    svd.matrixV().leftCols(k).transpose();
  const double truncation = (best - b).cwiseAbs().maxCoeff();
  EXPECT_NEAR((full.Blocks[0].Trajectories() - b).cwiseAbs().maxCoeff(), truncation, 0.01);

  // The chunks: ..., SVDB, SVDS x (S - 1), SVDT x (T - 1), AEND.
  const std::vector<Chunk> chunks = ParseContainer(e.File);
  std::size_t first = 0;
  while (chunks[first].Type != chunk::SvdBase)
  {
    ++first;
  }
  ASSERT_EQ(chunks.size(), first + 1 + (spatial - 1) + (temporal - 1));
  for (std::size_t c = first; c < chunks.size(); ++c)
  {
    const std::size_t layers = c - first; // enhancement layers complete before the cut
    const int expectSpatial = 1 + static_cast<int>(std::min<std::size_t>(layers, spatial - 1));
    const int expectTemporal = 1 + static_cast<int>(layers > spatial - 1 ? layers - (spatial - 1) : 0);
    const std::uint64_t boundary = chunks[c].Offset + ChunkOverhead + chunks[c].Size;
    for (std::uint64_t cut : { boundary, boundary + 7 })
    {
      if (cut >= e.File.size())
      {
        continue;
      }
      const CompressedFile part = CompressedFile::FromBytes(Bytes(e.File.begin(), e.File.begin() + static_cast<std::ptrdiff_t>(cut)));
      EXPECT_FALSE(part.Truncation.empty());
      const ScalableGeometry& p = *part.Blocks[0].Scalable;
      EXPECT_EQ(p.DecodedSpatialLayers(), expectSpatial) << "cut at " << cut;
      EXPECT_EQ(p.DecodedTemporalLayers(), expectTemporal) << "cut at " << cut;
      EXPECT_EQ(part.Blocks[0].HasFullGeometry(), expectSpatial == spatial && expectTemporal == temporal);
      // The layers held decode to exactly what the full file gives there.
      const std::vector<std::int64_t> points = p.Decomposition().PointsUpTo(expectSpatial);
      for (std::int64_t f : FramesUpTo(nf, temporal, expectTemporal))
      {
        std::vector<double> a(3 * points.size()), z(3 * points.size());
        p.Points(points, f, a.data());
        g.Points(points, f, z.data());
        ASSERT_EQ(a, z) << "frame " << f;
      }
    }
  }
  // Every spatial layer's point count matches the decomposition of the decoded cells.
  const SpatialLayers d = DecomposeSpatialLayers(full.Blocks[0].Cells(), nx * ny, spatial);
  for (int l = 1; l <= spatial; ++l)
  {
    EXPECT_EQ(g.Decomposition().PointsUpTo(l), d.PointsUpTo(l));
  }
  // A cut before the layers (inside the base) is an error.
  EXPECT_THROW(CompressedFile::FromBytes(Bytes(e.File.begin(), e.File.begin() + static_cast<std::ptrdiff_t>(chunks[first].Offset + 20))),
    FormatError);
  EXPECT_THROW(CompressedFile::FromBytes(Bytes(e.File.begin(), e.File.begin() + static_cast<std::ptrdiff_t>(chunks[first].Offset))),
    FormatError);
}

TEST(SvdCodec, CorruptLayerIsAnError)
{
  const Eigen::MatrixXd b = WavingTorus(16, 12, 9);
  const EncodedFile e = EncodeSequence(MakeSequence(b, TorusTriangles(16, 12)), SvdOptions(4, 2, 10, 99.9));
  // Swap two spatial layers: out of order, though each chunk's CRC holds.
  std::vector<Chunk> chunks = ParseContainer(e.File);
  ContainerWriter w;
  std::vector<std::size_t> order;
  for (std::size_t c = 0; c < chunks.size(); ++c)
  {
    order.push_back(c);
  }
  std::size_t s = 0;
  while (chunks[s].Type != chunk::SvdSpatial)
  {
    ++s;
  }
  std::swap(order[s], order[s + 1]);
  for (std::size_t c : order)
  {
    w.Add(chunks[c].Type.c_str(), Bytes(chunks[c].Payload, chunks[c].Payload + chunks[c].Size));
  }
  EXPECT_THROW(CompressedFile::FromBytes(w.Finish()), FormatError);
}

TEST(SvdCodec, RateControlMeetsTargets)
{
  const Eigen::MatrixXd b = WavingTorus(24, 16, 33);
  const Sequence s = MakeSequence(b, TorusTriangles(24, 16));
  const EncoderOptions o = SvdOptions(4, 3, 12, 99.9);
  RateTarget kg;
  kg.KGError = 0.5;
  const RateOutcome byError = EncodeToTarget(s, o, kg);
  ASSERT_TRUE(byError.Met) << byError.Note;
  // Measured here, independently of the search's own bookkeeping.
  const double measured = KGError(b, CompressedSequence::FromBytes(byError.File.File).Trajectories());
  EXPECT_LE(measured, 0.5);
  RateTarget size;
  size.BitsPerVertexFrame = 2.0;
  const RateOutcome bySize = EncodeToTarget(s, o, size);
  ASSERT_TRUE(bySize.Met) << bySize.Note;
  EXPECT_LE(8.0 * static_cast<double>(bySize.File.File.size()) / (24.0 * 16.0 * 33.0), 2.0);
}

TEST(SvdCodec, RefinementPlanesRefineAtFullResolution)
{
  // Each plane halves every value's quantization interval: the error falls
  // plane by plane, and a file cut between planes decodes at that quality.
  const int nx = 24, ny = 16, nf = 17;
  const Eigen::MatrixXd b = test::ExactRankTrajectories(nx * ny, nf, 3, 5);
  EncoderOptions o = SvdOptions(4, 3, 8, 99.999999);
  o.Svd.QualityLayers = 3;
  const EncodedFile e = EncodeSequence(MakeSequence(b, TorusTriangles(nx, ny)), o);
  std::vector<std::uint64_t> planeEnds;
  for (const Chunk& c : ParseContainer(e.File))
  {
    if (c.Type == chunk::SvdQuality)
    {
      planeEnds.push_back(c.Offset + ChunkOverhead + c.Size);
    }
  }
  ASSERT_EQ(planeEnds.size(), 3u);
  EncoderOptions coarseOptions = o;
  coarseOptions.Svd.QualityLayers = 0;
  const EncodedFile coarse = EncodeSequence(MakeSequence(b, TorusTriangles(nx, ny)), coarseOptions);
  std::vector<double> errors{ (CompressedSequence::FromBytes(coarse.File).Trajectories() - b).norm() };
  for (std::size_t p = 0; p < planeEnds.size(); ++p)
  {
    const Bytes prefix(e.File.begin(), e.File.begin() + static_cast<std::ptrdiff_t>(planeEnds[p]));
    const CompressedFile f = CompressedFile::FromBytes(p + 1 == planeEnds.size() ? e.File : prefix);
    ASSERT_TRUE(f.Blocks[0].HasFullGeometry());
    EXPECT_EQ(f.Blocks[0].Scalable->DecodedQualityLayers(), static_cast<int>(p + 1));
    errors.push_back((f.Blocks[0].Trajectories() - b).norm());
    // A plane halves the interval: the error shrinks by well over a quarter.
    EXPECT_LT(errors.back(), 0.75 * errors[errors.size() - 2]) << "plane " << p + 1;
  }
  // The planes are what the file without them lacks.
  EXPECT_LT(coarse.File.size(), planeEnds.front());
}
