// Rate-distortion points of AnimGC's methods and of the peers a ParaView user
// could pick instead, on one sequence dumped by run_rd.py. One JSON line per
// point: {"codec", "setting", "geometry_bytes", "bpvf", "kg", "sted", ...}.
//
// usage: rd_bench TRAJECTORIES.f64 TRIANGLES.i64 [CPCA_SEEDS] [CODECS]
//        rd_bench TRAJECTORIES.f64 TRIANGLES.i64 --decoded DECODED.f64 CODEC,SETTING BYTES
// (the second measures a peer decoded by another program, e.g. SZ3's)
// Rates are geometry only (connectivity and side data excluded) for every
// codec; Draco's connectivity cost is reported on its own line.
#include "animgc/Figures.h"
#include "animgc/file/FileReader.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/metrics/Distortion.h"
#include "animgc/metrics/KGError.h"
#include "BenchInput.h"

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>
#include <draco/point_cloud/point_cloud_builder.h>
#include <meshoptimizer.h>
#include <zfp.h>
#include <zstd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace
{
using Matrix = Eigen::MatrixXd;

struct Context
{
  Matrix Original;
  animgc::MeshGraph Graph;
  animgc::Topology Cells;
  std::int64_t Nv = 0, Nf = 0;
};

void Emit(const Context& c, const std::string& codec, const std::string& setting, std::uint64_t bytes,
  const Matrix& decoded)
{
  // Distortion of what each decoder outputs as float32.
  const Matrix rounded = decoded.cast<float>().cast<double>();
  animgc::DistortionOptions o;
  o.ComputeAISTED = false;
  o.ComputeDMPD = false;
  const animgc::DistortionReport r = animgc::ComputeDistortion(c.Original, rounded, c.Graph, o);
  std::printf("{\"codec\": \"%s\", \"setting\": \"%s\", \"geometry_bytes\": %llu, \"bpvf\": %.6g, \"kg\": %.6g, "
              "\"sted\": %.6g, \"max_error\": %.6g}\n",
    codec.c_str(), setting.c_str(), static_cast<unsigned long long>(bytes),
    animgc::BitsPerVertexFrame(bytes, static_cast<std::int64_t>(c.Nv), static_cast<std::int64_t>(c.Nf)), r.KGError, r.STED, r.MaxError);
  std::fflush(stdout);
}

void AnimGC(const Context& c, animgc::Method method, animgc::BitAllocation allocation, const std::string& name,
  std::uint64_t seed, animgc::CoefficientPrediction prediction = animgc::EncoderOptions{}.Prediction)
{
  animgc::Sequence s;
  s.NumberOfPoints = c.Nv;
  s.Cells = c.Cells;
  for (std::int64_t f = 0; f < c.Nf; ++f)
  {
    s.Times.push_back(static_cast<double>(f));
  }
  s.Trajectories = c.Original;
  animgc::EncoderOptions options;
  options.Codec = method;
  options.Allocation = allocation;
  options.Clustered.RandomSeed = seed;
  options.Prediction = prediction;
  const animgc::SequenceEncoder encoder(s, options);
  for (int bits : { 10, 11, 12, 13, 14, 15, 16 })
  {
    for (double energy : { 99.0, 99.5, 99.9, 99.95, 99.98, 99.99, 99.995, 99.998, 99.999, 99.9995, 99.9999 })
    {
      const animgc::EncodedFile f = encoder.Encode({ energy, 0, bits });
      const animgc::CompressedSequence d = animgc::CompressedSequence::FromBytes(f.File);
      Emit(c, name, "q=" + std::to_string(bits) + " E=" + std::to_string(energy) + " seed=" + std::to_string(seed),
        f.GeometryBytes, d.Trajectories());
    }
  }
}

/// ZFP fixed accuracy on each coordinate as a 2D array (frames x vertices,
/// vertices fastest): blocks of 4 frames x 4 consecutive vertices.
void Zfp(const Context& c)
{
  const double diagonal = (c.Original.colwise().maxCoeff() - c.Original.colwise().minCoeff()).norm() / std::sqrt(c.Nf);
  for (double relative : { 1.0, 3e-1, 1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5 })
  {
    const double tolerance = relative * diagonal;
    std::uint64_t total = 0;
    Matrix decoded(c.Nv, 3 * c.Nf);
    for (int k = 0; k < 3; ++k)
    {
      std::vector<double> field(static_cast<std::size_t>(c.Nv * c.Nf));
      for (std::int64_t f = 0; f < c.Nf; ++f)
      {
        for (std::int64_t i = 0; i < c.Nv; ++i)
        {
          field[f * c.Nv + i] = c.Original(i, 3 * f + k);
        }
      }
      zfp_field* zf = zfp_field_2d(field.data(), zfp_type_double, c.Nv, c.Nf);
      zfp_stream* zs = zfp_stream_open(nullptr);
      zfp_stream_set_accuracy(zs, tolerance);
      std::vector<unsigned char> buffer(zfp_stream_maximum_size(zs, zf));
      bitstream* bs = stream_open(buffer.data(), buffer.size());
      zfp_stream_set_bit_stream(zs, bs);
      zfp_stream_rewind(zs);
      const std::size_t size = zfp_compress(zs, zf);
      total += size;
      std::vector<double> out(field.size());
      zfp_field* zo = zfp_field_2d(out.data(), zfp_type_double, c.Nv, c.Nf);
      zfp_stream_rewind(zs);
      zfp_decompress(zs, zo);
      for (std::int64_t f = 0; f < c.Nf; ++f)
      {
        for (std::int64_t i = 0; i < c.Nv; ++i)
        {
          decoded(i, 3 * f + k) = out[f * c.Nv + i];
        }
      }
      zfp_field_free(zo);
      zfp_field_free(zf);
      zfp_stream_close(zs);
      stream_close(bs);
    }
    Emit(c, "ZFP", "accuracy=" + std::to_string(relative), total, decoded);
  }
}

/// Draco: every frame a point cloud in the original order (sequential
/// encoding), positions quantized to q bits; connectivity once, reported apart.
void Draco(const Context& c)
{
  for (int q : { 6, 7, 8, 10, 12, 14, 16 })
  {
    std::uint64_t total = 0;
    Matrix decoded(c.Nv, 3 * c.Nf);
    for (std::int64_t f = 0; f < c.Nf; ++f)
    {
      draco::PointCloudBuilder builder;
      builder.Start(static_cast<draco::PointIndex::ValueType>(c.Nv));
      const int att = builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
      for (std::int64_t i = 0; i < c.Nv; ++i)
      {
        const float p[3] = { static_cast<float>(c.Original(i, 3 * f)), static_cast<float>(c.Original(i, 3 * f + 1)),
          static_cast<float>(c.Original(i, 3 * f + 2)) };
        builder.SetAttributeValueForPoint(att, draco::PointIndex(static_cast<std::uint32_t>(i)), p);
      }
      std::unique_ptr<draco::PointCloud> pc = builder.Finalize(false);
      draco::Encoder encoder;
      encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, q);
      encoder.SetEncodingMethod(draco::POINT_CLOUD_SEQUENTIAL_ENCODING);
      draco::EncoderBuffer buffer;
      if (!encoder.EncodePointCloudToBuffer(*pc, &buffer).ok())
      {
        std::cerr << "draco encode failed\n";
        return;
      }
      total += buffer.size();
      draco::DecoderBuffer in;
      in.Init(buffer.data(), buffer.size());
      draco::Decoder decoder;
      auto result = decoder.DecodePointCloudFromBuffer(&in);
      const std::unique_ptr<draco::PointCloud> out = std::move(result).value();
      const draco::PointAttribute* pos = out->GetNamedAttribute(draco::GeometryAttribute::POSITION);
      for (std::int64_t i = 0; i < c.Nv; ++i)
      {
        float p[3];
        pos->GetMappedValue(draco::PointIndex(static_cast<std::uint32_t>(i)), p);
        for (int k = 0; k < 3; ++k)
        {
          decoded(i, 3 * f + k) = p[k];
        }
      }
    }
    Emit(c, "Draco", "q=" + std::to_string(q), total, decoded);
  }
  // Connectivity: the first frame as a mesh (Edgebreaker) minus as a point cloud.
  draco::TriangleSoupMeshBuilder mesh;
  const std::int64_t faces = static_cast<std::int64_t>(c.Cells.Lists[2].Connectivity.size() / 3);
  mesh.Start(static_cast<int>(faces));
  const int att = mesh.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
  for (std::int64_t t = 0; t < faces; ++t)
  {
    draco::Vector3f v[3];
    for (int k = 0; k < 3; ++k)
    {
      const std::int64_t id = c.Cells.Lists[2].Connectivity[3 * t + k];
      v[k] = draco::Vector3f(static_cast<float>(c.Original(id, 0)), static_cast<float>(c.Original(id, 1)),
        static_cast<float>(c.Original(id, 2)));
    }
    mesh.SetAttributeValuesForFace(att, draco::FaceIndex(static_cast<std::uint32_t>(t)), v[0].data(), v[1].data(),
      v[2].data());
  }
  std::unique_ptr<draco::Mesh> m = mesh.Finalize();
  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, 14);
  draco::EncoderBuffer buffer;
  if (m && encoder.EncodeMeshToBuffer(*m, &buffer).ok())
  {
    std::printf("{\"codec\": \"Draco mesh of frame 0 (connectivity + 14-bit positions)\", \"bytes\": %zu}\n",
      buffer.size());
  }
}

