#pragma once
// The dual-arm flattening policy (thesis 4.5.2, DecideDualArm) behind the Policy interface:
// halts when no wrinkle is seen or the garment is flat (thesis 4.6.2: every flattening
// distance < 0.5 cm), else plans one dual- or single-arm action (two motions: to the grasp and
// close; pull, release, leave and home). After an action whose grasp missed (a touch signal
// off) the next decision takes the next wrinkle by volume (DualArmOptions::wrinkle_rank).

#include "policies/dual_arm/dual_arm_policy.h"
#include "policies/policy.h"

namespace cb::policies {

class DualArmFlatteningPolicy : public Policy {
 public:
  explicit DualArmFlatteningPolicy(const DualArmOptions& options = {});
  /// "dual-arm" or "single-arm" (DualArmOptions::mode).
  std::string Name() const override;
  void Reset() override;
  Decision Decide(const Observation& observation) override;
  /// {"grasp_success": every arm used feels cloth after the first motion (closing)}.
  nlohmann::json Judge(const std::vector<Outcome>& outcomes) override;
  /// The last decision in full (for pictures).
  const DualArmDecision& last() const { return last_; }

 private:
  DualArmOptions options_;
  DualArmDecision last_;
  int missed_ = 0;  // consecutive actions whose grasp missed
};

/// The decision as the iteration record's decision details (docs/trials_format.md).
nlohmann::json DualArmDecisionJson(const DualArmDecision& d,
                                   const std::vector<perception::Wrinkle>& wrinkles);

}  // namespace cb::policies
