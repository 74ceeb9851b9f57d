// A sequence split into pieces and encoded by processes (threads here, MPI
// ranks in ParaView) gives the file a serial encoding of the whole gives,
// up to the rounding of sums taken in another order.
#include "TestSupport.h"

#include "animgc/file/FileReader.h"
#include "animgc/Figures.h"
#include "animgc/metrics/Distortion.h"
#include "animgc/encoder/DistributedEncoder.h"
#include "animgc/Errors.h"
#include "animgc/analysis/Segmentation.h"
#include "animgc/coding/MeshConnectivity.h"

#include <gtest/gtest.h>

#include <condition_variable>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <thread>

using namespace animgc;

namespace
{
/// Processes as threads: AllGather is a barrier at which each thread leaves
/// its bytes and takes everyone's.
class ThreadExchange
{
public:
  explicit ThreadExchange(int size)
    : Slots(static_cast<std::size_t>(size))
  {
  }
  std::vector<Bytes> AllGather(int rank, const Bytes& mine)
  {
    std::unique_lock<std::mutex> lock(Mutex);
    Slots[static_cast<std::size_t>(rank)] = mine;
    const std::uint64_t generation = Generation;
    if (++Arrived == Slots.size())
    {
      Last = std::make_shared<std::vector<Bytes>>(Slots);
      Arrived = 0;
      ++Generation;
      Changed.notify_all();
    }
    else
    {
      Changed.wait(lock, [&] { return Generation != generation; });
    }
    return *Last;
  }

private:
  std::mutex Mutex;
  std::condition_variable Changed;
  std::vector<Bytes> Slots;
  std::size_t Arrived = 0;
  std::uint64_t Generation = 0;
  std::shared_ptr<std::vector<Bytes>> Last;
};

class ThreadCommunicator final : public Communicator
{
public:
  ThreadCommunicator(ThreadExchange& exchange, int rank, int size)
    : Exchange(exchange)
    , MyRank(rank)
    , MySize(size)
  {
  }
  int Rank() const override { return MyRank; }
  int Size() const override { return MySize; }
  std::vector<Bytes> AllGather(const Bytes& mine) override { return Exchange.AllGather(MyRank, mine); }

private:
  ThreadExchange& Exchange;
  int MyRank, MySize;
};

/// Runs body(rank, communicator) on size threads; the exceptions they throw, by rank.
std::vector<std::string> RunProcesses(int size, const std::function<void(int, Communicator&)>& body)
{
  ThreadExchange exchange(size);
  std::vector<std::string> errors(static_cast<std::size_t>(size));
  std::vector<std::thread> threads;
  for (int r = 0; r < size; ++r)
  {
    threads.emplace_back(
      [&, r]
      {
        ThreadCommunicator comm(exchange, r, size);
        try
        {
          body(r, comm);
        }
        catch (const std::exception& e)
        {
          errors[static_cast<std::size_t>(r)] = e.what();
        }
      });
  }
  for (std::thread& t : threads)
  {
    t.join();
  }
  return errors;
}

Bytes FloatBytes(const std::vector<float>& values)
{
  Bytes b(values.size() * sizeof(float));
  std::memcpy(b.data(), values.data(), b.size());
  return b;
}

constexpr int GridX = 13, GridY = 11, Frames = 9;

/// The waving grid with a per-frame point array, a constant cell array and
/// a field array; with a cut column, its squares left out (two objects).
/// still: every frame's points are the first frame's (a solver's fixed mesh).
Sequence WholeSequence(int cutColumn = -1, bool still = false)
{
  Eigen::MatrixXd b = test::WavingSheet(GridX, GridY, Frames);
  for (int f = 1; still && f < Frames; ++f)
  {
    b.middleCols(3 * f, 3) = b.leftCols(3);
  }
  Topology cells = test::GridTriangles(GridX, GridY);
  if (cutColumn >= 0)
  {
    CellList kept;
    const CellList& all = cells.Lists[2];
    for (std::int64_t c = 0; c < all.NumberOfCells(); ++c)
    {
      if ((c / 2) % (GridX - 1) != cutColumn)
      {
        kept.Connectivity.insert(kept.Connectivity.end(), all.Connectivity.begin() + all.Offsets[c],
          all.Connectivity.begin() + all.Offsets[c + 1]);
        kept.Offsets.push_back(static_cast<std::int64_t>(kept.Connectivity.size()));
      }
    }
    cells.Lists[2] = kept;
  }
  const std::int64_t n = b.rows();
  SequenceBuilder builder(Frames);
  for (int f = 0; f < Frames; ++f)
  {
    std::vector<double> xyz(static_cast<std::size_t>(3 * n));
    std::vector<float> heat(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        xyz[static_cast<std::size_t>(3 * i + k)] = b(i, 3 * f + k);
      }
      heat[static_cast<std::size_t>(i)] = static_cast<float>(i * 0.5 + f);
    }
    std::vector<float> material(static_cast<std::size_t>(cells.NumberOfCells()));
    for (std::size_t c = 0; c < material.size(); ++c)
    {
      material[c] = static_cast<float>(c % 7);
    }
    std::vector<std::pair<ArrayInfo, ArrayValues>> arrays;
    arrays.push_back({ { "heat", Association::Point, ScalarType::Float, 1, {}, 0 }, { n, FloatBytes(heat), {} } });
    arrays.push_back({ { "material", Association::Cell, ScalarType::Float, 1, {}, ArrayInfo::NoRole },
      { static_cast<std::int64_t>(material.size()), FloatBytes(material), {} } });
    arrays.push_back({ { "label", Association::Field, ScalarType::String, 1, {}, ArrayInfo::NoRole },
      { 1, {}, { "sheet" } } });
    Topology t = cells;
    builder.AddFrame(0.25 * f, xyz.data(), n, ScalarType::Double, std::move(t), std::move(arrays));
  }
  return builder.Finish();
}

