// Tests of the referee (benchmarks/referee/) on cloth shapes whose answers follow from geometry:
// a flat sheet (coverage 1, one layer, no wrinkle, zero instability), a sheet folded once
// (coverage and layered area from the fold line), Gaussian ridges of known height and width.

#include "benchmarks/referee/referee.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "cell/error.h"

namespace cb::bench {
namespace {

constexpr double kT = 0.003;  // sheet thickness [m]: a resting layer's nodes at 1.5 mm

// A rectangular sheet of size_x x size_y [m] with nodes every `step` [m], its rest point (x, y)
// (origin at the sheet's corner) placed at shape(x, y); two counter-clockwise triangles per cell.
RefereeCloth Sheet(double size_x, double size_y, double step,
                 const std::function<Eigen::Vector3d(double, double)>& shape) {
  RefereeCloth c;
  const int nx = static_cast<int>(std::lround(size_x / step)) + 1;
  const int ny = static_cast<int>(std::lround(size_y / step)) + 1;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) c.nodes.push_back(shape(i * step, j * step));
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const uint32_t a = j * nx + i, b = a + 1, d = a + nx, e = d + 1;
      c.triangles.push_back({a, b, e});
      c.triangles.push_back({a, e, d});
    }
  c.thickness = kT;
  c.flat_area = size_x * size_y;
  return c;
}

RefereeCloth FlatSheet(double dx = 0, double dy = 0) {
  return Sheet(0.4, 0.3, 0.01,
               [&](double x, double y) { return Eigen::Vector3d(x + dx, y + dy, kT / 2); });
}

// A ridge along y of height `a` [m] and Gaussian sigma `s` [m] across x, centred at x = 0.2.
RefereeCloth Ridge(double a, double s) {
  return Sheet(0.4, 0.3, 0.0025, [&](double x, double y) {
    const double u = (x - 0.2) / s;
    return Eigen::Vector3d(x, y, kT / 2 + a * std::exp(-0.5 * u * u));
  });
}

TEST(RefereeTest, AFlatSheetCoversItsAreaInOneLayerWithoutWrinkles) {
  const RefereeFigures r = Judge(FlatSheet());
  // The grid's cell centres sit half a pitch inside the sheet's edges: 200 x 150 of them cover
  // exactly 0.4 x 0.3 m; the diagonals of the 10 mm cells pass through cell centres, so the edge
  // tie rule must count each point once (else layers would read 2 along every diagonal).
  EXPECT_NEAR(r.projected_area, 0.12, 1e-9);
  EXPECT_NEAR(r.coverage, 1.0, 1e-9);
  EXPECT_EQ(r.max_layers, 1);
  EXPECT_DOUBLE_EQ(r.layered_fraction, 0.0);
  EXPECT_NEAR(r.max_wrinkle_height, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.wrinkled_fraction, 0.0);
  EXPECT_DOUBLE_EQ(r.global_instability, 0.0);
  EXPECT_DOUBLE_EQ(r.global_percent, 100.0);
}

TEST(RefereeTest, ASheetFoldedOnceCoversLessAndHasTwoLayersWhereFolded) {
  // The last 0.1 m of the 0.4 m sheet folded back over x in [0.2, 0.3], resting one thickness
  // above the bottom layer: it covers 0.3 x 0.3 of 0.12 m^2 (0.75), two layers over 0.1 x 0.3
  // (0.25 of the flat area), and stands exactly at its resting height (no wrinkle).
  const RefereeCloth c = Sheet(0.4, 0.3, 0.01, [](double x, double y) {
    if (x <= 0.3 + 1e-9) return Eigen::Vector3d(x, y, kT / 2);
    return Eigen::Vector3d(0.6 - x, y, kT / 2 + kT);
  });
  const RefereeFigures r = Judge(c);
  EXPECT_NEAR(r.coverage, 0.75, 1e-9);
  EXPECT_NEAR(r.layered_fraction, 0.25, 1e-9);
  EXPECT_EQ(r.max_layers, 2);
  EXPECT_NEAR(r.max_wrinkle_height, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.wrinkled_fraction, 0.0);
}

TEST(RefereeTest, AGaussianRidgeHasItsHeightAndTheAreaAboveFiveMillimetres) {
  const double a = 0.010, s = 0.010;
  const RefereeFigures r = Judge(Ridge(a, s));
  // Heights are sampled at the 2 mm grid's cell centres, the nearest 1 mm either side of the
  // crest, between nodes 2.5 mm apart: linear interpolation there gives 0.9877 a.
  EXPECT_NEAR(r.max_wrinkle_height, a, 0.02 * a);
  EXPECT_LE(r.max_wrinkle_height, a);
  // a exp(-d^2 / 2 s^2) > 5 mm for |d| < s sqrt(2 ln 2) = 11.774 mm: a strip 23.55 mm wide along
  // the 0.3 m sheet, 0.0589 of its 0.12 m^2 (linear interpolation between nodes and the 2 mm
  // sampling move the edge by less than a millimetre: 5 % tolerance).
  const double expected = 2 * s * std::sqrt(2 * std::log(2.0)) * 0.3 / 0.12;
  EXPECT_NEAR(r.wrinkled_fraction, expected, 0.05 * expected);
  EXPECT_EQ(r.max_layers, 1);
  EXPECT_NEAR(r.coverage, 1.0, 1e-9);  // the shape is a height field over the whole sheet
  EXPECT_GT(r.global_instability, 0.0);
  EXPECT_LT(r.global_percent, 100.0);
}

