#include "animgc/encoder/DistributedEncoder.h"

#include "animgc/Errors.h"
#include "animgc/Figures.h"
#include "animgc/analysis/Pca.h"
#include "animgc/analysis/Segmentation.h"
#include "animgc/file/FileReader.h"
#include "animgc/file/SideChunks.h"
#include "animgc/methods/MeshTraversal.h"
#include "animgc/metrics/KGError.h"
#include "animgc/parallel/Threads.h"

#include <algorithm>
#include <limits>
#include <optional>

namespace animgc
{

namespace
{
/// Rank 0's file size and geometry bytes, on every process.
void ShareFigures(DistributedEncoding& result, Communicator& comm)
{
  Bytes figures;
  if (comm.Rank() == 0)
  {
    ByteWriter w;
    w.U64(result.File.File.size());
    w.U64(result.File.GeometryBytes);
    w.U64(result.File.CorrectionBytes);
    w.I64(result.File.CorrectedVertices);
    figures = std::move(w.Data);
  }
  comm.Broadcast(figures);
  ByteReader r(figures.data(), figures.size(), "the file's figures");
  result.FileBytes = r.U64();
  result.File.GeometryBytes = r.U64();
  result.File.CorrectionBytes = r.U64();
  result.File.CorrectedVertices = r.I64();
}
}

namespace
{
/// Threads per process: the setting, or by default the cores shared out
/// among the processes (a run of one process per core takes one each).
int ThreadsPerProcess(const EncoderOptions& options, const Communicator& comm)
{
  return options.Threads > 0 ? options.Threads : std::max(1, ResolveThreads(0) / std::max(1, comm.Size()));
}
}

/// What the rate does not change: the file's side data, each piece's rows,
/// the reduced sums and the method's analysis.
struct DistributedEncoder::Analysis
{
  Analysis(const SequencePiece& piece, const EncoderOptions& options, Communicator& comm)
    : Piece(piece)
    , Options(options)
    , Comm(comm)
  {
  }
  const SequencePiece& Piece;
  EncoderOptions Options;
  Communicator& Comm;
  Sequence Side;                   // rank 0 only: the file's side data
  std::vector<SideChunk> SideChunks;   // rank 0 only: its TOPO, points and array chunks
  std::optional<PointReference> StaticReference; // rank 0 only: the points of a static mesh
  DistributedEncoding Layout;      // the figures every encoding shares: rows, sizes
  std::vector<Eigen::Index> Owned; // local points this piece stores
  std::array<double, 6> Bounds{};
  Eigen::VectorXd Mean;                // the file's mean trajectory
  BlockPrediction Prediction;          // PRED
  std::optional<PredictionMesh> Mesh;  // rank 0 only, with a coefficient prediction
  std::unique_ptr<BlockAnalysis> Geometry; // the method's analysis; reads the members above; none for static points

