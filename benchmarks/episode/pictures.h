#pragma once
// Pictures of decisions for strips and figures: depth maps with the chosen pull (single arm) or
// the planned poses (dual arm, thesis Fig. 4.8).

#include <opencv2/core.hpp>
#include <vector>

#include "cell/frame.h"
#include "perception/types.h"
#include "policies/dual_arm/dual_arm_policy.h"
#include "policies/flattening/single_arm.h"

namespace cb::bench {

/// A colour picture of the frame's depth (cloth region stretched to the colour map), with the
/// pull drawn as an arrow when given. Used for strips.
cv::Mat DepthPicture(const Frame& frame, const policies::SingleArmDecision* decision = nullptr);

/// The cloth's depth stretched to grey, CV_8U: near (high) bright, 255 x (hi - z) / (hi - lo) x
/// gain + offset over the cloth's depth range [lo, hi]; 0 off the cloth (mask) and at no data.
cv::Mat ClothDepthGrey(const Frame& frame, double gain, double offset);

/// First, middle and last pictures side by side with their iteration numbers.
cv::Mat PictureStrip(const std::vector<cv::Mat>& pictures);

/// A thesis Fig. 4.8-style picture: the depth map (bone colour map, light = high), the chosen
/// wrinkle (red: the largest by volume whose flattening distance is at least the halting one)
/// and the next two largest by volume (orange, yellow), the grasp points (white
/// rings), the grasping directions (red arrows from the grasp point into the cloth) and the
/// pulling directions (blue arrows, 3x the pull, at least 20 px) of the arms used; a line of
/// text says what was decided.
cv::Mat PlannedPosesPicture(const Frame& frame, const std::vector<perception::Wrinkle>& wrinkles,
                            const policies::DualArmDecision& decision);

}  // namespace cb::bench