/// Piece r of pieces: a contiguous range of the cells, plus the next range's
/// first cells as ghost cells; its points numbered locally in descending
/// global order (any order must do).
SequencePiece PieceOf(const Sequence& whole, int r, int pieces)
{
  const CellList& polys = whole.Cells.Lists[2];
  const std::int64_t cells = polys.NumberOfCells();
  const std::int64_t begin = cells * r / pieces, end = cells * (r + 1) / pieces;
  const std::int64_t ghostEnd = std::min(cells, end + GridX);
  std::vector<std::int64_t> globalPoints;
  for (std::int64_t c = begin; c < ghostEnd; ++c)
  {
    for (std::int64_t k = polys.Offsets[c]; k < polys.Offsets[c + 1]; ++k)
    {
      globalPoints.push_back(polys.Connectivity[k]);
    }
  }
  std::sort(globalPoints.begin(), globalPoints.end(), std::greater<>());
  globalPoints.erase(std::unique(globalPoints.begin(), globalPoints.end()), globalPoints.end());
  std::vector<std::int64_t> localOf(static_cast<std::size_t>(whole.NumberOfPoints), -1);
  for (std::size_t i = 0; i < globalPoints.size(); ++i)
  {
    localOf[static_cast<std::size_t>(globalPoints[i])] = static_cast<std::int64_t>(i);
  }
  SequencePiece piece;
  piece.GlobalPoints = globalPoints;
  Topology t;
  t.Kind = DatasetKind::PolyData;
  t.Lists.resize(4);
  for (std::int64_t c = begin; c < ghostEnd; ++c)
  {
    for (std::int64_t k = polys.Offsets[c]; k < polys.Offsets[c + 1]; ++k)
    {
      t.Lists[2].Connectivity.push_back(localOf[static_cast<std::size_t>(polys.Connectivity[k])]);
    }
    t.Lists[2].Offsets.push_back(static_cast<std::int64_t>(t.Lists[2].Connectivity.size()));
    piece.GlobalCells.push_back(c);
    piece.GhostCells.push_back(c >= end ? 1 : 0);
  }
  const std::int64_t n = static_cast<std::int64_t>(globalPoints.size());
  SequenceBuilder builder(whole.NumberOfFrames(), true);
  for (std::int64_t f = 0; f < whole.NumberOfFrames(); ++f)
  {
    std::vector<double> xyz(static_cast<std::size_t>(3 * n));
    for (std::int64_t i = 0; i < n; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        xyz[static_cast<std::size_t>(3 * i + k)] = whole.Trajectories(globalPoints[static_cast<std::size_t>(i)], 3 * f + k);
      }
    }
    std::vector<std::pair<ArrayInfo, ArrayValues>> arrays;
    for (const ArrayTrack& track : whole.Arrays)
    {
      const ArrayValues& v = track.Constant ? track.Frames.front() : track.Frames[static_cast<std::size_t>(f)];
      ArrayValues mine;
      if (track.Info.Where == Association::Field)
      {
        mine = v;
      }
      else
      {
        const bool points = track.Info.Where == Association::Point;
        const std::int64_t tuples = points ? n : ghostEnd - begin;
        mine.Tuples = tuples;
        for (std::int64_t i = 0; i < tuples; ++i)
        {
          const std::int64_t from = points ? globalPoints[static_cast<std::size_t>(i)] : begin + i;
          mine.Values.insert(mine.Values.end(), v.Values.begin() + 4 * from, v.Values.begin() + 4 * from + 4);
        }
      }
      arrays.push_back({ track.Info, mine });
    }
    Topology frameCells = t;
    builder.AddFrame(whole.Times[static_cast<std::size_t>(f)], xyz.data(), n, ScalarType::Double,
      std::move(frameCells), std::move(arrays));
  }
  piece.Local = builder.Finish();
  return piece;
}

struct Outcome
{
  Bytes File;
  std::vector<std::string> Errors;
  std::vector<DistributedEncoding> PerRank;
};

Outcome EncodeInPieces(const Sequence& whole, int pieces, const EncoderOptions& options, const Rate& rate,
  bool reorder, const std::function<void(int, SequencePiece&)>& spoil = {})
{
  Outcome out;
  out.PerRank.resize(static_cast<std::size_t>(pieces));
  out.Errors = RunProcesses(pieces,
    [&](int r, Communicator& comm)
    {
      SequencePiece piece = PieceOf(whole, r, pieces);
      if (spoil)
      {
        spoil(r, piece);
      }
      out.PerRank[static_cast<std::size_t>(r)] = EncodeDistributed(piece, options, rate, reorder, comm);
    });
  out.File = out.PerRank.front().File.File;
  return out;
}

