#include "robot/collision.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cb::robot {
namespace {

/// Height below which nothing of the table slab is modelled [m]: everything of the arm under
/// the table top and over its area counts as inside the table (legs, frame, the floor).
constexpr double kSlabDepth = 1.0;
/// Slack of the fingertip height test [m]: tool poses come from IK (1e-4 m tolerance) and a
/// finger's corners sit a few tenths of a millimetre lower when the gripper tilts by the IK's
/// rotation tolerance.
constexpr double kFingertipSlack = 5e-4;

/// "left_link_u" -> "left link_u" (arm, then the link without the arm prefix).
std::string Pretty(const std::string& link) {
  std::string s = link;
  const size_t p = s.find('_');
  if (p != std::string::npos) s[p] = ' ';
  return s;
}

/// The link name without its arm prefix ("left_link_u" -> "link_u").
std::string Suffix(const std::string& link) {
  const size_t p = link.find('_');
  return p == std::string::npos ? link : link.substr(p + 1);
}

bool IsFinger(const std::string& link) { return Suffix(link).rfind("finger", 0) == 0; }

/// Squared distance between segments p1-q1 and p2-q2 (closest points by clamped parameters).
double SegmentDistance2(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                        const Eigen::Vector3d& p2, const Eigen::Vector3d& q2) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double eps = 1e-18;
  double s = 0, t = 0;
  if (a <= eps && e <= eps) return r.squaredNorm();
  if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      // parallel segments (denom 0): any s works, take 0 and clamp t below
      s = denom > eps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p1 + s * d1 - (p2 + t * d2)).squaredNorm();
}

/// A shape as an oriented box: centre, axes (columns), half extents. Cylinders and spheres are
/// taken by their bounding boxes (conservative by at most (sqrt 2 - 1) r at the edges).
struct Obb {
  Eigen::Vector3d c;
  Eigen::Matrix3d r;
  Eigen::Vector3d h;
};

Obb ToObb(const VisualShape& s) {
  Obb o;
  o.c = s.pose.translation();
  o.r = s.pose.linear();
  switch (s.type) {
    case VisualShape::Type::kBox:
      o.h = 0.5 * s.size;
      break;
    case VisualShape::Type::kCylinder:
      o.h = Eigen::Vector3d(s.size.x(), s.size.x(), 0.5 * s.size.z());
      break;
    case VisualShape::Type::kSphere:
      o.h = Eigen::Vector3d::Constant(s.size.x());
      break;
  }
  return o;
}

/// Separating-axis test of an oriented box against an axis-aligned box (centre, half extents).
bool Overlaps(const Obb& b, const Eigen::Vector3d& ac, const Eigen::Vector3d& ah) {
  const Eigen::Matrix3d& r = b.r;  // columns: b's axes in the world (= a's) frame
  const Eigen::Matrix3d abs_r = r.cwiseAbs().array() + 1e-12;
  const Eigen::Vector3d t = b.c - ac;
  for (int i = 0; i < 3; ++i)  // a's axes
    if (std::abs(t[i]) > ah[i] + abs_r.row(i).dot(b.h)) return false;
  for (int j = 0; j < 3; ++j)  // b's axes
    if (std::abs(t.dot(r.col(j))) > abs_r.col(j).dot(ah) + b.h[j]) return false;
  for (int i = 0; i < 3; ++i) {  // cross products of a's axis i and b's axis j
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ah[i1] * abs_r(i2, j) + ah[i2] * abs_r(i1, j);
      const double rb = b.h[j1] * abs_r(i, j2) + b.h[j2] * abs_r(i, j1);
      const double d = std::abs(t[i2] * r(i1, j) - t[i1] * r(i2, j));
      if (d > ra + rb) return false;
    }
  }
  return true;
}

