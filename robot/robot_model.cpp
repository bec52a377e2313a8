#include "robot/robot_model.h"

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "cell/data_dir.h"
#include "cell/error.h"

namespace cb::robot {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// One primitive of a link, in the link frame.
struct Shape {
  VisualShape::Type type = VisualShape::Type::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // as VisualShape::size
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
};

struct LinkGeom {
  std::string name;
  std::vector<Shape> visual, collision;
};

/// A joint between two links: parent_T_child = origin * motion(q).
struct Segment {
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  int joint = -1;  // index into the arm's six joints, -1 when fixed
};

/// A link hanging off the chain (the fingers): its pose needs the gripper opening.
struct Attached {
  int parent = 0;  // index into chain links (< chain.size() + 1) or earlier attached links
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  enum class Kind { kFixed, kPrismatic, kRevolute } kind = Kind::kFixed;
  double lower = 0, upper = 0, multiplier = 1, offset = 0;
  bool mimic = false;
  LinkGeom geom;
};

struct ArmData {
  ArmModel model;
  Eigen::Isometry3d world_T_base = Eigen::Isometry3d::Identity();
  std::vector<Segment> chain;      // chain[k]: link k -> link k + 1; link 0 is the base
  std::vector<LinkGeom> links;     // chain.size() + 1 entries
  std::vector<Attached> attached;  // in parent-before-child order
};

Eigen::Isometry3d ToEigen(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

Eigen::Isometry3d Motion(const Segment& s, double q) {
  Eigen::Isometry3d m = s.origin;
  if (s.joint >= 0) m.rotate(Eigen::AngleAxisd(q, s.axis));
  return m;
}

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw Error(path + ": " + what);
}

/// Resolves a mesh URI relative to the URDF's folder; throws for what we cannot resolve.
std::string ResolveMesh(const std::string& urdf_path, const std::string& link,
                        const std::string& uri) {
  if (uri.rfind("package://", 0) == 0)
    Fail(urdf_path, "link '" + link + "': mesh '" + uri + "': package:// URIs are not supported");
  std::string file = uri.rfind("file://", 0) == 0 ? uri.substr(7) : uri;
  std::filesystem::path p(file);
  if (p.is_relative()) p = std::filesystem::path(urdf_path).parent_path() / p;
  return p.lexically_normal().string();
}

/// Checks the XML itself before urdfdom sees it, so that the errors name the element: urdfdom
/// only logs its reasons and returns nothing.
void PreCheck(const std::string& path, const std::string& text) {
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  if (doc.Error()) {
    std::ostringstream m;
    m << "malformed XML at line " << doc.ErrorRow() << ", column " << doc.ErrorCol() << ": "
      << doc.ErrorDesc();
    Fail(path, m.str());
  }
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) Fail(path, "no <robot> element");
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const char* type = j->Attribute("type");
    std::string n = name ? name : "?";
    if (!type) Fail(path, "joint '" + n + "': missing type");
    std::string t = type;
    if (t != "revolute" && t != "prismatic") continue;
    const TiXmlElement* limit = j->FirstChildElement("limit");
    if (!limit) Fail(path, "joint '" + n + "': missing <limit>");
    for (const char* attr : {"lower", "upper", "velocity", "effort"}) {
      if (!limit->Attribute(attr))
        Fail(path, "joint '" + n + "': <limit> has no '" + std::string(attr) + "'");
    }
  }
  for (const TiXmlElement* l = robot->FirstChildElement("link"); l;
       l = l->NextSiblingElement("link")) {
    const char* name = l->Attribute("name");
    std::string n = name ? name : "?";
    for (const char* kind : {"visual", "collision"}) {
      for (const TiXmlElement* v = l->FirstChildElement(kind); v; v = v->NextSiblingElement(kind)) {
        const TiXmlElement* g = v->FirstChildElement("geometry");
        const TiXmlElement* mesh = g ? g->FirstChildElement("mesh") : nullptr;
        if (!mesh) continue;
        const char* file = mesh->Attribute("filename");
        if (!file) Fail(path, "link '" + n + "': <mesh> without filename");
        std::string resolved = ResolveMesh(path, n, file);
        if (!std::filesystem::is_regular_file(resolved))
          Fail(path, "link '" + n + "': mesh file '" + resolved + "' not found");
      }
    }
  }
}