double Diagonal(const std::array<double, 6>& b)
{
  return std::sqrt(std::pow(b[1] - b[0], 2) + std::pow(b[3] - b[2], 2) + std::pow(b[5] - b[4], 2));
}
}

TEST(Distributed, PiecesGiveTheSerialFileUpToRounding)
{
  for (Method method : { Method::PCA, Method::SCPCA, Method::CPCA, Method::SVD, Method::OPCA })
  for (bool reorder : { true, false })
  {
    for (int pieces : { 1, 2, 3 })
    {
      for (int components : { 0, 4 })
      {
        SCOPED_TRACE(std::string(MethodName(method)) + ", " + std::to_string(pieces) + " pieces, components " +
          std::to_string(components) + (reorder ? ", coder order" : ", input order"));
        // OPCA: a grid cut in two objects, numbered by their first point in the file.
        const Sequence whole = WholeSequence(method == Method::OPCA ? GridX / 2 : -1);
        Sequence serialInput = whole;
        if (reorder)
        {
          ASSERT_TRUE(ReorderToCoderOrder(serialInput));
        }
        EncoderOptions options;
        options.Codec = method;
        options.Clustered.Clusters = 3;
        options.Rate.EnergyThreshold = 99.5;
        options.Rate.Components = components;
        options.Rate.QuantizationBits = 11;
        options.Svd.SpatialLayers = 3;
        options.Svd.QualityLayers = components > 0 ? 2 : 0;
        if (components > 0)
        {
          // S-CPCA's sampled subtractive clustering: the same sample on every process.
          options.Clustered.Subtractive.ExactPotentialLimit = 64;
          options.Clustered.Subtractive.PotentialSources = 40;
        }
        const Rate rate{ 99.5, components, 11 };
        const EncodedFile serial = EncodeSequence(serialInput, options);
        if (method == Method::OPCA)
        {
          ASSERT_EQ(serial.ComponentsPerCluster.size(), 2u);
        }
        const Outcome parallel = EncodeInPieces(whole, pieces, options, rate, reorder);
        for (const std::string& e : parallel.Errors)
        {
          ASSERT_EQ(e, "");
        }
        for (const DistributedEncoding& d : parallel.PerRank)
        {
          EXPECT_EQ(d.FileBytes, serial.File.size());
          EXPECT_EQ(d.File.Components, serial.Components);
          EXPECT_EQ(d.File.ComponentsPerCluster, serial.ComponentsPerCluster);
          EXPECT_EQ(d.NumberOfPoints, whole.NumberOfPoints);
        }
        EXPECT_EQ(parallel.File.size(), serial.File.size());

        const CompressedSequence a = CompressedSequence::FromBytes(serial.File);
        const CompressedSequence b = CompressedSequence::FromBytes(parallel.File);
        EXPECT_EQ(b.Header.Times, a.Header.Times);
        EXPECT_EQ(b.Header.Bounds, a.Header.Bounds);
        EXPECT_TRUE(b.Cells() == a.Cells());
        ASSERT_EQ(b.Arrays.size(), a.Arrays.size());
        for (std::size_t k = 0; k < a.Arrays.size(); ++k)
        {
          EXPECT_TRUE(b.Arrays[k].Info.SameLayout(a.Arrays[k].Info));
          EXPECT_EQ(b.Arrays[k].Constant, a.Arrays[k].Constant);
          EXPECT_TRUE(b.Arrays[k].Frames == a.Arrays[k].Frames) << a.Arrays[k].Info.Name;
          EXPECT_EQ(b.ArrayBound(k), a.ArrayBound(k)) << a.Arrays[k].Info.Name;
          for (std::int64_t f = 0; f < a.NumberOfFrames(); ++f)
          {
            EXPECT_TRUE(b.ArrayAt(k, f) == a.ArrayAt(k, f)) << a.Arrays[k].Info.Name << " frame " << f;
          }
        }
        // Clustered and SVD payloads store quantization ranges as float32: a
        // range one float step apart moves every value by about 1e-8 here.
        const double tolerance = (method == Method::PCA ? 1e-9 : 1e-7) * Diagonal(a.Header.Bounds);
        EXPECT_LE((b.Trajectories() - a.Trajectories()).cwiseAbs().maxCoeff(), tolerance);
        // Each point is stored by exactly one piece, at the row the serial file has it.
        std::vector<int> stored(static_cast<std::size_t>(whole.NumberOfPoints), 0);
        for (const DistributedEncoding& d : parallel.PerRank)
        {
          for (std::size_t i = 0; i < d.FileRows.size(); ++i)
          {
            ASSERT_GE(d.FileRows[i], 0);
            if (d.Stored[i])
            {
              ++stored[static_cast<std::size_t>(d.FileRows[i])];
            }
          }
        }
        EXPECT_EQ(std::count(stored.begin(), stored.end(), 1), whole.NumberOfPoints);
      }
    }
  }
}