TEST(RefereeTest, ARidgeBelowTheWrinkleScaleHasNoWrinkledArea) {
  const RefereeFigures r = Judge(Ridge(0.002, 0.010));
  EXPECT_NEAR(r.max_wrinkle_height, 0.002, 0.02 * 0.002);
  EXPECT_DOUBLE_EQ(r.wrinkled_fraction, 0.0);
  // the threshold is a parameter: at 1 mm the same ridge is wrinkled over |d| < s sqrt(2 ln 2)
  RefereeOptions o;
  o.wrinkle_height = 0.001;
  const double expected = 2 * 0.010 * std::sqrt(2 * std::log(2.0)) * 0.3 / 0.12;
  EXPECT_NEAR(Judge(Ridge(0.002, 0.010), o).wrinkled_fraction, expected, 0.05 * expected);
}

TEST(RefereeTest, TheIdealRenderFramesTheWholeClothWhereverItLies) {
  const RefereeOptions o;
  for (const Eigen::Vector2d& shift : {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.6, -0.45)}) {
    const RefereeCloth c = FlatSheet(shift.x(), shift.y());
    const Frame f = IdealClothRender(c, o.camera);
    const Eigen::Vector3d eye = f.camera.world_T_camera.translation();
    EXPECT_NEAR(eye.x(), shift.x() + 0.2, 1e-12);
    EXPECT_NEAR(eye.y(), shift.y() + 0.15, 1e-12);
    EXPECT_DOUBLE_EQ(eye.z(), o.camera.world_T_camera.translation().z());
    // every cloth pixel at depth 1 m - 1.5 mm; its pixel footprints add up to the sheet's area
    double area = 0;
    int pixels = 0;
    for (int v = 0; v < f.depth.rows; ++v)
      for (int u = 0; u < f.depth.cols; ++u)
        if (f.mask.at<uint8_t>(v, u)) {
          const double z = f.depth.at<float>(v, u);
          EXPECT_NEAR(z, 1.0 - kT / 2, 1e-6);
          area += z * z / (f.camera.fx * f.camera.fy);
          ++pixels;
        } else {
          EXPECT_TRUE(std::isnan(f.depth.at<float>(v, u)));
        }
    // sampling the edges at pixel centres: within one pixel row around the perimeter
    const double pixel = (1.0 - kT / 2) / f.camera.fx;
    EXPECT_NEAR(area, 0.12, 1.4 * pixel);
    EXPECT_GT(pixels, 0);
    // nothing on the image border: the whole sheet is in view
    for (int u = 0; u < f.mask.cols; ++u) {
      EXPECT_EQ(f.mask.at<uint8_t>(0, u), 0);
      EXPECT_EQ(f.mask.at<uint8_t>(f.mask.rows - 1, u), 0);
    }
  }
}

TEST(RefereeTest, TheIdealRenderKeepsTheNearestLayer) {
  // folded: the top layer (4.5 mm up) hides the bottom one where both lie
  const RefereeCloth c = Sheet(0.4, 0.3, 0.01, [](double x, double y) {
    if (x <= 0.3 + 1e-9) return Eigen::Vector3d(x, y, kT / 2);
    return Eigen::Vector3d(0.6 - x, y, kT / 2 + kT);
  });
  const Frame f = IdealClothRender(c, RefereeOptions{}.camera);
  const Eigen::Isometry3d camera_T_world = f.camera.world_T_camera.inverse();
  const Eigen::Vector2d folded = f.camera.Project(camera_T_world * Eigen::Vector3d(0.25, 0.15, 0));
  const Eigen::Vector2d single = f.camera.Project(camera_T_world * Eigen::Vector3d(0.1, 0.15, 0));
  EXPECT_NEAR(f.depth.at<float>(int(std::lround(folded.y())), int(std::lround(folded.x()))),
              1.0 - 1.5 * kT, 1e-6);
  EXPECT_NEAR(f.depth.at<float>(int(std::lround(single.y())), int(std::lround(single.x()))),
              1.0 - 0.5 * kT, 1e-6);
}

TEST(RefereeTest, BadStatesAndOptionsAreRefusedWithTheReason) {
  RefereeCloth c = FlatSheet();
  c.triangles.push_back({0, 1, static_cast<uint32_t>(c.nodes.size())});
  try {
    Judge(c);
    FAIL() << "expected cb::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("refers to node"), std::string::npos) << e.what();
  }
  c = FlatSheet();
  c.nodes[3].z() = std::nan("");
  EXPECT_THROW(Judge(c), Error);
  c = FlatSheet();
  c.triangles.clear();
  EXPECT_THROW(Judge(c), Error);
  RefereeOptions o;
  o.grid = 0;
  EXPECT_THROW(Judge(FlatSheet(), o), Error);
}

TEST(RefereeTest, FiguresRoundTripThroughJson) {
  RefereeFigures r = Judge(Ridge(0.01, 0.01));
  r.global_instability = std::nan("");  // undefined figures are written as null
  const RefereeFigures back = RefereeFromJson(RefereeToJson(r), "test");
  EXPECT_DOUBLE_EQ(back.coverage, r.coverage);
  EXPECT_DOUBLE_EQ(back.layered_fraction, r.layered_fraction);
  EXPECT_EQ(back.max_layers, r.max_layers);
  EXPECT_DOUBLE_EQ(back.max_wrinkle_height, r.max_wrinkle_height);
  EXPECT_DOUBLE_EQ(back.wrinkled_fraction, r.wrinkled_fraction);
  EXPECT_TRUE(std::isnan(back.global_instability));
  EXPECT_DOUBLE_EQ(back.global_percent, r.global_percent);
  nlohmann::json j = RefereeToJson(r);
  j.erase("coverage");
  EXPECT_THROW(RefereeFromJson(j, "test"), Error);
}

}  // namespace
}  // namespace cb::bench
