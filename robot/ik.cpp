#include "robot/ik.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace cb::robot {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// Rotation errors are weighted by this length [m/rad] so that the default tolerances
/// (1e-4 m, 1e-3 rad) weigh about the same in the least-squares cost.
constexpr double kRotationWeight = 0.1;
/// Largest joint step of one iteration [rad]: keeps the linearisation honest far from the goal.
constexpr double kMaxStep = 0.4;
/// Stall test of one start: measured on random targets (docs/robot.md), converging starts
/// shrink the cost by orders of magnitude within 20 iterations.
constexpr int kStallWindow = 20;
constexpr double kStallRatio = 0.5;

/// Pose error target - current: position [m], rotation vector [rad] (world frame).
Vector6d PoseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& t) {
  Vector6d e;
  e.head<3>() = target.translation() - t.translation();
  const Eigen::AngleAxisd aa(target.linear() * t.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

double Cost(const Vector6d& e) {
  return e.head<3>().squaredNorm() + kRotationWeight * kRotationWeight * e.tail<3>().squaredNorm();
}

struct Attempt {
  ArmJoints q{};
  Vector6d e = Vector6d::Zero();
  int iterations = 0;
  bool ok = false;
};

/// Levenberg-Marquardt damped least squares from `q`, joints projected onto their limits
/// after every step (a step that raises the cost is refused and the damping raised).
Attempt Descend(const RobotModel& m, int arm, const Eigen::Isometry3d& target, ArmJoints q,
                const IkOptions& o) {
  const auto& lim = m.arm(arm).limits;
  for (int i = 0; i < 6; ++i) q[i] = std::clamp(q[i], lim[i].lower, lim[i].upper);
  Attempt a;
  Eigen::Isometry3d t;
  Matrix6d j = m.Jacobian(arm, q, &t);
  Vector6d e = PoseError(target, t);
  double cost = Cost(e);
  double lambda = 1e-3;
  const Vector6d w =
      (Vector6d() << 1, 1, 1, kRotationWeight, kRotationWeight, kRotationWeight).finished();
  int it = 0;
  double window_cost = cost;
  for (; it < o.max_iterations; ++it) {
    if (e.head<3>().norm() < o.position_tolerance && e.tail<3>().norm() < o.rotation_tolerance) {
      a.ok = true;
      break;
    }
    // a start that stalls (cost down by less than kStallRatio over kStallWindow iterations)
    // is given up early: a fresh start is cheaper than crawling along a limit
    if (it > 0 && it % kStallWindow == 0) {
      if (cost > kStallRatio * window_cost) break;
      window_cost = cost;
    }
    const Matrix6d jw = w.asDiagonal() * j;
    const Vector6d ew = w.cwiseProduct(e);
    const Matrix6d jtj = jw.transpose() * jw;
    const Vector6d g = jw.transpose() * ew;
    bool improved = false;
    while (lambda < 1e8) {
      Matrix6d a_mat = jtj;
      a_mat.diagonal().array() += lambda;
      Vector6d dq = a_mat.ldlt().solve(g);
      const double big = dq.cwiseAbs().maxCoeff();
      if (big > kMaxStep) dq *= kMaxStep / big;
      ArmJoints qn = q;
      for (int i = 0; i < 6; ++i) qn[i] = std::clamp(q[i] + dq[i], lim[i].lower, lim[i].upper);
      Eigen::Isometry3d tn;
      const Matrix6d jn = m.Jacobian(arm, qn, &tn);
      const Vector6d en = PoseError(target, tn);
      const double cn = Cost(en);
      if (cn < cost) {
        q = qn;
        j = jn;
        e = en;
        cost = cn;
        lambda = std::max(lambda * 0.3, 1e-9);
        improved = true;
        break;
      }
      lambda *= 5.0;
    }
    if (!improved) break;  // a local minimum (often on a limit): the caller restarts
  }
  a.q = q;
  a.e = e;
  a.iterations = it;
  return a;
}

/// The deterministic starts tried after the caller's seed: the arm turned towards the target
/// with three elbow/wrist shapes (tool roughly down and forward), then home, then seeded random
/// configurations (fixed seed) when more restarts are asked for.
std::vector<ArmJoints> Starts(const RobotModel& m, int arm, const Eigen::Isometry3d& target,
                              int restarts) {
  const ArmModel& am = m.arm(arm);
  const Eigen::Vector3d p = m.BasePose(arm).inverse() * target.translation();
  const double s = std::atan2(p.y(), p.x());
  const double d = kPi / 180.0;
  std::vector<ArmJoints> starts = {
      {s, 30 * d, -20 * d, 0, 60 * d, 0},
      {s, 30 * d, -20 * d, kPi * 0.8, -30 * d, kPi * 0.8},  // the flipped wrist (R, B, T)
      {s, 10 * d, 30 * d, 0, 90 * d, 0},
      am.home,
      {s, 60 * d, -40 * d, 0, 45 * d, 0},
      {s, 10 * d, 30 * d, -kPi * 0.8, -30 * d, -kPi * 0.8},
      {s, -40 * d, 60 * d, 0, 120 * d, 0},  // leaning back, forearm up
      {s, 80 * d, -60 * d, 0, 10 * d, 0},   // far forward and down
  };
  std::mt19937_64 rng(20261214);
  while (static_cast<int>(starts.size()) < restarts) {
    ArmJoints q;
    for (int i = 0; i < 6; ++i)
      q[i] = std::uniform_real_distribution<double>(am.limits[i].lower, am.limits[i].upper)(rng);
    starts.push_back(q);
  }
  starts.resize(std::max(0, restarts));
  return starts;
}

/// An upper bound of the arm's reach from the base origin: the lengths of every link after S.
double ReachBound(const RobotModel& m, int arm) {
  const ArmJoints zero{};
  const auto poses = m.LinkPoses(arm, zero);
  double sum = 0;
  for (size_t k = 2; k < poses.size(); ++k)
    sum += (poses[k].translation() - poses[k - 1].translation()).norm();
  return sum;
}

}  // namespace

bool IkOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(position_tolerance > 0)) return fail("position_tolerance must be > 0");
  if (!(rotation_tolerance > 0)) return fail("rotation_tolerance must be > 0");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (restarts < 0) return fail("restarts must be >= 0");
  return true;
}