TEST(Distributed, StaticPointsAreStoredOnceAsInASerialRun)
{
  // A fixed mesh in 1, 2 or 3 pieces: the serial file's bytes (the points
  // once, exactly, in PREF; no geometry), also with a KG target.
  const Sequence whole = WholeSequence(-1, true);
  for (Method method : { Method::PCA, Method::SCPCA, Method::SVD })
  {
    for (int pieces : { 1, 2, 3 })
    {
      SCOPED_TRACE(std::string(MethodName(method)) + ", " + std::to_string(pieces) + " pieces");
      EncoderOptions options;
      options.Codec = method;
      options.Clustered.Clusters = 3;
      options.Svd.SpatialLayers = 3;
      const EncodedFile serial = EncodeSequence(whole, options);
      const Outcome parallel = EncodeInPieces(whole, pieces, options, options.Rate, false);
      for (const std::string& e : parallel.Errors)
      {
        ASSERT_EQ(e, "");
      }
      EXPECT_EQ(parallel.File, serial.File);
      const CompressedSequence decoded = CompressedSequence::FromBytes(parallel.File);
      ASSERT_TRUE(decoded.Reference && decoded.Reference->Static());
      EXPECT_TRUE((decoded.Trajectories().array() == whole.Trajectories.ToDouble().array()).all());
      RateTarget target;
      target.KGError = 0.1;
      std::vector<DistributedEncoding> targeted(static_cast<std::size_t>(pieces));
      const std::vector<std::string> errors = RunProcesses(pieces, [&](int r, Communicator& comm) {
        targeted[static_cast<std::size_t>(r)] =
          EncodeDistributedToTarget(PieceOf(whole, r, pieces), options, target, false, comm);
      });
      ASSERT_EQ(errors.front(), "");
      EXPECT_TRUE(CompressedSequence::FromBytes(targeted.front().File.File).Reference != nullptr);
    }
  }
}

TEST(Distributed, AnUnusablePieceFailsEveryProcessWithItsReason)
{
  const Sequence whole = WholeSequence();
  EncoderOptions options;
  const Rate rate{ 99.9, 0, 12 };
  // A point that no piece holds: the last point's id is raised past the others.
  const Outcome missing = EncodeInPieces(whole, 2, options, rate, true,
    [](int r, SequencePiece& piece)
    {
      if (r == 1)
      {
        piece.GlobalPoints.front() += 5;
      }
    });
  for (const std::string& e : missing.Errors)
  {
    EXPECT_NE(e.find("is in no piece"), std::string::npos) << e;
  }
  // A cell on two pieces that neither marks as a ghost.
  const Outcome twice = EncodeInPieces(whole, 2, options, rate, true,
    [](int, SequencePiece& piece) { std::fill(piece.GhostCells.begin(), piece.GhostCells.end(), 0); });
  for (const std::string& e : twice.Errors)
  {
    EXPECT_NE(e.find("is in two pieces"), std::string::npos) << e;
  }
  // A method the parallel encoder does not run, refused on every process.
  EncoderOptions objects;
  objects.Codec = Method::MOPCA;
  const Outcome refused = EncodeInPieces(whole, 2, objects, rate, true);
  for (const std::string& e : refused.Errors)
  {
    EXPECT_NE(e.find("OPCA or SVD, not M-OPCA"), std::string::npos) << e;
  }
  objects.Codec = Method::OPCA;
  objects.MinimumObjectPoints = 10;
  const Outcome merged = EncodeInPieces(whole, 2, objects, rate, true);
  for (const std::string& e : merged.Errors)
  {
    EXPECT_NE(e.find("MinimumObjectPoints must be 0"), std::string::npos) << e;
  }
}