/// A mesh stands in as its bounding box (in the mesh frame, scaled): our checks and renderer
/// use primitives only.
Shape MeshBox(const std::string& path, const std::string& link, const urdf::Mesh& mesh,
              const Eigen::Isometry3d& origin) {
  const std::string file = ResolveMesh(path, link, mesh.filename);
  const aiScene* scene = aiImportFile(file.c_str(), aiProcess_JoinIdenticalVertices);
  if (!scene)
    Fail(path, "link '" + link + "': mesh '" + file + "' could not be read: " + aiGetErrorString());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      Eigen::Vector3d p(am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  aiReleaseImport(scene);
  if (!(lo.array() <= hi.array()).all())
    Fail(path, "link '" + link + "': mesh '" + file + "' has no vertices");
  Eigen::Vector3d scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
  Shape s;
  s.type = VisualShape::Type::kBox;
  s.size = ((hi - lo).cwiseProduct(scale)).cwiseAbs();
  s.origin = origin;
  s.origin.translate(0.5 * (hi + lo).cwiseProduct(scale));
  return s;
}

Shape ToShape(const std::string& path, const std::string& link, const urdf::Geometry& g,
              const urdf::Pose& pose) {
  Shape s;
  s.origin = ToEigen(pose);
  switch (g.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(g);
      s.type = VisualShape::Type::kBox;
      s.size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      s.type = VisualShape::Type::kCylinder;
      s.size = Eigen::Vector3d(c.radius, c.radius, c.length);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& c = static_cast<const urdf::Sphere&>(g);
      s.type = VisualShape::Type::kSphere;
      s.size = Eigen::Vector3d::Constant(c.radius);
      break;
    }
    case urdf::Geometry::MESH:
      return MeshBox(path, link, static_cast<const urdf::Mesh&>(g), s.origin);
  }
  return s;
}

LinkGeom ReadGeom(const std::string& path, const urdf::Link& l) {
  LinkGeom g;
  g.name = l.name;
  for (const auto& v : l.visual_array)
    if (v && v->geometry) g.visual.push_back(ToShape(path, l.name, *v->geometry, v->origin));
  for (const auto& c : l.collision_array)
    if (c && c->geometry) g.collision.push_back(ToShape(path, l.name, *c->geometry, c->origin));
  return g;
}

/// world_T_link of a link whose path to the root has fixed joints only; false otherwise.
bool FixedPose(const urdf::Link& link, Eigen::Isometry3d* pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const urdf::Link* l = &link;
  while (l->parent_joint) {
    if (l->parent_joint->type != urdf::Joint::FIXED) return false;
    t = ToEigen(l->parent_joint->parent_to_joint_origin_transform) * t;
    l = l->getParent().get();
    if (!l) break;
  }
  *pose = t;
  return true;
}

VisualShape Posed(const Shape& s, const Eigen::Isometry3d& world_T_link, const std::string& link) {
  VisualShape v;
  v.type = s.type;
  v.size = s.size;
  v.pose = world_T_link * s.origin;
  v.link = link;
  return v;
}

/// The capsule bounding a primitive: along the box's longest side (radius = half diagonal of
/// the cross-section), along a cylinder's axis, or a sphere as a point with a radius.
Capsule Bound(const VisualShape& s) {
  Capsule c;
  c.link = s.link;
  const Eigen::Vector3d centre = s.pose.translation();
  if (s.type == VisualShape::Type::kSphere) {
    c.a = c.b = centre;
    c.radius = s.size.x();
    return c;
  }
  int k = 2;
  if (s.type == VisualShape::Type::kBox) s.size.maxCoeff(&k);
  Eigen::Vector3d half = 0.5 * s.size;
  const Eigen::Vector3d axis = s.pose.linear().col(k);
  double along = s.type == VisualShape::Type::kBox ? half[k] : half.z();
  c.radius = s.type == VisualShape::Type::kBox ? std::hypot(half[(k + 1) % 3], half[(k + 2) % 3])
                                               : s.size.x();
  c.a = centre - along * axis;
  c.b = centre + along * axis;
  return c;
}

}  // namespace

struct RobotModel::Data {
  std::string path;
  std::vector<ArmData> arms;
  GripperGeometry gripper;
  Eigen::Isometry3d head = Eigen::Isometry3d::Identity();
  std::vector<VisualShape> fixed_visuals;
};

