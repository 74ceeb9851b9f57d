// The dataset tree of a composite or structured input (TREE): written with
// each block, read back equal, checked against the block's counts, a new
// block where it changes, and a change of data type refused.
#include "TestSupport.h"

#include "animgc/DataTree.h"
#include "animgc/encoder/RateControl.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/file/FileReader.h"

#include <gtest/gtest.h>

using namespace animgc;

namespace
{
constexpr int Nx = 6, Ny = 5;

TreeNode Leaf(TreeKind kind, std::int64_t points, std::int64_t cells, const char* name = nullptr)
{
  TreeNode leaf;
  leaf.Kind = kind;
  leaf.Points = points;
  leaf.Cells = cells;
  leaf.Named = name != nullptr;
  leaf.Name = name ? name : "";
  return leaf;
}

/// A partitioned collection of two element blocks (the sheet's rows split
/// in two), an empty set, an assembly and an absent array: IOSS's layout.
std::shared_ptr<const TreeNode> ExodusLike(std::int64_t firstPoints, std::int64_t firstCells)
{
  TreeNode root;
  root.Kind = TreeKind::PartitionedCollection;
  root.Assembly = "<?xml version=\"1.0\"?><IOSS type=\"vtkDataAssembly\" version=\"1.0\" id=\"0\"/>";
  for (auto [name, points, cells] : { std::make_tuple("block_1", firstPoints, firstCells),
         std::make_tuple("block_2", Nx * Ny - firstPoints, 2 * (Nx - 1) * (Ny - 1) - firstCells) })
  {
    TreeNode block;
    block.Kind = TreeKind::Partitioned;
    block.Named = true;
    block.Name = name;
    block.Children.push_back(Leaf(TreeKind::UnstructuredGrid, points, cells));
    root.Children.push_back(block);
  }
  root.Children[1].Children[0].Absent.push_back({ Association::Point, "Stress" });
  root.Children[1].Children[0].FieldArrays.push_back("ElementBlockIds");
  TreeNode set;
  set.Kind = TreeKind::Partitioned;
  set.Named = true;
  set.Name = "nodeset \xc3\xa9";
  root.Children.push_back(set);
  return std::make_shared<const TreeNode>(root);
}

std::vector<Sequence> Frames(int frames, const std::vector<std::shared_ptr<const TreeNode>>& trees)
{
  const Eigen::MatrixXd b = test::WavingSheet(Nx, Ny, frames);
  BlockSequenceBuilder builder(frames);
  for (int f = 0; f < frames; ++f)
  {
    std::vector<double> xyz(3 * Nx * Ny);
    for (int i = 0; i < Nx * Ny; ++i)
    {
      for (int c = 0; c < 3; ++c)
      {
        xyz[3 * i + c] = b(i, 3 * f + c);
      }
    }
    Topology cells = test::GridTriangles(Nx, Ny);
    cells.Kind = DatasetKind::UnstructuredGrid;
    cells.CellTypes.assign(static_cast<std::size_t>(cells.NumberOfCells()), 5);
    cells.Lists = { cells.Lists[2] };
    builder.AddFrame(0.5 * f, xyz.data(), Nx * Ny, ScalarType::Double, std::move(cells), {}, trees[f]);
  }
  return builder.Finish();
}
} // namespace

TEST(DataTree, TravelsWithEachBlock)
{
  // Frames 0-2 cut the sheet after row 2, frames 3-5 after row 3: two blocks, each with its tree.
  const auto early = ExodusLike(2 * Nx, 2 * 2 * (Nx - 1)), late = ExodusLike(3 * Nx, 3 * 2 * (Nx - 1));
  std::vector<Sequence> blocks = Frames(6, { early, early, early, late, late, late });
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(*blocks[0].Structure, *early);
  EncoderOptions options;
  const Bytes file = EncodeBlocksToTarget(blocks, options, {}).File.File;
  const CompressedFile decoded = CompressedFile::FromBytes(file);
  ASSERT_EQ(decoded.Blocks.size(), 2u);
  ASSERT_TRUE(decoded.Blocks[0].Structure && decoded.Blocks[1].Structure);
  EXPECT_EQ(*decoded.Blocks[0].Structure, *early);
  EXPECT_EQ(*decoded.Blocks[1].Structure, *late);
  EXPECT_TRUE(test::HasChunk(decoded.Blocks[1], "TREE"));
  // A plain mesh writes no tree.
  const Bytes plain = EncodeBlocksToTarget(Frames(3, { nullptr, nullptr, nullptr }), options, {}).File.File;
  EXPECT_FALSE(test::HasChunk(CompressedSequence::FromBytes(plain), "TREE"));
}

