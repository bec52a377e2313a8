#pragma once
// Cloth states of the dual-arm flattening benchmarks (thesis 4.6.2), made by committed
// generators and written as snapshots with a manifest (scenes/dual_arm/, docs/reports.md):
// - benchmark8: eight single-wrinkle states, the wrinkle at -45 ... 45 deg from the robot's view
//   (thesis Fig. 4.9): a flat cloth whose nodes are laid over an arc-length preserving bump
//   along a line through the cloth centre, settled, then turned by the angle;
// - towels: thirty highly wrinkled towel states (Table 4.4): a flat towel crumpled by seeded
//   low grasp-lift-drops (sim/crumple.h), then settled.
// Repeats of a state differ by a seeded rigid perturbation (PerturbState), since the simulation
// is deterministic.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/cloth_material.h"
#include "sim/cloth_world.h"
#include "sim/crumple.h"
#include "sim/perturb.h"
#include "sim/snapshot.h"

namespace cb::bench {

/// The bump that makes one wrinkle.
struct SingleWrinkleOptions {
  /// [m] bump height: 2.5 cm, a "salient" wrinkle (Fig. 4.9) that settles to ~1.5-2 cm.
  double height = 0.04;
  /// [m] bump base width across the line (a raised-cosine profile).
  double width = 0.10;
  /// Settling after the bump is laid (sim/cloth_world.h).
  sim::SettleOptions settle{0.005, 0.1, 3.0};
  bool IsValid(std::string* why) const;
};

/// The angles [rad] of the eight benchmark states: -45 + k x 90 / 7 deg, k = 0..7.
std::vector<double> Benchmark8Angles();

/// Node positions of a flat cloth (rest positions `flat`, grid nodes_x x nodes_y) laid over the
/// bump: each node's signed distance s from the line through the cloth centre at `angle`
/// (measured from world +x, counter-clockwise seen from above) becomes the arc length along the
/// raised-cosine profile, so no link is stretched.
std::vector<Eigen::Vector3f> LayOverBump(const std::vector<Eigen::Vector3f>& flat, double angle,
                                         const SingleWrinkleOptions& options);

/// A single-wrinkle state: the material's flat cloth at rest, laid over the bump along its own x
/// axis (the grid rows), settled, then turned rigidly by `angle` about the vertical through its
/// centroid (bumps laid diagonally to the grid relax flat in our cloth model), settled briefly.
/// Throws cb::Error when the simulation fails.
sim::Snapshot MakeSingleWrinkle(const sim::ClothMaterial& material, double angle,
                                const SingleWrinkleOptions& options = {},
                                const sim::ClothWorldOptions& world = {});

/// The towel crumpling: low lifts and short sideways moves make wrinkles in every direction
/// rather than piles (thesis 4.6.2: "a square towel is randomly wrinkled").
sim::CrumpleOptions TowelCrumpleOptions(uint64_t seed);

/// A towel state: flat towel at rest, TowelCrumpleOptions(seed), settled.
sim::Snapshot MakeTowelState(const sim::ClothMaterial& material, uint64_t seed,
                             const sim::ClothWorldOptions& world = {});

/// Repeats of a state differ by a seeded rigid perturbation (sim/perturb.h).
using sim::Perturbation;
using sim::PerturbState;

/// The seed of repeat r (1-based) of state index i (1-based): i x 1000 + r.
uint64_t RepeatSeed(int state_index, int repeat);

/// Writes the states of a suite ("benchmark8", "towels" or "towels-tuning") into `dir`: files
/// and manifest.json (format, suite, material, generator parameters, per state its file,
/// angle or seed). Returns the manifest. Throws cb::Error on failure.
nlohmann::json WriteDualArmStates(const std::string& suite, const std::string& dir,
                                  const sim::ClothMaterial& material);

}  // namespace cb::bench
