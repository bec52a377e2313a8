#include <gtest/gtest.h>

#include <limits>

#include "cell/cell.h"
#include "cell/error.h"

namespace cb {
namespace {

TEST(ActionTest, KindsHaveNames) {
  EXPECT_EQ(ActionKind(PullAction{}), "pull");
  EXPECT_EQ(ActionKind(GraspLiftDropAction{}), "grasp_lift_drop");
  EXPECT_EQ(ActionKind(SettleAction{}), "settle");
}

TEST(ActionTest, ValidationNamesTheField) {
  std::string why;
  PullAction pull;
  EXPECT_TRUE(ValidateAction(pull, &why));
  pull.displacement.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ValidateAction(pull, &why));
  EXPECT_EQ(why, "pull: displacement must be finite");
  GraspLiftDropAction g;
  g.speed = -1;
  EXPECT_FALSE(ValidateAction(g, &why));
  EXPECT_EQ(why, "grasp_lift_drop: speed must be positive");
  EXPECT_FALSE(ValidateAction(SettleAction{0.0}, &why));
  EXPECT_EQ(why, "settle: max_time must be positive");
}

// A cell that counts how often its backend is reached.
class CountingCell : public Cell {
 public:
  int calls = 0;
  DepthSensor& Sensor() override { throw Error("no sensor"); }
  std::string Name() const override { return "counting"; }

 protected:
  Outcome DoExecute(const Action&) override {
    ++calls;
    return {};
  }
};

TEST(ActionTest, CellRefusesInvalidActionsWithoutReachingTheBackend) {
  CountingCell cell;
  PullAction bad;
  bad.speed = 0;
  const Outcome o = cell.Execute(bad);
  EXPECT_EQ(o.status, OutcomeStatus::kRefused);
  EXPECT_EQ(o.reason, "pull: speed must be positive");
  EXPECT_EQ(cell.calls, 0);
  EXPECT_TRUE(cell.Execute(PullAction{}).ok());
  EXPECT_EQ(cell.calls, 1);
}

}  // namespace
}  // namespace cb
