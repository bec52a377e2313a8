#pragma once
// Crumpling: random grasp-lift-drops from a seed (thesis Fig. 3.10: "randomly grasping and
// dropping the virtual cloth onto a virtual table between 1 and 5 times").

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cell/action.h"
#include "sim/actions.h"
#include "sim/cloth_world.h"
#include "sim/snapshot.h"

namespace cb::sim {

/// How high a drop lifts the cloth before moving it sideways and letting go.
enum class CrumpleLift {
  /// A fraction of the grasped nodes' reach, drawn from [hang_min, hang_max]. The reach is the
  /// held nodes' largest distance to any node in the flat layout: the length of cloth that
  /// would hang below the gripper. At a fraction of 1 or more the whole cloth hangs free and,
  /// released, falls and piles on itself; below 1 the rest stays on the table and the hanging
  /// part is laid over it by the sideways move (folds). Scales with the cloth's size
  /// (docs/simulation.md "Crumpling").
  kReachFraction,
  /// A height drawn from [lift_min, lift_max] above the grasp point, whatever the cloth's size.
  kRange,
};

/// Ranges the random drops are drawn from (uniformly, std::mt19937_64).
struct CrumpleOptions {
  uint64_t seed = 1;
  int drops = 3;               ///< 1-5 in the thesis (Fig. 3.10)
  CrumpleLift lift = CrumpleLift::kReachFraction;
  /// kReachFraction: lift / reach is drawn from [hang_min, hang_max]. Up to 0.8, not the whole
  /// cloth hangs: a whole hanging cloth released collapses into a heap that, with self-collision
  /// off (sim/cloth_world.h), interpenetrates to 25-38 layers at a tenth of the flat area,
  /// which no real cloth does. From 0.3, every state of the design seeds starts below 50 %
  /// referee global flatness (the thesis's eight needed 5-27 pulls to reach it). Both bounds
  /// were set on design seeds from the initial states alone, never an RNI (docs/simulation.md
  /// "Crumpling").
  double hang_min = 0.3;
  double hang_max = 0.8;
  double lift_min = 0.08;      ///< [m] kRange: a lift lower than the cloth's half size makes
  double lift_max = 0.20;      ///< [m] folds, higher ones let it hang and pile
  double sideways_min = 0.08;  ///< [m] random sideways move while lifted: folds the cloth
  double sideways_max = 0.20;  ///< [m] over itself rather than dropping it in a heap
  /// Fraction of the cloth centroid's offset from the table centre undone by each sideways
  /// move, so that crumpled states stay in the camera's view (docs/simulation.md "Crumpling").
  double recentre = 0.7;
  double grasp_radius = 0.015;  ///< [m] a small pinch, as a gripper
  double speed = 0.5;           ///< [m/s] gripper speed
  ActionOptions action;         ///< settle criterion after each drop

  bool IsValid(std::string* why) const;
};

/// What a crumple did.
struct CrumpleResult {
  bool ok = true;
  std::string reason;                      ///< why it failed (a drop's Outcome reason)
  std::vector<GraspLiftDropAction> drops;  ///< the drops carried out, in order
  double sim_time = 0.0;                   ///< [s] simulated
};

/// Applies `options.drops` random grasp-lift-drops to the world (normally a flat cloth at
/// rest). The grasp point is a uniformly drawn node's (x, y). Same seed and world, same result.
CrumpleResult Crumple(ClothWorld* world, const CrumpleOptions& options);

/// Says whether a cloth at rest counts as crumpled (e.g. the referee's global flatness below the
/// benchmark's level: benchmarks/states/state_files.h).
using CrumpledTest = std::function<bool(const ClothWorld&)>;

/// As Crumple, then more drops from the same random stream while `crumpled` says no, up to
/// `max_drops` in all: a cloth that one drop left nearly flat is dropped again, as a person
/// crumpling it would. The first `options.drops` drops equal Crumple's bit for bit.
CrumpleResult CrumpleUntil(ClothWorld* world, const CrumpleOptions& options,
                           const CrumpledTest& crumpled, int max_drops);

}  // namespace cb::sim

namespace cb::sim {

/// One of the eight flattening benchmark states (thesis Fig. 3.10).
struct Flatten8Entry {
  std::string file;  ///< snapshot file name inside scenes/flatten8/
  uint64_t seed;     ///< crumple seed
  int drops;         ///< number of grasp-lift-drops (1-5, thesis Fig. 3.10)
};

/// The fixed plan of the eight states: seeds 1-8, drops 1, 2, 3, 4, 5, 3, 4, 5.
std::vector<Flatten8Entry> Flatten8Plan();

/// A flat cloth of `material` at rest, crumpled with `seed` and `drops` (default options
/// otherwise). Throws cb::Error naming the seed when the simulation fails.
Snapshot MakeCrumpled(const ClothMaterial& material, uint64_t seed, int drops,
                      const ClothWorldOptions& world = {});
/// As above, dropping again while `crumpled` says no (CrumpleUntil, at most `max_drops`).
/// `drops_done` (optional) receives the number of drops carried out.
Snapshot MakeCrumpled(const ClothMaterial& material, uint64_t seed, int drops,
                      const ClothWorldOptions& world, const CrumpledTest& crumpled,
                      int max_drops, int* drops_done = nullptr);

}  // namespace cb::sim
