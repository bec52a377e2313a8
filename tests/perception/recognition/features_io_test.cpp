// Feature files, the clothes-dataset loader and extraction over a tiny synthetic dataset written
// in a temporary directory, and the real CTU depth maps through the whole feature chain.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "cell/error.h"
#include "cell/io/depth_png.h"
#include "perception/recognition/features/dataset.h"
#include "perception/recognition/features/extract.h"
#include "perception/recognition/features/feature_file.h"
#include "tests/support/crumpled_depth.h"
#include "tests/support/error_of.h"

namespace cb::perception::recognition {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("cb_features_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

using cb::testing::ErrorOf;

FeatureTable SmallTable() {
  FeatureTable t;
  t.layout = FeatureLayout::Lstb();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  t.values.resize(3, 539);
  for (int i = 0; i < t.values.size(); ++i) t.values.data()[i] = u(rng);
  t.items = {1, 2, 3};
  t.categories = {0, 0, 4};
  t.configurations = {1, 20, 7};
  return t;
}

TEST(FeatureFileTest, CsvAndNpyRoundTrip) {
  const fs::path dir = TempDir("files");
  const FeatureTable t = SmallTable();
  for (const char* name : {"f.csv", "f.npy"}) {
    SCOPED_TRACE(name);
    const std::string path = (dir / name).string();
    WriteFeatureTable(path, t);
    const FeatureTable r = ReadFeatureTable(path, FeatureLayout::Lstb());
    EXPECT_TRUE(r.layout == t.layout);
    EXPECT_EQ(r.items, t.items);
    EXPECT_EQ(r.categories, t.categories);
    EXPECT_EQ(r.configurations, t.configurations);
    EXPECT_EQ(r.values, t.values);  // %.17g and raw doubles are exact
  }
  // The CSV header names each block's columns.
  std::ifstream f(dir / "f.csv");
  std::string l1, l2;
  std::getline(f, l1);
  std::getline(f, l2);
  EXPECT_EQ(l1, "# clothbench-features 1 layout=lbp:174,si:9,tsd:100,bsp:256");
  EXPECT_EQ(l2.rfind("item,category,configuration,lbp_0,lbp_1,", 0), 0u);
  EXPECT_NE(l2.find(",lbp_173,si_0,"), std::string::npos);
  EXPECT_NE(l2.find(",si_8,tsd_0,"), std::string::npos);
  EXPECT_NE(l2.find(",tsd_99,bsp_0,"), std::string::npos);
  EXPECT_EQ(l2.substr(l2.size() - 8), ",bsp_255");
  // The NPY is a plain n x (3 + D) float64 array.
  std::ifstream n(dir / "f.npy", std::ios::binary);
  std::string head(128, '\0');
  n.read(head.data(), 128);
  EXPECT_NE(head.find("'shape': (3, 542)"), std::string::npos);
}

TEST(FeatureFileTest, ReaderNamesTheFileOnMismatch) {
  const fs::path dir = TempDir("mismatch");
  FeatureTable t = SmallTable();
  const std::string path = (dir / "f.csv").string();
  WriteFeatureTable(path, t);
  // Another layout expected: the message names the file and both layouts.
  FeatureLayout other{{{"lbp", 174}, {"si", 9}}};
  std::string e = ErrorOf([&] { ReadFeatureTable(path, other); });
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("lbp:174,si:9,tsd:100,bsp:256"), std::string::npos) << e;
  EXPECT_NE(e.find("expected lbp:174,si:9"), std::string::npos) << e;
  // Same dimension, other block names.
  FeatureLayout renamed{{{"lbp", 174}, {"si", 9}, {"tsd", 100}, {"llc", 256}}};
  EXPECT_NE(ErrorOf([&] { ReadFeatureTable(path, renamed); }).find(path), std::string::npos);
  // A short row.
  {
    std::ofstream f(path, std::ios::app);
    f << "4,1,1,0.5\n";
  }
  e = ErrorOf([&] { ReadFeatureTable(path); });
  EXPECT_NE(e.find(path + ":6"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 542"), std::string::npos) << e;
  // No header; NPY without its layout file; an unknown extension.
  {
    std::ofstream f(path);
    f << "1,2,3\n";
  }
  EXPECT_NE(ErrorOf([&] { ReadFeatureTable(path); }).find("header"), std::string::npos);
  const std::string npy = (dir / "g.npy").string();
  WriteFeatureTable(npy, t);
  fs::remove(npy + ".header");
  EXPECT_NE(ErrorOf([&] { ReadFeatureTable(npy); }).find(npy + ".header"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { WriteFeatureTable((dir / "f.txt").string(), t); }).find("extension"),
            std::string::npos);
}

// Writes one capture in the dataset's format: depth in 0.1 mm (16-bit), mask 0 / 255.
void WriteCapture(const fs::path& dir, int item, int config, const Frame& f) {
  fs::create_directories(dir);
  cv::Mat d16(f.depth.size(), CV_16U);
  for (int v = 0; v < f.depth.rows; ++v)
    for (int u = 0; u < f.depth.cols; ++u) {
      const float z = f.depth.at<float>(v, u);
      d16.at<uint16_t>(v, u) = std::isfinite(z) ? static_cast<uint16_t>(std::lround(z * 1e4)) : 0;
    }
  const std::string stem =
      (dir / ("clothes_" + std::to_string(item) + "_capture_" + std::to_string(config) + "_")).string();
  cv::imwrite(stem + "depth.png", d16);
  cv::imwrite(stem + "mask.png", f.mask);
}

TEST(DatasetTest, ListsAndLoadsTheLayout) {
  const fs::path dir = TempDir("dataset");
  const CameraModel cam = NominalCamera(64, 48);
  const Frame f = testing::CrumpledClothFrame(cam, 1, 5);
  WriteCapture(dir / "02", 11, 3, f);
  WriteCapture(dir / "01", 7, 2, f);
  WriteCapture(dir / "01", 7, 1, f);
  { std::ofstream r(dir / "01" / "README.txt"); r << "not a capture"; }
  const std::vector<DatasetSample> s = ListDataset(dir.string());
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].category, 1);
  EXPECT_EQ(s[0].item, 7);
  EXPECT_EQ(s[0].configuration, 1);
  EXPECT_EQ(s[1].configuration, 2);
  EXPECT_EQ(s[2].category, 2);
  EXPECT_EQ(s[2].item, 11);
  const Frame g = LoadDatasetFrame(s[2].depth_path, s[2].mask_path);
  // 0.1 mm units: the depth comes back to within the quantisation.
  double worst = 0;
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u)
      worst = std::max(worst, double(std::abs(g.depth.at<float>(v, u) - f.depth.at<float>(v, u))));
  EXPECT_LT(worst, 0.6e-4);
  EXPECT_EQ(g.camera.fx, 570.3 * 64 / 640);
  EXPECT_EQ(cv::countNonZero(g.mask), cv::countNonZero(f.mask));
}