/// meshoptimizer's vertex codec on positions quantized to q bits over the
/// bounding box (16-bit lanes, 8-byte vertices), frame after frame, then zstd.
void MeshOptimizer(const Context& c)
{
  const Eigen::RowVectorXd lo = c.Original.colwise().minCoeff();
  const Eigen::RowVectorXd hi = c.Original.colwise().maxCoeff();
  Eigen::Vector3d minimum, maximum;
  for (int k = 0; k < 3; ++k)
  {
    minimum[k] = std::numeric_limits<double>::infinity();
    maximum[k] = -minimum[k];
    for (std::int64_t f = 0; f < c.Nf; ++f)
    {
      minimum[k] = std::min(minimum[k], lo[3 * f + k]);
      maximum[k] = std::max(maximum[k], hi[3 * f + k]);
    }
  }
  for (int q : { 5, 6, 7, 8, 10, 12, 14, 16 })
  {
    const double levels = std::ldexp(1.0, q) - 1.0;
    std::vector<unsigned char> stream;
    Matrix decoded(c.Nv, 3 * c.Nf);
    std::vector<std::uint16_t> vertices(static_cast<std::size_t>(4 * c.Nv));
    for (std::int64_t f = 0; f < c.Nf; ++f)
    {
      for (std::int64_t i = 0; i < c.Nv; ++i)
      {
        for (int k = 0; k < 3; ++k)
        {
          const double range = maximum[k] - minimum[k];
          const double level = range > 0 ? std::round((c.Original(i, 3 * f + k) - minimum[k]) / range * levels) : 0;
          vertices[4 * i + k] = static_cast<std::uint16_t>(level);
          decoded(i, 3 * f + k) = minimum[k] + (range > 0 ? level / levels * range : 0.0);
        }
        vertices[4 * i + 3] = 0;
      }
      std::vector<unsigned char> buffer(meshopt_encodeVertexBufferBound(c.Nv, 8));
      buffer.resize(meshopt_encodeVertexBuffer(buffer.data(), buffer.size(), vertices.data(), c.Nv, 8));
      stream.insert(stream.end(), buffer.begin(), buffer.end());
    }
    std::vector<unsigned char> packed(ZSTD_compressBound(stream.size()));
    const std::size_t size = ZSTD_compress(packed.data(), packed.size(), stream.data(), stream.size(), 19);
    Emit(c, "meshoptimizer+zstd", "q=" + std::to_string(q), size, decoded);
  }
}

