// The tables of the built-in geometry methods (GeometryMethod.h) and array
// coders (ArrayCoder.h): each is its own file in methods/ and one line of
// MethodTable.cpp.
#pragma once

#include "animgc/methods/ArrayCoder.h"
#include "animgc/methods/GeometryMethod.h"

#include <memory>
#include <vector>

namespace animgc
{

std::vector<std::unique_ptr<GeometryMethod>> BuiltInMethods();
std::vector<std::unique_ptr<ArrayCoder>> BuiltInArrayCoders();

} // namespace animgc
