#pragma once
// The benchmark's crumpled states: random grasp-lift-drops (sim/crumple.h) until the referee
// says the cloth is crumpled, i.e. its global flatness is below the level the RNI counts to
// (docs/simulation.md "Crumpling").

#include <cstdint>

#include "sim/cloth_world.h"
#include "sim/snapshot.h"

namespace cb::bench {

/// [%] a state is crumpled when the referee's global flatness is below this: the RNI level
/// (thesis 3.7.2, "iterations to 50 %"), so that no benchmark state has reached it before the
/// first pull (the thesis's eight each needed 5 or more).
constexpr double kCrumpledBelowPercent = 50.0;
/// Drops at most, planned ones included (a state still not crumpled then is an error).
constexpr int kMaxCrumpleDrops = 10;

/// True when the referee (benchmarks/referee, default options) finds the world's cloth below
/// kCrumpledBelowPercent global flatness.
bool IsCrumpled(const sim::ClothWorld& world);

/// A flat cloth of `material` crumpled with `drops` drops from `seed`, then dropped again (the
/// same random stream) until IsCrumpled, at most kMaxCrumpleDrops drops. `drops_done` receives
/// the number carried out. Throws cb::Error naming the seed when the simulation fails or the
/// cloth is still not crumpled after kMaxCrumpleDrops.
sim::Snapshot MakeCrumpledState(const sim::ClothMaterial& material, std::uint64_t seed, int drops,
                                const sim::ClothWorldOptions& world = {},
                                int* drops_done = nullptr);

}  // namespace cb::bench
