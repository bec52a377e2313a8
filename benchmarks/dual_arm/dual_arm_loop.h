#pragma once
// One dual-arm flattening trial (thesis 4.5.2, 4.6.2): capture -> parse -> decide (dual-arm
// policy with the robot planner) -> execute the RobotMotionActions on the cell -> repeat, until
// the garment is flat (every flattening distance < 0.5 cm), nothing is planable, the cell
// refuses, the cloth leaves the view, or the iteration cap. Each iteration is recorded (the
// wrinkle, grasp points, directions, distance, arms, Alg. 7 offsets, planning and grasp success,
// flatness, timings; docs/reports.md "Dual-arm trial records").

#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "cell/cell.h"
#include "perception/parse.h"
#include "policies/dual_arm/dual_arm_policy.h"
#include "robot/robot_model.h"

namespace cb::bench {

/// Parses one frame (any perception options); throws cb::Error on input it cannot handle.
using DualArmParseFn = std::function<perception::Parse(const Frame&)>;

/// Options of the loop.
struct DualArmLoopOptions {
  /// Actions at most. The thesis's largest RNI is 14 (Table 4.4, single arm, robot head) and 19
  /// with the Xtion; 20 bounds a trial without cutting any run the thesis reports.
  int max_iterations = 20;
  policies::DualArmOptions policy;
  bool keep_pictures = true;  ///< one Fig. 4.8-style picture per iteration
  /// Halt "out_of_view" once this many cloth pixels lie on the image border (as the flatten
  /// loop: flatness of the visible part no longer describes the cloth; < 0 = never).
  int max_border_pixels = 20;
  bool IsValid(std::string* why) const;
};

/// What one trial produced.
struct DualArmTrialResult {
  nlohmann::json record;          ///< the trial object (without suite and ids)
  std::vector<cv::Mat> pictures;  ///< CV_8UC3 per iteration (when keep_pictures)
};

/// Runs the loop. Never throws for a refused or failed action (recorded, the loop halts);
/// exceptions from capture or parsing propagate (the runner records a failed trial).
DualArmTrialResult RunDualArmLoop(Cell& cell, const robot::RobotModel& model,
                                  const DualArmParseFn& parse, const DualArmLoopOptions& options);

/// The decision as the iteration record's "decision" object.
nlohmann::json DecisionJson(const policies::DualArmDecision& d,
                            const std::vector<perception::Wrinkle>& wrinkles);

/// A thesis Fig. 4.8-style picture: the depth map (bone colour map, light = high), the chosen
/// wrinkle (red: the largest by volume whose flattening distance is at least the halting one)
/// and the next two largest by volume (orange, yellow), the grasp points (white
/// rings), the grasping directions (red arrows from the grasp point into the cloth) and the
/// pulling directions (blue arrows, 3x the pull, at least 20 px) of the arms used; a line of
/// text says what was decided.
cv::Mat PlannedPosesPicture(const Frame& frame, const std::vector<perception::Wrinkle>& wrinkles,
                            const policies::DualArmDecision& decision);

}  // namespace cb::bench