namespace {

/// Extracts arm `side` ("left", "right"): the chain <side>_base_link -> <side>_tool0.
ArmData ReadArm(const std::string& path, const urdf::ModelInterface& m, const std::string& side,
                std::map<std::string, bool>* claimed) {
  ArmData arm;
  arm.model.name = side;
  const std::string base_name = side + "_base_link", tool_name = side + "_tool0";
  auto base = m.getLink(base_name);
  auto tool = m.getLink(tool_name);
  if (!base) Fail(path, "link '" + base_name + "' not found");
  if (!tool) Fail(path, "link '" + tool_name + "' not found");
  if (!FixedPose(*base, &arm.world_T_base))
    Fail(path, "link '" + base_name + "' must be fixed to the root");
  // walk from tool0 up to the base
  std::vector<urdf::LinkConstSharedPtr> up;
  for (urdf::LinkConstSharedPtr l = tool; l; l = l->getParent()) {
    up.push_back(l);
    if (l->name == base_name) break;
  }
  if (up.back()->name != base_name)
    Fail(path, "arm '" + side + "': '" + tool_name + "' does not descend from '" + base_name + "'");
  std::reverse(up.begin(), up.end());
  int revolute = 0;
  for (size_t k = 1; k < up.size(); ++k) {
    const urdf::Joint& j = *up[k]->parent_joint;
    Segment s;
    s.origin = ToEigen(j.parent_to_joint_origin_transform);
    if (j.type == urdf::Joint::REVOLUTE) {
      Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
      if (axis.norm() < 1e-9) Fail(path, "joint '" + j.name + "': zero axis");
      s.axis = axis.normalized();
      s.joint = revolute++;
      if (revolute <= 6) {
        arm.model.joint_names.push_back(j.name);
        JointLimit lim;
        lim.lower = j.limits->lower;
        lim.upper = j.limits->upper;
        lim.velocity = j.limits->velocity;
        lim.effort = j.limits->effort;
        if (!(lim.lower < lim.upper) || !(lim.velocity > 0))
          Fail(path, "joint '" + j.name + "': <limit> needs lower < upper and velocity > 0");
        arm.model.limits.push_back(lim);
      }
    } else if (j.type != urdf::Joint::FIXED) {
      Fail(path, "arm '" + side + "': joint '" + j.name +
                     "' is not revolute (the arm chain must be six revolute joints)");
    }
    arm.chain.push_back(s);
  }
  if (revolute != 6) {
    Fail(path, "arm '" + side + "': chain '" + base_name + "' -> '" + tool_name + "' has " +
                   std::to_string(revolute) + " revolute joints, expected 6");
  }
  std::map<std::string, int> index;
  for (size_t k = 0; k < up.size(); ++k) {
    arm.links.push_back(ReadGeom(path, *up[k]));
    arm.model.link_names.push_back(up[k]->name);
    index[up[k]->name] = static_cast<int>(k);
    (*claimed)[up[k]->name] = true;
  }
  // links hanging off the moving chain (fingers), breadth first: parents before children
  for (size_t k = 1; k < up.size(); ++k) {
    std::vector<urdf::LinkConstSharedPtr> todo;
    for (const auto& c : up[k]->child_links)
      if (!index.count(c->name)) todo.push_back(c);
    for (size_t t = 0; t < todo.size(); ++t) {
      const urdf::Link& l = *todo[t];
      const urdf::Joint& j = *l.parent_joint;
      Attached a;
      a.parent = index.at(j.parent_link_name);
      a.origin = ToEigen(j.parent_to_joint_origin_transform);
      Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
      if (j.type != urdf::Joint::FIXED && axis.norm() < 1e-9)
        Fail(path, "joint '" + j.name + "': zero axis");
      if (j.type != urdf::Joint::FIXED) a.axis = axis.normalized();
      a.kind = j.type == urdf::Joint::FIXED       ? Attached::Kind::kFixed
               : j.type == urdf::Joint::PRISMATIC ? Attached::Kind::kPrismatic
                                                  : Attached::Kind::kRevolute;
      if (j.limits) {
        a.lower = j.limits->lower;
        a.upper = j.limits->upper;
      }
      if (j.mimic) {
        a.mimic = true;
        a.multiplier = j.mimic->multiplier;
        a.offset = j.mimic->offset;
      }
      a.geom = ReadGeom(path, l);
      index[l.name] = static_cast<int>(up.size() + arm.attached.size());
      (*claimed)[l.name] = true;
      arm.attached.push_back(a);
      for (const auto& c : l.child_links) todo.push_back(c);
    }
  }
  // homes (docs/robot.md): S turned outwards by 90 deg (arm beside its pedestal, away from the
  // table and the camera's view), upper arm vertical, forearm horizontal, B = 90 deg (gripper
  // pointing down); clamped into the URDF's limits.
  const double s = side == "left" ? kPi / 2 : -kPi / 2;
  arm.model.home = {s, 0.0, 0.0, 0.0, kPi / 2, 0.0};
  for (int i = 0; i < 6; ++i) {
    arm.model.home[i] =
        std::clamp(arm.model.home[i], arm.model.limits[i].lower, arm.model.limits[i].upper);
  }
  return arm;
}

}  // namespace

