// Writes the fuzzer's seed corpus: small valid .agc files covering every
// method, both dataset kinds, blocks, empty blocks, vertex corrections,
// arrays of several types and the SVD layers and planes.
//
// usage: animgc_fuzz_seeds DIRECTORY
#include "../Core/TestSupport.h"

#include "animgc/DataTree.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/format/Container.h"
#include "animgc/encoder/RateControl.h"
#include "animgc/encoder/SharedCoefficients.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

using namespace animgc;

namespace
{
/// Two separate grids (two objects) waving over the frames, with a point
/// array, a cell array and a field string.
void AddFrames(BlockSequenceBuilder& builder, int frames, int firstFrame, int nx, int ny, bool twoObjects, DatasetKind kind)
{
  for (int f = 0; f < frames; ++f)
  {
    Topology t = test::GridTriangles(nx, ny);
    std::int64_t points = nx * ny;
    if (twoObjects)
    {
      // The same grid again, on the next points.
      const CellList first = t.Lists[2];
      for (std::size_t k = 0; k < first.Connectivity.size(); ++k)
      {
        t.Lists[2].Connectivity.push_back(first.Connectivity[k] + points);
      }
      for (std::size_t c = 1; c < first.Offsets.size(); ++c)
      {
        t.Lists[2].Offsets.push_back(t.Lists[2].Offsets.back() + 3);
      }
      points *= 2;
    }
    if (kind == DatasetKind::UnstructuredGrid)
    {
      Topology u;
      u.Kind = kind;
      u.Lists.push_back(t.Lists[2]);
      u.CellTypes.assign(static_cast<std::size_t>(u.Lists[0].NumberOfCells()), 5);
      t = u;
    }
    std::vector<double> xyz(static_cast<std::size_t>(3 * points));
    for (std::int64_t i = 0; i < points; ++i)
    {
      const double x = static_cast<double>(i % nx), y = static_cast<double>((i / nx) % ny), t0 = 0.3 * (firstFrame + f);
      xyz[3 * i] = x + (i >= nx * ny ? 10.0 : 0.0);
      xyz[3 * i + 1] = y + 0.1 * std::sin(x + t0);
      xyz[3 * i + 2] = 0.2 * std::cos(y + 2 * t0);
    }
    std::vector<std::pair<ArrayInfo, ArrayValues>> arrays;
    ArrayInfo temperature{ "Temperature", Association::Point, ScalarType::Float, 1, {} };
    ArrayValues tv;
    tv.Tuples = points;
    for (std::int64_t i = 0; i < points; ++i)
    {
      const float v = static_cast<float>(i + f);
      tv.Values.insert(tv.Values.end(), reinterpret_cast<const std::uint8_t*>(&v), reinterpret_cast<const std::uint8_t*>(&v) + 4);
    }
    arrays.emplace_back(temperature, tv);
    ArrayInfo label{ "Label", Association::Field, ScalarType::String, 1, {} };
    ArrayValues lv;
    lv.Tuples = 1;
    lv.Strings = { "frame " + std::to_string(f) };
    arrays.emplace_back(label, lv);
    builder.AddFrame(0.1 * (firstFrame + f), xyz.data(), points, ScalarType::Float, std::move(t), std::move(arrays));
  }
}

void Write(const std::string& directory, const std::string& name, const Bytes& file)
{
  std::ofstream out(directory + "/" + name + ".agc", std::ios::binary);
  out.write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
  std::cout << name << ": " << file.size() << " bytes\n";
}
}

