// The simulated clothes dataset (sim/clothes_dataset.h): the layout the thesis-dataset loader
// reads back (perception/recognition/features/dataset.h), resume, determinism, the outlines.

#include "sim/clothes_dataset.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include <Eigen/Geometry>

#include <opencv2/imgcodecs.hpp>

#include "cell/error.h"
#include "perception/recognition/features/dataset.h"

namespace cb::sim {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("cb_clothes_dataset_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

std::string Bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

ClothesDatasetOptions Tiny(const fs::path& out) {
  ClothesDatasetOptions o;
  o.out = out.string();
  o.categories = {"towel", "tshirt"};
  o.items = 1;
  o.configs = 2;  // one crumpled, one flat
  o.seed = 7;
  o.spacing = 0.04;
  o.max_drops = 1;
  return o;
}

TEST(ClothesDataset, TinyDatasetHasTheLayoutTheLoaderReads) {
  const fs::path dir = TempDir("layout");
  const ClothesDatasetStats s = MakeClothesDataset(Tiny(dir));
  EXPECT_EQ(s.written, 4);
  EXPECT_EQ(s.skipped, 0);
  EXPECT_TRUE(fs::exists(dir / "items.json"));
  const auto samples = perception::recognition::ListDataset(dir.string());
  ASSERT_EQ(samples.size(), 4u);
  std::set<int> cats;
  for (const auto& smp : samples) {
    cats.insert(smp.category);
    EXPECT_FALSE(smp.rgb_path.empty());
    const cv::Mat raw = cv::imread(smp.depth_path, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(raw.type(), CV_16U);
    // The table top is at z = 0, the camera 1.5 m above it: 15000 in 0.1 mm units.
    EXPECT_EQ(raw.at<uint16_t>(2, 2), 15000);
    const Frame f = perception::recognition::LoadDatasetFrame(smp.depth_path, smp.mask_path);
    EXPECT_EQ(f.depth.cols, 640);
    EXPECT_EQ(f.depth.rows, 480);
    // Garment pixels lie above the table: between 1.40 and 1.4995 m from the camera.
    int garment = 0;
    for (int y = 0; y < f.mask.rows; ++y)
      for (int x = 0; x < f.mask.cols; ++x)
        if (f.mask.at<uint8_t>(y, x)) {
          ++garment;
          const float z = f.depth.at<float>(y, x);
          ASSERT_GT(z, 1.40f);
          ASSERT_LT(z, 1.4999f);
        }
    EXPECT_GT(garment, 2000);
  }
  // Folder 01 = t-shirt (item 1), 05 = towel (item 5 with one item per category).
  EXPECT_EQ(cats, (std::set<int>{1, 5}));
  EXPECT_EQ(samples.front().item, 1);
  EXPECT_EQ(samples.back().item, 5);
  EXPECT_EQ(samples.back().configuration, 2);
  fs::remove_all(dir);
}

TEST(ClothesDataset, ResumeSkipsFinishedSamplesAndIsDeterministic) {
  const fs::path a = TempDir("resume_a"), b = TempDir("resume_b");
  ClothesDatasetOptions o = Tiny(a);
  o.categories = {"jeans"};
  MakeClothesDataset(o);
  const fs::path crumpled = a / "04" / "clothes_4_capture_1_depth.png";
  const fs::path flat = a / "04" / "clothes_4_capture_2_depth.png";
  const std::string first = Bytes(crumpled);
  ASSERT_FALSE(first.empty());
  // Everything complete: nothing is simulated again.
  ClothesDatasetStats s = MakeClothesDataset(o);
  EXPECT_EQ(s.written, 0);
  EXPECT_EQ(s.skipped, 2);
  // A sample missing one file is made again, bit for bit the same; the other is skipped.
  fs::remove(a / "04" / "clothes_4_capture_1_mask.png");
  s = MakeClothesDataset(o);
  EXPECT_EQ(s.written, 1);
  EXPECT_EQ(s.skipped, 1);
  EXPECT_EQ(Bytes(crumpled), first);
  // A fresh folder with the same seed: the same files.
  o.out = b.string();
  MakeClothesDataset(o);
  EXPECT_EQ(Bytes(b / "04" / "clothes_4_capture_1_depth.png"), first);
  EXPECT_EQ(Bytes(b / "04" / "clothes_4_capture_2_depth.png"), Bytes(flat));
  EXPECT_EQ(Bytes(b / "items.json"), Bytes(a / "items.json"));
  // No temporary file is left behind.
  for (const auto& e : fs::recursive_directory_iterator(a))
    EXPECT_EQ(e.path().filename().string().rfind(".tmp_", 0), std::string::npos) << e.path();
  // Another seed: another crumple.
  o.out = (b / "other").string();
  o.seed = 8;
  MakeClothesDataset(o);
  EXPECT_NE(Bytes(b / "other" / "04" / "clothes_4_capture_1_depth.png"), first);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(ClothesDataset, XtionCopyHasTheSameStatesWithSensorNoise) {
  const fs::path a = TempDir("xtion");
  ClothesDatasetOptions o = Tiny(a / "ideal");
  o.categories = {"towel"};
  o.configs = 1;
  o.xtion_out = (a / "xtion").string();
  MakeClothesDataset(o);
  const cv::Mat ideal = cv::imread((a / "ideal/05/clothes_5_capture_1_depth.png").string(),
                                   cv::IMREAD_UNCHANGED);
  const cv::Mat noisy = cv::imread((a / "xtion/05/clothes_5_capture_1_depth.png").string(),
                                   cv::IMREAD_UNCHANGED);
  ASSERT_EQ(ideal.size(), noisy.size());
  int both = 0, differ = 0;
  double sum = 0;
  for (int y = 0; y < ideal.rows; ++y)
    for (int x = 0; x < ideal.cols; ++x) {
      const int i = ideal.at<uint16_t>(y, x), n = noisy.at<uint16_t>(y, x);
      if (i && n) {
        ++both;
        differ += i != n;
        sum += n - i;
      }
    }
  ASSERT_GT(both, 100000);
  EXPECT_GT(differ, both / 2);                 // noise and quantisation everywhere
  EXPECT_LT(std::abs(sum / both), 100.0);      // but centred within 1 cm of the true depth
  fs::remove_all(a);
}

TEST(ClothesDataset, EveryDrawnItemMeshesToAValidPattern) {
  ClothesDatasetOptions o;
  o.out = "unused";
  o.items = 12;
  for (uint64_t seed : {1, 2, 3}) {
    o.seed = seed;
    const std::vector<ClothesItem> items = MakeClothesItems(o);
    ASSERT_EQ(items.size(), 60u);
    for (const ClothesItem& it : items) {
      const ClothMaterial m = ItemMaterial(it);
      EXPECT_EQ(CheckPattern(*m.pattern_mesh), "") << it.category_name << " " << it.id;
      // Every flat garment, turned by up to 10 deg, fits the 1.5 m camera's view (1.68 x
      // 1.26 m at the table).
      for (double yaw : {-0.175, 0.175}) {
        Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
        for (const auto& v : it.outline) {
          const Eigen::Vector2d r = Eigen::Rotation2Dd(yaw) * v;
          lo = lo.cwiseMin(r);
          hi = hi.cwiseMax(r);
        }
        EXPECT_LT(hi.x() - lo.x(), 1.64) << it.category_name << " " << it.id;
        EXPECT_LT(hi.y() - lo.y(), 1.22) << it.category_name << " " << it.id;
      }
    }
  }
  // Items are the same whatever subset of categories is made.
  o.categories = {"sweater"};
  const auto some = MakeClothesItems(o);
  o.categories = ClothesCategories();
  const auto all = MakeClothesItems(o);
  EXPECT_EQ(some[0].id, all[24].id);
  EXPECT_EQ(some[0].outline, all[24].outline);
}

TEST(ClothesDataset, OutlinesHaveTheirCategoryShape) {
  TopCut t;
  const auto tee = TopOutline(t);
  EXPECT_GT(PolygonArea(tee), 0.0);
  t.collar = true;
  EXPECT_EQ(TopOutline(t).size(), tee.size() + 2);  // collar tips and the placket notch
  JeansCut j;
  const auto jeans = JeansOutline(j);
  Eigen::Vector2d lo = jeans[0], hi = jeans[0];
  for (const auto& v : jeans) { lo = lo.cwiseMin(v); hi = hi.cwiseMax(v); }
  EXPECT_NEAR(hi.y() - lo.y(), j.length, 1e-12);
  EXPECT_NEAR(std::abs(PolygonArea(TowelOutline(0.5, 0.4))), 0.2, 1e-12);
  t.sleeve_angle = 80;
  EXPECT_THROW(TopOutline(t), Error);
}

TEST(ClothesDataset, BadOptionsGiveClearErrors) {
  ClothesDatasetOptions o;
  o.out = "x";
  o.categories = {"hat"};
  try {
    MakeClothesItems(o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown category 'hat'"), std::string::npos);
  }
  o.categories = {"towel"};
  o.configs = 0;
  EXPECT_THROW(MakeClothesItems(o), Error);
}

}  // namespace
}  // namespace cb::sim
