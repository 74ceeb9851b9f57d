#include "animgc/encoder/DistributedEncoder.h"

#include "animgc/Errors.h"
#include "animgc/Figures.h"
#include "animgc/analysis/Pca.h"
#include "animgc/analysis/Segmentation.h"
#include "animgc/format/FileReader.h"
#include "animgc/format/SideChunks.h"
#include "animgc/methods/PcaCodec.h"
#include "animgc/methods/SpatialLayers.h"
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
/// the reduced sums and the method's model.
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
  std::vector<SideChunk> SideChunks;   // rank 0 only: its TOPO and array chunks
  DistributedEncoding Layout;      // the figures every encoding shares: rows, sizes
  std::vector<Eigen::Index> Owned; // local points this piece stores
  std::array<double, 6> Bounds{};
  Eigen::VectorXd Mean;                // PCA
  PrincipalTrajectories Spectrum;      // PCA
  Eigen::MatrixXd Rows;                // CPCA, S-CPCA, SVD: the stored rows
  RowShare Share;                      // their rows in the file
  ClusterModel Clusters;               // CPCA, S-CPCA
  SvdModel Svd;                        // SVD
  BlockPrediction Prediction;          // PRED
  std::optional<PredictionMesh> Mesh;  // rank 0 only, with a coefficient prediction

  DistributedEncoding EncodePca(const Rate& rate, const VertexCorrections* corrections) const;
  /// The file of a block geometry (its payloads on rank 0), written on rank
  /// 0; its figures on every process.
  DistributedEncoding Write(const BlockGeometry& geometry, const Rate& rate, const VertexCorrections* corrections) const;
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

