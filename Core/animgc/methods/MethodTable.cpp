#include "animgc/methods/MethodTable.h"

#include "animgc/methods/ArrayCodec.h"
#include "animgc/methods/PredictiveArrayCodec.h"

namespace animgc
{

// Each defined in its method's file.
std::unique_ptr<GeometryMethod> MakePcaMethod();
std::unique_ptr<GeometryMethod> MakeClusteredMethod(Method id);
std::unique_ptr<GeometryMethod> MakeObjectMethod(Method id);
std::unique_ptr<GeometryMethod> MakeSvdMethod();

std::vector<std::unique_ptr<GeometryMethod>> BuiltInMethods()
{
  std::vector<std::unique_ptr<GeometryMethod>> methods;
  methods.push_back(MakePcaMethod());                     // PcaMethod.cpp
  methods.push_back(MakeClusteredMethod(Method::CPCA));   // ClusteredMethod.cpp
  methods.push_back(MakeClusteredMethod(Method::SCPCA));  // ClusteredMethod.cpp
  methods.push_back(MakeClusteredMethod(Method::OPCA));   // ClusteredMethod.cpp
  methods.push_back(MakeObjectMethod(Method::MOPCA));     // ObjectMethods.cpp
  methods.push_back(MakeObjectMethod(Method::GlobalPCA)); // ObjectMethods.cpp
  methods.push_back(MakeSvdMethod());                     // SvdMethod.cpp
  return methods;
}

std::vector<std::unique_ptr<ArrayCoder>> BuiltInArrayCoders()
{
  std::vector<std::unique_ptr<ArrayCoder>> coders;
  coders.push_back(MakeTrajectoryArrayCoder()); // ArrayCodec.cpp
  coders.push_back(MakePredictiveArrayCoder()); // PredictiveArrayCodec.cpp
  return coders;
}

} // namespace animgc
