#include "sim/crumple.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "cell/error.h"
#include "sim/cloth_topology.h"

namespace cb::sim {
namespace {

// Uniform double in [lo, hi) from 53 random bits: std::uniform_real_distribution's algorithm is
// implementation-defined, this is the same on every standard library.
double Uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

// [m] the length of cloth that hangs below the held nodes: their largest distance to any node in
// the flat layout (0 when nothing is held).
double HangingLength(const std::vector<Eigen::Vector2d>& rest, const std::vector<int>& held) {
  double reach2 = 0;
  for (int h : held)
    for (const Eigen::Vector2d& r : rest) reach2 = std::max(reach2, (r - rest[h]).squaredNorm());
  return std::sqrt(reach2);
}

}  // namespace

bool CrumpleOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (drops < 0 || drops > 50) return fail("crumple: drops must be in [0, 50]");
  if (!(lift_min >= 0 && lift_max >= lift_min && lift_max < 2))
    return fail("crumple: need 0 <= lift_min <= lift_max < 2 m");
  if (!(hang_min >= 0 && hang_max >= hang_min && hang_max <= 3))
    return fail("crumple: need 0 <= hang_min <= hang_max <= 3");
  if (!(sideways_min >= 0 && sideways_max >= sideways_min && sideways_max < 1))
    return fail("crumple: need 0 <= sideways_min <= sideways_max < 1 m");
  if (!(recentre >= 0 && recentre <= 1)) return fail("crumple: recentre must be in [0, 1]");
  if (!(grasp_radius > 0 && speed > 0)) return fail("crumple: grasp_radius, speed must be > 0");
  return action.IsValid(why);
}

CrumpleResult Crumple(ClothWorld* world, const CrumpleOptions& o) {
  return CrumpleUntil(world, o, nullptr, o.drops);
}

CrumpleResult CrumpleUntil(ClothWorld* world, const CrumpleOptions& o,
                           const CrumpledTest& crumpled, int max_drops) {
  std::string why;
  if (!o.IsValid(&why)) throw Error(why);
  std::mt19937_64 rng(o.seed);
  const std::vector<Eigen::Vector2d> rest = MakeTopology(world->material()).rest;
  CrumpleResult result;
  const double t0 = world->Time();
  // Crumpling stands for a person crumpling the cloth (thesis Fig. 3.10), not the robot's
  // gripper: its grasps are rigid even in a world with friction-limited grips
  // (ClothWorldOptions::grip_normal_force), so that a state is the same with grips on or off.
  const double grip = world->GripLimit(0);
  world->SetGripLimit(0, std::numeric_limits<double>::infinity());
  for (int d = 0; d < std::max(o.drops, max_drops); ++d) {
    if (d >= o.drops && (!crumpled || crumpled(*world))) break;
    const std::vector<Eigen::Vector3f> p = world->NodePositions();
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (const auto& x : p) centroid += x.head<2>().cast<double>();
    centroid /= static_cast<double>(p.size());
    const size_t node = static_cast<size_t>(rng() % p.size());
    GraspLiftDropAction a;
    a.grasp_point = p[node].cast<double>();
    a.grasp_radius = o.grasp_radius;
    a.speed = o.speed;
    a.lift_height = o.lift == CrumpleLift::kReachFraction
                        ? Uniform(rng, o.hang_min, o.hang_max) *
                              HangingLength(rest, world->NodesUnder(a.grasp_point.head<2>(),
                                                                    o.grasp_radius))
                        : Uniform(rng, o.lift_min, o.lift_max);
    const double angle = Uniform(rng, 0, 2 * M_PI);
    const double dist = Uniform(rng, o.sideways_min, o.sideways_max);
    a.sideways = Eigen::Vector2d(std::cos(angle), std::sin(angle)) * dist - o.recentre * centroid;
    const Outcome out = ExecuteGraspLiftDrop(world, a, o.action);
    result.drops.push_back(a);
    if (out.status == OutcomeStatus::kFailed) {
      result.ok = false;
      result.reason = "drop " + std::to_string(d + 1) + ": " + out.reason;
      break;
    }
  }
  world->SetGripLimit(0, grip);
  result.sim_time = world->Time() - t0;
  return result;
}

}  // namespace cb::sim

namespace cb::sim {

std::vector<Flatten8Entry> Flatten8Plan() {
  const int drops[8] = {1, 2, 3, 4, 5, 3, 4, 5};
  std::vector<Flatten8Entry> plan;
  for (int k = 0; k < 8; ++k)
    plan.push_back(
        {"state" + std::to_string(k + 1) + ".snap", static_cast<uint64_t>(k + 1), drops[k]});
  return plan;
}

Snapshot MakeCrumpled(const ClothMaterial& material, uint64_t seed, int drops,
                      const ClothWorldOptions& world_options) {
  return MakeCrumpled(material, seed, drops, world_options, nullptr, drops);
}

Snapshot MakeCrumpled(const ClothMaterial& material, uint64_t seed, int drops,
                      const ClothWorldOptions& world_options, const CrumpledTest& crumpled,
                      int max_drops, int* drops_done) {
  ClothWorld world(material, world_options, 0.0);
  CrumpleOptions o;
  o.seed = seed;
  o.drops = drops;
  const CrumpleResult r = CrumpleUntil(&world, o, crumpled, max_drops);
  if (!r.ok) throw Error("crumple seed " + std::to_string(seed) + ": " + r.reason);
  if (drops_done) *drops_done = static_cast<int>(r.drops.size());
  return {material, world.State()};
}

}  // namespace cb::sim
