#include "sim/crumple.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace cb::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(CB_SOURCE_DIR) / "scenes" / "flatten8";

std::string Read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(CrumpleTest, SameSeedSameResult) {
  const Snapshot a = MakeCrumpled(ClothMaterial{}, 42, 1);
  const Snapshot b = MakeCrumpled(ClothMaterial{}, 42, 1);
  EXPECT_EQ(a.state.positions, b.state.positions);
  const Snapshot c = MakeCrumpled(ClothMaterial{}, 43, 1);
  EXPECT_NE(a.state.positions, c.state.positions);
}

// Regenerating the committed benchmark states reproduces them bit for bit. All eight take
// ~40 s on 2 cores: CI checks the first two (1 and 2 drops); `clothbench scenes flatten8`
// regenerates all.
TEST(CrumpleTest, Flatten8SubsetReproducesCommittedFiles) {
  const auto plan = Flatten8Plan();
  ASSERT_EQ(plan.size(), 8u);
  for (size_t k = 0; k < 2; ++k) {
    const fs::path committed = kDir / plan[k].file;
    ASSERT_TRUE(fs::exists(committed)) << committed;
    const Snapshot s = MakeCrumpled(ClothMaterial{}, plan[k].seed, plan[k].drops);
    const std::string out = (fs::temp_directory_path() / ("cb_" + plan[k].file)).string();
    SaveSnapshot(out, s.material, s.state);
    EXPECT_TRUE(Read(out) == Read(committed)) << plan[k].file << " differs";
  }
}

// The committed states lie on the table, in the default camera's view (about 1.15 x 0.87 m),
// crumpled (not flat) but spread out (not a ball).
TEST(CrumpleTest, CommittedStatesAreCrumpledOnTheTableInView) {
  for (const auto& e : Flatten8Plan()) {
    const Snapshot s = LoadSnapshot((kDir / e.file).string());
    Eigen::Vector3f lo = s.state.positions[0], hi = lo;
    int raised = 0;
    for (const auto& p : s.state.positions) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      raised += p.z() > 0.004f;  // on top of another layer
    }
    SCOPED_TRACE(e.file);
    EXPECT_GT(lo.x(), -1.15f / 2);
    EXPECT_LT(hi.x(), 1.15f / 2);
    EXPECT_GT(lo.y(), -0.87f / 2);
    EXPECT_LT(hi.y(), 0.87f / 2);
    EXPECT_GT(lo.z(), -0.001f);                        // on the table
    EXPECT_LT(hi.z(), 0.10f);                          // not a tall ball
    EXPECT_GT(raised, 100);                            // folds: layers on layers
    EXPECT_GT((hi - lo).head<2>().minCoeff(), 0.12f);  // spread, not a ball
  }
}

}  // namespace
}  // namespace cb::sim
