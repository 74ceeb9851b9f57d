#include "vtkAnimGCCompressionSettings.h"

#include "animgc/Rate.h"
#include "animgc/methods/ArrayBounds.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/parallel/Threads.h"

#include <vtkObjectFactory.h>

#include <algorithm>

vtkStandardNewMacro(vtkAnimGCCompressionSettings);

vtkAnimGCCompressionSettings::vtkAnimGCCompressionSettings()
  : CoefficientPrediction(static_cast<int>(animgc::EncoderOptions{}.Prediction))
  , ArrayErrorBound(animgc::ArrayErrorSettings::DefaultRelative)
{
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
     << indent << "QualityLayers: " << this->QualityLayers << "\n"
     << indent << "ArrayErrorBound: " << this->ArrayErrorBound << "\n"
     << indent << "LosslessArrays: " << this->LosslessArrays.size() << "\n"
     << indent << "ArrayAbsoluteErrors: " << this->ArrayAbsoluteErrors.size() << "\n";
}
