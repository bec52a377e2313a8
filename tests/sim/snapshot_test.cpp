#include "sim/snapshot.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "cell/error.h"

namespace cb::sim {
namespace {

namespace fs = std::filesystem;

std::string Tmp(const std::string& name) { return (fs::temp_directory_path() / name).string(); }

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void WriteBytes(const std::string& path, const std::string& b) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << b;
}

std::string ErrorOf(const std::string& path) {
  try {
    LoadSnapshot(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// A cloth in mid-fall onto the table: positions, velocities and contacts all non-trivial.
std::unique_ptr<ClothWorld> FallingCloth() {
  auto w = std::make_unique<ClothWorld>(ClothMaterial{}, ClothWorldOptions{}, 0.05);
  // a bump in the middle so that the cloth folds over as it lands
  ClothState s = w->State();
  for (size_t k = 0; k < s.positions.size(); ++k)
    s.velocities[k] = Eigen::Vector3f(0, 0, 0.3f * std::sin(0.01f * k));
  w->SetState(s);
  w->Step(40);
  return w;
}

TEST(SnapshotTest, LoadAndStepIsBitIdentical) {
  auto a = FallingCloth();
  const std::string path = Tmp("cb_snap_roundtrip.snap");
  SaveSnapshot(path, *a);
  const Snapshot s = LoadSnapshot(path);
  EXPECT_EQ(s.material, a->material());
  EXPECT_EQ(s.state.time, a->Time());
  auto b = WorldFromSnapshot(s);
  ASSERT_TRUE(a->Step(200).ok);
  ASSERT_TRUE(b->Step(200).ok);
  const auto pa = a->NodePositions(), pb = b->NodePositions();
  const auto va = a->NodeVelocities(), vb = b->NodeVelocities();
  EXPECT_EQ(0, std::memcmp(pa.data(), pb.data(), pa.size() * sizeof(pa[0])));
  EXPECT_EQ(0, std::memcmp(va.data(), vb.data(), va.size() * sizeof(va[0])));
  EXPECT_EQ(a->Time(), b->Time());
  // the same state writes the same bytes
  const std::string again = Tmp("cb_snap_again.snap");
  SaveSnapshot(path, *a);
  SaveSnapshot(again, *b);
  EXPECT_EQ(Read(path), Read(again));
}

class SnapshotErrorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ClothWorld w(ClothMaterial{});
    SaveSnapshot(good_, w);
    bytes_ = Read(good_);
  }
  std::string good_ = Tmp("cb_snap_good.snap");
  std::string bad_ = Tmp("cb_snap_bad.snap");
  std::string bytes_;
};

TEST_F(SnapshotErrorTest, Truncated) {
  WriteBytes(bad_, bytes_.substr(0, bytes_.size() / 2));
  EXPECT_EQ(ErrorOf(bad_), "snapshot " + bad_ +
                               ": truncated: " + std::to_string(bytes_.size() / 2) +
                               " bytes, header says " + std::to_string(bytes_.size()));
  WriteBytes(bad_, bytes_.substr(0, 10));
  EXPECT_EQ(ErrorOf(bad_), "snapshot " + bad_ + ": truncated: 10 bytes, too short for a header");
}

TEST_F(SnapshotErrorTest, CorruptByte) {
  std::string b = bytes_;
  b[b.size() - 100] ^= 0x40;  // inside the velocities
  WriteBytes(bad_, b);
  EXPECT_EQ(ErrorOf(bad_).rfind("snapshot " + bad_ + ": corrupt: checksum mismatch", 0), 0u)
      << ErrorOf(bad_);
}

TEST_F(SnapshotErrorTest, WrongVersion) {
  std::string b = bytes_;
  b[8] = 2;
  WriteBytes(bad_, b);
  EXPECT_EQ(ErrorOf(bad_), "snapshot " + bad_ + ": unsupported format version 2 (expected 1)");
}

TEST_F(SnapshotErrorTest, NotASnapshot) {
  WriteBytes(bad_, "name: cotton\n");
  EXPECT_EQ(ErrorOf(bad_), "snapshot " + bad_ + ": not a clothbench snapshot (bad magic)");
  EXPECT_EQ(ErrorOf("/nonexistent.snap"), "snapshot /nonexistent.snap: cannot open file");
}

TEST_F(SnapshotErrorTest, WrongMaterial) {
  ClothMaterial silk;
  silk.name = "silk";
  silk.bending_stiffness = 0.01;
  try {
    LoadSnapshotFor(good_, silk);
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("snapshot " + good_ + ": made with material 'cotton' (fingerprint ", 0), 0u)
        << m;
    EXPECT_NE(m.find("expected 'silk'"), std::string::npos) << m;
  }
  EXPECT_EQ(LoadSnapshotFor(good_, ClothMaterial{}).positions.size(), 2430u);
}

}  // namespace
}  // namespace cb::sim
