// The VTK-level tests' check: a failed condition is printed with its line
// and counted, and the test goes on (main returns failure when Failures > 0).
#pragma once

#include <iostream>

namespace
{
int Failures = 0;
}

#define CHECK(condition, message)                                                                  \
  do                                                                                               \
  {                                                                                                \
    if (!(condition))                                                                              \
    {                                                                                              \
      std::cerr << __LINE__ << ": check failed: " #condition " -- " << message << "\n";           \
      ++Failures;                                                                                  \
    }                                                                                              \
  } while (0)
