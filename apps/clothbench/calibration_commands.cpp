// clothbench calibrate stereo: both cameras and the pair from chessboard image pairs
// (perception/stereo/chessboard_calibration.h); calibrate hand-eye: the head in the robot's
// frame (perception/stereo/hand_eye.h). docs/stereo.md "Calibration".

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/clothbench/commands.h"
#include "cell/error.h"
#include "perception/stereo/chessboard_calibration.h"
#include "perception/stereo/hand_eye.h"

#include <nlohmann/json.hpp>

#include <fstream>

namespace cb::app {
namespace {

struct StereoCalibrateArgs {
  std::vector<std::string> left, right;
  std::string board = "9x6";
  double square = 0.025;
  std::string out = "stereo_calibration.yaml";
};

void RunCalibrateStereo(const StereoCalibrateArgs& a) {
  perception::stereo::ChessboardOptions o;
  int w = 0, h = 0;
  char extra = 0;
  if (std::sscanf(a.board.c_str(), "%dx%d%c", &w, &h, &extra) != 2)
    throw Error("--board " + a.board + ": expected inner corners as COLSxROWS, e.g. 9x6");
  o.inner_corners = cv::Size(w, h);
  o.square = a.square;
  const perception::stereo::StereoCalibrationResult r =
      perception::stereo::CalibrateStereoFromFiles(a.left, a.right, o);
  perception::stereo::SaveStereoCalibration(a.out, r);
  for (const std::string& why : r.rejected) std::printf("skipped %s\n", why.c_str());
  const auto& c = r.calibration;
  std::printf(
      "%d pairs: RMS reprojection error %.3f px (left alone %.3f px, right alone %.3f px); "
      "baseline %.4f m; f %.1f / %.1f px\nwrote %s\n",
      r.pairs_used, r.rms_px, r.rms_left_px, r.rms_right_px, c.T.norm(), c.K_left(0, 0),
      c.K_right(0, 0), a.out.c_str());
}

struct HandEyeArgs {
  std::string stations;
  std::string setup = "eye-to-hand";
  std::string out = "hand_eye.json";
};

// A 4 x 4 rigid transform, row-major, metres.
Eigen::Isometry3d PoseFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 16)
    throw Error(where + ": expected 16 numbers (a 4 x 4 matrix, row-major, metres)");
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) {
    if (!j[i].is_number()) throw Error(where + ": element " + std::to_string(i) + " is not a number");
    m(i / 4, i % 4) = j[i].get<double>();
  }
  Eigen::Isometry3d t;
  t.matrix() = m;
  return t;
}

void RunCalibrateHandEye(const HandEyeArgs& a) {
  perception::stereo::HandEyeSetup setup;
  if (a.setup == "eye-to-hand")
    setup = perception::stereo::HandEyeSetup::kEyeToHand;
  else if (a.setup == "eye-in-hand")
    setup = perception::stereo::HandEyeSetup::kEyeInHand;
  else
    throw Error("--setup " + a.setup + ": expected eye-to-hand or eye-in-hand");
  std::ifstream in(a.stations);
  if (!in) throw Error(a.stations + ": cannot read the stations");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw Error(a.stations + ": not JSON (" + e.what() + ")");
  }
  if (!j.is_array()) throw Error(a.stations + ": expected a list of stations");
  std::vector<perception::stereo::HandEyeStation> st;
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string where = a.stations + ": station " + std::to_string(i);
    if (!j[i].is_object() || !j[i].contains("base_T_gripper") || !j[i].contains("camera_T_target"))
      throw Error(where + ": needs base_T_gripper and camera_T_target");
    st.push_back({PoseFromJson(j[i]["base_T_gripper"], where + " base_T_gripper"),
                  PoseFromJson(j[i]["camera_T_target"], where + " camera_T_target")});
  }
  const perception::stereo::HandEyeResult r = perception::stereo::CalibrateHandEye(st, setup);
  nlohmann::json o;
  o["format"] = "clothbench hand-eye 1";
  o["setup"] = a.setup;
  const Eigen::Matrix<double, 4, 4, Eigen::RowMajor> rows = r.pose.matrix();
  o[setup == perception::stereo::HandEyeSetup::kEyeToHand ? "base_T_camera" : "gripper_T_camera"] =
      std::vector<double>(rows.data(), rows.data() + 16);
  o["residual_m"] = r.residual_m;
  o["residual_rad"] = r.residual_rad;
  o["stations"] = st.size();
  std::ofstream(a.out) << o.dump(2) << "\n";
  std::printf("%zu stations: residual %.2f mm, %.3f mrad\nwrote %s\n", st.size(),
              1e3 * r.residual_m, 1e3 * r.residual_rad, a.out.c_str());
}

}  // namespace

void RegisterCalibrationCommands(CLI::App& app) {
  CLI::App* calibrate = app.get_subcommand("calibrate");
  auto a = std::make_shared<StereoCalibrateArgs>();
  CLI::App* st = calibrate->add_subcommand(
      "stereo", "Stereo head from chessboard pairs (OpenCV calibrateCamera + stereoCalibrate)");
  st->add_option("--left", a->left, "left images, in pair order")->required()->expected(-1);
  st->add_option("--right", a->right, "right images, in the same order")->required()->expected(-1);
  st->add_option("--board", a->board, "inner corners COLSxROWS")->capture_default_str();
  st->add_option("--square", a->square, "square side [m] (sets the baseline's scale)")
      ->capture_default_str();
  st->add_option("--out", a->out, "calibration file to write (YAML)")->capture_default_str();
  st->callback([a] { RunCalibrateStereo(*a); });

  auto h = std::make_shared<HandEyeArgs>();
  CLI::App* he = calibrate->add_subcommand(
      "hand-eye", "Camera pose from robot poses and target views (OpenCV calibrateHandEye)");
  he->add_option("--stations", h->stations,
                 "JSON list of {base_T_gripper, camera_T_target}: 4 x 4 row-major, metres")
      ->required();
  he->add_option("--setup", h->setup, "eye-to-hand (fixed head) or eye-in-hand")
      ->capture_default_str();
  he->add_option("--out", h->out, "result JSON to write")->capture_default_str();
  he->callback([h] { RunCalibrateHandEye(*h); });
}

}  // namespace cb::app