TEST(Distributed, ARateTargetChoosesTheSerialRate)
{
  // The search is the serial one, its trials measured over the pieces: the
  // same trials, the same choice and the same file size as a serial run.
  const Sequence whole = WholeSequence();
  Sequence serialInput = whole;
  ASSERT_TRUE(ReorderToCoderOrder(serialInput));
  RateTarget byError, bySize;
  byError.KGError = 0.5;
  bySize.BitsPerVertexFrame = 20.0;
  for (Method method : { Method::PCA, Method::SCPCA, Method::SVD })
  {
    for (const RateTarget* target : { &byError, &bySize })
    {
      SCOPED_TRACE(std::string(MethodName(method)) + (target == &byError ? ", KG target" : ", bpvf target"));
      EncoderOptions options;
      options.Codec = method;
      options.Clustered.Clusters = 3;
      options.Svd.SpatialLayers = 3;
      const RateOutcome serial = EncodeToTarget(serialInput, options, *target);
      ASSERT_GT(serial.Evaluations, 10);
      ASSERT_TRUE(serial.Met) << serial.Note;
      std::vector<DistributedEncoding> perRank(2);
      const std::vector<std::string> errors = RunProcesses(2,
        [&](int r, Communicator& comm)
        {
          const SequencePiece piece = PieceOf(whole, r, 2);
          perRank[static_cast<std::size_t>(r)] = EncodeDistributedToTarget(piece, options, *target, true, comm);
        });
      for (const std::string& e : errors)
      {
        ASSERT_EQ(e, "");
      }
      for (const DistributedEncoding& d : perRank)
      {
        EXPECT_EQ(d.Rate.QuantizationBits, serial.QuantizationBits);
        EXPECT_DOUBLE_EQ(d.Rate.EnergyThreshold, serial.EnergyThreshold);
        EXPECT_EQ(d.Rate.Evaluations, serial.Evaluations);
        EXPECT_EQ(d.Rate.Met, serial.Met);
        EXPECT_EQ(d.FileBytes, serial.File.File.size());
      }
      // The chosen file meets the target as the serial one does.
      const CompressedSequence decoded = CompressedSequence::FromBytes(perRank.front().File.File);
      const double kg = SummarizeErrors(serialInput.Trajectories.ToDouble(), decoded.Trajectories()).KGError;
      EXPECT_NEAR(kg, serial.Errors.KGError, 1e-6 * serial.Errors.KGError);
      if (target == &byError)
      {
        EXPECT_LE(kg, target->KGError);
      }
      else
      {
        EXPECT_LE(BitsPerVertexFrame(perRank.front().FileBytes, whole.NumberOfPoints, whole.NumberOfFrames()),
          target->BitsPerVertexFrame);
      }
    }
  }
  // A bound on single vertices: each process corrects its own points, and
  // the file is the serial one, with as many corrections, within the bound.
  RateTarget bound;
  bound.MaxVertexError = 0.002;
  for (Method method : { Method::PCA, Method::SVD })
  {
    SCOPED_TRACE(std::string(MethodName(method)) + ", MaxVertexError");
    EncoderOptions options;
    options.Codec = method;
    options.Rate.EnergyThreshold = 99.0;
    options.Rate.QuantizationBits = 8;
    options.Svd.SpatialLayers = 3;
    const RateOutcome serial = EncodeToTarget(serialInput, options, bound);
    ASSERT_GT(serial.File.CorrectedVertices, 5);
    ASSERT_TRUE(serial.Met) << serial.Note;
    std::vector<DistributedEncoding> perRank(3);
    const std::vector<std::string> errors = RunProcesses(3,
      [&](int r, Communicator& comm)
      { perRank[static_cast<std::size_t>(r)] = EncodeDistributedToTarget(PieceOf(whole, r, 3), options, bound, true, comm); });
    for (const std::string& e : errors)
    {
      ASSERT_EQ(e, "");
    }
    for (const DistributedEncoding& d : perRank)
    {
      EXPECT_EQ(d.File.CorrectedVertices, serial.File.CorrectedVertices);
      EXPECT_EQ(d.FileBytes, serial.File.File.size());
      EXPECT_TRUE(d.Rate.Met) << d.Rate.Note;
    }
    const CompressedSequence decoded = CompressedSequence::FromBytes(perRank.front().File.File);
    EXPECT_EQ(decoded.Corrections.Count(), serial.File.CorrectedVertices);
    EXPECT_LE(SummarizeErrors(serialInput.Trajectories.ToDouble(), decoded.Trajectories()).MaxError, bound.MaxVertexError);
  }
}

TEST(Distributed, AProcessWithoutPointsOrArraysTakesPart)
{
  // SVD: rank 0, which has no rows, codes the whole U and hands rows back.
  for (Method method : { Method::PCA, Method::SVD })
  {
    SCOPED_TRACE(MethodName(method));
    const Sequence whole = WholeSequence();
    Sequence serialInput = whole;
    ASSERT_TRUE(ReorderToCoderOrder(serialInput));
    EncoderOptions options;
    options.Codec = method;
    options.Svd.QualityLayers = 1;
    const Rate rate{ options.Rate.EnergyThreshold, 0, options.Rate.QuantizationBits };
    const EncodedFile serial = EncodeSequence(serialInput, options);
    std::vector<Bytes> files(3);
    const std::vector<std::string> errors = RunProcesses(3,
      [&](int r, Communicator& comm)
      {
        SequencePiece piece;
        if (r == 0)
        {
          // The empty process is rank 0 here: the one that assembles the file.
          SequenceBuilder builder(whole.NumberOfFrames(), true);
          for (double t : whole.Times)
          {
            Topology none;
            none.Lists.resize(4);
            builder.AddFrame(t, nullptr, 0, ScalarType::Float, std::move(none), {});
          }
          piece.Local = builder.Finish();
        }
        else
        {
          piece = PieceOf(whole, r - 1, 2);
        }
        files[static_cast<std::size_t>(r)] = EncodeDistributed(piece, options, rate, true, comm).File.File;
      });
    for (const std::string& e : errors)
    {
      ASSERT_EQ(e, "");
    }
    EXPECT_TRUE(files[1].empty() && files[2].empty());
    ASSERT_EQ(files[0].size(), serial.File.size());
    const CompressedSequence a = CompressedSequence::FromBytes(serial.File);
    const CompressedSequence b = CompressedSequence::FromBytes(files[0]);
    EXPECT_TRUE(b.Cells() == a.Cells());
    const double tolerance = (method == Method::PCA ? 1e-9 : 1e-7) * Diagonal(a.Header.Bounds);
    EXPECT_LE((b.Trajectories() - a.Trajectories()).cwiseAbs().maxCoeff(), tolerance);
  }
}

