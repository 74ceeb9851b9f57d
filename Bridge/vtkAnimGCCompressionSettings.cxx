#include "vtkAnimGCCompressionSettings.h"

#include "animgc/Rate.h"

#include <vtkObjectFactory.h>

#include <algorithm>

vtkStandardNewMacro(vtkAnimGCCompressionSettings);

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
     << indent << "RandomSeed: " << this->RandomSeed << "\n"
     << indent << "SubtractiveRadius: " << this->SubtractiveRadius << "\n"
     << indent << "TargetBitsPerVertexFrame: " << this->TargetBitsPerVertexFrame << "\n"
     << indent << "TargetKGError: " << this->TargetKGError << "\n"
     << indent << "MaxVertexError: " << this->MaxVertexError << "\n"
     << indent << "SpatialLayers: " << this->SpatialLayers << "\n"
     << indent << "TemporalLayers: " << this->TemporalLayers << "\n"
     << indent << "QualityLayers: " << this->QualityLayers << "\n";
}
