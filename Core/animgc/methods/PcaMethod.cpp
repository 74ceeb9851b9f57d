// PCA (thesis 2.2) as a geometry method: chunk GPCA.
#include "animgc/methods/GeometryMethod.h"

#include "animgc/Errors.h"
#include "animgc/analysis/Pca.h"
#include "animgc/methods/PcaCodec.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>

namespace animgc
{

namespace
{
BlockGeometry PcaBlockGeometry(PcaEncoding pca)
{
  BlockGeometry g;
  g.Codec = Method::PCA;
  g.Chunks.push_back({ chunk::PcaGeometry, std::move(pca.Payload) });
  g.Components = pca.Components;
  g.RetainedEnergyPercent = pca.RetainedEnergyPercent;
  return g;
}

/// PCA's analyses: one cluster of every point.
class OneClusterAnalysis : public BlockAnalysis
{
public:
  std::vector<int> PointClusters(int& clusters) const override
  {
    clusters = 1;
    return std::vector<int>(static_cast<std::size_t>(NumberOfPoints), 0);
  }

protected:
  std::int64_t NumberOfPoints = 0;
};

class PcaSpectrumAnalysis : public OneClusterAnalysis
{
public:
  std::vector<std::int64_t> ComponentsAt(const Rate& rate) const override { return { ComponentsAtRate(Spectrum, rate) }; }

protected:
  PrincipalTrajectories Spectrum;
};

/// The errors trials measure on a serial block's decoded geometry, if asked.
std::optional<ErrorSummary> MeasuredWith(ClusterTrials* trials, const PcaGeometry& geometry, std::int64_t points)
{
  if (!trials)
  {
    return std::nullopt;
  }
  std::vector<std::int64_t> everyRow(static_cast<std::size_t>(points));
  std::iota(everyRow.begin(), everyRow.end(), std::int64_t(0));
  return trials->MeasureOf(geometry, everyRow);
}

class SerialPca final : public PcaSpectrumAnalysis
{
public:
  SerialPca(const Sequence& sequence, const EncoderOptions& options)
    : Source(sequence)
  {
    NumberOfPoints = sequence.NumberOfPoints;
    Spectrum = sequence.Trajectories.Visit(
      [&](const auto& b) { return PcaSpectrum(b, SelectableSpectrum(options.Clustered)); });
  }
  Coded Encode(const Rate& rate, const GeometryPrediction& prediction, ClusterTrials* trials) const override
  {
    Coded out;
    PcaGeometry geometry;
    PcaEncoding pca = Source.Trajectories.Visit([&](const auto& b)
      { return EncodePcaGeometry(b, rate, {}, &Spectrum, prediction, trials ? &geometry : nullptr); });
    out.Errors = MeasuredWith(trials, geometry, Source.NumberOfPoints);
    out.Geometry = PcaBlockGeometry(std::move(pca));
    return out;
  }

private:
  const Sequence& Source;
};

/// A key block: its coefficients are the leading of the whole sequence's
/// directions, the Fewest a KG target needs (without one, as many as the
/// energy threshold asks for), at the key's own coefficient bits when
/// given; the mean and eigen-trajectories fit them.
class KeyPca final : public OneClusterAnalysis
{
public:
  KeyPca(const Sequence& sequence, KeyColumns key)
    : Source(sequence)
    , Directions(std::move(key.Directions))
    , Fewest(key.Fewest)
    , CoefficientBits(key.CoefficientBits)
  {
    NumberOfPoints = sequence.NumberOfPoints;
    if (!Directions || Directions->Columns.rows() != NumberOfPoints)
    {
      throw std::logic_error("a key block's directions are of other points");
    }
  }
  std::vector<std::int64_t> ComponentsAt(const Rate& rate) const override
  {
    const Eigen::VectorXd& e = Directions->Energies;
    const Eigen::Index available = e.size();
    if (Fewest > 0)
    {
      return { std::min(available, Fewest) };
    }
    const Eigen::Index asked = rate.Components > 0
      ? rate.Components
      : ComponentsForEnergy(e, rate.EnergyThreshold, std::max(0.0, Directions->SequenceEnergy - e.sum()));
    return { std::min(available, std::max(asked, Fewest)) };
  }
  Coded Encode(const Rate& rate, const GeometryPrediction& prediction, ClusterTrials* trials) const override
  {
    Coded out;
    PcaGeometry geometry;
    const Eigen::Index c = ComponentsAt(rate).front();
    PcaEncoding pca = Source.Trajectories.Visit([&](const auto& b)
      {
        return EncodePcaKeyGeometry(
          b, Directions->Columns.leftCols(c), rate, CoefficientBits, prediction, trials ? &geometry : nullptr);
      });
    out.Errors = MeasuredWith(trials, geometry, NumberOfPoints);
    out.Geometry = PcaBlockGeometry(std::move(pca));
    return out;
  }

private:
  const Sequence& Source;
  std::shared_ptr<const SequenceDirections> Directions;
  Eigen::Index Fewest = 0;
  int CoefficientBits = 0;
};

/// A block that takes a key block's decoded coefficients (GPCS): only its
/// mean and eigen-trajectories are coded, so only the bits choose its rate.
class SharedPca final : public OneClusterAnalysis
{
public:
  SharedPca(const Sequence& sequence, EarlierCoefficients earlier)
    : Source(sequence)
    , Earlier(std::move(earlier))
  {
    NumberOfPoints = sequence.NumberOfPoints;
    if (!Earlier.Key || Earlier.Key->NumberOfPoints() != NumberOfPoints)
    {
      throw std::logic_error("a block takes the coefficients of a key block of other points");
    }
  }
  std::vector<std::int64_t> ComponentsAt(const Rate&) const override { return { Earlier.Key->Coefficients.cols() }; }
  Coded Encode(const Rate& rate, const GeometryPrediction& prediction, ClusterTrials* trials) const override
  {
    if (prediction.Mesh)
    {
      throw std::logic_error("a block without coefficients predicts none along the mesh");
    }
    Coded out;
    PcaGeometry geometry;
    PcaEncoding pca = Source.Trajectories.Visit([&](const auto& b) {
      return EncodePcaSharedGeometry(b, *Earlier.Key, Earlier.BlocksBack, rate, prediction, trials ? &geometry : nullptr);
    });
    out.Errors = MeasuredWith(trials, geometry, NumberOfPoints);
    out.Geometry = PcaBlockGeometry(std::move(pca));
    out.Geometry.Chunks.front().Type = chunk::SharedPcaGeometry;
    return out;
  }

private:
  const Sequence& Source;
  EarlierCoefficients Earlier;
};

/// The spectrum reduced over the pieces; rank 0 quantizes the model, every
/// process fits its points to it, rank 0 codes all coefficients in file order.
class PiecesPca final : public PcaSpectrumAnalysis
{
public:
  explicit PiecesPca(const PieceInput& input)
    : Input(input)
  {
    NumberOfPoints = input.NumberOfPoints;
    const Eigen::Index cols = 3 * static_cast<Eigen::Index>(input.NumberOfFrames);
    // The Gram matrix around the mean, summed block by block without a copy of the rows.
    const auto centredRows = [&](Eigen::Index first, Eigen::MatrixXd& block)
    {
      input.Local.Trajectories.Visit([&](const auto& b) { GatherRowsInto(b, input.Owned.data() + first, block); });
      block.rowwise() -= input.Mean.transpose();
    };
    Spectrum = PrincipalTrajectoriesByBlocks(static_cast<Eigen::Index>(input.Owned.size()), cols, centredRows,
      std::min(static_cast<Eigen::Index>(NumberOfPoints), cols), &input.Comm);
    ReportProgress(input.Progress, 1.0);
    Input.Progress = nullptr; // the caller's, for the analysis alone
  }
  Coded Encode(const Rate& rate, const GeometryPrediction& prediction, ClusterTrials*) const override;

private:
  /// This process's levels with the file rows of its points, for rank 0.
  Bytes LocalLevels(const PcaModel& model, const Rate& rate, std::vector<UniformQuantizer>& quantizers) const;
  /// Rank 0: every process's levels in file order.
  std::vector<std::uint32_t> LevelsInFileOrder(const std::vector<Bytes>& parts, Eigen::Index c) const;
  PieceInput Input;
};

Bytes PiecesPca::LocalLevels(const PcaModel& model, const Rate& rate, std::vector<UniformQuantizer>& quantizers) const
{
  Communicator& comm = Input.Comm;
  const Eigen::Index cols = 3 * static_cast<Eigen::Index>(Input.NumberOfFrames);
  const Eigen::Index ownedRows = static_cast<Eigen::Index>(Input.Owned.size());
  const Eigen::Index c = model.Components;
  ByteWriter mine;
  Eigen::MatrixXd block;
  Eigen::MatrixXd coefficients(ownedRows, c);
  const Eigen::Index rowsPerBlock = RowsPerBlock(cols);
  for (Eigen::Index first = 0; first < ownedRows; first += rowsPerBlock)
  {
    block.resize(std::min(rowsPerBlock, ownedRows - first), cols);
    Input.Local.Trajectories.Visit([&](const auto& b) { GatherRowsInto(b, Input.Owned.data() + first, block); });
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
  mine.U64(Input.Owned.size());
  for (Eigen::Index i : Input.Owned)
  {
    mine.I64(Input.FileRows[static_cast<std::size_t>(i)]);
  }
  for (std::uint32_t level : levels)
  {
    mine.U32(level);
  }
  return std::move(mine.Data);
}

std::vector<std::uint32_t> PiecesPca::LevelsInFileOrder(const std::vector<Bytes>& parts, Eigen::Index c) const
{
  const std::int64_t points = NumberOfPoints;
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
  return levels;
}

BlockAnalysis::Coded PiecesPca::Encode(const Rate& rate, const GeometryPrediction& prediction, ClusterTrials*) const
{
  Communicator& comm = Input.Comm;
  PcaModel model;
  OnRoot(comm, [&] { model = EncodePcaModel(Input.Mean, Spectrum, rate, prediction.InTime); });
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
  const std::vector<Bytes> parts = comm.Gather(c > 0 ? LocalLevels(model, rate, quantizers) : Bytes{});
  PcaEncoding pca;
  pca.Components = c;
  pca.RetainedEnergyPercent = model.RetainedEnergyPercent;
  OnRoot(comm,
    [&]
    {
      if (c > 0)
      {
        CoefficientCoding coding(prediction);
        WriteQuantizedColumns(
          quantizers, LevelsInFileOrder(parts, c), rate.QuantizationBits, model.Prefix, coding.Coding());
      }
      pca.Payload = std::move(model.Prefix.Data);
    });
  Coded out;
  out.Geometry = PcaBlockGeometry(std::move(pca));
  return out;
}

ClusteredGeometry DecodePcaBlock(ByteReader& reader, Eigen::Index numberOfPoints, Eigen::Index numberOfFrames,
  const GeometryPrediction& prediction, const std::vector<int>*)
{
  return ClusteredGeometry::FromPca(DecodePcaGeometry(reader, numberOfPoints, numberOfFrames, prediction));
}

ClusteredGeometry DecodeSharedPcaBlock(ByteReader& reader, Eigen::Index numberOfPoints, Eigen::Index numberOfFrames,
  const GeometryPrediction& prediction, const ClusteredGeometry& key)
{
  if (key.Clusters.size() != 1)
  {
    reader.Fail("the key block's geometry is not PCA's");
  }
  return ClusteredGeometry::FromPca(
    DecodePcaSharedGeometry(reader, numberOfPoints, numberOfFrames, prediction, key.Clusters.front()));
}

class PcaMethod final : public GeometryMethod
{
public:
  Method Id() const override { return Method::PCA; }
  const char* Name() const override { return "PCA"; }
  MethodTraits Traits() const override { return CoefficientMethodTraits(); }
  std::vector<std::string> ChunkTypes() const override
  {
    return { chunk::Prediction, chunk::PcaGeometry, chunk::SharedPcaGeometry };
  }
  std::unique_ptr<BlockAnalysis> Analyse(
    const Sequence& sequence, const EncoderOptions& options, const ProgressCallback&) const override
  {
    if (options.SharedCoefficients)
    {
      return std::make_unique<SharedPca>(sequence, *options.SharedCoefficients);
    }
    if (options.KeyCoefficients)
    {
      return std::make_unique<KeyPca>(sequence, *options.KeyCoefficients);
    }
    return std::make_unique<SerialPca>(sequence, options);
  }
  std::unique_ptr<BlockAnalysis> AnalysePieces(const PieceInput& input) const override
  {
    if (input.Options.SharedCoefficients || input.Options.KeyCoefficients)
    {
      throw std::logic_error("windows sharing coefficients are encoded serially");
    }
    return std::make_unique<PiecesPca>(input);
  }
  std::unique_ptr<BlockDecoder> Decoder() const override
  {
    return CoefficientDecoder(chunk::PcaGeometry, DecodePcaBlock, chunk::SharedPcaGeometry, DecodeSharedPcaBlock);
  }
};
}

std::unique_ptr<GeometryMethod> MakePcaMethod()
{
  return std::make_unique<PcaMethod>();
}

} // namespace animgc