/// Whether two oriented boxes, each grown by `grow` on every side, overlap (separating axes in
/// a's frame).
bool ObbsOverlap(const Obb& a, const Obb& b, double grow) {
  Obb bl;
  bl.c = a.r.transpose() * (b.c - a.c);
  bl.r = a.r.transpose() * b.r;
  bl.h = b.h.array() + grow;
  return Overlaps(bl, Eigen::Vector3d::Zero(), a.h.array() + grow);
}

/// A pair of shapes with their bounding capsules: the capsules first (cheap), the boxes only
/// when the capsules cannot separate them.
bool PairCollides(const Capsule& x, const Capsule& y, const VisualShape& sx,
                  const VisualShape& sy, double clearance) {
  return CapsuleDistance(x, y) < clearance && BoxesWithin(sx, sy, clearance);
}

/// Roles of a link in the self-collision test (by its name without the arm prefix).
enum Role { kOther, kTip, kWrist, kForearm, kBase, kShoulder, kUpperArm };

Role RoleOf(const std::string& link) {
  const std::string s = Suffix(link);
  if (s == "gripper" || s == "finger_1" || s == "finger_2" || s == "link_t") return kTip;
  if (s == "link_b") return kWrist;
  if (s == "link_r") return kForearm;
  if (s == "base_link") return kBase;
  if (s == "link_s") return kShoulder;
  if (s == "link_l") return kUpperArm;
  return kOther;
}

/// Self-collision pairs within one arm: the wrist and gripper against the base, the S housing
/// and the upper arm; the forearm against the base. Neighbours within three joints are left
/// out: their capsules overlap by construction at the joints.
bool SelfPair(Role x, Role y) {
  auto one_way = [](Role p, Role q) {
    if (p == kTip) return q == kBase || q == kShoulder || q == kUpperArm;
    if (p == kWrist) return q == kBase || q == kShoulder;
    if (p == kForearm) return q == kBase;
    return false;
  };
  return one_way(x, y) || one_way(y, x);
}

}  // namespace

bool BoxesWithin(const VisualShape& a, const VisualShape& b, double clearance) {
  return ObbsOverlap(ToObb(a), ToObb(b), 0.5 * clearance);
}

double CapsuleDistance(const Capsule& x, const Capsule& y) {
  return std::sqrt(SegmentDistance2(x.a, x.b, y.a, y.b)) - x.radius - y.radius;
}

bool CollisionOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(clearance >= 0) || !std::isfinite(clearance)) return fail("clearance must be >= 0");
  if (!std::isfinite(fingertip_min_height)) return fail("fingertip_min_height must be finite");
  if (!(table_size_x > 0 && table_size_y > 0)) return fail("table size must be positive");
  for (const KeepOutBox& b : keep_out)
    if (!(b.min.allFinite() && b.max.allFinite() && (b.max - b.min).minCoeff() > 0))
      return fail("a keep-out box needs finite corners with min < max on every axis");
  return true;
}