TEST(DatasetTest, ClearErrors) {
  const fs::path dir = TempDir("bad");
  EXPECT_NE(ErrorOf([&] { ListDataset((dir / "none").string()); }).find("not a directory"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ListDataset(dir.string()); }).find("no category folder"), std::string::npos);
  const CameraModel cam = NominalCamera(64, 48);
  const Frame f = testing::CrumpledClothFrame(cam, 1, 5);
  WriteCapture(dir / "03", 1, 1, f);
  fs::remove(dir / "03" / "clothes_1_capture_1_mask.png");
  std::string e = ErrorOf([&] { ListDataset(dir.string()); });
  EXPECT_NE(e.find("missing mask"), std::string::npos) << e;
  EXPECT_NE(e.find("clothes_1_capture_1_mask.png"), std::string::npos) << e;
  WriteCapture(dir / "03", 1, 1, f);
  fs::remove(dir / "03" / "clothes_1_capture_1_depth.png");
  e = ErrorOf([&] { ListDataset(dir.string()); });
  EXPECT_NE(e.find("missing depth map"), std::string::npos) << e;
  WriteCapture(dir / "03", 1, 1, f);
  { std::ofstream r(dir / "03" / "clothes_1_capture_x_depth.png"); }
  EXPECT_NE(ErrorOf([&] { ListDataset(dir.string()); }).find("does not match"), std::string::npos);
  fs::remove(dir / "03" / "clothes_1_capture_x_depth.png");
  const std::vector<DatasetSample> s = ListDataset(dir.string());
  ASSERT_EQ(s.size(), 1u);
  // A mask of another size; an empty mask; an 8-bit depth map.
  cv::imwrite(s[0].mask_path, cv::Mat(40, 64, CV_8U, cv::Scalar(255)));
  e = ErrorOf([&] { LoadDatasetFrame(s[0].depth_path, s[0].mask_path); });
  EXPECT_NE(e.find(s[0].mask_path), std::string::npos) << e;
  EXPECT_NE(e.find(s[0].depth_path), std::string::npos) << e;
  cv::imwrite(s[0].mask_path, cv::Mat(48, 64, CV_8U, cv::Scalar(0)));
  e = ErrorOf([&] { LoadDatasetFrame(s[0].depth_path, s[0].mask_path); });
  EXPECT_NE(e.find("empty"), std::string::npos) << e;
  cv::imwrite(s[0].depth_path, cv::Mat(48, 64, CV_8U, cv::Scalar(3)));
  e = ErrorOf([&] { LoadDatasetFrame(s[0].depth_path, s[0].mask_path); });
  EXPECT_NE(e.find("16-bit"), std::string::npos) << e;
}

