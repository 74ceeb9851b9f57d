// The defaults a user sees are the Core's: every numeric property of the
// XML's CompressionSettings and AnimationDistortion proxies has the default
// of a fresh VTK object, whose constructor takes it from the Core
// (animgc::UserOptions, RateTarget, DistortionOptions); the settings make the
// Core's options (the same file bytes); the XML's ranges of the Core's
// range checks are the Core's.
#include "vtkAnimGCCompressionSettings.h"
#include "vtkAnimGCEncoding.h"
#include "vtkAnimationDistortion.h"

#include "../Core/TestSupport.h"

#include "animgc/Rate.h"
#include "animgc/encoder/SequenceEncoder.h"
#include "animgc/metrics/DistortionReport.h"
#include "animgc/parallel/Threads.h"

#include "Check.h"

#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLUtilities.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <string>

namespace
{

vtkXMLDataElement* ProxyNamed(vtkXMLDataElement* root, const std::string& name)
{
  for (int g = 0; g < root->GetNumberOfNestedElements(); ++g)
  {
    vtkXMLDataElement* group = root->GetNestedElement(g);
    for (int p = 0; p < group->GetNumberOfNestedElements(); ++p)
    {
      vtkXMLDataElement* proxy = group->GetNestedElement(p);
      if (proxy->GetAttribute("name") && name == proxy->GetAttribute("name"))
      {
        return proxy;
      }
    }
  }
  return nullptr;
}

using Getters = std::map<std::string, std::function<double()>>;

/// Every Int/DoubleVectorProperty of the proxy with a default has a getter
/// that gives it, and every getter has its property.
void CheckDefaults(vtkXMLDataElement* root, const std::string& proxyName, const Getters& getters)
{
  vtkXMLDataElement* proxy = ProxyNamed(root, proxyName);
  CHECK(proxy, "no proxy " << proxyName);
  if (!proxy)
  {
    return;
  }
  std::map<std::string, bool> seen;
  for (int i = 0; i < proxy->GetNumberOfNestedElements(); ++i)
  {
    vtkXMLDataElement* property = proxy->GetNestedElement(i);
    const std::string tag = property->GetName();
    const char* defaults = property->GetAttribute("default_values");
    if ((tag != "IntVectorProperty" && tag != "DoubleVectorProperty") || !defaults)
    {
      continue;
    }
    const std::string name = property->GetAttribute("name");
    const auto getter = getters.find(name);
    CHECK(getter != getters.end(), proxyName << "." << name << " has no getter in this test");
    if (getter != getters.end())
    {
      const double xml = std::strtod(defaults, nullptr);
      CHECK(xml == getter->second(), proxyName << "." << name << ": XML " << defaults << ", VTK " << getter->second());
      seen[name] = true;
    }
  }
  for (const auto& [name, get] : getters)
  {
    CHECK(seen.count(name), proxyName << " has no property " << name);
  }
}

/// The max of the range domain of a property.
double DomainMax(vtkXMLDataElement* root, const std::string& proxyName, const std::string& propertyName)
{
  vtkXMLDataElement* proxy = ProxyNamed(root, proxyName);
  vtkXMLDataElement* property = proxy ? proxy->FindNestedElementWithNameAndAttribute("IntVectorProperty", "name",
                                          propertyName.c_str())
                                      : nullptr;
  if (!property && proxy)
  {
    property = proxy->FindNestedElementWithNameAndAttribute("DoubleVectorProperty", "name", propertyName.c_str());
  }
  vtkXMLDataElement* domain = property ? property->FindNestedElementWithName("IntRangeDomain") : nullptr;
  if (!domain && property)
  {
    domain = property->FindNestedElementWithName("DoubleRangeDomain");
  }
  return domain && domain->GetAttribute("max") ? std::strtod(domain->GetAttribute("max"), nullptr) : std::nan("");
}
}

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    std::cerr << "usage: TestDefaultsMirrorCore ParaViewPlugin.xml\n";
    return EXIT_FAILURE;
  }
  vtkSmartPointer<vtkXMLDataElement> root =
    vtkSmartPointer<vtkXMLDataElement>::Take(vtkXMLUtilities::ReadElementFromFile(argv[1]));
  if (!root)
  {
    std::cerr << "cannot read " << argv[1] << "\n";
    return EXIT_FAILURE;
  }

  vtkNew<vtkAnimGCCompressionSettings> s;
  CheckDefaults(root, "CompressionSettings",
    { { "Method", [&] { return s->GetMethod(); } }, { "EnergyThreshold", [&] { return s->GetEnergyThreshold(); } },
      { "Components", [&] { return s->GetComponents(); } },
      { "QuantizationBits", [&] { return s->GetQuantizationBits(); } },
      { "TargetBitsPerVertexFrame", [&] { return s->GetTargetBitsPerVertexFrame(); } },
      { "TargetKGError", [&] { return s->GetTargetKGError(); } },
      { "MaxVertexError", [&] { return s->GetMaxVertexError(); } },
      { "ArrayErrorBound", [&] { return s->GetArrayErrorBound(); } },
      { "NumberOfClusters", [&] { return s->GetNumberOfClusters(); } },
      { "BitAllocation", [&] { return s->GetBitAllocation(); } },
      { "CoefficientPrediction", [&] { return s->GetCoefficientPrediction(); } },
      { "RandomSeed", [&] { return s->GetRandomSeed(); } },
      { "MinimumObjectPoints", [&] { return static_cast<double>(s->GetMinimumObjectPoints()); } },
      { "StaticTolerance", [&] { return s->GetStaticTolerance(); } },
      { "SpatialLayers", [&] { return s->GetSpatialLayers(); } },
      { "TemporalLayers", [&] { return s->GetTemporalLayers(); } },
      { "QualityLayers", [&] { return s->GetQualityLayers(); } }, { "Threads", [&] { return s->GetThreads(); } },
      { "FramesPerWindow", [&] { return static_cast<double>(s->GetFramesPerWindow()); } },
      { "MemoryBudget", [&] { return s->GetMemoryBudget(); } },
      { "ShareCoefficients", [&] { return s->GetShareCoefficients(); } },
      { "PreservePointOrder", [&] { return s->GetPreservePointOrder(); } },
      { "SubtractiveRadius", [&] { return s->GetSubtractiveRadius(); } } });

  vtkNew<vtkAnimationDistortion> d;
  CheckDefaults(root, "AnimationDistortion",
    { { "TopologicalDistance", [&] { return d->GetTopologicalDistance(); } },
      { "TemporalWindow", [&] { return d->GetTemporalWindow(); } },
      { "TemporalEdgeOffset", [&] { return d->GetTemporalEdgeOffset(); } },
      { "TemporalWeight", [&] { return d->GetTemporalWeight(); } },
      { "AISTEDWeight", [&] { return d->GetAISTEDWeight(); } },
      { "RoughnessConstant", [&] { return d->GetRoughnessConstant(); } },
      { "SpeedConstant", [&] { return d->GetSpeedConstant(); } },
      { "AngleConstant", [&] { return d->GetAngleConstant(); } },
      { "SpeedThreshold1", [&] { return d->GetSpeedThreshold1(); } },
      { "SpeedThreshold2", [&] { return d->GetSpeedThreshold2(); } },
      { "SlowSpeedWeight", [&] { return d->GetSlowSpeedWeight(); } },
      { "FastSpeedWeight", [&] { return d->GetFastSpeedWeight(); } },
      { "FramePoolingExponent", [&] { return d->GetFramePoolingExponent(); } },
      { "RoughnessWeight", [&] { return d->GetRoughnessWeight(); } },
      { "SpeedWeight", [&] { return d->GetSpeedWeight(); } }, { "AngleWeight", [&] { return d->GetAngleWeight(); } },
      { "ComputeAHD", [&] { return d->GetComputeAHD(); } } });
  const animgc::DistortionOptions core;
  CHECK(d->GetTemporalWeight() == core.TemporalWeight && d->GetAngleConstant() == core.AngleConstant,
    "the distortion filter starts from the Core's options");

  // The fresh settings are the Core's options: the same file, no target.
  const animgc::Sequence sheet = animgc::test::WavingGridBlocks(6, 5, 4, 1.0, animgc::test::GridTriangles(6, 5)).front();
  CHECK(animgc::EncodeSequence(sheet, animgc::bridge::OptionsOf(s)).File ==
      animgc::EncodeSequence(sheet, animgc::UserOptions()).File,
    "the default settings encode as animgc::UserOptions()");
  CHECK(!animgc::bridge::TargetOf(s).Active(), "no rate target by default");

  // The ranges the Core checks, as the XML shows and the setters clamp them.
  const std::pair<const char*, double> ranges[] = { { "QuantizationBits", animgc::MaximumQuantizationBits },
    { "Threads", animgc::MaximumThreads }, { "ArrayErrorBound", animgc::ArrayErrorSettings::MaximumRelative },
    { "FramesPerWindow", static_cast<double>(animgc::WindowSettings::MaximumFramesPerWindow) },
    { "MemoryBudget", animgc::WindowSettings::MaximumMemoryBudget } };
  for (const auto& [name, maximum] : ranges)
  {
    CHECK(DomainMax(root, "CompressionSettings", name) == maximum, name << "'s XML range");
  }
  s->SetQuantizationBits(1000);
  s->SetThreads(100000);
  s->SetArrayErrorBound(1e9);
  s->SetFramesPerWindow(-3);
  s->SetMemoryBudget(1e300);
  CHECK(s->GetQuantizationBits() == animgc::MaximumQuantizationBits, "QuantizationBits clamped to the Core's");
  CHECK(s->GetThreads() == animgc::MaximumThreads, "Threads clamped to the Core's");
  CHECK(s->GetArrayErrorBound() == animgc::ArrayErrorSettings::MaximumRelative, "ArrayErrorBound clamped");
  CHECK(s->GetFramesPerWindow() == 0, "FramesPerWindow clamped");
  CHECK(s->GetMemoryBudget() == animgc::WindowSettings::MaximumMemoryBudget, "MemoryBudget clamped");
  if (Failures)
  {
    std::cerr << Failures << " failures\n";
    return EXIT_FAILURE;
  }
  std::cout << "the XML's defaults and ranges are the Core's\n";
  return EXIT_SUCCESS;
}