int main(int argc, char* argv[])
{
  if (argc != 2)
  {
    std::cerr << "usage: animgc_fuzz_seeds DIRECTORY\n";
    return 1;
  }
  const std::string dir = argv[1];
  try
  {
    for (Method method : { Method::PCA, Method::CPCA, Method::SCPCA, Method::OPCA, Method::SVD })
    {
      for (DatasetKind kind : { DatasetKind::PolyData, DatasetKind::UnstructuredGrid })
      {
        BlockSequenceBuilder builder(9);
        AddFrames(builder, 9, 0, 5, 4, method == Method::OPCA, kind);
        EncoderOptions options;
        options.Codec = method;
        options.Clustered.Clusters = 2;
        options.Rate.QuantizationBits = 8;
        options.Svd = { 3, 2, 1 };
        const std::string name = std::string(MethodName(method)) + (kind == DatasetKind::PolyData ? "-poly" : "-grid");
        Write(dir, name, EncodeBlocksToTarget(builder.Finish(), options, {}).File.File);
      }
    }
    // Every stream of coefficient residuals under counted frequencies
    // (format 1.11; the default counts only streams of 2^14 values and more).
    for (Method method : { Method::PCA, Method::SCPCA })
    {
      BlockSequenceBuilder builder(9);
      AddFrames(builder, 9, 0, 5, 4, false, DatasetKind::PolyData);
      EncoderOptions options;
      options.Codec = method;
      options.Clustered.Clusters = 2;
      options.Rate.QuantizationBits = 8;
      options.CountedResidualsFromLog2 = 1;
      Write(dir, std::string("counted-residuals-") + MethodName(method),
        EncodeBlocksToTarget(builder.Finish(), options, {}).File.File);
    }
    // Blocks: one object, then two, then one again.
    for (Method method : { Method::PCA, Method::MOPCA, Method::GlobalPCA, Method::SVD })
    {
      BlockSequenceBuilder builder(10);
      AddFrames(builder, 3, 0, 4, 4, false, DatasetKind::PolyData);
      AddFrames(builder, 3, 3, 4, 4, true, DatasetKind::PolyData);
      AddFrames(builder, 4, 6, 4, 4, false, DatasetKind::PolyData);
      EncoderOptions options;
      options.Codec = method;
      options.Rate.QuantizationBits = 8;
      options.Svd = { 2, 2, 0 };
      Write(dir, std::string("blocks-") + MethodName(method), EncodeBlocksToTarget(builder.Finish(), options, {}).File.File);
    }
    // Vertex corrections.
    BlockSequenceBuilder builder(6);
    AddFrames(builder, 6, 0, 5, 4, false, DatasetKind::PolyData);
    EncoderOptions options;
    options.Rate.QuantizationBits = 6;
    RateTarget bound;
    bound.MaxVertexError = 1e-3;
    Write(dir, "PCA-corrections", EncodeBlocksToTarget(builder.Finish(), options, bound).File.File);
    // One-frame blocks (a remeshed run): points by prediction (PBND), the array under its bound (BPRD).
    BlockSequenceBuilder remeshed(2);
    AddFrames(remeshed, 1, 0, 6, 5, false, DatasetKind::UnstructuredGrid);
    AddFrames(remeshed, 1, 1, 7, 5, false, DatasetKind::UnstructuredGrid);
    EncoderOptions bounded;
    bounded.ArrayErrors.Relative = 1e-3;
    RateTarget vertexBound;
    vertexBound.MaxVertexError = 1e-2;
    Write(dir, "one-frame-blocks", EncodeBlocksToTarget(remeshed.Finish(), bounded, vertexBound).File.File);
    // Windows of one mesh (TPRV), then a remesh, streamed as a writer does.
    {
      WindowSettings windows;
      windows.FramesPerWindow = 3;
      BlockStreamEncoder stream(bounded, {});
      BlockSequenceBuilder windowed(10, true, windows, [&](Sequence& window) { stream.Add(window); });
      AddFrames(windowed, 7, 0, 5, 4, false, DatasetKind::PolyData);
      AddFrames(windowed, 3, 7, 4, 4, false, DatasetKind::PolyData);
      windowed.Finish();
      Write(dir, "windows", stream.Finish().File.File);
    }
    // S-CPCA windows of one mesh keeping the first window's clusters (CPCA
    // label streams left out, 1.10).
    {
      WindowSettings windows;
      windows.FramesPerWindow = 3;
      EncoderOptions clustered;
      clustered.Codec = Method::SCPCA;
      clustered.Clustered.Clusters = 2;
      clustered.Rate.QuantizationBits = 8;
      BlockStreamEncoder stream(clustered, {});
      BlockSequenceBuilder windowed(9, true, windows, [&](Sequence& window) { stream.Add(window); });
      AddFrames(windowed, 9, 0, 5, 4, false, DatasetKind::PolyData);
      windowed.Finish();
      Write(dir, "windows-cluster-labels", stream.Finish().File.File);
    }
    // Windows of one mesh sharing the first one's coefficients (GPCS), two passes.
    {
      WindowSettings windows;
      windows.FramesPerWindow = 3;
      std::vector<Sequence> cut;
      BlockSequenceBuilder windowed(9, true, windows, [&](Sequence& window) { cut.push_back(window); });
      AddFrames(windowed, 9, 0, 5, 4, false, DatasetKind::PolyData);
      windowed.Finish();
      CoefficientSketch sketch;
      for (const Sequence& w : cut)
      {
        sketch.Add(w);
      }
      EncoderOptions pca;
      pca.Rate.QuantizationBits = 8;
      BlockStreamEncoder stream(pca, {});
      stream.ShareCoefficients(sketch.Directions());
      for (const Sequence& w : cut)
      {
        stream.Add(w);
      }
      Write(dir, "shared-coefficients", stream.Finish().File.File);
      // At a KG target: the key's coefficients at bits of their own (GPCA's flag, 1.9).
      RateTarget target;
      target.KGError = 2.0;
      BlockStreamEncoder toTarget(pca, target);
      toTarget.ShareCoefficients(sketch.Directions());
      for (const Sequence& w : cut)
      {
        toTarget.Add(w);
      }
      Write(dir, "shared-coefficients-kg", toTarget.Finish().File.File);
    }
    // A dataset tree (TREE): a named leaf with an absent array and field data, an empty block.
    BlockSequenceBuilder treeBuilder(5);
    AddFrames(treeBuilder, 5, 0, 5, 4, false, DatasetKind::UnstructuredGrid);
    std::vector<Sequence> blocks = treeBuilder.Finish();
    TreeNode root, leaf;
    root.Kind = TreeKind::MultiBlock;
    leaf.Kind = TreeKind::UnstructuredGrid;
    leaf.Named = true;
    leaf.Name = "block_1";
    leaf.Points = blocks[0].NumberOfPoints;
    leaf.Cells = blocks[0].Cells.NumberOfCells();
    leaf.Absent.push_back({ Association::Point, "Stress" });
    leaf.FieldArrays.push_back("TimeValue");
    root.Children = { leaf, TreeNode{} };
    blocks[0].Structure = std::make_shared<const TreeNode>(root);
    Write(dir, "tree", EncodeBlocksToTarget(blocks, EncoderOptions{}, {}).File.File);
  }
  catch (const std::exception& e)
  {
    std::cerr << "animgc_fuzz_seeds: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