TEST(ExtractTest, TinyDatasetToFeatureFile) {
  const fs::path dir = TempDir("extract");
  const CameraModel cam = NominalCamera(320, 240);
  for (int cat = 1; cat <= 2; ++cat)
    for (int conf = 1; conf <= 2; ++conf)
      WriteCapture(dir / (cat == 1 ? "01" : "02"), 10 * cat, conf,
                   testing::CrumpledClothFrame(cam, 100 * cat + conf));
  const std::vector<FeatureInput> inputs = LoadDatasetInputs(dir.string());
  ASSERT_EQ(inputs.size(), 4u);
  const FeatureOptions o;
  const Eigen::MatrixXf d = CollectDescriptors(inputs, o, 100000, 1);
  ASSERT_GE(d.rows(), 256);
  EXPECT_EQ(CollectDescriptors(inputs, o, 300, 1).rows(), 300);
  const Codebook cb = TrainCodebook(d, {});
  const FeatureTable t = ExtractFeatureTable(inputs, cb, o);
  ASSERT_EQ(t.Rows(), 4);
  EXPECT_EQ(t.categories, (std::vector<int>{1, 1, 2, 2}));
  EXPECT_EQ(t.items, (std::vector<int>{10, 10, 20, 20}));
  EXPECT_EQ(t.configurations, (std::vector<int>{1, 2, 1, 2}));
  EXPECT_TRUE(t.values.allFinite());
  const std::string out = (dir / "f.csv").string();
  WriteFeatureTable(out, t);
  const FeatureTable r = ReadFeatureTable(out, FeatureLayout::Lstb());
  EXPECT_EQ(r.values, t.values);
  // Deterministic: the same inputs give the same features.
  EXPECT_EQ(ExtractFeatureTable(inputs, cb, o).values, t.values);

  // The FINDDD + BoF baseline on the same inputs (dense step 3 px for enough descriptors).
  FindddOptions fo;
  fo.stride = 3;
  const Eigen::MatrixXf fd = CollectDescriptors(inputs, o, 100000, 1, FeatureSet::kFinddd, fo);
  ASSERT_GE(fd.rows(), 512);
  ASSERT_EQ(fd.cols(), 208);
  KMeansOptions ko;
  ko.K = 512;
  const Codebook fcb = TrainCodebook(fd, ko);
  const FeatureTable ft = ExtractFeatureTable(inputs, fcb, o, {}, FeatureSet::kFinddd, fo);
  EXPECT_TRUE(ft.layout == FindddLayout());
  ASSERT_EQ(ft.values.cols(), 512);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(ft.values.row(i).norm(), 1.0, 1e-9);
  const std::string fout = (dir / "finddd.npy").string();
  WriteFeatureTable(fout, ft);
  EXPECT_EQ(ReadFeatureTable(fout, FindddLayout()).values, ft.values);
  EXPECT_NE(ErrorOf([&] { ReadFeatureTable(fout, FeatureLayout::Lstb()); }).find("finddd:512"),
            std::string::npos);
  EXPECT_THROW(ExtractFeatureTable(inputs, cb, o, {}, FeatureSet::kFinddd, fo), Error);
}

// The three real Kinect-like maps (CTU spread garments, millimetre PNGs, nominal VGA intrinsics
// per their README) through the whole chain with the Kinect surface defaults: no error, finite
// features, ridges and BSP descriptors found. The whole map (garment and table) is analysed: the
// examples have no garment mask.
TEST(ExtractTest, RealCtuDepthMaps) {
  std::vector<FeatureInput> inputs;
  for (const char* name : {"cloD00023.png", "cloD01158.png", "cloD02321.png"}) {
    Frame f;
    f.camera = CameraModel();
    const std::string path = std::string(CB_SHARED_DIR) + "/data/ctu-spread-garments/" + name;
    f.depth = io::ReadDepthPng16(path);
    inputs.push_back(FrameInput(f, path));
  }
  FeatureOptions o;
  o.surface = SurfaceOptions::KinectVga();
  const Eigen::MatrixXf d = CollectDescriptors(inputs, o, 100000, 1);
  ASSERT_GE(d.rows(), 256);
  const Codebook cb = TrainCodebook(d, {});
  for (const FeatureInput& in : inputs) {
    SCOPED_TRACE(in.name);
    const FeatureVector v = ComputeFeatures(in.load(), cb, o);
    ASSERT_EQ(v.values.size(), 539);
    EXPECT_TRUE(v.values.allFinite());
    EXPECT_GT(v.ridge_points, 0);
    EXPECT_GT(v.bsp_descriptors, 0);
    for (const char* b : {"lbp", "si", "bsp"}) EXPECT_NEAR(v.Block(b).norm(), 1.0, 1e-9) << b;
    EXPECT_LE(v.Block("tsd").norm(), 1.0 + 1e-9);
  }
}

}  // namespace
}  // namespace cb::perception::recognition
