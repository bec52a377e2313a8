#include "benchmarks/grasp/grasp_trial.h"

#include <cstdio>

#include "benchmarks/episode/episode.h"
#include "cell/error.h"
#include "cell_factory/make_cell.h"

namespace cb::bench {
namespace {

// SplitMix64 (Steele, Lea, Flood 2014): a bijective mixer, so distinct inputs never collide.
uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

GraspTrialOptions::GraspTrialOptions() {
  parse.method = perception::ParseMethod::kGeometry;
  parse.compute_grasps = true;
  parse.compute_flatness = false;  // the grasp policy does not use flatness
  parse.keep_maps = false;
  cell.render_rgb = false;  // perception reads depth and mask only
  // the arms' free-space legs over the resting dropped cloth need no cloth steps (~2.2 of a
  // trial's ~6 simulated seconds); 1 mm/s is a fifth of the 5 mm/s rest criterion
  cell.freeze_speed = 0.001;
}

bool GraspTrialOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (parse.method != perception::ParseMethod::kGeometry)
    return fail("parse.method must be geometry (the only method with grasp candidates)");
  if (!parse.compute_grasps) return fail("parse.compute_grasps must be on");
  if (cell.urdf.empty()) return fail("cell.urdf must name the arms' URDF");
  if (!(success_height > 0 && success_height < 1))
    return fail("success_height must be in (0, 1) m");
  if (drops < 0 || drops > 100) return fail("drops must be in [0, 100]");
  std::string w;
  if (!policy.IsValid(&w)) return fail(w);
  if (!parse.IsValid(&w)) return fail("parse: " + w);
  return true;
}

std::string GraspTrialId(const GraspItem& item, int trial) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%02d", trial);
  return item.name + "/" + buf;
}

uint64_t GraspTrialSeed(uint64_t base_seed, int item_index, int trial) {
  return SplitMix64(SplitMix64(base_seed) ^ (static_cast<uint64_t>(item_index) << 32) ^
                    static_cast<uint64_t>(trial));
}

EpisodeRecord GraspTrialIdentity(const GraspTrialSpec& spec, const GraspTrialOptions& options) {
  EpisodeRecord id;
  id.suite = "grasp";
  id.trial_id = GraspTrialId(spec.item, spec.trial);
  id.config = spec.item.name;
  id.config_index = spec.item.index;
  id.seed = spec.seed;
  id.method = perception::ParseMethodName(options.parse.method);
  id.policy = "grasping";
  id.trial = {{"item", spec.item.name},
              {"category", spec.item.category},
              {"trial", spec.trial},
              {"max_attempts", options.policy.max_attempts},
              {"first_strategy", policies::GraspStrategyName(options.policy.first_strategy)},
              {"success_height", options.success_height}};
  return id;
}

EpisodeRecord RunGraspTrial(const GraspTrialSpec& spec, const GraspTrialOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("grasp trial: " + why);
  CellSpec cs = options.cell;
  cs.state.material = spec.item.material;
  cs.state.drops = options.drops;
  cs.state.drop_seed = spec.seed;
  MadeCell made;
  try {
    made = MakeCell(cs);
  } catch (const Error& e) {
    throw Error("grasp trial " + GraspTrialId(spec.item, spec.trial) + ": " + e.what());
  }
  if (!made.cell->robot_model())
    throw Error("grasp trial: the cell has no arms (" + options.cell.urdf + ")");
  policies::GraspingPolicy policy(options.policy);
  EpisodeOptions eopt;
  eopt.max_iterations = 1000;   // the policy bounds its own attempts
  eopt.max_border_pixels = -1;  // a dropped garment may reach the border; grasping still works
  const perception::ParseOptions popt = options.parse;
  EpisodeResult r = RunEpisode(
      *made.cell, [&popt](const Frame& f) { return perception::ParseFrame(f, popt); }, policy,
      eopt);
  EpisodeRecord rec = std::move(r.record);
  rec.trial = {{"preparation", made.preparation}};
  rec.result = GraspResult(rec, options.success_height);
  return rec;
}

}  // namespace cb::bench
