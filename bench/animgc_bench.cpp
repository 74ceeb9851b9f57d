// Times the Core alone on data dumped by the benchmark scripts and reports
// peak memory, as one JSON line.
//
// usage: animgc_bench codec TRAJECTORIES.f64 ENERGY_PERCENT QUANTIZATION_BITS [METHOD [K [ALLOCATION]]]
//        (METHOD: 1 PCA, 2 CPCA, 3 S-CPCA; ALLOCATION: 0 uniform, 1 non-uniform)
//        animgc_bench metrics TRAJECTORIES.f64 TRIANGLES.i64
//        animgc_bench connectivity TRIANGLES.i64 NUMBER_OF_POINTS
//        animgc_bench sheet-cells SIDE (the waving sheet's triangles: the TOPO the writer codes
//        against Draco's stream alone, bytes and seconds to code and to decode, best of three)
//        animgc_bench large POINTS FRAMES METHOD [FILE.agc] [--threads N] [--dump FILE.f32] [--target-kg KG] [--peak-trace]
//                           [--frames-per-window W]
//        (--frames-per-window: encoded window by window as the writer streams, never more than W frames held)
//        (a generated waving sheet, float32, compressed (into FILE.agc if given) with N threads
//        (default: every core) and decoded with progress; peak memory against raw; --dump
//        writes the points for the peers: u64 N_v, u64 N_f, float32 [N_f][N_v][3]; --target-kg
//        searches the rate for a KG error, percent; --peak-trace prints the peak resident MiB
//        whenever it grew since the last progress report, to find the encoder's stage at its peak)
//        animgc_bench segmentation POINTS FRAMES (a generated sequence: grids
//        of 1024 points, one more every 100 frames, POINTS in the last block)
// TRAJECTORIES.f64: u64 N_v, u64 N_f, then B (N_v x 3N_f) as float64, row-major.
// TRIANGLES.i64: u64 count, then count x 3 int64 point indices.
// The metrics mode compares the sequence with its PCA reconstruction
// (99.9 %, 12 bits) and times STED + AISTED, DMPD, and the full set.
#include "animgc/file/FileReader.h"
#include "animgc/encoder/RateControl.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/encoder/SharedCoefficients.h"
#include "animgc/file/SideChunks.h"
#include "animgc/metrics/Distortion.h"
#include "animgc/metrics/KGError.h"
#include "animgc/methods/PcaCodec.h"
#include "animgc/analysis/Segmentation.h"
#include "animgc/coding/CountedCoder.h"
#include "animgc/coding/MeshConnectivity.h"
#include "animgc/coding/RangeCoder.h"
#include "animgc/format/FileHeader.h"
#include "animgc/format/Lossless.h"
#include "animgc/parallel/Threads.h"
#include "BenchInput.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <malloc.h>
#include <memory>
#include <optional>
#include <random>
#include <string>