IkResult SolveIk(const RobotModel& model, int arm, const Eigen::Isometry3d& target,
                 const ArmJoints& seed, const IkOptions& options) {
  IkResult r;
  std::string why;
  if (!options.IsValid(&why)) {
    r.why = "invalid options: " + why;
    return r;
  }
  if (arm < 0 || arm >= model.ArmCount()) {
    r.why = "no arm " + std::to_string(arm);
    return r;
  }
  if (!target.matrix().allFinite()) {
    r.why = "unreachable: target pose is not finite";
    return r;
  }
  for (double v : seed) {
    if (!std::isfinite(v)) {
      r.why = "seed is not finite";
      return r;
    }
  }
  const Eigen::Vector3d p = target.translation() - model.BasePose(arm).translation();
  const double reach = ReachBound(model, arm);
  if (p.norm() > reach) {
    std::ostringstream s;
    s.precision(3);
    s << "unreachable: target " << p.norm() << " m from the arm's base, beyond its reach of "
      << reach << " m";
    r.why = s.str();
    return r;
  }
  // the seed first; the other starts are only made when it fails (most calls track a path)
  std::vector<ArmJoints> starts = {seed};
  Attempt best;
  double best_cost = INFINITY;
  int total = 0;
  for (size_t k = 0; k < starts.size(); ++k) {
    Attempt a = Descend(model, arm, target, starts[k], options);
    total += a.iterations;
    if (a.ok) {
      best = a;
      break;
    }
    if (Cost(a.e) < best_cost) {
      best_cost = Cost(a.e);
      best = a;
    }
    if (k == 0)
      for (const ArmJoints& s : Starts(model, arm, target, options.restarts)) starts.push_back(s);
  }
  r.q = best.q;
  r.iterations = total;
  r.position_error = best.e.head<3>().norm();
  r.rotation_error = best.e.tail<3>().norm();
  r.ok = best.ok;
  if (!r.ok) {
    std::ostringstream s;
    s.precision(3);
    s << "unreachable: IK did not converge from " << starts.size()
      << " starts (best position error " << r.position_error * 1000 << " mm, rotation error "
      << r.rotation_error << " rad";
    const auto& lim = model.arm(arm).limits;
    for (int i = 0; i < 6; ++i) {
      if (best.q[i] <= lim[i].lower + 1e-9 || best.q[i] >= lim[i].upper - 1e-9) {
        s << ", joint '" << model.arm(arm).joint_names[i] << "' at its limit";
        break;
      }
    }
    s << ")";
    r.why = s.str();
  }
  return r;
}

bool Reachable(const RobotModel& model, int arm, const Eigen::Isometry3d& target,
               const ArmJoints& seed, std::string* why) {
  IkResult r = SolveIk(model, arm, target, seed);
  if (!r.ok && why) *why = r.why;
  return r.ok;
}

}  // namespace cb::robot
