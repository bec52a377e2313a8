#pragma once
// The single-arm pull (thesis 3.6) behind the Policy interface: halts when perception finds no
// wrinkle or the global-flatness target is reached, else one pull per decision
// (DecideSingleArmPull), or halts "no_action" when no pull can be made.

#include <optional>

#include "policies/flattening/single_arm.h"
#include "policies/policy.h"

namespace cb::policies {

struct SingleArmPolicyOptions {
  SingleArmOptions pull;
  /// Halt once global flatness [%] reaches this; empty = never (run to no wrinkle / the cap,
  /// as thesis Fig. 3.11, so that RNI to 50 % can be read off the whole curve).
  std::optional<double> flatness_target;
  bool IsValid(std::string* why) const;
};

class SingleArmPullPolicy : public Policy {
 public:
  explicit SingleArmPullPolicy(const SingleArmPolicyOptions& options = {});
  std::string Name() const override { return "single-arm-pull"; }
  void Reset() override { last_ = {}; }
  Decision Decide(const Observation& observation) override;
  /// The last pull decision in full (for pictures); empty before the first one.
  const SingleArmDecision& last() const { return last_; }

 private:
  SingleArmPolicyOptions options_;
  SingleArmDecision last_;
};

}  // namespace cb::policies
