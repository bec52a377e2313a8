#include "benchmarks/states/crumpled_state.h"

#include <string>

#include "benchmarks/referee/referee.h"
#include "cell/error.h"
#include "sim/crumple.h"

namespace cb::bench {

bool IsCrumpled(const sim::ClothWorld& world) {
  RefereeCloth cloth;
  for (const auto& p : world.NodePositions()) cloth.nodes.push_back(p.cast<double>());
  cloth.triangles = world.Triangles();
  cloth.thickness = world.material().TotalThickness();
  cloth.flat_area = world.material().FlatArea();
  return Judge(cloth).global_percent < kCrumpledBelowPercent;
}

sim::Snapshot MakeCrumpledState(const sim::ClothMaterial& material, std::uint64_t seed, int drops,
                                const sim::ClothWorldOptions& world, int* drops_done) {
  int done = 0;
  sim::Snapshot s =
      sim::MakeCrumpled(material, seed, drops, world, IsCrumpled, kMaxCrumpleDrops, &done);
  if (done >= kMaxCrumpleDrops) {
    const auto w = sim::WorldFromSnapshot(s, world);
    if (!IsCrumpled(*w))
      throw Error("crumple seed " + std::to_string(seed) + ": still at " +
                  std::to_string(kCrumpledBelowPercent) + " % referee global flatness or more after " +
                  std::to_string(done) + " drops");
  }
  if (drops_done) *drops_done = done;
  return s;
}

}  // namespace cb::bench
