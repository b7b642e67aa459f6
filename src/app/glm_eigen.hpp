// The window works in glm (OpenGL's maths), the core in Eigen: one conversion each way.
#pragma once

#include <Eigen/Core>
#include <glm/glm.hpp>

namespace plumbline::app {

inline glm::dvec3 Glm(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Vector3d Eig(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

}  // namespace plumbline::app