bool InCollision(const RobotModel& model, const std::vector<ArmJoints>& q,
                 const CollisionOptions& options, std::string* why) {
  auto report = [&](const std::string& m) {
    if (why) *why = m;
    return true;
  };
  std::string bad;
  if (!options.IsValid(&bad)) return report("invalid collision options: " + bad);
  if (static_cast<int>(q.size()) != model.ArmCount()) {
    return report("expected " + std::to_string(model.ArmCount()) + " arm configurations, got " +
                  std::to_string(q.size()));
  }
  std::vector<std::vector<VisualShape>> shapes(q.size());
  std::vector<std::vector<Capsule>> caps(q.size());
  for (size_t arm = 0; arm < q.size(); ++arm) {
    for (double v : q[arm])
      if (!std::isfinite(v)) return report(model.arm(arm).name + " joints are not finite");
    shapes[arm] = model.CollisionShapes(static_cast<int>(arm), q[arm]);
    caps[arm] = model.CollisionCapsules(static_cast<int>(arm), q[arm]);  // same order
  }
  // arm against arm: every shape pair (links, gripper, fingers, base and pedestal), capsules
  // first, then the boxes of the pairs the capsules cannot separate
  for (size_t i = 0; i < q.size(); ++i) {
    for (size_t j = i + 1; j < q.size(); ++j) {
      for (size_t a = 0; a < caps[i].size(); ++a) {
        for (size_t b = 0; b < caps[j].size(); ++b) {
          if (PairCollides(caps[i][a], caps[j][b], shapes[i][a], shapes[j][b],
                            options.clearance))
            return report(Pretty(caps[i][a].link) + " vs " + Pretty(caps[j][b].link));
        }
      }
    }
  }
  // an arm against itself: links far apart along the chain
  for (size_t i = 0; i < q.size(); ++i) {
    std::vector<Role> roles;
    for (const Capsule& c : caps[i]) roles.push_back(RoleOf(c.link));
    for (size_t a = 0; a < caps[i].size(); ++a) {
      for (size_t b = a + 1; b < caps[i].size(); ++b) {
        if (!SelfPair(roles[a], roles[b])) continue;
        if (PairCollides(caps[i][a], caps[i][b], shapes[i][a], shapes[i][b], options.clearance))
          return report(Pretty(caps[i][a].link) + " vs " + Pretty(caps[i][b].link));
      }
    }
  }
  // the table: the exact boxes (cylinders by their boxes) against the slab under the top;
  // fingertips and tool0 may come down to fingertip_min_height instead
  const double hx = 0.5 * options.table_size_x, hy = 0.5 * options.table_size_y;
  const Eigen::Vector3d slab_c(0, 0, 0.5 * (options.clearance - kSlabDepth));
  const Eigen::Vector3d slab_h(hx, hy, 0.5 * (options.clearance + kSlabDepth));
  auto over_table = [&](const Eigen::Vector3d& p) {
    return std::abs(p.x()) <= hx && std::abs(p.y()) <= hy;
  };
  for (size_t i = 0; i < q.size(); ++i) {
    const int arm = static_cast<int>(i);
    for (const VisualShape& s : shapes[i]) {
      const std::string base = model.arm(arm).name + "_base_link";
      if (s.link == base) continue;  // the pedestal stands beside the table by design
      // keep-out boxes, grown by the clearance
      for (const KeepOutBox& b : options.keep_out) {
        const Eigen::Vector3d half =
            0.5 * (b.max - b.min) + Eigen::Vector3d::Constant(options.clearance);
        if (Overlaps(ToObb(s), 0.5 * (b.min + b.max), half))
          return report(Pretty(s.link) + " in the keep-out box '" + b.name + "'");
      }
      if (IsFinger(s.link)) {
        const Obb o = ToObb(s);
        for (int c = 0; c < 8; ++c) {
          const Eigen::Vector3d corner = o.c + o.r * Eigen::Vector3d((c & 1) ? o.h.x() : -o.h.x(),
                                                                     (c & 2) ? o.h.y() : -o.h.y(),
                                                                     (c & 4) ? o.h.z() : -o.h.z());
          if (corner.z() < options.fingertip_min_height - kFingertipSlack && over_table(corner)) {
            std::ostringstream m;
            m << Pretty(s.link) << " below the fingertip height " << options.fingertip_min_height
              << " m over the table";
            return report(m.str());
          }
        }
        continue;
      }
      if (Overlaps(ToObb(s), slab_c, slab_h)) return report(Pretty(s.link) + " vs table");
    }
    const Eigen::Vector3d tool = model.ForwardKinematics(arm, q[i]).translation();
    if (tool.z() < options.fingertip_min_height - kFingertipSlack && over_table(tool)) {
      std::ostringstream m;
      m << model.arm(arm).name << " tool0 below the fingertip height "
        << options.fingertip_min_height << " m over the table";
      return report(m.str());
    }
  }
  return false;
}

}  // namespace cb::robot