DistributedEncoder::DistributedEncoder(const SequencePiece& piece, const EncoderOptions& options, bool reorder,
  Communicator& comm, const ProgressCallback& progress)
  : State(std::make_unique<Analysis>(piece, options, comm))
{
  const ScopedThreads threads(ThreadsPerProcess(options, comm));
  Analysis& a = *State;
  const Sequence& local = piece.Local;
  {
    std::string error;
    if (options.Codec == Method::MOPCA || options.Codec == Method::GlobalPCA)
    {
      error = std::string("a parallel run compresses with PCA, CPCA, S-CPCA, OPCA or SVD, not ") +
        MethodName(options.Codec) + " (choose one of them, or compress in a serial run)";
    }
    else if (options.Codec == Method::OPCA && options.MinimumObjectPoints > 0)
    {
      error = "a parallel run keeps every connected component as an object: MinimumObjectPoints must be 0";
    }
    else if (static_cast<std::int64_t>(piece.GlobalPoints.size()) != local.NumberOfPoints)
    {
      error = "the piece has " + std::to_string(local.NumberOfPoints) + " points but " +
        std::to_string(piece.GlobalPoints.size()) + " global point ids";
    }
    else if ((!piece.GhostCells.empty() &&
               static_cast<std::int64_t>(piece.GhostCells.size()) != local.Cells.NumberOfCells()) ||
      (!piece.GlobalCells.empty() && static_cast<std::int64_t>(piece.GlobalCells.size()) != local.Cells.NumberOfCells()))
    {
      error = "the piece's ghost or global cell ids do not match its cells";
    }
    else if (!local.Cells.Faces.empty())
    {
      error = "a parallel run cannot store polyhedra";
    }
    else if (local.NumberOfFrames() < 1)
    {
      error = "the piece has no frames";
    }
    AgreeOnErrors(comm, error);
  }

  // Rank 0 assembles the side data; each piece learns its points' file rows.
  AssembledPieces assembled = AssemblePieces(piece, reorder, comm);
  a.Side = std::move(assembled.Side);
  if (comm.Rank() == 0)
  {
    a.SideChunks = SideChunksOf(a.Side, ArrayBoundsOf(a.Side, options));
  }
  ReportProgress(progress, 0.2);
  DistributedEncoding& layout = a.Layout;
  layout.FileRows = std::move(assembled.FileRows);
  layout.Stored = std::move(assembled.Stored);
  layout.NumberOfPoints = assembled.NumberOfPoints;
  layout.NumberOfFrames = local.NumberOfFrames();
  const Eigen::Index points = static_cast<Eigen::Index>(layout.NumberOfPoints);
  const Eigen::Index cols = 3 * static_cast<Eigen::Index>(layout.NumberOfFrames);
  for (std::size_t i = 0; i < layout.Stored.size(); ++i)
  {
    if (layout.Stored[i])
    {
      a.Owned.push_back(static_cast<Eigen::Index>(i));
    }
  }
  const Eigen::Index ownedRows = static_cast<Eigen::Index>(a.Owned.size());

  // The reduced quantities: bounds, mean trajectory.
  double lower[3], upper[3];
  std::fill_n(lower, 3, std::numeric_limits<double>::infinity());
  std::fill_n(upper, 3, -std::numeric_limits<double>::infinity());
  a.Mean = Eigen::VectorXd::Zero(cols);
  for (Eigen::Index i : a.Owned)
  {
    for (Eigen::Index c = 0; c < cols; ++c)
    {
      const double v = local.Trajectories(i, c);
      lower[c % 3] = std::min(lower[c % 3], v);
      upper[c % 3] = std::max(upper[c % 3], v);
    }
    local.Trajectories.Visit([&](const auto& b) { a.Mean += b.row(i).transpose().template cast<double>(); });
  }
  comm.Minimum(lower, 3);
  comm.Maximum(upper, 3);
  comm.Sum(a.Mean.data(), static_cast<std::size_t>(cols));
  a.Mean /= static_cast<double>(points);
  for (int k = 0; k < 3; ++k)
  {
    a.Bounds[2 * k] = lower[k];
    a.Bounds[2 * k + 1] = upper[k];
  }
  const auto analysed = [&](double p) { ReportProgress(progress, 0.2 + 0.8 * p); };
  // The whole cells are rank 0's: it decides, and every process learns it.
  double joined = 0.0;
  OnRoot(comm, [&] { joined = AnyCellJoinsPoints(a.Side.Cells) ? 1.0 : 0.0; });
  comm.Maximum(&joined, 1);
  a.Prediction = PredictionFor(options.Codec, joined > 0.0, points, options);
  if (a.Prediction.NeedsMesh())
  {
    OnRoot(comm, [&] { a.Mesh.emplace(a.Side.Cells, points); });
  }
  if (options.Codec == Method::PCA)
  {
    // The Gram matrix around the mean, summed block by block without a copy of the rows.
    const auto centredRows = [&](Eigen::Index first, Eigen::MatrixXd& block)
    {
      local.Trajectories.Visit([&](const auto& b) { GatherRowsInto(b, a.Owned.data() + first, block); });
      block.rowwise() -= a.Mean.transpose();
    };
    a.Spectrum = PrincipalTrajectoriesByBlocks(ownedRows, cols, centredRows, std::min(points, cols), &comm);
    analysed(1.0);
    return;
  }
  // The stored rows of all processes, in the file's row numbering.
  a.Share = RowShare{ &comm, {}, points };
  a.Rows.resize(ownedRows, cols);
  local.Trajectories.Visit([&](const auto& b) { GatherRowsInto(b, a.Owned.data(), a.Rows); });
  for (Eigen::Index i : a.Owned)
  {
    a.Share.Rows.push_back(layout.FileRows[static_cast<std::size_t>(i)]);
  }
  if (options.Codec == Method::SVD)
  {
    // The spectrum over all rows; rank 0 decomposes the file's cells into spatial layers.
    a.Svd = AnalyzeSvd(a.Rows, {}, options.Svd, &a.Share);
    OnRoot(comm,
      [&] { a.Svd.Spatial = DecomposeSpatialLayers(a.Side.Cells, points, options.Svd.SpatialLayers); });
    analysed(1.0);
    return;
  }
  std::vector<int> objectLabels;
  if (options.Codec == Method::OPCA)
  {
    // The objects are the connected components of the file's cells, found on rank 0.
    Eigen::MatrixXd objects(0, 1);
    OnRoot(comm,
      [&]
      {
        const std::vector<std::int32_t> components = ConnectedComponents(points, a.Side.Cells);
        objects = Eigen::Map<const Eigen::Matrix<std::int32_t, Eigen::Dynamic, 1>>(
          components.data(), static_cast<Eigen::Index>(components.size()))
                    .cast<double>();
      });
    const Eigen::MatrixXd mine = RowsFromRoot(objects, a.Share);
    for (Eigen::Index i = 0; i < mine.rows(); ++i)
    {
      objectLabels.push_back(static_cast<int>(mine(i, 0)));
    }
  }
  a.Clusters = AnalyzeClusters(a.Rows, ClusteringOf(options, std::move(objectLabels)), analysed, &a.Share);
}

DistributedEncoder::~DistributedEncoder() = default;

const DistributedEncoding& DistributedEncoder::Layout() const
{
  return State->Layout;
}

std::vector<std::int64_t> DistributedEncoder::ComponentsAt(const Rate& rate) const
{
  return animgc::ComponentsAt(State->Options.Codec, State->Spectrum, State->Clusters, rate);
}

DistributedEncoding DistributedEncoder::Encode(const Rate& rate, const VertexCorrections* corrections) const
{
  const Analysis& a = *State;
  const ScopedThreads threads(ThreadsPerProcess(a.Options, a.Comm));
  if (a.Options.Codec == Method::PCA)
  {
    return a.EncodePca(rate, corrections);
  }
  if (a.Options.Codec == Method::SVD)
  {
    const SvdEncoding encoding = EncodeSvdGeometry(a.Rows, a.Svd, rate, a.Options.Allocation, &a.Share);
    return a.Write(GeometryOf(encoding), rate, corrections);
  }
  const ClusteredEncoding encoding = EncodeClusteredGeometry(
    a.Rows, a.Clusters, rate, a.Options.Allocation, &a.Share, a.Prediction.With(a.Mesh));
  return a.Write(GeometryOf(a.Options.Codec, encoding, a.Prediction), rate, corrections);
}