namespace
{
double Seconds(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Peak resident memory of this program (VmHWM; unlike ru_maxrss it does not
/// include what the parent had before exec).
double PeakMegabytes()
{
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key)
  {
    if (key == "VmHWM:")
    {
      double kilobytes = 0.0;
      status >> kilobytes;
      return kilobytes / 1024.0;
    }
    status.ignore(1 << 20, '\n');
  }
  return 0.0;
}

/// Restarts VmHWM from the present resident size (Linux's clear_refs "5"),
/// so that the decoder's peak is measured apart from the encoder's; the
/// heap the encoder freed is handed back first (malloc_trim).
bool ResetPeak()
{
  malloc_trim(0);
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
  clear.flush();
  return static_cast<bool>(clear);
}
}

animgc::Topology ReadTriangles(const char* path)
{
  animgc::Topology t;
  t.Lists.resize(4);
  t.Lists[2].Connectivity = bench::ReadTriangles(path);
  for (std::size_t k = 0; k < t.Lists[2].Connectivity.size() / 3; ++k)
  {
    t.Lists[2].Offsets.push_back(3 * static_cast<std::int64_t>(k + 1));
  }
  return t;
}

int Metrics(const char* trajectoriesPath, const char* trianglesPath)
{
  const Eigen::MatrixXd original = bench::ReadTrajectories(trajectoriesPath);
  animgc::Rate settings;
  const animgc::PcaEncoding encoded = animgc::EncodePcaGeometry(original, settings);
  animgc::ByteReader reader(encoded.Payload.data(), encoded.Payload.size(), "bench");
  const Eigen::MatrixXd reconstructed =
    animgc::DecodePcaGeometry(reader, original.rows(), original.cols() / 3).Trajectories();
  auto start = std::chrono::steady_clock::now();
  const animgc::MeshGraph graph = animgc::BuildMeshGraph(ReadTriangles(trianglesPath), original.rows());
  const double graphSeconds = Seconds(start);
  auto timed = [&](bool sted, bool aisted, bool dmpd)
  {
    animgc::DistortionOptions o;
    o.ComputeSTED = sted;
    o.ComputeAISTED = aisted;
    o.ComputeDMPD = dmpd;
    const auto begin = std::chrono::steady_clock::now();
    const animgc::DistortionReport r = animgc::ComputeDistortion(original, reconstructed, graph, o);
    return std::make_pair(Seconds(begin), r);
  };
  const auto stedAisted = timed(true, true, false);
  const auto dmpd = timed(false, false, true);
  const auto all = timed(true, true, true);
  std::printf("{\"graph_seconds\": %.4f, \"sted_aisted_seconds\": %.4f, \"dmpd_seconds\": %.4f, "
              "\"all_seconds\": %.4f, \"peak_mb\": %.1f, \"STED\": %.6g, \"AISTED\": %.6g, \"DMPD\": %.6g, "
              "\"KGError\": %.6g, \"edges\": %lld}\n",
    graphSeconds, stedAisted.first, dmpd.first, all.first, PeakMegabytes(), all.second.STED, all.second.AISTED,
    all.second.DMPD, all.second.KGError, static_cast<long long>(graph.NumberOfEdges()));
  return 0;
}

/// Opening an .agc file (parsing, decoding the levels) and decoding every
/// frame in the points' type (float32 output for a float32 file, as the
/// reader's): seconds and MB/s of float32 output, best of three runs.
int Decode(const char* path)
{
  // As the reader opens a file: the first block's geometry at the open, a
  // later block's when its first frame is asked for (counted in the frames).
  const auto file = std::make_shared<const animgc::Bytes>(animgc::ReadWholeFile(path));
  double open = 1e300, everyBlock = 1e300, frames = 1e300, later = 1e300;
  std::int64_t vertexFrames = 0;
  std::size_t blocks = 0;
  double checksum = 0.0;
  for (int run = 0; run < 3; ++run)
  {
    auto start = std::chrono::steady_clock::now();
    animgc::CompressedFile opened = animgc::CompressedFile::Open(file);
    open = std::min(open, Seconds(start));
    blocks = opened.Blocks.size();
    vertexFrames = opened.VertexFrames;
    // In the points' type, as the reader decodes into its VTK points.
    std::vector<double> xyz;
    std::vector<float> xyz32;
    double reconstruct = 0.0, blocks = 0.0;
    for (std::int64_t f = 0; f < opened.NumberOfFrames(); ++f)
    {
      const auto [b, local] = opened.Locate(f);
      start = std::chrono::steady_clock::now();
      opened.DecodeBlock(b);
      blocks += Seconds(start);
      start = std::chrono::steady_clock::now();
      const auto coordinates = static_cast<std::size_t>(3 * opened.Blocks[b].Header.NumberOfPoints);
      if (opened.Blocks[b].Header.PointType == animgc::ScalarType::Float)
      {
        xyz32.resize(coordinates);
        opened.Blocks[b].FramePoints(local, xyz32.data());
      }
      else
      {
        xyz.resize(coordinates);
        opened.Blocks[b].FramePoints(local, xyz.data());
      }
      reconstruct += Seconds(start);
      checksum += coordinates == 0 ? 0.0 : xyz32.empty() ? xyz[0] : xyz32[0];
    }
    frames = std::min(frames, reconstruct);
    later = std::min(later, blocks);
    start = std::chrono::steady_clock::now();
    (void)animgc::CompressedFile::FromBytes(*file);
    everyBlock = std::min(everyBlock, Seconds(start));
  }
  const double megabytes = 12.0 * static_cast<double>(vertexFrames) / 1e6;
  // frames: the reconstruction of every frame; later_blocks: the later
  // blocks' geometry decodes on the way (what playback adds to the open).
  std::printf("{\"blocks\": %zu, \"open_seconds\": %.4f, \"open_every_block_seconds\": %.4f, "
              "\"later_blocks_seconds\": %.4f, \"frames_seconds\": %.4f, \"frames_mb_per_s\": %.1f, "
              "\"open_and_frames_mb_per_s\": %.1f, \"checksum\": %.6g}\n",
    blocks, open, everyBlock, later, frames, megabytes / frames, megabytes / (open + later + frames), checksum);
  return 0;
}

int Codec(int argc, char* argv[])
{
  if (argc < 5 || argc > 8)
  {
    std::cerr << "usage: animgc_bench codec TRAJECTORIES.f64 ENERGY_PERCENT QUANTIZATION_BITS [METHOD [K [ALLOCATION]]]\n";
    return 1;
  }
  animgc::Sequence sequence;
  sequence.Trajectories = bench::ReadTrajectories(argv[2]);
  const std::uint64_t nv = sequence.Trajectories.rows(), nf = sequence.Trajectories.cols() / 3;
  sequence.NumberOfPoints = static_cast<std::int64_t>(nv);
  sequence.Cells.Lists.resize(4);
  for (std::uint64_t f = 0; f < nf; ++f)
  {
    sequence.Times.push_back(static_cast<double>(f));
  }
  animgc::EncoderOptions options;
  options.Rate.EnergyThreshold = std::stod(argv[3]);
  options.Rate.QuantizationBits = std::stoi(argv[4]);
  if (argc > 5)
  {
    options.Codec = static_cast<animgc::Method>(std::stoi(argv[5]));
  }
  if (argc > 6)
  {
    options.Clustered.Clusters = std::stoi(argv[6]);
  }
  if (argc > 7)
  {
    options.Allocation = static_cast<animgc::BitAllocation>(std::stoi(argv[7]));
  }

  const double loaded = PeakMegabytes();
  auto start = std::chrono::steady_clock::now();
  const animgc::EncodedFile encoded = animgc::EncodeSequence(sequence, options);
  const double encodeSeconds = Seconds(start);
  const double encodePeak = PeakMegabytes();

  // The decoder's peak without the input: it is read again for the errors.
  sequence.Trajectories = Eigen::MatrixXd();
  const bool decodePeakMeasured = ResetPeak();
  start = std::chrono::steady_clock::now();
  const animgc::CompressedSequence decoded = animgc::CompressedSequence::FromBytes(encoded.File);
  std::vector<double> xyz(3 * nv);
  double checksum = 0.0;
  for (std::uint64_t f = 0; f < nf; ++f)
  {
    decoded.FramePoints(static_cast<std::int64_t>(f), xyz.data());
    checksum += xyz[0];
  }
  const double decodeSeconds = Seconds(start);
  const double decodePeak = decodePeakMeasured ? PeakMegabytes() : -1.0;
  const animgc::ErrorSummary errors =
    animgc::SummarizeErrors(bench::ReadTrajectories(argv[2]), decoded.Trajectories());

  std::printf("{\"encode_seconds\": %.4f, \"decode_seconds\": %.4f, \"geometry_bytes\": %llu, "
              "\"components\": %d, \"kg_error\": %.6g, \"max_error\": %.6g, \"input_mb\": %.1f, "
              "\"encode_peak_mb\": %.1f, \"decode_peak_mb\": %.1f, \"checksum\": %.6g}\n",
    encodeSeconds, decodeSeconds, static_cast<unsigned long long>(encoded.GeometryBytes),
    static_cast<int>(encoded.Components), errors.KGError, errors.MaxError, loaded, encodePeak, decodePeak, checksum);
  return 0;
}

/// Bytes of one triangle list under each connectivity coder.
int Connectivity(const char* trianglesPath, std::int64_t points)
{
  animgc::CellList list;
  list.Connectivity = bench::ReadTriangles(trianglesPath);
  for (std::size_t c = 1; c <= list.Connectivity.size() / 3; ++c)
  {
    list.Offsets.push_back(static_cast<std::int64_t>(3 * c));
  }
  animgc::Bytes raw(list.Connectivity.size() * 4);
  for (std::size_t i = 0; i < list.Connectivity.size(); ++i)
  {
    const auto v = static_cast<std::uint32_t>(list.Connectivity[i]);
    std::memcpy(raw.data() + 4 * i, &v, 4);
  }
  const std::size_t zstd = animgc::CompressLossless(raw).size();
  const std::size_t general = animgc::GeneralCellListStream(list).size();
  auto start = std::chrono::steady_clock::now();
  const std::optional<animgc::Bytes> kept = animgc::EncodeTriangles(list.Connectivity, points);
  const double keptSeconds = Seconds(start);
  start = std::chrono::steady_clock::now();
  const std::optional<animgc::CoderOrder> coder = animgc::EncodeTrianglesInCoderOrder(list.Connectivity, points);
  const double coderSeconds = Seconds(start);
  std::printf("{\"triangles\": %zu, \"uint32_zstd_bytes\": %zu, \"general_bytes\": %zu, "
              "\"edgebreaker_order_kept_bytes\": %lld, \"edgebreaker_coder_order_bytes\": %lld, "
              "\"order_kept_seconds\": %.4f, \"coder_order_seconds\": %.4f}\n",
    list.Connectivity.size() / 3, zstd, general, kept ? static_cast<long long>(kept->size()) : -1LL,
    coder ? static_cast<long long>(coder->Stream.size()) : -1LL, keptSeconds, coderSeconds);
  return 0;
}

/// Times the Segmenter alone on a generated block-isomorphic sequence.
/// A generated sheet of about POINTS points waving over FRAMES frames
/// (float32 input), compressed and decoded by the Core with progress on
/// stderr; peak memory against the raw float32 size.
/// The cells of a side x side sheet: two triangles per square.
animgc::Topology SheetCells(std::int64_t side)
{
  animgc::Topology cells;
  cells.Lists.resize(4);
  for (std::int64_t j = 0; j + 1 < side; ++j)
  {
    for (std::int64_t i = 0; i + 1 < side; ++i)
    {
      const std::int64_t a = j * side + i, b = a + 1, c = a + side, d = c + 1;
      cells.Lists[2].Connectivity.insert(cells.Lists[2].Connectivity.end(), { a, b, d, a, d, c });
      cells.Lists[2].Offsets.push_back(static_cast<std::int64_t>(cells.Lists[2].Connectivity.size()) - 3);
      cells.Lists[2].Offsets.push_back(static_cast<std::int64_t>(cells.Lists[2].Connectivity.size()));
    }
  }
  return cells;
}

/// The sheet's cells as the writer codes them (TOPO) against Draco's
/// stream with both orders kept (TOPO coding 1), each encoded and decoded.
int SheetCellsCoding(std::int64_t side)
{
  const animgc::Topology cells = SheetCells(side);
  animgc::FileHeader header;
  header.Kind = cells.Kind;
  header.NumberOfPoints = side * side;
  header.NumberOfCells = cells.NumberOfCells();
  const std::vector<std::int64_t>& triangles = cells.Lists[2].Connectivity;
  double topologyEncode = 1e300, topologyDecode = 1e300, dracoEncode = 1e300, dracoDecode = 1e300;
  animgc::Bytes topology;
  std::optional<animgc::Bytes> draco;
  for (int run = 0; run < 3; ++run)
  {
    auto start = std::chrono::steady_clock::now();
    topology = animgc::SerializeTopology(cells, side * side, {});
    topologyEncode = std::min(topologyEncode, Seconds(start));
    start = std::chrono::steady_clock::now();
    if (!(animgc::ParseTopology(animgc::ByteReader(topology.data(), topology.size(), "TOPO"), header) == cells))
    {
      throw std::runtime_error("the sheet's TOPO does not decode to its cells");
    }
    topologyDecode = std::min(topologyDecode, Seconds(start));
    start = std::chrono::steady_clock::now();
    draco = animgc::EncodeTriangles(triangles, side * side);
    dracoEncode = std::min(dracoEncode, Seconds(start));
    start = std::chrono::steady_clock::now();
    animgc::ByteReader r(draco->data(), draco->size(), "Draco");
    if (animgc::DecodeTriangles(r, side * side, static_cast<std::int64_t>(triangles.size() / 3)) != triangles)
    {
      throw std::runtime_error("Draco's stream does not decode to the sheet's triangles");
    }
    dracoDecode = std::min(dracoDecode, Seconds(start));
  }
  std::printf("{\"triangles\": %zu, \"topo_bytes\": %zu, \"topo_encode_seconds\": %.4f, "
              "\"topo_decode_seconds\": %.4f, \"draco_order_kept_bytes\": %zu, \"draco_encode_seconds\": %.4f, "
              "\"draco_decode_seconds\": %.4f}\n",
    triangles.size() / 3, topology.size(), topologyEncode, topologyDecode, draco->size(), dracoEncode, dracoDecode);
  return 0;
}

/// Point v of the waving sheet at frame f, rounded to float32 as the
/// writer's input is (bench/make_sheet_pvd.py makes the same points).
void SheetPoint(std::int64_t side, std::int64_t v, std::int64_t f, float* xyz)
{
  const double t = 0.05 * static_cast<double>(f);
  const double x = static_cast<double>(v % side) / side, y = static_cast<double>(v / side) / side;
  xyz[0] = static_cast<float>(x + 0.02 * std::sin(6 * y + t));
  xyz[1] = static_cast<float>(y);
  xyz[2] = static_cast<float>(0.1 * std::sin(8 * x - 3 * t) * std::cos(5 * y + t) + 0.05 * x * y * std::sin(2 * t));
}

/// The sheet of Large encoded window by window as the writer streams it
/// (BlockSequenceBuilder's sink into BlockStreamEncoder): only a window of
/// frames is ever held. Each window's block is decoded and checked against
/// it while it is held (open and frame times are summed over the windows).
int LargeWindowed(std::int64_t targetPoints, std::int64_t frames, int method, const char* output, int threads,
  std::int64_t framesPerWindow, std::uint8_t countedFromLog2)
{
  const std::int64_t side = static_cast<std::int64_t>(std::sqrt(static_cast<double>(targetPoints)));
  const std::int64_t points = side * side;
  const animgc::Topology cells = SheetCells(side);
  const double rawMegabytes = 12.0 * static_cast<double>(points) * static_cast<double>(frames) / (1024.0 * 1024.0);
  animgc::EncoderOptions options;
  options.Codec = static_cast<animgc::Method>(method);
  options.Rate.EnergyThreshold = 99.99;
  options.Threads = threads;
  options.Windows.FramesPerWindow = framesPerWindow;
  options.CountedResidualsFromLog2 = countedFromLog2;
  animgc::BlockStreamEncoder stream(options, {});
  double windowRaw = 0.0, encodeSeconds = 0.0, encodePeak = 0.0, windowChecksSeconds = 0.0, framesSeconds = 0.0, error = 0.0;
  std::vector<double> xyz(static_cast<std::size_t>(3 * points));
  std::optional<animgc::CompressedSequence> previous; // the window decoded last: the next may refer to its cells
  animgc::BlockSequenceBuilder builder(frames, animgc::ReadsSinglePrecision(options.Codec), options.Windows,
    [&](animgc::Sequence& window)
    {
      windowRaw = std::max(windowRaw, 12.0 * static_cast<double>(points * window.NumberOfFrames()) / (1024.0 * 1024.0));
      auto start = std::chrono::steady_clock::now();
      stream.Add(window);
      encodeSeconds += Seconds(start);
      encodePeak = PeakMegabytes();
      std::cerr << "window of " << window.NumberOfFrames() << " frames from t = " << window.Times.front()
                << " encoded, peak " << encodePeak << " MiB\n";
      // Each window opened alone as it is written, with its own mesh and
      // plan (the reader shares them across windows): a check, not the
      // reader's open, which `decode` times.
      start = std::chrono::steady_clock::now();
      animgc::CompressedSequence decoded =
        animgc::CompressedSequence::FromBytes(stream.LastBlockFile(), previous ? &*previous : nullptr);
      windowChecksSeconds += Seconds(start);
      for (std::int64_t f = 0; f < window.NumberOfFrames(); ++f)
      {
        start = std::chrono::steady_clock::now();
        decoded.FramePoints(f, xyz.data());
        framesSeconds += Seconds(start);
        for (std::int64_t v = 0; v < points; ++v)
        {
          for (int c = 0; c < 3; ++c)
          {
            error = std::max(error, std::abs(xyz[static_cast<std::size_t>(3 * v + c)] - window.Trajectories(v, 3 * f + c)));
          }
        }
      }
      previous.reset();
      previous.emplace(std::move(decoded));
    });
  for (std::int64_t f = 0; f < frames; ++f)
  {
    for (std::int64_t v = 0; v < points; ++v)
    {
      float p[3];
      SheetPoint(side, v, f, p);
      std::copy(p, p + 3, xyz.begin() + 3 * v);
    }
    if (builder.CurrentCells())
    {
      builder.AddFrameOnSameCells(static_cast<double>(f), xyz.data(), points, animgc::ScalarType::Float, {});
    }
    else
    {
      animgc::Topology copy = cells;
      builder.AddFrame(static_cast<double>(f), xyz.data(), points, animgc::ScalarType::Float, std::move(copy), {});
    }
  }
  builder.Finish();
  const std::size_t windows = stream.Blocks();
  const animgc::RateOutcome outcome = stream.Finish();
  if (output)
  {
    std::ofstream(output, std::ios::binary)
      .write(reinterpret_cast<const char*>(outcome.File.File.data()), static_cast<std::streamsize>(outcome.File.File.size()));
  }
  std::printf("{\"points\": %lld, \"frames\": %lld, \"frames_per_window\": %lld, \"windows\": %zu, "
              "\"method\": \"%s\", \"threads\": %d, \"raw_float32_mb\": %.1f, \"window_raw_mb\": %.1f, "
              "\"file_bytes\": %zu, \"encode_seconds\": %.2f, \"window_checks_seconds\": %.3f, "
              "\"decode_frames_seconds\": %.3f, \"max_error\": %.4g, \"peak_mb_encode\": %.1f, \"peak_mb\": %.1f, "
              "\"peak_over_window_raw\": %.2f}\n",
    static_cast<long long>(points), static_cast<long long>(frames), static_cast<long long>(framesPerWindow), windows,
    animgc::MethodName(options.Codec), animgc::ResolveThreads(threads), rawMegabytes, windowRaw,
    outcome.File.File.size(), encodeSeconds, windowChecksSeconds, framesSeconds, error, encodePeak, PeakMegabytes(),
    PeakMegabytes() / windowRaw);
  return 0;
}

int Large(std::int64_t targetPoints, std::int64_t frames, int method, const char* output, int threads, const char* dump, bool peakTrace,
  double targetKG)
{
  const std::int64_t side = static_cast<std::int64_t>(std::sqrt(static_cast<double>(targetPoints)));
  animgc::Sequence s;
  s.NumberOfPoints = side * side;
  s.PointType = animgc::ScalarType::Float;
  s.Cells = SheetCells(side);
  // Held as a writer holds float32 points (TrajectoryMatrix).
  s.Trajectories.Resize(s.NumberOfPoints, 3 * frames, animgc::ReadsSinglePrecision(static_cast<animgc::Method>(method)));
  for (std::int64_t f = 0; f < frames; ++f)
  {
    s.Times.push_back(static_cast<double>(f));
    for (std::int64_t v = 0; v < s.NumberOfPoints; ++v)
    {
      float p[3];
      SheetPoint(side, v, f, p);
      for (int c = 0; c < 3; ++c)
      {
        s.Trajectories.Set(v, 3 * f + c, p[c]);
      }
    }
  }
  if (dump)
  {
    std::ofstream out(dump, std::ios::binary);
    const std::uint64_t header[2] = { static_cast<std::uint64_t>(s.NumberOfPoints), static_cast<std::uint64_t>(frames) };
    out.write(reinterpret_cast<const char*>(header), sizeof(header));
    std::vector<float> frame(static_cast<std::size_t>(3 * s.NumberOfPoints));
    for (std::int64_t f = 0; f < frames; ++f)
    {
      for (std::int64_t v = 0; v < s.NumberOfPoints; ++v)
      {
        for (int c = 0; c < 3; ++c)
        {
          frame[static_cast<std::size_t>(3 * v + c)] = static_cast<float>(s.Trajectories(v, 3 * f + c));
        }
      }
      out.write(reinterpret_cast<const char*>(frame.data()), static_cast<std::streamsize>(frame.size() * sizeof(float)));
    }
  }
  const double rawMegabytes = 12.0 * static_cast<double>(s.NumberOfPoints) * static_cast<double>(frames) / (1024.0 * 1024.0);
  const double loaded = PeakMegabytes();
  animgc::EncoderOptions options;
  options.Codec = static_cast<animgc::Method>(method);
  options.Rate.EnergyThreshold = 99.99;
  options.Threads = threads;
  int lastPercent = -1;
  double lastPeak = 0.0;
  const auto progress = [&lastPercent, &lastPeak, peakTrace](double p)
  {
    if (peakTrace)
    {
      const double peak = PeakMegabytes();
      if (peak > lastPeak)
      {
        lastPeak = peak;
        std::cerr << "peak " << peak << " MiB at progress " << p << "\n";
      }
    }
    const int percent = static_cast<int>(100.0 * p);
    if (percent / 10 != lastPercent / 10)
    {
      std::cerr << "encode " << percent << " %\n";
      lastPercent = percent;
    }
  };
  auto start = std::chrono::steady_clock::now();
  int evaluations = 0;
  animgc::EncodedFile encoded;
  if (targetKG > 0.0)
  {
    animgc::RateTarget target;
    target.KGError = targetKG;
    const animgc::RateOutcome outcome = animgc::EncodeToTarget(s, options, target, progress);
    encoded = outcome.File;
    evaluations = outcome.Evaluations;
  }
  else
  {
    encoded = animgc::EncodeSequence(s, options, progress);
  }
  const double encodeSeconds = Seconds(start);
  const double encodePeak = PeakMegabytes();
  if (output)
  {
    // To compare the files of two builds.
    std::ofstream(output, std::ios::binary)
      .write(reinterpret_cast<const char*>(encoded.File.data()), static_cast<std::streamsize>(encoded.File.size()));
  }
  start = std::chrono::steady_clock::now();
  const animgc::CompressedSequence decoded = animgc::CompressedSequence::FromBytes(encoded.File);
  const double openSeconds = Seconds(start);
  std::vector<double> xyz(static_cast<std::size_t>(3 * s.NumberOfPoints));
  std::vector<float> xyz32(xyz.size());
  double error = 0.0;
  double framesSeconds = 0.0;
  for (std::int64_t f = 0; f < frames; ++f)
  {
    start = std::chrono::steady_clock::now();
    decoded.FramePoints(f, xyz.data());
    std::copy(xyz.begin(), xyz.end(), xyz32.begin()); // the float32 points a reader outputs
    framesSeconds += Seconds(start);
    for (std::int64_t v = 0; v < s.NumberOfPoints; ++v)
    {
      for (int c = 0; c < 3; ++c)
      {
        error = std::max(error, std::abs(xyz[static_cast<std::size_t>(3 * v + c)] - s.Trajectories(v, 3 * f + c)));
      }
    }
  }
  std::printf("{\"points\": %lld, \"frames\": %lld, \"method\": \"%s\", \"threads\": %d, \"target_kg\": %g, "
              "\"evaluations\": %d, \"raw_float32_mb\": %.1f, "
              "\"input_mb\": %.1f, \"file_bytes\": %zu, \"components\": %d, \"encode_seconds\": %.2f, "
              "\"encode_mb_per_s\": %.1f, \"open_seconds\": %.3f, \"decode_frames_seconds\": %.3f, "
              "\"decode_frames_mb_per_s\": %.0f, \"max_error\": %.4g, \"peak_mb_after_input\": %.1f, "
              "\"peak_mb_encode\": %.1f, \"peak_mb\": %.1f, \"peak_over_raw\": %.2f}\n",
    static_cast<long long>(s.NumberOfPoints), static_cast<long long>(frames), animgc::MethodName(options.Codec),
    animgc::ResolveThreads(threads), targetKG, evaluations, rawMegabytes,
    (s.Trajectories.SinglePrecision() ? 1.0 : 2.0) * rawMegabytes, encoded.File.size(),
    static_cast<int>(encoded.Components), encodeSeconds, rawMegabytes / encodeSeconds, openSeconds, framesSeconds,
    rawMegabytes / framesSeconds, error, loaded, encodePeak, PeakMegabytes(), PeakMegabytes() / rawMegabytes);
  return 0;
}

int Segmentation(std::int64_t targetPoints, std::int64_t frames)
{
  const int side = 32; // 1024 points per grid object
  const std::int64_t grids = std::max<std::int64_t>(1, targetPoints / (side * side));
  double seconds = 0.0;
  animgc::Segmenter segmenter;
  std::int64_t points = 0;
  for (std::int64_t f = 0; f < frames; ++f)
  {
    // One more grid every 100 frames, up to all of them in the last block:
    // a new block each time, the grids already there tracked.
    const std::int64_t present = std::max<std::int64_t>(1, grids - (frames - 1) / 100 + f / 100);
    animgc::Topology cells;
    cells.Lists.resize(4);
    std::vector<double> xyz;
    points = 0;
    for (std::int64_t g = 0; g < present; ++g)
    {
      for (int j = 0; j + 1 < side; ++j)
      {
        for (int i = 0; i + 1 < side; ++i)
        {
          const std::int64_t a = points + j * side + i, b = a + 1, c = a + side, d = c + 1;
          cells.Lists[2].Connectivity.insert(cells.Lists[2].Connectivity.end(), { a, b, d, a, d, c });
          cells.Lists[2].Offsets.push_back(static_cast<std::int64_t>(cells.Lists[2].Connectivity.size()) - 3);
          cells.Lists[2].Offsets.push_back(static_cast<std::int64_t>(cells.Lists[2].Connectivity.size()));
        }
      }
      for (int j = 0; j < side; ++j)
      {
        for (int i = 0; i < side; ++i)
        {
          xyz.insert(xyz.end(), { 40.0 * static_cast<double>(g) + i, static_cast<double>(j),
            std::sin(0.1 * static_cast<double>(f) + 0.2 * i + static_cast<double>(g)) });
        }
      }
      points += side * side;
    }
    const auto start = std::chrono::steady_clock::now();
    segmenter.AddFrame(points, xyz.data(), cells);
    seconds += Seconds(start);
  }
  const auto start = std::chrono::steady_clock::now();
  const animgc::SegmentationResult r = segmenter.Finish();
  seconds += Seconds(start);
  std::printf("{\"points\": %lld, \"frames\": %lld, \"blocks\": %zu, \"unique_objects\": %d, "
              "\"segmentation_seconds\": %.4f, \"peak_mb\": %.1f}\n",
    static_cast<long long>(grids * side * side), static_cast<long long>(frames), r.Blocks.size(),
    r.NumberOfUniqueObjects, seconds, PeakMegabytes());
  return 0;
}

/// One block, independent windows and windows sharing the first one's
/// coefficients (two passes) of a dumped sequence at a KG target.
int SharedWindows(const char* trajectoriesPath, const char* trianglesPath, std::int64_t framesPerWindow, double kg,
  int method, Eigen::Index directions)
{
  animgc::Sequence whole;
  whole.Trajectories = bench::ReadTrajectories(trajectoriesPath);
  whole.NumberOfPoints = whole.Trajectories.rows();
  whole.PointType = animgc::ScalarType::Float;
  whole.Cells = ReadTriangles(trianglesPath);
  const std::int64_t frames = whole.Trajectories.cols() / 3;
  std::vector<animgc::Sequence> windows;
  for (std::int64_t first = 0; first < frames; first += framesPerWindow)
  {
    const std::int64_t count = std::min(framesPerWindow, frames - first);
    animgc::Sequence w;
    w.NumberOfPoints = whole.NumberOfPoints;
    w.PointType = whole.PointType;
    w.Cells = whole.Cells;
    w.Trajectories = Eigen::MatrixXd(whole.Trajectories.Visit(
      [&](const auto& b) { return Eigen::MatrixXd(b.middleCols(3 * first, 3 * count).template cast<double>()); }));
    for (std::int64_t f = first; f < first + count; ++f)
    {
      w.Times.push_back(static_cast<double>(f));
      whole.Times.push_back(static_cast<double>(f));
    }
    w.ContinuesPreviousCells = first > 0;
    windows.push_back(std::move(w));
  }
  animgc::EncoderOptions options;
  options.Codec = static_cast<animgc::Method>(method);
  animgc::RateTarget target;
  target.KGError = kg;
  const animgc::RateOutcome one = animgc::EncodeToTarget(whole, options, target);
  animgc::BlockStreamEncoder independent(options, target);
  for (const animgc::Sequence& w : windows)
  {
    independent.Add(w);
  }
  const animgc::RateOutcome alone = independent.Finish();
  std::printf("{\"windows\": %zu, \"one_block_bytes\": %zu, \"one_block_kg\": %.4f, \"one_block_components\": %lld, "
              "\"one_block_bits\": %d, \"independent_bytes\": %zu, \"independent_kg\": %.4f",
    windows.size(), one.File.File.size(), one.Errors.KGError, static_cast<long long>(one.File.Components),
    one.QuantizationBits, alone.File.File.size(), alone.Errors.KGError);
  // The first pass, then the second.
  animgc::CoefficientSketch sketch(directions);
  auto start = std::chrono::steady_clock::now();
  for (const animgc::Sequence& w : windows)
  {
    sketch.Add(w);
  }
  const double sketchSeconds = Seconds(start);
  animgc::BlockStreamEncoder shared(options, target);
  shared.ShareCoefficients(sketch.Directions());
  start = std::chrono::steady_clock::now();
  for (const animgc::Sequence& w : windows)
  {
    shared.Add(w);
  }
  const animgc::RateOutcome together = shared.Finish();
  const double encodeSeconds = Seconds(start);
  const animgc::CompressedFile file = animgc::CompressedFile::FromBytes(together.File.File);
  int sharing = 0;
  for (const animgc::ChunkSummary& c : file.Chunks)
  {
    sharing += c.Type == animgc::chunk::SharedPcaGeometry;
  }
  std::printf(", \"two_passes\": {\"bytes\": %zu, \"kg\": %.4f, \"sharing_windows\": %d, \"key_components\": %lld, "
              "\"encode_seconds\": %.3f}",
    together.File.File.size(), together.Errors.KGError, sharing,
    static_cast<long long>(file.Blocks.front().Geometry.TotalComponents()), encodeSeconds);
  // The key's bits: its mean's and eigen-trajectories', and its coefficients' (FORMAT.md GPCA, 1.9).
  int keyBits = 0, keyCoefficientBits = 0;
  std::printf(", \"geometry_chunks\": [");
  bool first = true;
  for (const animgc::ChunkSummary& c : file.Chunks)
  {
    if (c.Type != animgc::chunk::PcaGeometry && c.Type != animgc::chunk::SharedPcaGeometry)
    {
      continue;
    }
    std::printf("%s[\"%s\", %llu]", first ? "" : ", ", c.Type.c_str(), static_cast<unsigned long long>(c.Size));
    first = false;
    if (c.Type == animgc::chunk::PcaGeometry && keyBits == 0)
    {
      animgc::ByteReader r(together.File.File.data() + c.Offset + 12, c.Size, "key");
      const std::uint8_t bits = r.U8();
      keyBits = keyCoefficientBits = bits & 0x7f;
      if (bits & 0x80)
      {
        r.F64();
        r.F64();
        r.Take(r.U64());
        r.U32();
        keyCoefficientBits = r.U8();
      }
    }
  }
  std::printf("], \"key_bits\": %d, \"key_coefficient_bits\": %d", keyBits, keyCoefficientBits);
  std::printf(", \"sketch_seconds\": %.3f}\n", sketchSeconds);
  return 0;
}

/// One block's PCA as GPCA codes it (the model quantized first, the
/// coefficients fitted to it, one bits for both) against a block coded as
/// a key is (the coefficients quantized first at bits of their own, the
/// mean and eigen-trajectories fitted to them), without prediction: the
/// smallest payload of each within the KG target over a grid of rates.
int OwnCoefficientBits(const char* trajectoriesPath, double kg)
{
  const Eigen::MatrixXd b = bench::ReadTrajectories(trajectoriesPath);
  const animgc::PrincipalTrajectories spectrum = animgc::PcaSpectrum(b);
  const auto measured = [&](const animgc::PcaGeometry& g) { return animgc::KGError(b, g.Trajectories()); };
  const Eigen::Index most = std::min<Eigen::Index>(spectrum.Basis.cols(), 160);
  std::size_t plain = SIZE_MAX;
  int plainComponents = 0, plainBits = 0;
  for (int c = 4; c <= most; c += 4)
  {
    for (int bits = 6; bits <= 16; ++bits)
    {
      animgc::Rate rate;
      rate.Components = c;
      rate.QuantizationBits = bits;
      animgc::PcaGeometry g;
      const std::size_t bytes = animgc::EncodePcaGeometry(b, rate, {}, &spectrum, {}, &g).Payload.size();
      if (measured(g) <= kg)
      {
        if (bytes < plain)
        {
          plain = bytes;
          plainComponents = c;
          plainBits = bits;
        }
        break; // more bits: a larger payload
      }
    }
  }
  // The coefficients of the block's own principal trajectories, around its mean.
  const Eigen::MatrixXd coefficients = (b.rowwise() - b.colwise().mean()) * spectrum.Basis.leftCols(most);
  std::size_t own = SIZE_MAX;
  int ownComponents = 0, ownBits = 0, ownCoefficientBits = 0;
  for (int c = std::max(4, plainComponents - 12); c <= std::min<int>(most, plainComponents + 12); c += 4)
  {
    for (int coefficientBits = 5; coefficientBits <= plainBits; ++coefficientBits)
    {
      for (int bits = std::max(6, coefficientBits - 2); bits <= 16; ++bits)
      {
        animgc::Rate rate;
        rate.QuantizationBits = bits;
        animgc::PcaGeometry g;
        const std::size_t bytes =
          animgc::EncodePcaKeyGeometry(b, coefficients.leftCols(c), rate, coefficientBits, {}, &g).Payload.size();
        if (measured(g) <= kg)
        {
          if (bytes < own)
          {
            own = bytes;
            ownComponents = c;
            ownBits = bits;
            ownCoefficientBits = coefficientBits;
          }
          break;
        }
      }
    }
  }
  std::printf("{\"kg\": %.3f, \"one_bits\": {\"bytes\": %zu, \"components\": %d, \"bits\": %d}, "
              "\"own_coefficient_bits\": {\"bytes\": %zu, \"components\": %d, \"bits\": %d, \"coefficient_bits\": %d}, "
              "\"ratio\": %.3f}\n",
    kg, plain, plainComponents, plainBits, own, ownComponents, ownBits, ownCoefficientBits,
    static_cast<double>(own) / static_cast<double>(plain));
  return 0;
}

/// The closed-loop residuals' two entropy coders on the same values: a
/// two-sided geometric source of parameter p (zigzagged), best of 5 decodes.
int EntropyCoders(std::size_t count, double p)
{
  std::mt19937 rng(1);
  std::geometric_distribution<int> magnitude(1.0 - p);
  std::bernoulli_distribution sign(0.5);
  std::vector<std::uint32_t> values(count);
  for (auto& v : values)
  {
    v = sign(rng) ? 2u * static_cast<std::uint32_t>(magnitude(rng)) : 2u * static_cast<std::uint32_t>(magnitude(rng)) + 1u;
  }
  animgc::RangeEncoder encoder;
  animgc::IntegerModel model;
  for (std::uint32_t v : values)
  {
    model.Encode(encoder, v);
  }
  const animgc::Bytes adaptive = encoder.Finish();
  const animgc::Bytes counted = animgc::EncodeCounted(values);
  double adaptiveSeconds = 1e30, countedSeconds = 1e30;
  std::uint64_t checksum = 0;
  for (int run = 0; run < 5; ++run)
  {
    auto start = std::chrono::steady_clock::now();
    animgc::RangeDecoder decoder(adaptive.data(), adaptive.size(), "adaptive");
    animgc::IntegerModel decoding;
    for (std::size_t i = 0; i < count; ++i)
    {
      checksum += decoding.Decode(decoder);
    }
    adaptiveSeconds = std::min(adaptiveSeconds, Seconds(start));
    start = std::chrono::steady_clock::now();
    const std::vector<std::uint32_t> decoded = animgc::DecodeCounted(counted.data(), counted.size(), count, "counted");
    countedSeconds = std::min(countedSeconds, Seconds(start));
    checksum += decoded.back();
  }
  std::printf("{\"values\": %zu, \"p\": %.2f, \"adaptive\": {\"bytes\": %zu, \"ns_per_value\": %.2f}, "
              "\"counted\": {\"bytes\": %zu, \"ns_per_value\": %.2f}, \"bytes_ratio\": %.4f, \"decode_ratio\": %.3f, "
              "\"checksum\": %llu}\n",
    count, p, adaptive.size(), 1e9 * adaptiveSeconds / count, counted.size(), 1e9 * countedSeconds / count,
    static_cast<double>(counted.size()) / adaptive.size(), countedSeconds / adaptiveSeconds,
    static_cast<unsigned long long>(checksum));
  return 0;
}

int main(int argc, char* argv[])
{
  try
  {
    if (argc == 3 && std::string(argv[1]) == "decode")
    {
      return Decode(argv[2]);
    }
    if (argc >= 2 && std::string(argv[1]) == "codec")
    {
      return Codec(argc, argv);
    }
    if (argc >= 5 && std::string(argv[1]) == "large")
    {
      const char* output = nullptr;
      const char* dump = nullptr;
      int threads = 0;
      double targetKG = 0.0;
      bool peakTrace = false;
      std::int64_t framesPerWindow = 0;
      std::uint8_t countedFromLog2 = animgc::CountedResidualsLog2;
      for (int a = 5; a < argc; ++a)
      {
        if (std::string(argv[a]) == "--counted-from-log2" && a + 1 < argc)
        {
          countedFromLog2 = static_cast<std::uint8_t>(std::stoi(argv[++a]));
          continue;
        }
        if (std::string(argv[a]) == "--peak-trace")
        {
          peakTrace = true;
          continue;
        }
        if (std::string(argv[a]) == "--target-kg" && a + 1 < argc)
        {
          targetKG = std::stod(argv[++a]);
          continue;
        }
        if (std::string(argv[a]) == "--frames-per-window" && a + 1 < argc)
        {
          framesPerWindow = std::stoll(argv[++a]);
          continue;
        }
        if (std::string(argv[a]) == "--threads" && a + 1 < argc)
        {
          threads = std::stoi(argv[++a]);
        }
        else if (std::string(argv[a]) == "--dump" && a + 1 < argc)
        {
          dump = argv[++a];
        }
        else
        {
          output = argv[a];
        }
      }
      if (framesPerWindow > 0)
      {
        return LargeWindowed(
          std::stoll(argv[2]), std::stoll(argv[3]), std::stoi(argv[4]), output, threads, framesPerWindow, countedFromLog2);
      }
      return Large(std::stoll(argv[2]), std::stoll(argv[3]), std::stoi(argv[4]), output, threads, dump, peakTrace, targetKG);
    }
    if (argc == 4 && std::string(argv[1]) == "segmentation")
    {
      return Segmentation(std::stoll(argv[2]), std::stoll(argv[3]));
    }
    if (argc == 4 && std::string(argv[1]) == "connectivity")
    {
      return Connectivity(argv[2], std::stoll(argv[3]));
    }
    if (argc == 3 && std::string(argv[1]) == "sheet-cells")
    {
      return SheetCellsCoding(std::stoll(argv[2]));
    }
    if (argc == 4 && std::string(argv[1]) == "own-coefficient-bits")
    {
      return OwnCoefficientBits(argv[2], std::stod(argv[3]));
    }
    if (argc >= 6 && argc <= 8 && std::string(argv[1]) == "shared-windows")
    {
      return SharedWindows(argv[2], argv[3], std::stoll(argv[4]), std::stod(argv[5]), argc > 6 ? std::stoi(argv[6]) : 1,
        argc > 7 ? std::stoll(argv[7]) : animgc::CoefficientSketch::DefaultDirections);
    }
    if (argc == 4 && std::string(argv[1]) == "entropy")
    {
      return EntropyCoders(static_cast<std::size_t>(std::stoll(argv[2])), std::stod(argv[3]));
    }
    if (argc == 4 && std::string(argv[1]) == "metrics")
    {
      return Metrics(argv[2], argv[3]);
    }
  }
  catch (const std::exception& e)
  {
    std::cerr << "animgc_bench: " << e.what() << "\n";
    return 2;
  }
  std::cerr << "usage: animgc_bench codec TRAJECTORIES.f64 ENERGY_PERCENT QUANTIZATION_BITS\n"
               "       animgc_bench metrics TRAJECTORIES.f64 TRIANGLES.i64\n"
               "       animgc_bench entropy VALUES GEOMETRIC_P\n"
               "       animgc_bench shared-windows TRAJECTORIES.f64 TRIANGLES.i64 FRAMES_PER_WINDOW KG [METHOD [DIRECTIONS]]\n"
               "       animgc_bench own-coefficient-bits TRAJECTORIES.f64 KG\n"
               "       animgc_bench connectivity TRIANGLES.i64 NUMBER_OF_POINTS\n"
               "       animgc_bench sheet-cells SIDE\n"
               "       animgc_bench segmentation POINTS FRAMES\n"
               "       animgc_bench large POINTS FRAMES METHOD [FILE.agc] [--threads N] [--dump FILE.f32] [--target-kg KG] "
               "[--frames-per-window W [--counted-from-log2 T]]\n";
  return 1;
}