namespace
{
/// Piece r of pieces of the grid's triangles with layers rings of ghost
/// cells around its own; its points in ascending global order, each owned
/// by the first piece whose own cells use it.
struct GhostedPiece
{
  std::vector<std::int64_t> Points;
  Topology Cells;
  std::vector<std::uint8_t> Owned;
};

GhostedPiece GhostedPieceOf(const Topology& whole, std::int64_t points, int r, int pieces, int layers)
{
  const CellList& polys = whole.Lists[2];
  const std::int64_t cells = polys.NumberOfCells();
  auto pieceOf = [&](std::int64_t c) { return static_cast<int>(c * pieces / cells); };
  std::vector<int> owner(static_cast<std::size_t>(points), pieces);
  for (std::int64_t c = 0; c < cells; ++c)
  {
    for (std::int64_t k = polys.Offsets[c]; k < polys.Offsets[c + 1]; ++k)
    {
      int& o = owner[static_cast<std::size_t>(polys.Connectivity[k])];
      o = std::min(o, pieceOf(c));
    }
  }
  std::vector<bool> taken(static_cast<std::size_t>(cells), false), reached(static_cast<std::size_t>(points), false);
  for (std::int64_t c = 0; c < cells; ++c)
  {
    taken[static_cast<std::size_t>(c)] = pieceOf(c) == r;
  }
  for (int layer = 0; layer < layers; ++layer)
  {
    for (std::int64_t c = 0; c < cells; ++c)
    {
      if (taken[static_cast<std::size_t>(c)])
      {
        for (std::int64_t k = polys.Offsets[c]; k < polys.Offsets[c + 1]; ++k)
        {
          reached[static_cast<std::size_t>(polys.Connectivity[k])] = true;
        }
      }
    }
    for (std::int64_t c = 0; c < cells; ++c)
    {
      for (std::int64_t k = polys.Offsets[c]; k < polys.Offsets[c + 1]; ++k)
      {
        if (reached[static_cast<std::size_t>(polys.Connectivity[k])])
        {
          taken[static_cast<std::size_t>(c)] = true;
        }
      }
    }
  }
  GhostedPiece piece;
  std::vector<std::int64_t> local(static_cast<std::size_t>(points), -1);
  for (std::int64_t c = 0; c < cells; ++c)
  {
    if (taken[static_cast<std::size_t>(c)])
    {
      for (std::int64_t k = polys.Offsets[c]; k < polys.Offsets[c + 1]; ++k)
      {
        local[static_cast<std::size_t>(polys.Connectivity[k])] = 0;
      }
    }
  }
  for (std::int64_t p = 0; p < points; ++p)
  {
    if (local[static_cast<std::size_t>(p)] == 0)
    {
      local[static_cast<std::size_t>(p)] = static_cast<std::int64_t>(piece.Points.size());
      piece.Points.push_back(p);
      piece.Owned.push_back(owner[static_cast<std::size_t>(p)] == r ? 1 : 0);
    }
  }
  piece.Cells.Kind = DatasetKind::PolyData;
  piece.Cells.Lists.resize(4);
  CellList& mine = piece.Cells.Lists[2];
  for (std::int64_t c = 0; c < cells; ++c)
  {
    if (taken[static_cast<std::size_t>(c)])
    {
      for (std::int64_t k = polys.Offsets[c]; k < polys.Offsets[c + 1]; ++k)
      {
        mine.Connectivity.push_back(local[static_cast<std::size_t>(polys.Connectivity[k])]);
      }
      mine.Offsets.push_back(static_cast<std::int64_t>(mine.Connectivity.size()));
    }
  }
  return piece;
}

Eigen::MatrixXd Rows(const Eigen::MatrixXd& m, const std::vector<std::int64_t>& rows)
{
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (std::size_t i = 0; i < rows.size(); ++i)
  {
    out.row(static_cast<Eigen::Index>(i)) = m.row(rows[i]);
  }
  return out;
}
}

