// The scalable SVD codec on a sequence dumped by bench/run_svd.py, as JSON lines.
//
// usage: svd_bench layers TRAJECTORIES.f64 TRIANGLES.i64 ENERGY|bpvf=TARGET BITS [SPATIAL TEMPORAL]
//          one line per (spatial layer, temporal layer): the bits of the file
//          up to those layers per vertex and frame of the full sequence (the
//          thesis's Tables 3.2-3.4), and KG and STED of those layers' points
//          and frames on that layer's connectivity against the original
//          points and frames; then the encode and layer-decode times.
//        svd_bench quality TRAJECTORIES.f64 TRIANGLES.i64 ENERGY BITS PLANES
//          bpvf and KG of the file through its last temporal layer and through
//          each refinement plane (quality scalability).
//        svd_bench matrices TRAJECTORIES.f64 ENERGY BITS
//          Table 3.1: SVD of the trajectory matrix B against the frame matrix
//          A, both quantized uniformly with the same coder.
#include "animgc/Figures.h"
#include "animgc/file/FileReader.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/format/Container.h"
#include "animgc/metrics/Distortion.h"
#include "animgc/metrics/KGError.h"
#include "animgc/analysis/Pca.h"
#include "animgc/coding/Quantizer.h"
#include "animgc/coding/RangeCoder.h"
#include "animgc/encoder/RateControl.h"
#include "BenchInput.h"

#include <Eigen/Cholesky>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <string>

