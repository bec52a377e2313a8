#pragma once
// The one episode loop (thesis Fig. 3.2, 4.3): capture -> perceive -> decide ->
// act -> record, for every suite and every cell. The loop owns what no policy should decide:
// the action budget, the camera-border check, refused and failed actions, the records and
// their timings; the policy owns the task (when it is done, what to do next).

#include <functional>
#include <optional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "benchmarks/episode/episode_record.h"
#include "cell/cell.h"
#include "perception/parse.h"
#include "policies/policy.h"

namespace cb::bench {

/// Parses one frame (any method and options); throws cb::Error for input it cannot handle.
using Perceiver = std::function<perception::Parse(const Frame&)>;

/// A picture of one decision: the frame, its parse, the policy's decision (null when the loop
/// halted without asking the policy) and the halt that ends the episode here (kNone: it goes on).
using PictureFn = std::function<cv::Mat(const Frame&, const perception::Parse&,
                                        const policies::Decision*, policies::HaltReason)>;

struct EpisodeOptions {
  /// Decisions that may act, at most; then the policy may only halt, and the loop ends
  /// "max_iterations".
  int max_iterations = 30;
  /// Halt "out_of_view" once this many cloth pixels lie on the image's outermost rows and
  /// columns: the cloth has left the camera's view, and flatness of the visible part no longer
  /// describes it (20 px ~ 4 cm of edge at 1 m; < 0 = never).
  int max_border_pixels = 20;
  PictureFn picture;  ///< empty: no pictures
  /// The referee judging the cloth at every iteration (cells with ground truth); empty: none.
  std::optional<RefereeOptions> referee = RefereeOptions{};
  bool IsValid(std::string* why) const;
};

struct EpisodeResult {
  EpisodeRecord record;           ///< identity fields (suite, trial_id, ...) left to the caller
  std::vector<cv::Mat> pictures;  ///< one per decision (when options.picture is set)
};

/// Runs one episode. Never throws for a refused or failed action (recorded; the episode ends);
/// exceptions from capture, perception or invalid options propagate (the trial runner records
/// them as a failed trial).
EpisodeResult RunEpisode(Cell& cell, const Perceiver& perceive, policies::Policy& policy,
                         const EpisodeOptions& options);

/// Cloth pixels (mask, or finite depth without a mask) on the image's outermost rows/columns.
int ClothPixelsOnImageBorder(const Frame& frame);

/// The parse's figures as recorded per iteration (border pixels of `frame` included).
PerceptionRecord SummarisePerception(const Frame& frame, const perception::Parse& parse);

}  // namespace cb::bench
