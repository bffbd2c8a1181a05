#pragma once
// Force-included first into every test translation unit (-include, test targets only).
// CppUTest's TestHarness.h defines `new` as a macro, which breaks Eigen and the standard headers included
// after it; so every such header is included here, before any test includes TestHarness.h.
// The core's Eigen configuration (the eigen_assert hook, EIGEN_RUNTIME_NO_MALLOC) comes first through
// irbnav/core/types.hpp, exactly as in the core's own translation units.
#if __has_include("irbnav/core/types.hpp")
#include "irbnav/core/types.hpp"
#include <Eigen/Dense>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>
