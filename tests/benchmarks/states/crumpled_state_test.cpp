#include "benchmarks/states/crumpled_state.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sim/crumple.h"

namespace cb::bench {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(CB_SOURCE_DIR) / "scenes" / "flatten8";

std::string Read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(CrumpledStateTest, AFlatClothIsNotCrumpled) {
  sim::ClothWorld flat(sim::ClothMaterial{}, {}, 0.0);
  EXPECT_FALSE(IsCrumpled(flat));
}

// Seed 1 with one drop leaves the cloth about 70 % flat by the referee (the first of the
// eight, before this rule): it is dropped again until below 50 %.
TEST(CrumpledStateTest, OneGentleDropIsFollowedByMoreUntilCrumpled) {
  sim::ClothWorld once(sim::ClothMaterial{}, {}, 0.0);
  sim::CrumpleOptions o;
  o.seed = 1;
  o.drops = 1;
  ASSERT_TRUE(sim::Crumple(&once, o).ok);
  ASSERT_FALSE(IsCrumpled(once));
  int drops = 0;
  const sim::Snapshot s = MakeCrumpledState(sim::ClothMaterial{}, 1, 1, {}, &drops);
  EXPECT_GE(drops, 2);
  EXPECT_LE(drops, kMaxCrumpleDrops);
  EXPECT_TRUE(IsCrumpled(*sim::WorldFromSnapshot(s)));
}

// Regenerating the committed benchmark states reproduces them bit for bit. All eight take
// ~30 s on 2 cores: CI checks the first two; `clothbench scenes flatten8` regenerates all.
TEST(CrumpledStateTest, Flatten8SubsetReproducesCommittedFiles) {
  const auto plan = sim::Flatten8Plan();
  ASSERT_EQ(plan.size(), 8u);
  for (size_t k = 0; k < 2; ++k) {
    const fs::path committed = kDir / plan[k].file;
    ASSERT_TRUE(fs::exists(committed)) << committed;
    const sim::Snapshot s = MakeCrumpledState(sim::ClothMaterial{}, plan[k].seed, plan[k].drops);
    const std::string out = (fs::temp_directory_path() / ("cb_" + plan[k].file)).string();
    sim::SaveSnapshot(out, s.material, s.state);
    EXPECT_TRUE(Read(out) == Read(committed)) << plan[k].file << " differs";
  }
}

}  // namespace
}  // namespace cb::bench
