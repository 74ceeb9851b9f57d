#include "vtkAnimGCCompressionSettings.h"

#include "animgc/Rate.h"
#include "animgc/methods/ArrayBounds.h"
#include "animgc/encoder/RateControl.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/parallel/Threads.h"

#include <vtkObjectFactory.h>

#include <algorithm>
#include <type_traits>

vtkStandardNewMacro(vtkAnimGCCompressionSettings);

template <typename Visit>
void vtkAnimGCCompressionSettings::ForEachOption(Visit&& visit, animgc::EncoderOptions& o, animgc::RateTarget& t)
{
  visit(this->Method, o.Codec);
  visit(this->EnergyThreshold, o.Rate.EnergyThreshold);
  visit(this->Components, o.Rate.Components);
  visit(this->QuantizationBits, o.Rate.QuantizationBits);
  visit(this->NumberOfClusters, o.Clustered.Clusters);
  visit(this->BitAllocation, o.Allocation);
  visit(this->CoefficientPrediction, o.Prediction);
  visit(this->RandomSeed, o.Clustered.RandomSeed);
  visit(this->SubtractiveRadius, o.Clustered.Subtractive.RadiusA);
  visit(this->MinimumObjectPoints, o.MinimumObjectPoints);
  visit(this->StaticTolerance, o.StaticTolerance);
  visit(this->SpatialLayers, o.Svd.SpatialLayers);
  visit(this->TemporalLayers, o.Svd.TemporalLayers);
  visit(this->QualityLayers, o.Svd.QualityLayers);
  visit(this->ArrayErrorBound, o.ArrayErrors.Relative);
  visit(this->Threads, o.Threads);
  visit(this->FramesPerWindow, o.Windows.FramesPerWindow);
  visit(this->MemoryBudget, o.Windows.MemoryBudget);
  visit(this->ShareCoefficients, o.Windows.ShareCoefficients);
  visit(this->TargetBitsPerVertexFrame, t.BitsPerVertexFrame);
  visit(this->TargetKGError, t.KGError);
  visit(this->MaxVertexError, t.MaxVertexError);
}

vtkAnimGCCompressionSettings::vtkAnimGCCompressionSettings()
{
  // The defaults are the Core's.
  animgc::EncoderOptions options = animgc::UserOptions();
  animgc::RateTarget target;
  this->ForEachOption([](auto& mine, const auto& core) { mine = static_cast<std::decay_t<decltype(mine)>>(core); },
    options, target);
}

animgc::EncoderOptions vtkAnimGCCompressionSettings::Options(animgc::RateTarget* target)
{
  animgc::EncoderOptions options;
  animgc::RateTarget rateTarget;
  this->ForEachOption([](const auto& mine, auto& core) { core = static_cast<std::decay_t<decltype(core)>>(mine); },
    options, rateTarget);
  options.ArrayErrors.Lossless = this->LosslessArrays;
  options.ArrayErrors.Absolute = this->ArrayAbsoluteErrors;
  if (target)
  {
    *target = rateTarget;
  }
  return options;
}

void vtkAnimGCCompressionSettings::SetCoefficientPrediction(int prediction)
{
  prediction = std::clamp(prediction, 0, static_cast<int>(animgc::LastCoefficientPrediction));
  if (prediction != this->CoefficientPrediction)
  {
    this->CoefficientPrediction = prediction;
    this->Modified();
  }
}

void vtkAnimGCCompressionSettings::SetThreads(int threads)
{
  threads = std::clamp(threads, 0, animgc::MaximumThreads);
  if (threads != this->Threads)
  {
    this->Threads = threads;
    this->Modified();
  }
}

void vtkAnimGCCompressionSettings::SetFramesPerWindow(vtkIdType frames)
{
  frames = std::clamp<vtkIdType>(frames, 0, animgc::WindowSettings::MaximumFramesPerWindow);
  if (frames != this->FramesPerWindow)
  {
    this->FramesPerWindow = frames;
    this->Modified();
  }
}

void vtkAnimGCCompressionSettings::SetMemoryBudget(double mebibytes)
{
  mebibytes = std::clamp(mebibytes, 0.0, animgc::WindowSettings::MaximumMemoryBudget);
  if (mebibytes != this->MemoryBudget)
  {
    this->MemoryBudget = mebibytes;
    this->Modified();
  }
}

void vtkAnimGCCompressionSettings::SetArrayErrorBound(double fraction)
{
  fraction = std::clamp(fraction, 0.0, animgc::ArrayErrorSettings::MaximumRelative);
  if (fraction != this->ArrayErrorBound)
  {
    this->ArrayErrorBound = fraction;
    this->Modified();
  }
}

void vtkAnimGCCompressionSettings::AddLosslessArray(const char* name)
{
  if (name && this->LosslessArrays.insert(name).second)
  {
    this->Modified();
  }
}

void vtkAnimGCCompressionSettings::ClearLosslessArrays()
{
  if (!this->LosslessArrays.empty())
  {
    this->LosslessArrays.clear();
    this->Modified();
  }
}

void vtkAnimGCCompressionSettings::AddArrayAbsoluteError(const char* name, double bound)
{
  if (name && *name)
  {
    this->ArrayAbsoluteErrors[name] = bound; // checked by the encoder, which names a bad one
    this->Modified();
  }
}

void vtkAnimGCCompressionSettings::ClearArrayAbsoluteErrors()
{
  if (!this->ArrayAbsoluteErrors.empty())
  {
    this->ArrayAbsoluteErrors.clear();
    this->Modified();
  }
}

void vtkAnimGCCompressionSettings::SetQuantizationBits(int bits)
{
  bits = std::clamp(bits, animgc::MinimumQuantizationBits, animgc::MaximumQuantizationBits);
  if (bits != this->QuantizationBits)
  {
    this->QuantizationBits = bits;
    this->Modified();
  }
}

void vtkAnimGCCompressionSettings::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << this->Method << "\n"
     << indent << "EnergyThreshold: " << this->EnergyThreshold << "\n"
     << indent << "Components: " << this->Components << "\n"
     << indent << "QuantizationBits: " << this->QuantizationBits << "\n"
     << indent << "NumberOfClusters: " << this->NumberOfClusters << "\n"
     << indent << "BitAllocation: " << this->BitAllocation << "\n"
     << indent << "CoefficientPrediction: " << this->CoefficientPrediction << "\n"
     << indent << "RandomSeed: " << this->RandomSeed << "\n"
     << indent << "SubtractiveRadius: " << this->SubtractiveRadius << "\n"
     << indent << "TargetBitsPerVertexFrame: " << this->TargetBitsPerVertexFrame << "\n"
     << indent << "TargetKGError: " << this->TargetKGError << "\n"
     << indent << "MaxVertexError: " << this->MaxVertexError << "\n"
     << indent << "SpatialLayers: " << this->SpatialLayers << "\n"
     << indent << "TemporalLayers: " << this->TemporalLayers << "\n"
     << indent << "Threads: " << this->Threads << "\n"
     << indent << "FramesPerWindow: " << this->FramesPerWindow << "\n"
     << indent << "ShareCoefficients: " << this->ShareCoefficients << "\n"
     << indent << "MemoryBudget: " << this->MemoryBudget << "\n"
     << indent << "QualityLayers: " << this->QualityLayers << "\n"
     << indent << "ArrayErrorBound: " << this->ArrayErrorBound << "\n"
     << indent << "LosslessArrays: " << this->LosslessArrays.size() << "\n"
     << indent << "ArrayAbsoluteErrors: " << this->ArrayAbsoluteErrors.size() << "\n";
}