/// What any user can write: every coordinate quantized with one step over
/// the sequence's bounding box (2^q levels across its largest side), each
/// frame's levels minus the previous frame's, int32, zstd level 19.
void QuantizeDeltaZstd(const Context& c)
{
  const Eigen::RowVectorXd lo = c.Original.colwise().minCoeff();
  const Eigen::RowVectorXd hi = c.Original.colwise().maxCoeff();
  double minimum[3], side = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    minimum[k] = lo(Eigen::seqN(k, c.Nf, 3)).minCoeff();
    side = std::max(side, hi(Eigen::seqN(k, c.Nf, 3)).maxCoeff() - minimum[k]);
  }
  for (int q : { 6, 7, 8, 9, 10, 11, 12, 13, 14, 16 })
  {
    const double step = side > 0 ? side / std::ldexp(1.0, q) : 1.0;
    std::vector<std::int32_t> deltas(static_cast<std::size_t>(3 * c.Nv * c.Nf));
    std::vector<std::int32_t> previous(static_cast<std::size_t>(3 * c.Nv), 0);
    Matrix decoded(c.Nv, 3 * c.Nf);
    for (std::int64_t f = 0; f < c.Nf; ++f)
    {
      for (std::int64_t i = 0; i < c.Nv; ++i)
      {
        for (int k = 0; k < 3; ++k)
        {
          const auto level = static_cast<std::int32_t>(std::lround((c.Original(i, 3 * f + k) - minimum[k]) / step));
          deltas[static_cast<std::size_t>(3 * (f * c.Nv + i) + k)] = level - previous[3 * i + k];
          previous[3 * i + k] = level;
          decoded(i, 3 * f + k) = minimum[k] + level * step;
        }
      }
    }
    std::vector<unsigned char> packed(ZSTD_compressBound(4 * deltas.size()));
    const std::size_t size = ZSTD_compress(packed.data(), packed.size(), deltas.data(), 4 * deltas.size(), 19);
    Emit(c, "quant+delta+zstd", "q=" + std::to_string(q), size, decoded);
  }
}

