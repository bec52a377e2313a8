#include "policies/policy.h"

#include <array>
#include <utility>

#include "cell/error.h"

namespace cb::policies {
namespace {

constexpr std::array<std::pair<HaltReason, const char*>, 18> kNames = {{
    {HaltReason::kNone, ""},
    {HaltReason::kOutOfView, "out_of_view"},
    {HaltReason::kMaxIterations, "max_iterations"},
    {HaltReason::kActionRefused, "action_refused"},
    {HaltReason::kActionFailed, "action_failed"},
    {HaltReason::kError, "error"},
    {HaltReason::kNoWrinkle, "no_wrinkle"},
    {HaltReason::kTarget, "target"},
    {HaltReason::kFlat, "flat"},
    {HaltReason::kNoAction, "no_action"},
    {HaltReason::kNoGeometry, "no_geometry"},
    {HaltReason::kNoRobot, "no_robot"},
    {HaltReason::kNoPlan, "no_plan"},
    {HaltReason::kSuccess, "success"},
    {HaltReason::kNoCandidates, "no_candidates"},
    {HaltReason::kNoPlannableCandidate, "no_plannable_candidate"},
    {HaltReason::kRetreatFailed, "retreat_failed"},
    {HaltReason::kMaxAttempts, "max_attempts"},
}};

}  // namespace

const char* HaltName(HaltReason reason) {
  for (const auto& [r, n] : kNames)
    if (r == reason && n) return n;
  return "";
}

HaltReason HaltFromName(const std::string& name) {
  std::string all;
  for (const auto& [r, n] : kNames) {
    if (!n) continue;
    if (name == n) return r;
    if (*n) all += std::string(all.empty() ? "" : ", ") + n;
  }
  throw Error("unknown halt reason '" + name + "' (expected one of: " + all + ")");
}

}  // namespace cb::policies