namespace
{
double Seconds(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

animgc::Sequence ReadSequence(const char* trajectories, const char* triangles)
{
  animgc::Sequence s;
  s.Trajectories = bench::ReadTrajectories(trajectories);
  s.NumberOfPoints = s.Trajectories.rows();
  s.PointType = animgc::ScalarType::Float;
  s.Cells.Lists.resize(4);
  if (triangles)
  {
    s.Cells.Lists[2].Connectivity = bench::ReadTriangles(triangles);
    for (std::size_t t = 0; t < s.Cells.Lists[2].Connectivity.size() / 3; ++t)
    {
      s.Cells.Lists[2].Offsets.push_back(3 * static_cast<std::int64_t>(t + 1));
    }
  }
  for (Eigen::Index f = 0; f < s.Trajectories.cols() / 3; ++f)
  {
    s.Times.push_back(static_cast<double>(f));
  }
  return s;
}

animgc::Topology TrianglesOf(const std::vector<animgc::Triangle>& triangles, const std::vector<std::int64_t>& newIndex)
{
  animgc::Topology t;
  t.Lists.resize(4);
  for (const animgc::Triangle& tri : triangles)
  {
    for (std::int64_t v : tri)
    {
      t.Lists[2].Connectivity.push_back(newIndex[static_cast<std::size_t>(v)]);
    }
    t.Lists[2].Offsets.push_back(static_cast<std::int64_t>(t.Lists[2].Connectivity.size()));
  }
  return t;
}

int Layers(int argc, char* argv[])
{
  const animgc::Sequence s = ReadSequence(argv[2], argv[3]);
  animgc::EncoderOptions o;
  o.Codec = animgc::Method::SVD;
  const std::string rateArgument = argv[4];
  o.Rate.EnergyThreshold = rateArgument.rfind("bpvf=", 0) == 0 ? 99.9 : std::stod(rateArgument);
  o.Rate.QuantizationBits = std::stoi(argv[5]);
  o.Svd.SpatialLayers = argc > 6 ? std::stoi(argv[6]) : 8;
  o.Svd.TemporalLayers = argc > 7 ? std::stoi(argv[7]) : 4;
  auto start = std::chrono::steady_clock::now();
  animgc::EncodedFile e;
  const std::string rate = argv[4];
  if (rate.rfind("bpvf=", 0) == 0)
  {
    // The whole file at most this rate, by the rate control's search.
    animgc::RateTarget target;
    target.BitsPerVertexFrame = std::stod(rate.substr(5));
    const animgc::RateOutcome r = animgc::EncodeToTarget(s, o, target);
    e = r.File;
    std::printf("{\"target_bpvf\": %g, \"energy\": %.6g, \"bits\": %d}\n", target.BitsPerVertexFrame, r.EnergyThreshold,
      r.QuantizationBits);
  }
  else
  {
    e = animgc::EncodeSequence(s, o);
  }
  const double encodeSeconds = Seconds(start);
  start = std::chrono::steady_clock::now();
  const animgc::CompressedSequence d = animgc::CompressedSequence::FromBytes(e.File);
  const double decodeSeconds = Seconds(start);
  const animgc::ScalableGeometry& g = *d.Scalable;

  // Bytes up to each layer: everything before SVDS, plus the layers held.
  const std::vector<animgc::Chunk> chunks = animgc::ParseContainer(e.File);
  std::uint64_t before = animgc::FilePreambleSize;
  std::vector<std::uint64_t> spatialBytes{ 0 }, temporalBytes{ 0 };
  for (const animgc::Chunk& c : chunks)
  {
    const std::uint64_t size = c.Size + animgc::ChunkOverhead;
    if (c.Type == animgc::chunk::SvdSpatial)
    {
      spatialBytes.push_back(spatialBytes.back() + size);
    }
    else if (c.Type == animgc::chunk::SvdTemporal)
    {
      temporalBytes.push_back(temporalBytes.back() + size);
    }
    else
    {
      before += size;
    }
  }
  animgc::DistortionOptions metrics;
  metrics.ComputeAISTED = false;
  metrics.ComputeDMPD = false;
  double reconstructSeconds = 0.0;
  for (int sl = 1; sl <= g.SpatialLayerCount(); ++sl)
  {
    const std::vector<std::int64_t> points = g.Decomposition().PointsUpTo(sl);
    std::vector<std::int64_t> newIndex(static_cast<std::size_t>(s.NumberOfPoints), -1);
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      newIndex[static_cast<std::size_t>(points[i])] = static_cast<std::int64_t>(i);
    }
    const animgc::MeshGraph graph = animgc::BuildMeshGraph(
      TrianglesOf(g.Decomposition().Triangles[static_cast<std::size_t>(sl - 1)], newIndex),
      static_cast<std::int64_t>(points.size()));
    for (int tl = 1; tl <= g.TemporalLayerCount(); ++tl)
    {
      const std::vector<std::int64_t> frames = animgc::FramesUpTo(g.NumberOfFrames(), g.TemporalLayerCount(), tl);
      Eigen::MatrixXd original(static_cast<Eigen::Index>(points.size()), 3 * static_cast<Eigen::Index>(frames.size()));
      Eigen::MatrixXd decoded(original.rows(), original.cols());
      std::vector<double> xyz(3 * points.size());
      const auto t0 = std::chrono::steady_clock::now();
      for (std::size_t f = 0; f < frames.size(); ++f)
      {
        g.Points(points, frames[f], xyz.data());
        for (std::size_t i = 0; i < points.size(); ++i)
        {
          for (int c = 0; c < 3; ++c)
          {
            decoded(static_cast<Eigen::Index>(i), 3 * static_cast<Eigen::Index>(f) + c) = static_cast<float>(xyz[3 * i + c]);
            original(static_cast<Eigen::Index>(i), 3 * static_cast<Eigen::Index>(f) + c) =
              s.Trajectories(points[i], 3 * frames[f] + c);
          }
        }
      }
      reconstructSeconds = std::max(reconstructSeconds, Seconds(t0));
      const animgc::DistortionReport r = animgc::ComputeDistortion(original, decoded, graph, metrics);
      const std::uint64_t bytes = before + spatialBytes[static_cast<std::size_t>(sl - 1)] +
        temporalBytes[static_cast<std::size_t>(tl - 1)];
      std::printf("{\"sl\": %d, \"tl\": %d, \"points\": %zu, \"frames\": %zu, \"bytes\": %llu, \"bpvf\": %.4f, "
                  "\"kg\": %.4f, \"sted\": %.5f}\n",
        sl, tl, points.size(), frames.size(), static_cast<unsigned long long>(bytes), animgc::BitsPerVertexFrame(bytes, s.NumberOfPoints, s.NumberOfFrames()),
        r.KGError, r.STED);
    }
  }
  std::printf("{\"components\": %d, \"file_bytes\": %zu, \"connectivity_and_side_bytes\": %llu, \"encode_seconds\": %.3f, "
              "\"decode_seconds\": %.3f, \"slowest_layer_reconstruction_seconds\": %.4f}\n",
    static_cast<int>(e.Components), e.File.size(),
    static_cast<unsigned long long>(before - (e.GeometryBytes - spatialBytes.back() - temporalBytes.back())),
    encodeSeconds, decodeSeconds, reconstructSeconds);
  return 0;
}

/// Rate and error of each prefix of a file with refinement planes: through
/// the last temporal layer, then through each plane.
int Quality(char* argv[])
{
  const animgc::Sequence s = ReadSequence(argv[2], argv[3]);
  animgc::EncoderOptions o;
  o.Codec = animgc::Method::SVD;
  o.Rate.EnergyThreshold = std::stod(argv[4]);
  o.Rate.QuantizationBits = std::stoi(argv[5]);
  o.Svd.QualityLayers = std::stoi(argv[6]);
  const animgc::EncodedFile e = animgc::EncodeSequence(s, o);
  std::vector<std::uint64_t> ends;
  for (const animgc::Chunk& c : animgc::ParseContainer(e.File))
  {
    if (c.Type == animgc::chunk::SvdTemporal || c.Type == animgc::chunk::SvdQuality)
    {
      ends.push_back(c.Offset + animgc::ChunkOverhead + c.Size);
    }
  }
  const std::size_t firstPlane = ends.size() - static_cast<std::size_t>(o.Svd.QualityLayers) - 1;
  for (std::size_t i = firstPlane; i < ends.size(); ++i)
  {
    const animgc::CompressedFile f = animgc::CompressedFile::FromBytes(
      i + 1 == ends.size() ? e.File : animgc::Bytes(e.File.begin(), e.File.begin() + static_cast<std::ptrdiff_t>(ends[i])));
    const Eigen::MatrixXd decoded = f.Blocks[0].Trajectories();
    std::printf("{\"planes\": %d, \"bytes\": %llu, \"bpvf\": %.4f, \"kg\": %.4f}\n",
      f.Blocks[0].Scalable->DecodedQualityLayers(), static_cast<unsigned long long>(ends[i]),
      animgc::BitsPerVertexFrame(ends[i], s.NumberOfPoints, s.NumberOfFrames()), animgc::KGError(s.Trajectories.Double(), decoded));
  }
  return 0;
}

/// Bytes of both factors of m ~ L S R^T, k by energy, every element of L and
/// R quantized uniformly with bits over its column's range and range coded;
/// the singular values as float32. Returns the bytes and the reconstruction.
std::pair<std::uint64_t, Eigen::MatrixXd> UniformSvd(const Eigen::MatrixXd& m, double energy, int bits, int& components)
{
  const animgc::PrincipalTrajectories p = animgc::ComputePrincipalTrajectories(m, std::min(m.rows(), m.cols()));
  const Eigen::Index k = animgc::ComponentsForEnergy(p, energy);
  components = static_cast<int>(k);
  std::uint64_t bytes = 4 * static_cast<std::uint64_t>(k);
  const auto quantize = [&](Eigen::MatrixXd& factor)
  {
    for (Eigen::Index j = 0; j < k; ++j)
    {
      const animgc::UniformQuantizer q = animgc::UniformQuantizer::ForValues(factor.col(j).data(), factor.rows(), bits);
      std::vector<std::uint32_t> levels;
      for (Eigen::Index i = 0; i < factor.rows(); ++i)
      {
        levels.push_back(q.Quantize(factor(i, j)));
        factor(i, j) = q.Dequantize(levels.back());
      }
      bytes += animgc::EncodeSymbols(levels, bits).size() + 16;
    }
  };
  Eigen::MatrixXd right = p.Basis.leftCols(k);
  quantize(right);
  // L S fitted to the quantized R, then quantized with S folded in.
  Eigen::MatrixXd left = m * right * (right.transpose() * right).ldlt().solve(Eigen::MatrixXd::Identity(k, k));
  quantize(left);
  return { bytes, left * right.transpose() };
}

int Matrices(char* argv[])
{
  const animgc::Sequence s = ReadSequence(argv[2], nullptr);
  const double energy = std::stod(argv[3]);
  const int bits = std::stoi(argv[4]);
  const double vertexFrames = static_cast<double>(s.NumberOfPoints) * static_cast<double>(s.Times.size());
  for (const char* which : { "B", "A" })
  {
    const bool frameMatrix = which[0] == 'A';
    const Eigen::MatrixXd m = frameMatrix ? animgc::FrameMatrix(s.Trajectories.Double()) : s.Trajectories.Double();
    int components = 0;
    const auto start = std::chrono::steady_clock::now();
    const animgc::PrincipalTrajectories spectrum = animgc::ComputePrincipalTrajectories(m, std::min(m.rows(), m.cols()));
    const double svdSeconds = Seconds(start);
    (void)spectrum;
    const auto [bytes, reconstruction] = UniformSvd(m, energy, bits, components);
    const Eigen::MatrixXd b = frameMatrix ? animgc::TrajectoriesOfFrames(reconstruction) : reconstruction;
    // CR against 12 bits per coordinate, as in the thesis.
    const double raw = 12.0 * 3.0 * vertexFrames / 8.0;
    std::printf("{\"matrix\": \"%s\", \"rows\": %d, \"cols\": %d, \"svd_seconds\": %.4f, \"cr\": %.3f, "
                "\"components\": %d, \"bpvf\": %.4f, \"kg\": %.4f}\n",
      which, static_cast<int>(m.rows()), static_cast<int>(m.cols()), svdSeconds, raw / static_cast<double>(bytes),
      components, animgc::BitsPerVertexFrame(bytes, s.NumberOfPoints, s.NumberOfFrames()), animgc::KGError(s.Trajectories.Double(), b));
  }
  return 0;
}
}

int main(int argc, char* argv[])
{
  try
  {
    if ((argc >= 6 && argc <= 8) && std::string(argv[1]) == "layers")
    {
      return Layers(argc, argv);
    }
    if (argc == 7 && std::string(argv[1]) == "quality")
    {
      return Quality(argv);
    }
    if (argc == 5 && std::string(argv[1]) == "matrices")
    {
      return Matrices(argv);
    }
  }
  catch (const std::exception& e)
  {
    std::cerr << "svd_bench: " << e.what() << "\n";
    return 2;
  }
  std::cerr << "usage: svd_bench layers TRAJECTORIES.f64 TRIANGLES.i64 ENERGY BITS [SPATIAL TEMPORAL]\n"
               "       svd_bench quality TRAJECTORIES.f64 TRIANGLES.i64 ENERGY BITS PLANES\n"
               "       svd_bench matrices TRAJECTORIES.f64 ENERGY BITS\n";
  return 1;
}
