// The table of the built-in geometry methods (GeometryMethod.h): a method
// is its own file in methods/ and one line of MethodTable.cpp.
#pragma once

#include "animgc/methods/GeometryMethod.h"

#include <memory>
#include <vector>

namespace animgc
{

std::vector<std::unique_ptr<GeometryMethod>> BuiltInMethods();

} // namespace animgc