/// Lossless float32, frame after frame, zstd level 19 (plain and byte-shuffled).
void LosslessZstd(const Context& c)
{
  std::vector<float> values;
  for (std::int64_t f = 0; f < c.Nf; ++f)
  {
    for (std::int64_t i = 0; i < c.Nv; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        values.push_back(static_cast<float>(c.Original(i, 3 * f + k)));
      }
    }
  }
  const std::size_t raw = values.size() * 4;
  std::vector<unsigned char> shuffled(raw);
  const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
  for (std::size_t v = 0; v < values.size(); ++v)
  {
    for (int b = 0; b < 4; ++b)
    {
      shuffled[b * values.size() + v] = bytes[4 * v + b];
    }
  }
  std::vector<unsigned char> packed(ZSTD_compressBound(raw));
  const std::size_t plain = ZSTD_compress(packed.data(), packed.size(), bytes, raw, 19);
  const std::size_t shuffle = ZSTD_compress(packed.data(), packed.size(), shuffled.data(), raw, 19);
  const Matrix decoded = c.Original.cast<float>().cast<double>();
  Emit(c, "float32+zstd", "level 19", plain, decoded);
  Emit(c, "float32+shuffle+zstd", "level 19", shuffle, decoded);
}
}

int main(int argc, char* argv[])
{
  const bool measure = argc == 7 && std::string(argv[3]) == "--decoded";
  if (argc < 3 || (argc > 3 && std::string(argv[3]) == "--decoded" && !measure))
  {
    std::cerr << "usage: rd_bench TRAJECTORIES.f64 TRIANGLES.i64 [CPCA_SEEDS] [CODECS]\n"
                 "       rd_bench TRAJECTORIES.f64 TRIANGLES.i64 --decoded DECODED.f64 CODEC,SETTING BYTES\n";
    return 1;
  }
  Context c;
  c.Original = bench::ReadTrajectories(argv[1]);
  c.Nv = c.Original.rows();
  c.Nf = c.Original.cols() / 3;
  const std::vector<std::int64_t> triangles = bench::ReadTriangles(argv[2]);
  c.Cells.Lists.resize(4);
  c.Cells.Lists[2].Connectivity = triangles;
  for (std::size_t t = 0; t < triangles.size() / 3; ++t)
  {
    c.Cells.Lists[2].Offsets.push_back(3 * static_cast<std::int64_t>(t + 1));
  }
  c.Graph = animgc::BuildMeshGraph(c.Cells, c.Nv);
  if (measure)
  {
    // A peer decoded elsewhere (bench/rd_peers.py): the same distortion figures.
    const Matrix decoded = bench::ReadTrajectories(argv[4]);
    const std::string label = argv[5];
    const std::size_t comma = label.find(',');
    if (decoded.rows() != c.Nv || decoded.cols() != c.Original.cols() || comma == std::string::npos)
    {
      std::cerr << "rd_bench: the decoded trajectories or the label CODEC,SETTING do not match\n";
      return 1;
    }
    Emit(c, label.substr(0, comma), label.substr(comma + 1), std::stoull(argv[6]), decoded);
    return 0;
  }
  const int seeds = argc > 3 ? std::stoi(argv[3]) : 5;
  const std::string codecs = argc > 4 ? argv[4] : "all";
  // CODECS: "all" or a comma-separated list of pca, scpca, noprediction, parallelogram, svd, cpca, peers.
  auto wanted = [&](const std::string& name)
  { return codecs == "all" || ("," + codecs + ",").find("," + name + ",") != std::string::npos; };
  if (wanted("pca"))
  {
    AnimGC(c, animgc::Method::PCA, animgc::BitAllocation::Uniform, "PCA", 0);
  }
  if (wanted("scpca"))
  {
    AnimGC(c, animgc::Method::SCPCA, animgc::BitAllocation::NonUniform, "S-CPCA non-uniform", 0);
    AnimGC(c, animgc::Method::SCPCA, animgc::BitAllocation::Uniform, "S-CPCA uniform", 0);
  }
  if (wanted("noprediction"))
  {
    AnimGC(c, animgc::Method::SCPCA, animgc::BitAllocation::NonUniform, "S-CPCA without prediction", 0,
      animgc::CoefficientPrediction::None);
    AnimGC(c, animgc::Method::CPCA, animgc::BitAllocation::NonUniform, "CPCA without prediction", 1,
      animgc::CoefficientPrediction::None);
  }
  if (wanted("parallelogram"))
  {
    AnimGC(c, animgc::Method::SCPCA, animgc::BitAllocation::NonUniform, "S-CPCA parallelogram prediction", 0,
      animgc::CoefficientPrediction::Parallelogram);
  }
  if (wanted("svd"))
  {
    AnimGC(c, animgc::Method::SVD, animgc::BitAllocation::NonUniform, "SVD", 0);
  }
  if (wanted("cpca"))
  {
    for (int seed = 1; seed <= seeds; ++seed)
    {
      AnimGC(c, animgc::Method::CPCA, animgc::BitAllocation::NonUniform, "CPCA", static_cast<std::uint64_t>(seed));
    }
  }
  if (wanted("peers"))
  {
    Zfp(c);
    Draco(c);
    MeshOptimizer(c);
    QuantizeDeltaZstd(c);
    LosslessZstd(c);
  }
  return 0;
}