DistributedEncoding DistributedEncoder::Analysis::EncodePca(const Rate& rate, const VertexCorrections* corrections) const
{
  Communicator& comm = Comm;
  const Sequence& local = Piece.Local;
  const Eigen::Index points = static_cast<Eigen::Index>(Layout.NumberOfPoints);
  const Eigen::Index cols = 3 * static_cast<Eigen::Index>(Layout.NumberOfFrames);
  const Eigen::Index ownedRows = static_cast<Eigen::Index>(Owned.size());

  // Rank 0 quantizes the model; every process fits its points to it.
  PcaModel model;
  OnRoot(comm, [&] { model = EncodePcaModel(Mean, Spectrum, rate, Prediction.Temporal); });
  Eigen::MatrixXd quantizedMean = model.Mean;
  Eigen::MatrixXd energy = Eigen::MatrixXd::Constant(1, 1, model.RetainedEnergyPercent);
  BroadcastMatrix(comm, quantizedMean);
  BroadcastMatrix(comm, model.Basis);
  BroadcastMatrix(comm, energy);
  model.Mean = quantizedMean.col(0);
  model.Components = model.Basis.cols();
  model.RetainedEnergyPercent = energy(0, 0);

  const Eigen::Index c = model.Components;
  std::vector<UniformQuantizer> quantizers(static_cast<std::size_t>(c));
  ByteWriter mine;
  if (c > 0)
  {
    Eigen::MatrixXd block;
    Eigen::MatrixXd coefficients(ownedRows, c);
    const Eigen::Index rowsPerBlock = RowsPerBlock(cols);
    for (Eigen::Index first = 0; first < ownedRows; first += rowsPerBlock)
    {
      block.resize(std::min(rowsPerBlock, ownedRows - first), cols);
      local.Trajectories.Visit([&](const auto& b) { GatherRowsInto(b, Owned.data() + first, block); });
      coefficients.middleRows(first, block.rows()) = FitPcaCoefficients(block, model);
    }
    std::vector<double> low(static_cast<std::size_t>(c), std::numeric_limits<double>::infinity());
    std::vector<double> high(static_cast<std::size_t>(c), -std::numeric_limits<double>::infinity());
    if (ownedRows > 0)
    {
      for (Eigen::Index j = 0; j < c; ++j)
      {
        low[static_cast<std::size_t>(j)] = coefficients.col(j).minCoeff();
        high[static_cast<std::size_t>(j)] = coefficients.col(j).maxCoeff();
      }
    }
    comm.Minimum(low.data(), low.size());
    comm.Maximum(high.data(), high.size());
    for (std::size_t j = 0; j < quantizers.size(); ++j)
    {
      quantizers[j].Bits = rate.QuantizationBits;
      quantizers[j].Minimum = low[j];
      quantizers[j].Maximum = high[j];
    }
    const std::vector<std::uint32_t> levels = QuantizeColumns(coefficients, quantizers);
    mine.U64(Owned.size());
    for (Eigen::Index i : Owned)
    {
      mine.I64(Layout.FileRows[static_cast<std::size_t>(i)]);
    }
    for (std::uint32_t level : levels)
    {
      mine.U32(level);
    }
  }
  const std::vector<Bytes> parts = comm.Gather(mine.Data);

  // Rank 0 codes all coefficients in file order, then writes the file.
  PcaEncoding pca;
  pca.Components = c;
  pca.RetainedEnergyPercent = model.RetainedEnergyPercent;
  OnRoot(comm,
    [&]
    {
      if (c > 0)
      {
        std::vector<std::uint32_t> levels(static_cast<std::size_t>(points * c));
        std::vector<bool> filled(static_cast<std::size_t>(points), false);
        for (std::size_t p = 0; p < parts.size(); ++p)
        {
          ByteReader r(parts[p].data(), parts[p].size(), "the coefficients of process " + std::to_string(p));
          const std::size_t n = static_cast<std::size_t>(r.Count(8));
          std::vector<std::int64_t> rows(n);
          for (std::int64_t& row : rows)
          {
            row = r.I64();
            if (row < 0 || row >= points || filled[static_cast<std::size_t>(row)])
            {
              throw InputError("process " + std::to_string(p) + " sent coefficients for row " + std::to_string(row) +
                ", which is not its own");
            }
            filled[static_cast<std::size_t>(row)] = true;
          }
          for (Eigen::Index j = 0; j < c; ++j)
          {
            for (std::size_t i = 0; i < n; ++i)
            {
              levels[static_cast<std::size_t>(j * points + rows[i])] = r.U32();
            }
          }
        }
        if (std::find(filled.begin(), filled.end(), false) != filled.end())
        {
          throw InputError("some points of the sequence have no coefficients");
        }
        CoefficientCoding coding(Prediction.With(Mesh));
        WriteQuantizedColumns(quantizers, levels, rate.QuantizationBits, model.Prefix, coding.Coding());
      }
      pca.Payload = std::move(model.Prefix.Data);
    });
  return Write(GeometryOf(pca, Prediction), rate, corrections);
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
  const DistributedEncoder encoder(piece, options, reorder, comm, [&](double p) { ReportProgress(progress, analysis * p); });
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
    result = encoder.Encode(rate, &corrections);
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