TEST(DataTree, SerializesEveryKind)
{
  TreeNode root;
  root.Kind = TreeKind::MultiBlock;
  TreeNode image = Leaf(TreeKind::ImageData, 12, 6, "image");
  image.Extent = { 0, 3, 0, 2, 0, 0 };
  image.Origin = { 0.5, -1.0, 2.0 };
  image.Spacing = { 0.1, 0.2, 0.3 };
  image.Direction = { 0, 1, 0, -1, 0, 0, 0, 0, 1 };
  TreeNode rectilinear = Leaf(TreeKind::RectilinearGrid, 8, 1);
  rectilinear.Extent = { 0, 1, 0, 1, 0, 1 };
  rectilinear.CoordinateType = ScalarType::Float;
  rectilinear.Coordinates = { std::vector<double>{ 0.0, 1.0 }, { 0.0, 0.5 }, { -1.0, 1.0 } };
  TreeNode structured = Leaf(TreeKind::StructuredGrid, 3, 2);
  structured.Extent = { 0, 2, 0, 0, 0, 0 };
  TreeNode pieces;
  pieces.Kind = TreeKind::MultiPiece;
  pieces.Children = { Leaf(TreeKind::PolyData, 4, 2), TreeNode{} };
  root.Children = { image, rectilinear, structured, pieces };
  const TreeNode read = ParseTree(ByteReader(SerializeTree(root).data(), SerializeTree(root).size(), "TREE"));
  EXPECT_EQ(read, root);
  EXPECT_NO_THROW(ValidateTree(read, 12 + 8 + 3 + 4, 6 + 1 + 2 + 2));
  EXPECT_EQ(LeavesOf(read).size(), 4u);
  EXPECT_TRUE(NeedsPointOrder(read));
  // VTK's counts for structured extents: a 4 x 3 x 1 image has 3 x 2 cells.
  EXPECT_EQ(StructuredCells(image.Extent), 6);
  EXPECT_EQ(StructuredPoints({ 0, -1, 0, 0, 0, 0 }), 0);
}

TEST(DataTree, RefusesTreesThatDoNotFitTheBlock)
{
  const auto tree = ExodusLike(2 * Nx, 20);
  EXPECT_NO_THROW(ValidateTree(*tree, Nx * Ny, 2 * (Nx - 1) * (Ny - 1)));
  EXPECT_THROW(ValidateTree(*tree, Nx * Ny + 1, 2 * (Nx - 1) * (Ny - 1)), FormatError);
  TreeNode image = Leaf(TreeKind::ImageData, 12, 5);
  image.Extent = { 0, 3, 0, 2, 0, 0 };
  EXPECT_THROW(ValidateTree(image, 12, 5), FormatError); // 6 cells, not 5
  image.Extent = { -(std::int64_t(1) << 31), std::int64_t(1) << 31, 0, 0, 0, 0 };
  EXPECT_THROW(ValidateTree(image, 12, 5), FormatError);
  TreeNode collection;
  collection.Kind = TreeKind::PartitionedCollection;
  collection.Children.push_back(Leaf(TreeKind::PolyData, 12, 5)); // a collection holds partitioned datasets
  EXPECT_THROW(ValidateTree(collection, 12, 5), FormatError);
  // Truncated payloads and unknown kinds.
  const Bytes bytes = SerializeTree(*tree);
  for (std::size_t cut : { std::size_t(0), std::size_t(1), bytes.size() / 2, bytes.size() - 1 })
  {
    EXPECT_THROW(ParseTree(ByteReader(bytes.data(), cut, "TREE")), FormatError);
  }
  Bytes unknown = bytes;
  unknown[0] = 42;
  EXPECT_THROW(ParseTree(ByteReader(unknown.data(), unknown.size(), "TREE")), FormatError);
}

TEST(DataTree, ATypeChangeIsRefused)
{
  const auto tree = ExodusLike(2 * Nx, 20);
  EXPECT_THROW(Frames(4, { tree, tree, nullptr, nullptr }), InputError);
  TreeNode image = Leaf(TreeKind::ImageData, Nx * Ny, (Nx - 1) * (Ny - 1));
  EXPECT_THROW(Frames(2, { tree, std::make_shared<const TreeNode>(image) }), InputError);
}