  /// The file of a block geometry (its payloads on rank 0), written on rank
  /// 0; its figures on every process.
  DistributedEncoding Write(const BlockGeometry& geometry, const Rate& rate, const VertexCorrections* corrections) const;
  /// The file at rate with the given prediction (PRED), on every process.
  DistributedEncoding Encode(const Rate& rate, const VertexCorrections* corrections, const BlockPrediction& prediction) const;
  /// The bounds and the mean trajectory over every piece's stored points.
  void ReduceBoundsAndMean();
  /// Collective: when every piece's points stay where they are in every
  /// frame (within StaticWithin), rank 0 keeps the first frame of all points
  /// for a static PREF, as a serial run does (StaticPoints), and no geometry
  /// is coded.
  bool StoreStaticPoints();
  /// Rank 0's TOPO, points (the static reference) and array chunks.
  void CodeSideChunks();
};

DistributedEncoding DistributedEncoder::Analysis::Write(
  const BlockGeometry& geometry, const Rate& rate, const VertexCorrections* corrections) const
{
  DistributedEncoding result = Layout;
  OnRoot(Comm, [&] { result.File = WriteBlockFile(Side, SideChunks, Bounds, rate, geometry, corrections); });
  ShareFigures(result, Comm);
  result.File.Components = geometry.Components;
  result.File.ComponentsPerCluster = geometry.ComponentsPerCluster;
  result.File.RetainedEnergyPercent = geometry.RetainedEnergyPercent;
  return result;
}

void DistributedEncoder::Analysis::ReduceBoundsAndMean()
{
  const Sequence& local = Piece.Local;
  const Eigen::Index cols = 3 * static_cast<Eigen::Index>(Layout.NumberOfFrames);
  double lower[3], upper[3];
  std::fill_n(lower, 3, std::numeric_limits<double>::infinity());
  std::fill_n(upper, 3, -std::numeric_limits<double>::infinity());
  Mean = Eigen::VectorXd::Zero(cols);
  for (Eigen::Index i : Owned)
  {
    for (Eigen::Index c = 0; c < cols; ++c)
    {
      const double v = local.Trajectories(i, c);
      lower[c % 3] = std::min(lower[c % 3], v);
      upper[c % 3] = std::max(upper[c % 3], v);
    }
    local.Trajectories.Visit([&](const auto& b) { Mean += b.row(i).transpose().template cast<double>(); });
  }
  Comm.Minimum(lower, 3);
  Comm.Maximum(upper, 3);
  Comm.Sum(Mean.data(), static_cast<std::size_t>(cols));
  Mean /= static_cast<double>(Layout.NumberOfPoints);
  for (int k = 0; k < 3; ++k)
  {
    Bounds[2 * k] = lower[k];
    Bounds[2 * k + 1] = upper[k];
  }
}

namespace
{
/// Why the piece cannot be encoded with the options ("" when it can).
std::string PieceProblem(const SequencePiece& piece, const EncoderOptions& options)
{
  const Sequence& local = piece.Local;
  const std::string refused = MethodOf(options.Codec).RefusesPieces(options);
  if (!refused.empty())
  {
    return refused;
  }
  if (static_cast<std::int64_t>(piece.GlobalPoints.size()) != local.NumberOfPoints)
  {
    return "the piece has " + std::to_string(local.NumberOfPoints) + " points but " +
      std::to_string(piece.GlobalPoints.size()) + " global point ids";
  }
  if ((!piece.GhostCells.empty() && static_cast<std::int64_t>(piece.GhostCells.size()) != local.Cells.NumberOfCells()) ||
    (!piece.GlobalCells.empty() && static_cast<std::int64_t>(piece.GlobalCells.size()) != local.Cells.NumberOfCells()))
  {
    return "the piece's ghost or global cell ids do not match its cells";
  }
  if (!local.Cells.Faces.empty())
  {
    return "a parallel run cannot store polyhedra";
  }
  if (local.NumberOfFrames() < 1)
  {
    return "the piece has no frames";
  }
  return "";
}
}

bool DistributedEncoder::Analysis::StoreStaticPoints()
{
  Analysis& a = *this;
  Communicator& comm = Comm;
  const Sequence& local = a.Piece.Local;
  const bool coded = !a.Options.OmitGeometry && StoresStaticPoints(a.Options.Codec) &&
    a.Layout.NumberOfPoints > 0 && a.Layout.NumberOfFrames >= 2;
  double moving = !coded || (local.NumberOfPoints > 0 && !StaticPoints(local, a.Options.StaticWithin)) ? 1.0 : 0.0;
  comm.Maximum(&moving, 1);
  if (moving > 0.0)
  {
    return false;
  }
  Eigen::MatrixXd first(static_cast<Eigen::Index>(a.Owned.size()), 3);
  RowShare share{ &comm, {}, a.Layout.NumberOfPoints };
  for (std::size_t k = 0; k < a.Owned.size(); ++k)
  {
    for (int c = 0; c < 3; ++c)
    {
      first(static_cast<Eigen::Index>(k), c) = local.Trajectories(a.Owned[k], c);
    }
    share.Rows.push_back(a.Layout.FileRows[static_cast<std::size_t>(a.Owned[k])]);
  }
  const Eigen::MatrixXd whole = RowsOnRoot(first, share);
  OnRoot(comm, [&] {
    PointReference& reference = a.StaticReference.emplace();
    reference.Points.resize(static_cast<std::size_t>(3 * whole.rows()));
    for (Eigen::Index i = 0; i < whole.rows(); ++i)
    {
      for (int c = 0; c < 3; ++c)
      {
        reference.Points[static_cast<std::size_t>(3 * i + c)] = whole(i, c);
      }
    }
  });
  return true;
}

void DistributedEncoder::Analysis::CodeSideChunks()
{
  OnRoot(Comm, [&] {
    std::optional<SideChunk> points;
    if (StaticReference)
    {
      points = SideChunk{ chunk::PointReference, SerializePointReference(*StaticReference, Side.PointType) };
    }
    const BlockMesh mesh(Side.Cells, Side.NumberOfPoints,
      ExactPoints{ StaticReference ? &StaticReference->Points : nullptr, Side.PointType });
    SideChunks = SideChunksOf(Side, ArrayBoundsOf(Side, Options), std::move(points), mesh);
  });
}

DistributedEncoder::DistributedEncoder(const SequencePiece& piece, const EncoderOptions& options, bool reorder,
  Communicator& comm, const ProgressCallback& progress)
  : State(std::make_unique<Analysis>(piece, options, comm))
{
  const ScopedThreads threads(ThreadsPerProcess(options, comm));
  Analysis& a = *State;
  const Sequence& local = piece.Local;
  {
    std::string error = PieceProblem(piece, options);
    AgreeOnErrors(comm, error);
  }

  // Rank 0 assembles the side data; each piece learns its points' file rows.
  AssembledPieces assembled = AssemblePieces(piece, reorder, comm);
  a.Side = std::move(assembled.Side);
  DistributedEncoding& layout = a.Layout;
  layout.FileRows = std::move(assembled.FileRows);
  layout.Stored = std::move(assembled.Stored);
  layout.NumberOfPoints = assembled.NumberOfPoints;
  layout.NumberOfFrames = local.NumberOfFrames();
  for (std::size_t i = 0; i < layout.Stored.size(); ++i)
  {
    if (layout.Stored[i])
    {
      a.Owned.push_back(static_cast<Eigen::Index>(i));
    }
  }
  a.ReduceBoundsAndMean();
  const bool storedStatic = a.StoreStaticPoints();
  a.CodeSideChunks();
  ReportProgress(progress, 0.2);
  if (storedStatic)
  {
    ReportProgress(progress, 1.0);
    return;
  }
  // The whole cells are rank 0's: it decides, and every process learns it.
  double joined = 0.0;
  OnRoot(comm, [&] { joined = AnyCellJoinsPoints(a.Side.Cells) ? 1.0 : 0.0; });
  comm.Maximum(&joined, 1);
  a.Prediction = PredictionFor(options.Codec, joined > 0.0, layout.NumberOfPoints, options);
  if (a.Prediction.NeedsMesh())
  {
    OnRoot(comm, [&] { a.Mesh.emplace(a.Side.Cells, layout.NumberOfPoints); });
  }
  const PieceInput input{ local, a.Side, comm, a.Options, a.Owned, layout.FileRows, layout.NumberOfPoints,
    layout.NumberOfFrames, a.Mean, [&progress](double p) { ReportProgress(progress, 0.2 + 0.8 * p); } };
  a.Geometry = MethodOf(options.Codec).AnalysePieces(input);
}

DistributedEncoder::~DistributedEncoder() = default;

const DistributedEncoding& DistributedEncoder::Layout() const
{
  return State->Layout;
}

std::vector<std::int64_t> DistributedEncoder::ComponentsAt(const Rate& rate) const
{
  return State->Geometry ? State->Geometry->ComponentsAt(rate) : std::vector<std::int64_t>{};
}

DistributedEncoding DistributedEncoder::Analysis::Encode(
  const Rate& rate, const VertexCorrections* corrections, const BlockPrediction& prediction) const
{
  const ScopedThreads threads(ThreadsPerProcess(Options, Comm));
  if (!Geometry)
  {
    BlockGeometry none; // static points: the PREF among the side chunks
    none.Codec = Options.Codec;
    return Write(none, rate, corrections);
  }
  BlockAnalysis::Coded coded = Geometry->Encode(rate, prediction.With(Mesh), nullptr);
  return Write(WithPrediction(std::move(coded.Geometry), prediction), rate, corrections);
}

DistributedEncoding DistributedEncoder::Encode(const Rate& rate, const VertexCorrections* corrections) const
{
  return State->Encode(rate, corrections, State->Prediction);
}

bool DistributedEncoder::PredictsByLeastSquares() const
{
  return State->Geometry && State->Prediction.Coefficients == CoefficientPrediction::LeastSquares;
}

DistributedEncoding DistributedEncoder::EncodeWithPrediction(
  const Rate& rate, CoefficientPrediction coefficients, const VertexCorrections* corrections) const
{
  return State->Encode(rate, corrections, State->Prediction.Replaced(coefficients));
}

DistributedEncoding EncodeDistributed(const SequencePiece& piece, const EncoderOptions& options,
  const Rate& rate, bool reorder, Communicator& comm, const ProgressCallback& progress)
{
  const DistributedEncoder encoder(piece, options, reorder, comm, [&](double p) { ReportProgress(progress, 0.7 * p); });
  DistributedEncoding result = encoder.Encode(rate);
  result.Rate.EnergyThreshold = rate.EnergyThreshold;
  result.Rate.QuantizationBits = rate.QuantizationBits;
  ReportProgress(progress, 1.0);
  return result;
}

namespace
{
/// An encoding's file on every process, decoded, and this piece's points' trajectories in it.
struct PieceReconstruction
{
  CompressedSequence File;
  Eigen::MatrixXd Trajectories;
};

PieceReconstruction ReconstructPiece(const DistributedEncoding& encoded, Communicator& comm)
{
  Bytes file = encoded.File.File;
  comm.Broadcast(file);
  PieceReconstruction r{ CompressedSequence::FromBytes(file), {} };
  r.Trajectories = DecodedPiece(r.File, encoded.FileRows).Trajectories();
  return r;
}

/// The rows of m of the points this piece stores.
template <typename Matrix>
Eigen::MatrixXd StoredRows(const Matrix& m, const std::vector<std::uint8_t>& stored)
{
  std::vector<Eigen::Index> kept;
  for (std::size_t i = 0; i < stored.size(); ++i)
  {
    if (stored[i])
    {
      kept.push_back(static_cast<Eigen::Index>(i));
    }
  }
  Eigen::MatrixXd rows(static_cast<Eigen::Index>(kept.size()), m.cols());
  GatherRowsInto(m, kept.data(), rows);
  return rows;
}
}

DistributedEncoding EncodeDistributedToTarget(const SequencePiece& piece, const EncoderOptions& options,
  const RateTarget& target, bool reorder, Communicator& comm, const ProgressCallback& progress)
{
  CheckTarget(target);
  const bool searched = target.BitsPerVertexFrame > 0.0 || target.KGError > 0.0;
  // The analysis is most of a run at a given rate, a small part of a search.
  const double analysis = searched ? 0.3 : 0.7;
  EncoderOptions analysed = options;
  analysed.StaticWithin = searched ? 0.0 : target.MaxVertexError; // as EncodeToTarget
  const DistributedEncoder encoder(piece, analysed, reorder, comm, [&](double p) { ReportProgress(progress, analysis * p); });
  const DistributedEncoding& layout = encoder.Layout();
  RateChoice choice;
  if (searched)
  {
    const RateTrialFunction trial = [&](double energy, int bits)
    {
      const DistributedEncoding encoded = encoder.Encode({ energy, 0, bits });
      const PieceReconstruction decoded = ReconstructPiece(encoded, comm);
      RateTrial t;
      t.FileBytes = encoded.FileBytes;
      t.BitsPerVertexFrame = BitsPerVertexFrame(t.FileBytes, layout.NumberOfPoints, layout.NumberOfFrames);
      // Rank 0's figure on every process, so that every search takes the same path.
      const ErrorSummary errors = SummarizeErrors(piece.Local.Trajectories, decoded.Trajectories, layout.Stored, comm);
      Eigen::MatrixXd kg = Eigen::MatrixXd::Constant(1, 1, errors.KGError);
      BroadcastMatrix(comm, kg);
      t.KGError = kg(0, 0);
      return t;
    };
    choice = SearchRate(
      target, options.Rate.QuantizationBits, trial, [&](double p) { ReportProgress(progress, 0.3 + 0.6 * p); },
      [&encoder](double energy) { return encoder.ComponentsAt({ energy, 0, MinimumQuantizationBits }); });
  }
  else
  {
    choice.EnergyThreshold = options.Rate.EnergyThreshold;
    choice.QuantizationBits = options.Rate.QuantizationBits;
  }
  const Rate rate{ choice.EnergyThreshold, searched ? 0 : options.Rate.Components, choice.QuantizationBits };
  DistributedEncoding result = encoder.Encode(rate);
  const CoefficientPrediction prediction = KeepSmallerPrediction(encoder, options, rate, result);
  if (target.MaxVertexError > 0.0)
  {
    // Each process finds its stored points' corrections; rank 0 codes them all.
    const PieceReconstruction decoded = ReconstructPiece(result, comm);
    RowShare stored{ &comm, {}, layout.NumberOfPoints };
    for (std::size_t i = 0; i < layout.Stored.size(); ++i)
    {
      if (layout.Stored[i])
      {
        stored.Rows.push_back(layout.FileRows[i]);
      }
    }
    const VertexCorrections corrections = ComputeCorrections(
      piece.Local.Trajectories.Visit([&](const auto& b) { return StoredRows(b, layout.Stored); }),
      StoredRows(decoded.Trajectories, layout.Stored), target.MaxVertexError,
      decoded.File.Header.PointType == ScalarType::Float, &stored);
    result = encoder.EncodeWithPrediction(rate, prediction, &corrections);
    const ErrorSummary errors = SummarizeErrors(
      piece.Local.Trajectories, ReconstructPiece(result, comm).Trajectories, layout.Stored, comm);
    if (errors.MaxError > target.MaxVertexError)
    {
      choice.Met = false;
      choice.Note = "max vertex error " + std::to_string(errors.MaxError) + " above the bound";
    }
  }
  result.Rate = choice;
  ReportProgress(progress, 1.0);
  return result;
}

FileFigures FiguresOf(const DistributedEncoding& encoded)
{
  FileFigures f =
    SizeFigures(encoded.FileBytes, encoded.File.GeometryBytes, encoded.NumberOfPoints * encoded.NumberOfFrames);
  f.NumberOfComponents = static_cast<int>(encoded.File.Components);
  f.SelectedEnergyThreshold = encoded.Rate.EnergyThreshold;
  f.SelectedQuantizationBits = encoded.Rate.QuantizationBits;
  f.CorrectedVertices = encoded.File.CorrectedVertices;
  f.TargetMet = encoded.Rate.Met;
  f.Note = encoded.Rate.Note;
  return f;
}

} // namespace animgc
