#pragma once
// Small fixed-size types of the DEM engine. Frame and units: docs/model.md §1 (x flow,
// y gradient, z vorticity; d = 1, ρ = 1, P = 1).
#include <cstdint>

#include <Eigen/Geometry>

namespace granlc::dem {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
// Body → lab rotation of a grain; its body z axis is the symmetry axis u.
using Quat = Eigen::Quaterniond;
// A periodic lattice vector (image flags, image keys; docs/dem.md "Small boxes").
using Lattice3 = Eigen::Matrix<std::int64_t, 3, 1>;

}  // namespace granlc::dem
