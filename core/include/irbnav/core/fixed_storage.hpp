#pragma once
/// @file
/// FixedStorage: the base-from-member idiom for the sized containers (SampleHistory<S, N>,
/// FixHistory<S, N>, FixQueue<N>). Listed as the first base, it is constructed before the
/// capacity-erased base that receives a pointer into it, so no member is used before its construction.

#include <array>
#include <cstddef>

namespace irbnav::core {

template <typename T, std::size_t N>
struct FixedStorage {
  std::array<T, N> storage{};
};

}  // namespace irbnav::core
