#pragma once
/// @file
/// Fixed-size Eigen aliases of the core, templated on the scalar (float and double are both built and
/// tested). Only fixed-size types are used in the core: none of them allocates.

#include "irbnav/core/eigen_config.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace irbnav::core {

template <typename S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <typename S>
using Mat3 = Eigen::Matrix<S, 3, 3>;
/// The error-state filter's 15-dimensional error state, its covariance and a measurement row.
template <typename S>
using Vec15 = Eigen::Matrix<S, 15, 1>;
template <typename S>
using Mat15 = Eigen::Matrix<S, 15, 15>;
template <typename S>
using Row15 = Eigen::Matrix<S, 1, 15>;
/// Hamilton quaternion, scalar first in every external form (w, x, y, z); Eigen stores x, y, z, w.
template <typename S>
using Quat = Eigen::Quaternion<S>;

/// Converts a hal array (double) to a core vector of scalar S.
template <typename S, typename A>
Vec3<S> toVec3(const A& a) {
  return Vec3<S>(static_cast<S>(a[0]), static_cast<S>(a[1]), static_cast<S>(a[2]));
}

}  // namespace irbnav::core