RobotModel RobotModel::LoadUrdf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot open the URDF file");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  PreCheck(path, text);
  urdf::ModelInterfaceSharedPtr m = urdf::parseURDF(text);
  if (!m) Fail(path, "urdfdom rejected the URDF (its reason is in the log above)");

  auto data = std::make_shared<Data>();
  data->path = path;
  std::map<std::string, bool> claimed;
  for (const std::string side : {"left", "right"})
    data->arms.push_back(ReadArm(path, *m, side, &claimed));

  auto head = m->getLink("head");
  if (!head) Fail(path, "link 'head' (the camera frame) not found");
  if (!FixedPose(*head, &data->head)) Fail(path, "link 'head' must be fixed to the root");

  std::vector<urdf::LinkSharedPtr> links;
  m->getLinks(links);  // sorted by name (std::map): deterministic order
  for (const auto& l : links) {
    Eigen::Isometry3d pose;
    if (FixedPose(*l, &pose)) {
      LinkGeom g = ReadGeom(path, *l);
      for (const Shape& s : g.visual) data->fixed_visuals.push_back(Posed(s, pose, l->name));
    } else if (!claimed.count(l->name)) {
      Fail(path, "link '" + l->name + "' moves but belongs to neither arm");
    }
  }

  // the gripper's dimensions from the left arm's first finger (defaults when absent)
  for (const Attached& a : data->arms[0].attached) {
    if (a.kind != Attached::Kind::kPrismatic || a.mimic) continue;
    data->gripper.max_opening = 2.0 * a.upper;
    for (const Shape& s : a.geom.collision) {
      if (s.type != VisualShape::Type::kBox) continue;
      data->gripper.finger_thickness = s.size.x();
      data->gripper.finger_width = s.size.y();
      data->gripper.finger_length = s.size.z();
      break;
    }
    break;
  }

  RobotModel model;
  model.data_ = std::move(data);
  return model;
}

RobotModel RobotModel::LoadDefault() {
  return LoadUrdf(DataPath("urdf/clopema.urdf"));
}

namespace {

/// A default-constructed model has no data: using it is a programming error, reported.
template <typename D>
const D& Loaded(const std::shared_ptr<const D>& d) {
  if (!d) throw Error("RobotModel: not loaded (use LoadUrdf or LoadDefault)");
  return *d;
}

}  // namespace

int RobotModel::ArmCount() const { return data_ ? static_cast<int>(data_->arms.size()) : 0; }

const ArmModel& RobotModel::arm(int i) const {
  const Data& d = Loaded(data_);
  if (i < 0 || i >= ArmCount()) throw Error("RobotModel: no arm " + std::to_string(i));
  return d.arms[i].model;
}

const GripperGeometry& RobotModel::gripper() const { return Loaded(data_).gripper; }

Eigen::Isometry3d RobotModel::HeadPose() const { return Loaded(data_).head; }

Eigen::Isometry3d RobotModel::BasePose(int arm) const {
  this->arm(arm);
  return data_->arms[arm].world_T_base;
}

namespace {

/// world_T_link for the chain links (base first).
void ChainPoses(const ArmData& a, const ArmJoints& q, std::vector<Eigen::Isometry3d>* out) {
  out->resize(a.chain.size() + 1);
  (*out)[0] = a.world_T_base;
  for (size_t k = 0; k < a.chain.size(); ++k) {
    const Segment& s = a.chain[k];
    (*out)[k + 1] = (*out)[k] * Motion(s, s.joint >= 0 ? q[s.joint] : 0.0);
  }
}

/// world_T_link for chain links then attached links (fingers at `opening`).
void AllPoses(const ArmData& a, const ArmJoints& q, double opening,
              std::vector<Eigen::Isometry3d>* out) {
  ChainPoses(a, q, out);
  // every prismatic finger joint is half the opening (clamped); a mimic joint follows the
  // last non-mimic one
  double master = 0.5 * opening;
  for (const Attached& t : a.attached) {
    Eigen::Isometry3d m = t.origin;
    if (t.kind == Attached::Kind::kPrismatic) {
      double v = t.multiplier * master + t.offset;
      if (!t.mimic) v = master = std::clamp(0.5 * opening, t.lower, t.upper);
      m.translate(v * t.axis);
    }
    out->push_back((*out)[t.parent] * m);
  }
}

}  // namespace

