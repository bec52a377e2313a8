#include "cell/cell_spec.h"

#include <cmath>

#include "cell/error.h"

namespace cb {

const char* SensorKindName(SensorKind kind) {
  switch (kind) {
    case SensorKind::kIdeal: return "ideal";
    case SensorKind::kXtion: return "xtion";
    case SensorKind::kStereoHead: return "stereo-head";
  }
  return "?";
}

SensorKind SensorKindFromName(std::string_view name) {
  for (SensorKind k : {SensorKind::kIdeal, SensorKind::kXtion, SensorKind::kStereoHead})
    if (name == SensorKindName(k)) return k;
  throw Error("unknown sensor '" + std::string(name) + "' (expected ideal, xtion or stereo-head)");
}

bool CellSpec::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (backend != "sim" && backend != "hardware" && backend != "emulated")
    return fail("backend must be 'sim', 'hardware' or 'emulated', got '" + backend + "'");
  if (backend == "hardware" && !hardware)
    return fail("backend 'hardware' needs a 'hardware' section (controller, grippers, cameras)");
  if (hardware && !hardware->IsValid(why)) return false;
  // a real cell's cloth is what lies on the table: only a simulator needs a state
  if (backend == "hardware") return !camera || camera->IsValid(why);
  if (state.snapshot.empty() == state.material.empty())
    return fail("state: give exactly one of snapshot and material");
  if (state.drops < 0 || state.drops > 100) return fail("state.drops must be in [0, 100]");
  if (freeze_speed && !(std::isfinite(*freeze_speed) && *freeze_speed >= 0))
    return fail("freeze_speed must be >= 0");
  if (solver_iterations && (*solver_iterations < 1 || *solver_iterations > 1000))
    return fail("solver_iterations must be in [1, 1000]");
  if (grip_normal_force && !(std::isfinite(*grip_normal_force) && *grip_normal_force >= 0))
    return fail("grip_normal_force must be >= 0 N");
  if (table_size && !((*table_size)[0] > 0 && (*table_size)[1] > 0 && (*table_size)[0] < 100 &&
                      (*table_size)[1] < 100))
    return fail("table_size must be two lengths in (0, 100) m");
  if (sensor != SensorKind::kIdeal && sensor != SensorKind::kXtion &&
      sensor != SensorKind::kStereoHead)
    return fail("sensor is not a known sensor kind");
  if (camera && !camera->IsValid(why)) return false;
  return true;
}

}  // namespace cb
