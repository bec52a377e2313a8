#include "perception/stereo/hand_eye.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <cmath>

#include "cell/error.h"

namespace cb::perception::stereo {
namespace {

bool Rigid(const Eigen::Isometry3d& t) {
  if (!t.matrix().allFinite()) return false;
  const Eigen::Matrix3d r = t.linear();
  return (r * r.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-6 && r.determinant() > 0;
}

}  // namespace

HandEyeResult CalibrateHandEye(const std::vector<HandEyeStation>& stations, HandEyeSetup setup) {
  if (stations.size() < 3)
    throw Error("hand-eye: " + std::to_string(stations.size()) +
                " stations; at least 3 with different orientations are needed");
  std::vector<cv::Mat> r_g, t_g, r_t, t_t;
  double max_turn = 0;
  for (size_t i = 0; i < stations.size(); ++i) {
    const HandEyeStation& s = stations[i];
    if (!Rigid(s.base_T_gripper) || !Rigid(s.camera_T_target))
      throw Error("hand-eye: station " + std::to_string(i) + " has a pose that is not rigid");
    // eye-to-hand: OpenCV's eye-in-hand solver with the base seen from the gripper
    const Eigen::Isometry3d g =
        setup == HandEyeSetup::kEyeToHand ? s.base_T_gripper.inverse() : s.base_T_gripper;
    cv::Mat R, t, Rt, tt;
    cv::eigen2cv(Eigen::Matrix3d(g.linear()), R);
    cv::eigen2cv(Eigen::Vector3d(g.translation()), t);
    cv::eigen2cv(Eigen::Matrix3d(s.camera_T_target.linear()), Rt);
    cv::eigen2cv(Eigen::Vector3d(s.camera_T_target.translation()), tt);
    r_g.push_back(R);
    t_g.push_back(t);
    r_t.push_back(Rt);
    t_t.push_back(tt);
    const Eigen::AngleAxisd turn(stations[0].base_T_gripper.linear().transpose() *
                                 s.base_T_gripper.linear());
    max_turn = std::max(max_turn, std::abs(turn.angle()));
  }
  if (max_turn < 0.1)
    throw Error("hand-eye: the gripper turned at most " + std::to_string(max_turn) +
                " rad between stations; turn it about two different axes (0.1 rad or more)");
  cv::Mat R, t;
  cv::calibrateHandEye(r_g, t_g, r_t, t_t, R, t, cv::CALIB_HAND_EYE_PARK);
  Eigen::Matrix3d Re;
  Eigen::Vector3d te;
  cv::cv2eigen(R, Re);
  cv::cv2eigen(t, te);
  HandEyeResult out;
  out.pose.linear() = Re;
  out.pose.translation() = te;
  if (!Rigid(out.pose)) throw Error("hand-eye: the solver gave no rigid pose (degenerate stations)");
  // the pose every station implies for the target in the frame it is fixed to
  std::vector<Eigen::Isometry3d> implied;
  for (const HandEyeStation& s : stations)
    implied.push_back(setup == HandEyeSetup::kEyeToHand
                          ? s.base_T_gripper.inverse() * out.pose * s.camera_T_target
                          : s.base_T_gripper * out.pose * s.camera_T_target);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : implied) mean += p.translation();
  mean /= static_cast<double>(implied.size());
  for (const auto& p : implied) {
    out.residual_m += (p.translation() - mean).norm() / implied.size();
    out.residual_rad +=
        Eigen::AngleAxisd(implied[0].linear().transpose() * p.linear()).angle() / implied.size();
  }
  return out;
}

}  // namespace cb::perception::stereo
