#pragma once
// A seeded rigid perturbation of a cloth state in the table plane: repeats of one benchmark
// state differ by it, since the simulation is deterministic (docs/reports.md).

#include <Eigen/Core>
#include <cstdint>

#include "sim/cloth_world.h"

namespace cb::sim {

/// Rotation about the vertical through the cloth's centroid by U(-max_rotation, max_rotation)
/// and a shift in the table plane by U(-max_shift, max_shift) per axis, drawn by
/// std::mt19937_64(seed). A cloth at rest on the flat table stays at rest (velocities zeroed).
struct Perturbation {
  uint64_t seed = 0;
  double max_rotation = 3.0 * 3.14159265358979323846 / 180.0;  ///< [rad] 3 deg
  double max_shift = 0.01;                                      ///< [m] 1 cm
  double rotation = 0;  ///< [rad] drawn
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();  ///< [m] drawn
};

/// Draws the perturbation (fills rotation and shift) and applies it to `state`.
void PerturbState(ClothState* state, Perturbation* perturbation);

}  // namespace cb::sim
