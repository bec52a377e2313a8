// Writes the seed corpus of simple_message_fuzz (fuzz/corpus/simple_message/, docs/fuzzing.md):
// one frame of every message type, a state-stream burst (feedback + status) and a motion
// exchange. Usage: cb_fuzz_simple_message_seeds CORPUS_DIR

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "hardware/simple_message/simple_message.h"

namespace sm = cb::hardware::sm;

namespace {

void Write(const std::string& path, const std::vector<sm::Message>& messages) {
  std::ofstream out(path, std::ios::binary);
  for (const sm::Message& m : messages) {
    const std::vector<uint8_t> b = sm::Encode(m);
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = std::string(argv[1]) + "/simple_message/";
  sm::JointArray q{0.1f, -0.2f, 0.3f, 0.0f, 1.57f, -3.0f};
  sm::GroupPoint g0{0, sm::kValidAll, 0.5f, q, {}, {}}, g1{1, sm::kValidAll, 0.5f, q, {}, {}};
  const sm::Message status = sm::Topic(sm::RobotStatus{1, 0, 0, 0, 0, 2, 1});
  const sm::Message feedback =
      sm::Topic(sm::JointFeedback{0, sm::kValidTime | sm::kValidPosition, 1.0f, q, {}, {}});
  Write(dir + "joint_position.bin", {sm::Topic(sm::JointPosition{1, q})});
  Write(dir + "robot_status.bin", {status});
  Write(dir + "traj_pt_full.bin",
        {sm::Request(sm::JointTrajPtFull{0, 1, sm::kValidAll, 0.5f, q, q, {}})});
  Write(dir + "joint_feedback.bin", {feedback});
  Write(dir + "motion_ctrl.bin",
        {sm::Request(sm::MotionCtrl{0, 0, static_cast<int32_t>(sm::Command::kStartTrajMode), {}})});
  Write(dir + "motion_reply.bin",
        {sm::Reply(sm::MotionReply{0, 3, 14, static_cast<int32_t>(sm::Result::kInvalid),
                                   sm::subcode::kInvalidDataStartPos, {}},
                   sm::ReplyCode::kFailure)});
  Write(dir + "traj_pt_full_ex.bin", {sm::Request(sm::JointTrajPtFullEx{2, {g0, g1}})});
  Write(dir + "joint_feedback_ex.bin", {sm::Topic(sm::JointFeedbackEx{{g0, g1}})});
  Write(dir + "state_burst.bin", {feedback, status, feedback, sm::Topic(sm::JointFeedbackEx{{g0, g1}})});
  // the I/O port's requests and replies (gripper and touch)
  Write(dir + "io_exchange.bin",
        {sm::Request(sm::WriteSingleIo{10010, 1}),
         sm::Reply(sm::WriteSingleIoReply{static_cast<int32_t>(sm::IoResult::kSuccess)}),
         sm::Request(sm::ReadSingleIo{27010}),
         sm::Reply(sm::ReadSingleIoReply{1, static_cast<int32_t>(sm::IoResult::kSuccess)})});
  return 0;
}