Eigen::Isometry3d RobotModel::ForwardKinematics(int arm, const ArmJoints& q) const {
  this->arm(arm);
  const ArmData& a = data_->arms[arm];
  Eigen::Isometry3d t = a.world_T_base;
  for (const Segment& s : a.chain) t = t * Motion(s, s.joint >= 0 ? q[s.joint] : 0.0);
  return t;
}

Eigen::Matrix<double, 6, 6> RobotModel::Jacobian(int arm, const ArmJoints& q,
                                                 Eigen::Isometry3d* tool) const {
  this->arm(arm);
  const ArmData& a = data_->arms[arm];
  Eigen::Vector3d axes[6], points[6];
  Eigen::Isometry3d t = a.world_T_base;
  for (const Segment& s : a.chain) {
    t = t * s.origin;
    if (s.joint >= 0) {
      axes[s.joint] = t.linear() * s.axis;
      points[s.joint] = t.translation();
      t.rotate(Eigen::AngleAxisd(q[s.joint], s.axis));
    }
  }
  Eigen::Matrix<double, 6, 6> j;
  for (int i = 0; i < 6; ++i) {
    j.block<3, 1>(0, i) = axes[i].cross(t.translation() - points[i]);
    j.block<3, 1>(3, i) = axes[i];
  }
  if (tool) *tool = t;
  return j;
}

std::vector<Eigen::Isometry3d> RobotModel::LinkPoses(int arm, const ArmJoints& q) const {
  this->arm(arm);
  std::vector<Eigen::Isometry3d> poses;
  ChainPoses(data_->arms[arm], q, &poses);
  return poses;
}

std::vector<VisualShape> RobotModel::CollisionShapes(int arm, const ArmJoints& q) const {
  this->arm(arm);
  const ArmData& a = data_->arms[arm];
  std::vector<Eigen::Isometry3d> poses;
  AllPoses(a, q, data_->gripper.max_opening, &poses);
  std::vector<VisualShape> out;
  for (size_t k = 0; k < a.links.size(); ++k)
    for (const Shape& s : a.links[k].collision) out.push_back(Posed(s, poses[k], a.links[k].name));
  for (size_t k = 0; k < a.attached.size(); ++k) {
    const LinkGeom& g = a.attached[k].geom;
    for (const Shape& s : g.collision) out.push_back(Posed(s, poses[a.links.size() + k], g.name));
  }
  return out;
}

std::vector<Capsule> RobotModel::CollisionCapsules(int arm, const ArmJoints& q) const {
  std::vector<Capsule> out;
  for (const VisualShape& s : CollisionShapes(arm, q)) out.push_back(Bound(s));
  return out;
}

std::vector<VisualShape> RobotModel::VisualShapes(int arm, const ArmJoints& q,
                                                  double opening) const {
  this->arm(arm);
  const ArmData& a = data_->arms[arm];
  std::vector<Eigen::Isometry3d> poses;
  AllPoses(a, q, opening, &poses);
  std::vector<VisualShape> out;
  // the base link is fixed: FixedVisualShapes has it
  for (size_t k = 1; k < a.links.size(); ++k)
    for (const Shape& s : a.links[k].visual) out.push_back(Posed(s, poses[k], a.links[k].name));
  for (size_t k = 0; k < a.attached.size(); ++k) {
    const LinkGeom& g = a.attached[k].geom;
    for (const Shape& s : g.visual) out.push_back(Posed(s, poses[a.links.size() + k], g.name));
  }
  return out;
}

std::vector<VisualShape> RobotModel::FixedVisualShapes() const {
  return Loaded(data_).fixed_visuals;
}

bool RobotModel::WithinLimits(int arm, const ArmJoints& q, std::string* why) const {
  const ArmModel& m = this->arm(arm);
  for (int i = 0; i < 6; ++i) {
    const JointLimit& l = m.limits[i];
    if (!(q[i] >= l.lower - 1e-9 && q[i] <= l.upper + 1e-9)) {
      if (why) {
        std::ostringstream s;
        s << "joint '" << m.joint_names[i] << "' at " << q[i] << " rad is outside [" << l.lower
          << ", " << l.upper << "]";
        *why = s.str();
      }
      return false;
    }
  }
  return true;
}

}  // namespace cb::robot