TEST(Distributed, DistortionOfPiecesWithGhostCellsIsTheWholeMeshs)
{
  const int nx = 10, ny = 30, nf = 7;
  const Eigen::MatrixXd original = test::WavingSheet(nx, ny, nf);
  Eigen::MatrixXd reconstructed = original;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.004);
  for (Eigen::Index k = 0; k < reconstructed.size(); ++k)
  {
    reconstructed.data()[k] += noise(rng);
  }
  const Topology cells = test::GridTriangles(nx, ny);
  const std::int64_t points = nx * ny;
  for (int d : { 1, 3 })
  {
    SCOPED_TRACE("topological distance " + std::to_string(d));
    DistortionOptions options;
    options.TopologicalDistance = d;
    const DistortionReport whole =
      ComputeDistortion(original, reconstructed, BuildMeshGraph(cells, points), options);
    const int pieces = 3;
    std::vector<DistortionReport> reports(pieces);
    std::vector<GhostedPiece> parts(pieces);
    const std::vector<std::string> errors = RunProcesses(pieces,
      [&](int r, Communicator& comm)
      {
        GhostedPiece& part = parts[static_cast<std::size_t>(r)];
        part = GhostedPieceOf(cells, points, r, pieces, std::max(2, d));
        DistortionPiece piece{ &comm, part.Points, part.Owned };
        reports[static_cast<std::size_t>(r)] = ComputeDistortion(Rows(original, part.Points),
          Rows(reconstructed, part.Points), BuildMeshGraph(part.Cells, static_cast<std::int64_t>(part.Points.size())),
          options, {}, &piece);
      });
    for (const std::string& e : errors)
    {
      ASSERT_EQ(e, "");
    }
    for (int r = 0; r < pieces; ++r)
    {
      const DistortionReport& p = reports[static_cast<std::size_t>(r)];
      const GhostedPiece& part = parts[static_cast<std::size_t>(r)];
      EXPECT_LT(part.Points.size(), static_cast<std::size_t>(points)) << "a piece, not the whole mesh";
      const std::pair<const char*, std::pair<double, double>> globals[] = { { "KG", { p.KGError, whole.KGError } },
        { "KG temporal mean", { p.KGErrorTemporalMean, whole.KGErrorTemporalMean } }, { "ARMS", { p.ARMS, whole.ARMS } },
        { "MaxError", { p.MaxError, whole.MaxError } }, { "MSE", { p.MSE, whole.MSE } }, { "SNR", { p.SNR, whole.SNR } },
        { "STED", { p.STED, whole.STED } }, { "STEDSpatial", { p.STEDSpatial, whole.STEDSpatial } },
        { "STEDTemporal", { p.STEDTemporal, whole.STEDTemporal } }, { "AISTED", { p.AISTED, whole.AISTED } },
        { "MEESpatial", { p.MEESpatial, whole.MEESpatial } }, { "MEETemporal", { p.MEETemporal, whole.MEETemporal } },
        { "AISTED weight", { p.AistedWeight, whole.AistedWeight } }, { "DMPD", { p.DMPD, whole.DMPD } },
        { "SWSPD", { p.SWSPD, whole.SWSPD } }, { "SPPD", { p.SPPD, whole.SPPD } }, { "APD", { p.APD, whole.APD } } };
      for (const auto& [name, values] : globals)
      {
        EXPECT_NEAR(values.first, values.second, 1e-9 * std::max(1.0, std::abs(values.second))) << name;
      }
      EXPECT_LE((p.FrameRMS - whole.FrameRMS).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LE((p.FrameSTEDSpatial - whole.FrameSTEDSpatial).cwiseAbs().maxCoeff(), 1e-12);
      // Owned vertices have their whole neighbourhood: their fields are the whole mesh's.
      for (std::size_t i = 0; i < part.Points.size(); ++i)
      {
        if (!part.Owned[i])
        {
          continue;
        }
        const Eigen::Index w = part.Points[i], l = static_cast<Eigen::Index>(i);
        for (const auto& [mine, all] : { std::make_pair(&p.STEDSpatialField, &whole.STEDSpatialField),
               std::make_pair(&p.STEDTemporalField, &whole.STEDTemporalField),
               std::make_pair(&p.AISTEDSpatialField, &whole.AISTEDSpatialField),
               std::make_pair(&p.DMPDRoughnessField, &whole.DMPDRoughnessField),
               std::make_pair(&p.VertexError, &whole.VertexError) })
        {
          ASSERT_LE((mine->row(l) - all->row(w)).cwiseAbs().maxCoeff(), 1e-9) << "vertex " << w;
        }
      }
    }
  }
}

TEST(Distributed, SharedPointsAreOwnedByTheLowestRankThatOwnsThem)
{
  // Points 0..10; process r holds 3r .. 3r+4 and owns them all, the first
  // two and last two shared with its neighbours.
  std::vector<std::vector<std::uint8_t>> owned(3);
  std::vector<std::vector<std::int64_t>> ids(3);
  const std::vector<std::string> errors = RunProcesses(3,
    [&](int r, Communicator& comm)
    {
      std::vector<std::int64_t>& mine = ids[static_cast<std::size_t>(r)];
      std::vector<std::uint8_t> shared;
      for (std::int64_t g = 3 * r; g < 3 * r + 5; ++g)
      {
        mine.push_back(g);
        shared.push_back(g - 3 * r < 2 || g - 3 * r > 2 ? 1 : 0);
      }
      owned[static_cast<std::size_t>(r)] = OwnOnce(mine, std::vector<std::uint8_t>(mine.size(), 1), shared, comm);
    });
  for (const std::string& e : errors)
  {
    ASSERT_EQ(e, "");
  }
  std::vector<int> owners(11, 0), owner(11, -1);
  for (int r = 0; r < 3; ++r)
  {
    for (std::size_t i = 0; i < ids[static_cast<std::size_t>(r)].size(); ++i)
    {
      if (owned[static_cast<std::size_t>(r)][i])
      {
        ++owners[static_cast<std::size_t>(ids[static_cast<std::size_t>(r)][i])];
        owner[static_cast<std::size_t>(ids[static_cast<std::size_t>(r)][i])] = r;
      }
    }
  }
  for (int g = 0; g < 11; ++g)
  {
    EXPECT_EQ(owners[static_cast<std::size_t>(g)], 1) << "point " << g;
  }
  // Points 3 and 4 are on processes 0 and 1: process 0 keeps them.
  EXPECT_EQ(owner[3], 0);
  EXPECT_EQ(owner[4], 0);
  EXPECT_EQ(owner[5], 1);
  EXPECT_EQ(owner[10], 2);
}

