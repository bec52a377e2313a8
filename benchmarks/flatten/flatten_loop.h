#pragma once
// One flattening trial (thesis 3.6-3.7): capture -> perceive -> flatness -> decide -> act, until
// no wrinkle is detected, a global-flatness target is reached, or the iteration cap.

#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "cell/cell.h"
#include "perception/types.h"
#include "policies/flattening/single_arm.h"

namespace cb::bench {

/// What the loop needs from perception for one frame (any method).
struct Perceived {
  std::vector<perception::Wrinkle> wrinkles;
  double global_flatness_raw = 0;  ///< entropy (nats), lower = flatter
  double global_flatness = 0;      ///< normalised [%]
  double local_flatness_raw = 0;   ///< score of the largest wrinkle, 0 when none
  double local_flatness = 100;     ///< normalised [%]
  double coverage = 0;             ///< visible cloth area / flat cloth area
  nlohmann::json stage_ms = nlohmann::json::object();  ///< per-stage timings [ms]
  double flatness_ms = 0;          ///< time of the flatness part [ms]
};

/// Perceives one frame; throws cb::Error on input it cannot handle.
using PerceiveFn = std::function<Perceived(const Frame&)>;

struct FlattenLoopOptions {
  int max_iterations = 30;  ///< actions at most (issue default; thesis ran "till no wrinkle")
  /// Halt once global flatness [%] reaches this; empty = never (run to no wrinkle / the cap,
  /// as thesis Fig. 3.11, so that RNI to 50 % can be read off the whole curve).
  std::optional<double> flatness_target;
  policies::SingleArmOptions policy;
  bool keep_pictures = true;  ///< keep a small depth picture per iteration (for strips)
  /// Halt ("out_of_view") once this many cloth pixels lie on the image's outermost rows and
  /// columns: the pulls have walked the cloth out of the camera's view, and flatness of the
  /// visible part no longer describes the cloth (20 px ~ 4 cm of edge at 1 m; < 0 = never).
  int max_border_pixels = 20;

  bool IsValid(std::string* why) const;
};

struct FlattenTrialResult {
  nlohmann::json record;          ///< the trial object of docs/trials_format.md (minus ids)
  std::vector<cv::Mat> pictures;  ///< CV_8UC3 per iteration (when keep_pictures)
};

/// Runs the loop on `cell`. Never throws for a failing action (it is recorded); exceptions from
/// perception or capture propagate (the runner records them as a failed trial).
FlattenTrialResult RunFlattenLoop(Cell& cell, const PerceiveFn& perceive,
                                  const FlattenLoopOptions& options);

/// A colour picture of the frame's depth (cloth region stretched to the colour map), with the
/// pull drawn as an arrow when given. Used for strips.
cv::Mat DepthPicture(const Frame& frame, const policies::SingleArmDecision* decision = nullptr);

/// The cloth's depth stretched to grey, CV_8U: near (high) bright, 255 x (hi - z) / (hi - lo) x
/// gain + offset over the cloth's depth range [lo, hi]; 0 off the cloth (mask) and at no data.
cv::Mat ClothDepthGrey(const Frame& frame, double gain, double offset);

/// Cloth pixels (mask, or finite depth without a mask) on the image's outermost rows/columns.
int ClothPixelsOnImageBorder(const Frame& frame);

/// First, middle and last pictures side by side with their iteration numbers.
cv::Mat PictureStrip(const std::vector<cv::Mat>& pictures);

}  // namespace cb::bench