TEST(Distributed, PiecesSegmentIntoTheWholeMeshsObjects)
{
  // Three grids side by side (three objects), the middle one still; the
  // pieces cut through the grids, so objects span pieces.
  const int nx = 6, ny = 5, grids = 3, frames = 4;
  Topology whole;
  whole.Kind = DatasetKind::PolyData;
  whole.Lists.resize(4);
  const Topology one = test::GridTriangles(nx, ny);
  for (int g = 0; g < grids; ++g)
  {
    const CellList& from = one.Lists[2];
    CellList& to = whole.Lists[2];
    for (std::int64_t c = 0; c < from.NumberOfCells(); ++c)
    {
      for (std::int64_t k = from.Offsets[c]; k < from.Offsets[c + 1]; ++k)
      {
        to.Connectivity.push_back(from.Connectivity[k] + g * nx * ny);
      }
      to.Offsets.push_back(static_cast<std::int64_t>(to.Connectivity.size()));
    }
  }
  const std::int64_t points = grids * nx * ny;
  std::vector<std::vector<double>> xyz(frames, std::vector<double>(static_cast<std::size_t>(3 * points)));
  for (int f = 0; f < frames; ++f)
  {
    for (std::int64_t p = 0; p < points; ++p)
    {
      const int g = static_cast<int>(p / (nx * ny));
      xyz[f][3 * p] = static_cast<double>(p % nx) + 10.0 * g;
      xyz[f][3 * p + 1] = static_cast<double>((p / nx) % ny);
      xyz[f][3 * p + 2] = g == 1 ? 0.0 : 0.1 * f * std::sin(static_cast<double>(p));
    }
  }
  SegmentationOptions options;
  options.StaticTolerance = 1e-9;
  Segmenter serial(options);
  for (int f = 0; f < frames; ++f)
  {
    serial.AddFrame(points, xyz[f].data(), whole);
  }
  const SegmentationResult expected = serial.Finish();
  ASSERT_EQ(expected.Blocks.size(), 1u);
  const SegmentedBlock& all = expected.Blocks.front();
  ASSERT_EQ(all.NumberOfObjects(), grids);

  const int pieces = 4;
  std::vector<SegmentationResult> results(pieces);
  std::vector<GhostedPiece> parts(pieces);
  const std::vector<std::string> errors = RunProcesses(pieces,
    [&](int r, Communicator& comm)
    {
      GhostedPiece& part = parts[static_cast<std::size_t>(r)];
      part = GhostedPieceOf(whole, points, r, pieces, 0);
      PieceSegmenter segmenter(options.StaticTolerance);
      for (int f = 0; f < frames; ++f)
      {
        std::vector<double> mine;
        for (std::int64_t g : part.Points)
        {
          mine.insert(mine.end(), &xyz[f][3 * g], &xyz[f][3 * g] + 3);
        }
        segmenter.AddFrame(static_cast<std::int64_t>(part.Points.size()), mine.data(), part.Cells);
      }
      results[static_cast<std::size_t>(r)] = segmenter.Finish(part.Points, {}, comm);
    });
  for (const std::string& e : errors)
  {
    ASSERT_EQ(e, "");
  }
  for (int r = 0; r < pieces; ++r)
  {
    const SegmentedBlock& mine = results[static_cast<std::size_t>(r)].Blocks.front();
    const GhostedPiece& part = parts[static_cast<std::size_t>(r)];
    EXPECT_EQ(mine.NumberOfPoints, all.NumberOfPoints);
    EXPECT_EQ(mine.NumberOfCells, all.NumberOfCells);
    EXPECT_EQ(mine.NumberOfObjects(), all.NumberOfObjects());
    EXPECT_EQ(mine.Static, all.Static);
    for (std::size_t i = 0; i < part.Points.size(); ++i)
    {
      ASSERT_EQ(mine.PointObject[i], all.PointObject[static_cast<std::size_t>(part.Points[i])]) << "point " << part.Points[i];
    }
  }
  // A piece cuts some grid: the merge through shared points is exercised.
  std::set<std::int32_t> inFirst(results[0].Blocks.front().PointObject.begin(), results[0].Blocks.front().PointObject.end());
  std::set<std::int32_t> inSecond(results[1].Blocks.front().PointObject.begin(), results[1].Blocks.front().PointObject.end());
  std::vector<std::int32_t> both;
  std::set_intersection(inFirst.begin(), inFirst.end(), inSecond.begin(), inSecond.end(), std::back_inserter(both));
  EXPECT_FALSE(both.empty());
}
