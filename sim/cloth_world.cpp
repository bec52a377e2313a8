#include "sim/cloth_world.h"

#include <BulletSoftBody/btDefaultSoftBodySolver.h>
#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "cell/error.h"
#include "sim/cloth_topology.h"
#include "sim/layer_contact.h"

namespace cb::sim {
namespace {

bool Fail(std::string* why, const std::string& m) {
  if (why) *why = m;
  return false;
}

bool Positive(double v) { return std::isfinite(v) && v > 0; }

// Table slab thickness [m]: only its top face matters; thick enough that the sparse SDF sees a
// solid below the cloth.
constexpr double kTableThickness = 0.1;

// A link's length beyond this multiple of its rest length means the solver blew up (cloth
// stretches a few per cent in normal use).
constexpr double kTornStretch = 3.0;

// A node deeper than this below the table top came from below the edge: not projected up.
constexpr float kBelowEdge = 0.02f;

// Fraction of nodes far below the table top at which the cloth counts as having left the table.
constexpr double kOffTableFraction = 0.25;

TriangleMesh MakeBox(const Eigen::Vector3f& c, const Eigen::Vector3f& s, MeshLabel label) {
  TriangleMesh m;
  m.label = label;
  const Eigen::Vector3f h = s / 2;
  for (int k = 0; k < 8; ++k)
    m.vertices.emplace_back(c.x() + ((k & 1) ? h.x() : -h.x()), c.y() + ((k & 2) ? h.y() : -h.y()),
                            c.z() + ((k & 4) ? h.z() : -h.z()));
  // Counter-clockwise seen from outside.
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

}  // namespace

bool ClothWorldOptions::IsValid(std::string* why) const {
  if (!Positive(time_step) || time_step > 0.02)
    return Fail(why, "world: time_step must be in (0, 0.02] s");
  if (solver_iterations < 1 || solver_iterations > 100)
    return Fail(why, "world: solver_iterations must be in [1, 100]");
  if (!(contact_hardness > 0 && contact_hardness <= 1))
    return Fail(why, "world: contact_hardness must be in (0, 1]");
  if (!Positive(sdf_cell)) return Fail(why, "world: sdf_cell must be positive");
  if (!(std::isfinite(gravity) && gravity >= 0)) return Fail(why, "world: gravity must be >= 0");
  if (!Positive(table_size_x) || !Positive(table_size_y))
    return Fail(why, "world: table size must be positive");
  if (!Positive(max_node_speed)) return Fail(why, "world: max_node_speed must be positive");
  if (!Positive(below_table)) return Fail(why, "world: below_table must be positive");
  if (!(std::isfinite(layer_margin) && layer_margin >= 0 && layer_margin < 0.05))
    return Fail(why, "world: layer_margin must be in [0, 0.05) m");
  if (!(std::isfinite(grip_normal_force) && grip_normal_force >= 0))
    return Fail(why, "world: grip_normal_force must be >= 0 N (0 = rigid grasps)");
  if (!(std::isfinite(grip_friction) && grip_friction > 0))
    return Fail(why, "world: grip_friction must be positive");
  return true;
}

bool SettleOptions::IsValid(std::string* why) const {
  if (!Positive(speed)) return Fail(why, "settle: speed must be positive");
  if (!(std::isfinite(hold) && hold >= 0)) return Fail(why, "settle: hold must be >= 0");
  if (!Positive(max_time)) return Fail(why, "settle: max_time must be positive");
  return true;
}

namespace {

// Bullet's default soft-body solver with our position solve (Impl::SolvePositions).
class ClothSolver : public btDefaultSoftBodySolver {
 public:
  explicit ClothSolver(std::function<void()> solve) : solve_(std::move(solve)) {}
  void solveConstraints(btScalar /*solverdt*/) override { solve_(); }

 private:
  std::function<void()> solve_;
};

}  // namespace

struct ClothWorld::Impl {
  ClothMaterial mat;
  ClothTopology topo;
  ClothWorldOptions opt;
  std::unique_ptr<btSoftBodyRigidBodyCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btSoftRigidDynamicsWorld> world;
  std::unique_ptr<btBoxShape> table_shape;
  std::unique_ptr<btDefaultMotionState> table_motion;
  std::unique_ptr<btRigidBody> table;
  btSoftBody* cloth = nullptr;  // owned; removed from the world before deletion
  double time = 0.0;
  std::vector<btScalar> node_im;  // 1 / node mass, restored on release
  int structural_links = 0;       // the first links are the structural ones
  std::vector<int> held;          // union of the hands' nodes (what the solver treats as kinematic)
  std::array<std::vector<int>, ClothWorld::kMaxHands> hands;
  // friction-limited grasps (ClothWorldOptions::grip_normal_force, SetGripLimit)
  std::vector<btVector3> hold_pull;   // per node: momentum the links passed to the rest, kg m
  std::array<Eigen::Vector3d, ClothWorld::kMaxHands> hold_force{};
  std::array<int, ClothWorld::kMaxHands> slipped{};
  std::array<bool, ClothWorld::kMaxHands> lost{};
  std::array<double, ClothWorld::kMaxHands> grip_limit{};  // [N] per hand; infinity = rigid
  std::array<int, ClothWorld::kMaxHands> gripped{};  // nodes the hand took hold of
  ClothHealth health;
  double max_speed = 0.0;
  // self-collision scratch, reused between steps
  std::vector<int> cell_start, cell_of, order, fill;
  std::vector<std::pair<int, int>> pairs;
  std::vector<float> depth;                // predicted node heights of this step
  std::vector<float> push;                 // table contact's normal correction of this step
  btAlignedObjectArray<btVector3> pushed;  // this step's layer-separation displacement
  std::unique_ptr<btSoftBodySolver> soft_solver;
  std::unique_ptr<LayerContact> layer_contact;  // SelfCollision::kNodeTriangle

  ~Impl() {
    if (world && cloth) world->removeSoftBody(cloth);
    delete cloth;
    if (world && table) world->removeRigidBody(table.get());
  }

  void Build(double drop_height) {
    config = std::make_unique<btSoftBodyRigidBodyCollisionConfiguration>();
    dispatcher = std::make_unique<btCollisionDispatcher>(config.get());
    broadphase = std::make_unique<btDbvtBroadphase>();
    solver = std::make_unique<btSequentialImpulseConstraintSolver>();
    soft_solver = std::make_unique<ClothSolver>([this] { SolvePositions(); });
    world = std::make_unique<btSoftRigidDynamicsWorld>(
        dispatcher.get(), broadphase.get(), solver.get(), config.get(), soft_solver.get());
    const btVector3 g(0, 0, static_cast<btScalar>(-opt.gravity));
    world->setGravity(g);
    btSoftBodyWorldInfo& wi = world->getWorldInfo();
    wi.m_gravity = g;  // soft bodies read gravity here (defaults to -10 on y in Bullet 3.24)
    wi.air_density = 0;
    wi.water_density = 0;
    wi.m_dispatcher = dispatcher.get();
    wi.m_broadphase = broadphase.get();
    wi.m_sparsesdf.Initialize();
    wi.m_sparsesdf.setDefaultVoxelsz(static_cast<btScalar>(opt.sdf_cell));
    wi.m_sparsesdf.Reset();

    // table: a static slab whose top face is z = 0
    table_shape = std::make_unique<btBoxShape>(
        btVector3(opt.table_size_x / 2, opt.table_size_y / 2, kTableThickness / 2));
    table_motion = std::make_unique<btDefaultMotionState>(
        btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -kTableThickness / 2)));
    btRigidBody::btRigidBodyConstructionInfo info(0, table_motion.get(), table_shape.get());
    info.m_friction = 1.0;  // the soft body's kDF is the whole cloth-table coefficient
    table = std::make_unique<btRigidBody>(info);
    world->addRigidBody(table.get());

    // cloth: the flat nodes (grid or pattern) in the plane z = drop_height, centred on the
    // origin
    const int n = topo.NodeCount();
    const btScalar margin = static_cast<btScalar>(mat.TotalThickness() / 2);
    std::vector<btVector3> x(n);
    std::vector<btScalar> m(n);
    for (int k = 0; k < n; ++k) {
      x[k] = btVector3(static_cast<btScalar>(topo.rest[k].x()),
                       static_cast<btScalar>(topo.rest[k].y()),
                       static_cast<btScalar>(drop_height + margin));
      m[k] = static_cast<btScalar>(topo.mass[k]);
    }
    cloth = new btSoftBody(&wi, n, x.data(), m.data());
    node_im.resize(n);
    for (int k = 0; k < n; ++k) node_im[k] = cloth->m_nodes[k].m_im;
    // Bullet's default margin is 0.25 m: the cloth would float 25 cm up
    cloth->getCollisionShape()->setMargin(margin);
    btSoftBody::Material* structural = cloth->m_materials[0];
    structural->m_kLST = static_cast<btScalar>(mat.stretch_stiffness);
    btSoftBody::Material* shear = cloth->appendMaterial();
    shear->m_kLST = static_cast<btScalar>(mat.shear_stiffness);
    btSoftBody::Material* bend = cloth->appendMaterial();
    bend->m_kLST = static_cast<btScalar>(mat.bending_stiffness);
    // structural links first (health checks read them), then shear, then bending (thesis 3.3:
    // structural, shear and bending constraints [Lander 1999]); ClothTopology keeps the
    // grid's historical order
    for (const auto& l : topo.structural) cloth->appendLink(l[0], l[1], structural, false);
    structural_links = cloth->m_links.size();
    if (mat.shear_stiffness > 0)
      for (const auto& l : topo.shear) cloth->appendLink(l[0], l[1], shear, false);
    if (mat.bending_stiffness > 0)
      for (const auto& l : topo.bending) cloth->appendLink(l[0], l[1], bend, false);
    for (int k = structural_links; k < cloth->m_links.size(); ++k) cloth->m_links[k].m_bbending = 1;
    // Rest lengths are the flat lengths. Compute them and the link constants now, while the
    // cloth is flat, and clear the "update runtime constants" flag: predictMotion would
    // otherwise reset the rest lengths to whatever shape the cloth has at its first step
    // (e.g. a crumpled state after SetState).
    cloth->updateConstants();
    cloth->m_bUpdateRtCst = false;

    btSoftBody::Config& cfg = cloth->m_cfg;
    cfg.piterations = opt.solver_iterations;
    cfg.kDP = static_cast<btScalar>(mat.damping);
    // Bullet's friction (kDF) removes a fixed fraction of the sliding per iteration, with no
    // static regime; table friction is our Coulomb step in SolvePositions instead.
    cfg.kDF = 0;
    cfg.kKHR = static_cast<btScalar>(opt.contact_hardness);
    cfg.kCHR = static_cast<btScalar>(opt.contact_hardness);
    cfg.kDG = 0;
    cfg.kLF = 0;
    // table contact is ours (ProjectOntoTable): Bullet's soft-rigid collision is off
    cfg.collisions = 0;
    cloth->setActivationState(DISABLE_DEACTIVATION);
    world->addSoftBody(cloth);
  }

  // Our own layer separation (docs/simulation.md; Bullet 3.24's classic CL_SELF had no effect).
  // Once per step, candidate pairs are collected: nodes more than two grid rings
  // apart (not neighbours in the cloth) closer than the self-collision distance plus a slack.
  // Each position iteration then pushes pairs closer than the distance apart, inside Bullet's
  // iteration loop (ClothSolver below), so that links, table contacts and layer separation
  // converge together and velocities follow from positions. A uniform grid with cell =
  // distance + slack finds candidates; cells and pairs are visited in a fixed order.
  void CollectPairs() {
    pairs.clear();
    const int n = cloth->m_nodes.size();
    const float d = static_cast<float>(mat.self_collision_distance) * 1.5f;
    const float d2 = d * d;
    btVector3 lo = cloth->m_nodes[0].m_x, hi = lo;
    for (int k = 1; k < n; ++k) {
      lo.setMin(cloth->m_nodes[k].m_x);
      hi.setMax(cloth->m_nodes[k].m_x);
    }
    const int gx = static_cast<int>((hi.x() - lo.x()) / d) + 1;
    const int gy = static_cast<int>((hi.y() - lo.y()) / d) + 1;
    const int gz = static_cast<int>((hi.z() - lo.z()) / d) + 1;
    const int64_t cells = int64_t{gx} * gy * gz;
    if (cells > 8'000'000) return;  // spread over metres: no folds to separate; health decides
    cell_start.assign(cells + 1, 0);
    cell_of.resize(n);
    order.resize(n);
    auto cell_xyz = [&](const btVector3& p, int* cx, int* cy, int* cz) {
      *cx = std::min(gx - 1, static_cast<int>((p.x() - lo.x()) / d));
      *cy = std::min(gy - 1, static_cast<int>((p.y() - lo.y()) / d));
      *cz = std::min(gz - 1, static_cast<int>((p.z() - lo.z()) / d));
    };
    for (int k = 0; k < n; ++k) {
      int cx, cy, cz;
      cell_xyz(cloth->m_nodes[k].m_x, &cx, &cy, &cz);
      cell_of[k] = (cz * gy + cy) * gx + cx;
      ++cell_start[cell_of[k] + 1];
    }
    for (int64_t c = 0; c < cells; ++c) cell_start[c + 1] += cell_start[c];
    fill.assign(cell_start.begin(), cell_start.end() - 1);
    for (int k = 0; k < n; ++k) order[fill[cell_of[k]]++] = k;  // node order within a cell
    const bool grid = topo.grid;
    const int nx = topo.nodes_x;
    for (int a = 0; a < n; ++a) {
      const btSoftBody::Node& na = cloth->m_nodes[a];
      int cx, cy, cz;
      cell_xyz(na.m_x, &cx, &cy, &cz);
      const int ai = grid ? a % nx : 0, aj = grid ? a / nx : 0;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = cx + dx, y = cy + dy, z = cz + dz;
            if (x < 0 || y < 0 || z < 0 || x >= gx || y >= gy || z >= gz) continue;
            const int c = (z * gy + y) * gx + x;
            for (int s = cell_start[c]; s < cell_start[c + 1]; ++s) {
              const int b = order[s];
              if (b <= a) continue;  // each pair once, a < b
              // neighbours in the cloth (two rings) are kept apart by the links
              if (grid ? std::abs(ai - b % nx) <= 2 && std::abs(aj - b / nx) <= 2
                       : topo.Near(a, b, 2))
                continue;
              if ((cloth->m_nodes[b].m_x - na.m_x).length2() < d2) pairs.emplace_back(a, b);
            }
          }
    }
    // grid cells were visited per node a in a fixed order: sort for a canonical pair order
    std::sort(pairs.begin(), pairs.end());
  }

  // One Gauss-Seidel sweep over the candidate pairs (positions only).
  void SeparateLayers() {
    const float d = static_cast<float>(mat.self_collision_distance);
    const float d2 = d * d;
    const float floor = static_cast<float>(mat.TotalThickness() / 2) + 0.0005f;  // on table
    const float mu_s = static_cast<float>(mat.friction_static);
    const float mu_k = static_cast<float>(mat.friction_kinetic);
    for (const auto& [a, b] : pairs) {
      btSoftBody::Node& na = cloth->m_nodes[a];
      btSoftBody::Node& nb = cloth->m_nodes[b];
      const btVector3 del = nb.m_x - na.m_x;
      const btScalar len2 = del.length2();
      if (len2 >= d2) continue;
      const btScalar len = std::sqrt(len2);
      // coincident nodes: separate along z (the usual stacking direction)
      const btVector3 nrm = len > 1e-7f ? del / len : btVector3(0, 0, 1);
      // held nodes do not move; a node lying on the table is not pushed into it (the table
      // carries the stack)
      const float wa = na.m_im > 0 && !(na.m_x.z() <= floor && nrm.z() > 0) ? 1.f : 0.f;
      const float wb = nb.m_im > 0 && !(nb.m_x.z() <= floor && nrm.z() < 0) ? 1.f : 0.f;
      if (wa + wb == 0) continue;
      const btScalar pen = d - len;
      const btScalar corr = pen / (wa + wb);
      na.m_x -= nrm * (corr * wa);
      nb.m_x += nrm * (corr * wb);
      pushed[a] -= nrm * (corr * wa);
      pushed[b] += nrm * (corr * wb);
      // position-based Coulomb friction between layers (the material's coefficients): cancel
      // the relative sliding of this step if it is small (static), else shorten it (kinetic)
      btVector3 slide = (nb.m_x - nb.m_q) - (na.m_x - na.m_q);
      slide -= nrm * btDot(slide, nrm);
      const btScalar sl = slide.length();
      if (sl <= 1e-9f) continue;
      const btScalar keep = sl < mu_s * pen ? 0 : std::max<btScalar>(0, 1 - mu_k * pen / sl);
      const btVector3 fix = slide * ((1 - keep) / (wa + wb));
      na.m_x += fix * wa;
      nb.m_x -= fix * wb;
    }
  }

  // The table top as an exact half-space constraint: a node over the table footprint and
  // below its contact height (half the thickness) goes back to that height. Bullet's SDF
  // contact against a box rests nodes at a margin-dependent, jittering height (0.17 mm up and
  // down every step at 240 Hz), which defeats a Coulomb friction bound; the plane is exact.
  void ProjectOntoTable() {
    const float ground = static_cast<float>(mat.TotalThickness() / 2);
    const float hx = static_cast<float>(opt.table_size_x / 2);
    const float hy = static_cast<float>(opt.table_size_y / 2);
    for (int k = 0; k < cloth->m_nodes.size(); ++k) {
      btVector3& p = cloth->m_nodes[k].m_x;
      if (p.z() < ground && p.z() > ground - kBelowEdge && std::abs(p.x()) < hx &&
          std::abs(p.y()) < hy)
        p.setZ(ground);
    }
  }

  // Inelastic layer contacts: removes the approach velocity of every pair in contact.
  void RemoveApproach() {
    const float d = static_cast<float>(mat.self_collision_distance) * 1.05f;
    for (const auto& [a, b] : pairs) {
      btSoftBody::Node& na = cloth->m_nodes[a];
      btSoftBody::Node& nb = cloth->m_nodes[b];
      const btVector3 del = nb.m_x - na.m_x;
      const btScalar len2 = del.length2();
      if (len2 >= d * d || len2 < 1e-14f) continue;
      const btVector3 nrm = del / std::sqrt(len2);
      const float wa = na.m_im > 0 ? 1.f : 0.f, wb = nb.m_im > 0 ? 1.f : 0.f;
      if (wa + wb == 0) continue;
      const btScalar vn = btDot(nb.m_v - na.m_v, nrm);
      if (vn >= 0) continue;
      na.m_v += nrm * (vn * wa / (wa + wb));
      nb.m_v -= nrm * (vn * wb / (wa + wb));
    }
  }

  // True while a hand with a finite grip limit holds nodes: only then the solve measures the
  // holds (our copy of the link solver) and nodes may slip; otherwise the step is Bullet's,
  // bit for bit as with rigid grips.
  bool FrictionGrip() const {
    for (int h = 0; h < ClothWorld::kMaxHands; ++h)
      if (!hands[h].empty() && std::isfinite(grip_limit[h])) return true;
    return false;
  }

  // Bullet's linear (link) position solver, btSoftBody::PSolve_Links at kst = 1, term for term,
  // that also sums the momentum each link passes from a held (kinematic) node to its free
  // neighbour: moving the free node b by dx changes its velocity by dx / dt, so the link passes
  // m_b dx / dt of momentum, and the gripper feels -m_b dx / dt^2 (summed over the iterations
  // of the step). m_b dx = del k (k carries 1 / m_b through m_c0 = im_b / kLST when im_a = 0).
  void SolveLinksMeasuringHolds() {
    btSoftBody* psb = cloth;
    btSoftBody::Node* base = &psb->m_nodes[0];
    for (int i = 0, ni = psb->m_links.size(); i < ni; ++i) {
      btSoftBody::Link& l = psb->m_links[i];
      if (!(l.m_c0 > 0)) continue;
      btSoftBody::Node& a = *l.m_n[0];
      btSoftBody::Node& b = *l.m_n[1];
      const btVector3 del = b.m_x - a.m_x;
      const btScalar len = del.length2();
      if (!(l.m_c1 + len > SIMD_EPSILON)) continue;
      const btScalar k = (l.m_c1 - len) / (l.m_c0 * (l.m_c1 + len));
      a.m_x -= del * (k * a.m_im);
      b.m_x += del * (k * b.m_im);
      // a stretched link (k < 0) pulls the held end towards the free one
      if (a.m_im == 0 && b.m_im > 0) hold_pull[&a - base] -= del * k;
      if (b.m_im == 0 && a.m_im > 0) hold_pull[&b - base] += del * k;
    }
  }

  // After a step: the pull on every held node, and the nodes whose pull exceeds their share of
  // the hand's friction (2 mu N / nodes the hand closed on) slip out, moving on with the
  // velocity they had in the gripper. A hand whose every node slipped has lost its grasp.
  void SlipHeldNodes() {
    const btScalar dt = static_cast<btScalar>(opt.time_step);
    const btScalar idt2 = 1 / (dt * dt);
    bool any = false;
    for (int h = 0; h < ClothWorld::kMaxHands; ++h) {
      std::vector<int>& mine = hands[h];
      hold_force[h].setZero();
      if (mine.empty()) continue;
      // each node stands for a patch of the pinched cloth and keeps the share of the normal
      // force it had when the fingers closed: cloth that slid out takes its share with it
      const double share = grip_limit[h] / static_cast<double>(gripped[h]);
      std::vector<int> keep;
      keep.reserve(mine.size());
      for (int k : mine) {
        const btVector3 f = hold_pull[k] * idt2;
        const Eigen::Vector3d pull(f.x(), f.y(), f.z() - opt.gravity / node_im[k]);
        hold_force[h] += pull;
        if (pull.norm() > share) {
          btSoftBody::Node& nd = cloth->m_nodes[k];
          nd.m_im = node_im[k];
          nd.m_v = (nd.m_x - nd.m_q) / dt;  // it was moving with the fingers
          held.erase(std::find(held.begin(), held.end(), k));
          ++slipped[h];
          any = true;
        } else {
          keep.push_back(k);
        }
      }
      mine.swap(keep);
      if (mine.empty()) lost[h] = true;
    }
    if (any) cloth->updateLinkConstants();
  }

  // Bullet's position solve (btSoftBody::solveConstraints with viterations = 0, diterations =
  // 0, no clusters), with the layer separation inside the iteration loop.
  void SolvePositions() {
    btSoftBody* psb = cloth;
    if (opt.self_collision == SelfCollision::kNodeNode) CollectPairs();
    LayerContact* faces = opt.self_collision == SelfCollision::kNodeTriangle ? layer_contact.get()
                                                                             : nullptr;
    if (faces) {
      LayerContactParams lp;
      lp.distance = static_cast<float>(mat.TotalThickness() + opt.layer_margin);
      lp.mu_static = static_cast<float>(mat.friction_static);
      lp.mu_kinetic = static_cast<float>(mat.friction_kinetic);
      lp.floor = static_cast<float>(mat.TotalThickness() / 2);
      lp.time_step = static_cast<float>(opt.time_step);
      faces->Collect(*psb, lp);
    }
    // predicted heights, to measure the table's normal correction for friction (Coulomb: the
    // friction bound is proportional to the normal push, thesis 3.3 / Bridson et al. 2002)
    const int n = psb->m_nodes.size();
    const float ground = static_cast<float>(mat.TotalThickness() / 2);
    const float hx = static_cast<float>(opt.table_size_x / 2);
    const float hy = static_cast<float>(opt.table_size_y / 2);
    depth.resize(n);
    for (int k = 0; k < n; ++k) depth[k] = psb->m_nodes[k].m_x.z();
    push.assign(n, 0.f);
    pushed.resize(n);
    for (int k = 0; k < n; ++k) pushed[k].setZero();
    const int iters = psb->m_cfg.piterations;
    const bool measure = FrictionGrip() && !held.empty();
    if (measure) hold_pull.assign(n, btVector3(0, 0, 0));
    for (int it = 0; it < iters; ++it) {
      const btScalar ti = it / static_cast<btScalar>(iters);
      for (int q = 0; q < psb->m_cfg.m_psequence.size(); ++q) {
        if (measure && psb->m_cfg.m_psequence[q] == btSoftBody::ePSolver::Linear)
          SolveLinksMeasuringHolds();
        else
          btSoftBody::getSolver(psb->m_cfg.m_psequence[q])(psb, 1, ti);
      }
      if (!pairs.empty()) SeparateLayers();
      if (faces) faces->Project(*psb);
      ProjectOntoTable();
    }
    if (faces) {
      faces->Friction(*psb);
      ProjectOntoTable();
    }
    const float mu_s = static_cast<float>(mat.friction_static);
    const float mu_k = static_cast<float>(mat.friction_kinetic);
    for (int k = 0; k < n; ++k) {
      btSoftBody::Node& nd = psb->m_nodes[k];
      btVector3& p = nd.m_x;
      const bool over = std::abs(p.x()) < hx && std::abs(p.y()) < hy;
      if (!over || nd.m_im == 0) continue;
      // table contact this step: how far the contact lifted the node (within 1 mm of its
      // resting height); used for friction once velocities are known
      push[k] = p.z() <= ground + 0.001f ? std::max(0.f, p.z() - depth[k]) : 0.f;
      // Static friction on positions while nothing holds the cloth: position-based links
      // move resting nodes a little every step (residual bending stress of a fold), which
      // friction on velocities alone cannot stop, so a slide below mu_s * push sticks. While
      // a gripper drives the cloth this is off: sticking would block the tension that has to
      // travel through the cloth within a step (docs/simulation.md).
      if (held.empty() && push[k] > 0) {
        const float sx = p.x() - nd.m_q.x(), sy = p.y() - nd.m_q.y();
        if (sx * sx + sy * sy < (mu_s * push[k]) * (mu_s * push[k])) {
          p.setX(nd.m_q.x());
          p.setY(nd.m_q.y());
        }
      }
    }
    // Velocities follow from positions (position-based dynamics), except the layer
    // separation's pushes: a pile landing at 2 m/s overlaps by several mm in one step, and
    // turning that push into velocity throws the cloth across the table. The separation is
    // inelastic instead: pushes move nodes, and the approach velocity of each pair is removed.
    const btScalar vc = psb->m_sst.isdt * (1 - psb->m_cfg.kDP);
    for (int k = 0; k < n; ++k) {
      btSoftBody::Node& nd = psb->m_nodes[k];
      nd.m_v = (nd.m_x - nd.m_q - (pairs.empty() ? btVector3(0, 0, 0) : pushed[k])) * vc;
      nd.m_f.setZero();
    }
    if (!pairs.empty()) RemoveApproach();
    if (faces) faces->RemoveApproach(*psb);
    // Coulomb table friction on velocities (thesis 3.3: static and sliding friction, Bridson
    // et al. 2002): the normal impulse per mass is push / dt; sliding slower than mu_s times
    // that stops, faster sliding loses mu_k times that. Positions are left to the links, so
    // that a pull's tension still travels through the cloth within the step.
    const float isdt = static_cast<float>(psb->m_sst.isdt);
    for (int k = 0; k < n; ++k) {
      if (push[k] <= 0) continue;
      btVector3& v = psb->m_nodes[k].m_v;
      const float vn = push[k] * isdt;
      const float vt = std::sqrt(v.x() * v.x() + v.y() * v.y());
      if (vt <= 0) continue;
      const float keep = vt <= mu_s * vn ? 0.f : 1 - mu_k * vn / vt;
      v.setX(v.x() * keep);
      v.setY(v.y() * keep);
    }
  }

  ClothHealth CheckHealth() {
    ClothHealth h;
    const int n = cloth->m_nodes.size();
    double vmax2 = 0;
    int below = 0;
    for (int k = 0; k < n; ++k) {
      const btSoftBody::Node& nd = cloth->m_nodes[k];
      if (!std::isfinite(nd.m_x.x()) || !std::isfinite(nd.m_x.y()) || !std::isfinite(nd.m_x.z()) ||
          !std::isfinite(nd.m_v.x()) || !std::isfinite(nd.m_v.y()) || !std::isfinite(nd.m_v.z())) {
        h.ok = false;
        h.reason = "nan position or velocity at node " + std::to_string(k);
        max_speed = std::numeric_limits<double>::infinity();
        return h;
      }
      vmax2 = std::max(vmax2, static_cast<double>(nd.m_v.length2()));
      if (nd.m_x.z() < -opt.below_table) ++below;
    }
    max_speed = std::sqrt(vmax2);
    if (max_speed > opt.max_node_speed) {
      h.ok = false;
      h.reason = "exploding velocity: a node moves at " + std::to_string(max_speed) +
                 " m/s (limit " + std::to_string(opt.max_node_speed) + ")";
      return h;
    }
    for (int k = 0; k < structural_links; ++k) {
      const btSoftBody::Link& l = cloth->m_links[k];
      const btScalar len = (l.m_n[1]->m_x - l.m_n[0]->m_x).length();
      if (len > kTornStretch * l.m_rl) {
        h.ok = false;
        h.reason = "exploding energy: a link is stretched to " + std::to_string(len / l.m_rl) +
                   " times its rest length";
        return h;
      }
    }
    if (below > kOffTableFraction * n) {
      h.ok = false;
      h.reason = "cloth left the table: " + std::to_string(below) + " of " + std::to_string(n) +
                 " nodes are more than " + std::to_string(opt.below_table) +
                 " m below the table top";
      return h;
    }
    return h;
  }
};

ClothWorld::ClothWorld(const ClothMaterial& material, const ClothWorldOptions& options,
                       double drop_height)
    : impl_(std::make_unique<Impl>()) {
  std::string why;
  if (!material.IsValid(&why)) throw Error(why);
  if (!options.IsValid(&why)) throw Error(why);
  if (!std::isfinite(drop_height) || drop_height < 0)
    throw Error("world: drop_height must be finite and >= 0");
  impl_->mat = material;
  impl_->topo = MakeTopology(material);
  impl_->opt = options;
  impl_->Build(drop_height);
  impl_->grip_limit.fill(options.grip_normal_force > 0
                             ? 2 * options.grip_friction * options.grip_normal_force
                             : std::numeric_limits<double>::infinity());
  if (options.self_collision == SelfCollision::kNodeTriangle)
    impl_->layer_contact = std::make_unique<LayerContact>(impl_->topo);
  impl_->health = impl_->CheckHealth();
}

ClothWorld::~ClothWorld() = default;

const ClothMaterial& ClothWorld::material() const { return impl_->mat; }
const ClothWorldOptions& ClothWorld::options() const { return impl_->opt; }

ClothHealth ClothWorld::Step(int steps) {
  Impl& w = *impl_;
  if (!w.health.ok) return w.health;  // a broken state is not stepped any further
  const btScalar dt = static_cast<btScalar>(w.opt.time_step);
  for (int s = 0; s < steps; ++s) {
    // maxSubSteps = 0: exactly one step of dt, no interpolation, no accumulator
    w.world->stepSimulation(dt, 0, dt);
    w.time += w.opt.time_step;
    w.health = w.CheckHealth();
    if (!w.health.ok) break;
    if (w.FrictionGrip() && !w.held.empty()) w.SlipHeldNodes();
    // held nodes stop unless MoveGrasped is called again before the next step
    for (int k : w.held) w.cloth->m_nodes[k].m_v.setZero();
  }
  return w.health;
}

SettleStatus ClothWorld::Settle(const SettleOptions& options, ClothHealth* health) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  SettleStatus st;
  const double t0 = Time();
  // The speed is measured as each node's displacement over a window of `hold` divided by
  // `hold`: nodes resting on the table or on another layer jitter by one step's fall
  // (g dt^2 = 0.17 mm at 240 Hz) and back, which a per-step velocity reads as 4 cm/s.
  const int window =
      std::max(1, static_cast<int>(std::lround(options.hold / impl_->opt.time_step)));
  const int max_steps = static_cast<int>(std::ceil(options.max_time / impl_->opt.time_step - 1e-9));
  ClothHealth h = impl_->health;
  std::vector<Eigen::Vector3f> start = NodePositions();
  double speed = std::numeric_limits<double>::infinity();
  for (int s = 0; h.ok && s < max_steps;) {
    const int n = std::min(window, max_steps - s);
    h = Step(n);
    s += n;
    if (!h.ok) break;
    const std::vector<Eigen::Vector3f> now = NodePositions();
    double d2 = 0;
    for (size_t k = 0; k < now.size(); ++k)
      d2 = std::max(d2, static_cast<double>((now[k] - start[k]).squaredNorm()));
    speed = std::sqrt(d2) / (n * impl_->opt.time_step);
    start = now;
    if (n == window && speed < options.speed) {
      st.settled = true;
      break;
    }
  }
  st.time = Time() - t0;
  st.max_speed = h.ok ? speed : impl_->max_speed;
  if (health) *health = h;
  return st;
}

double ClothWorld::Time() const { return impl_->time; }
void ClothWorld::AdvanceClock(int steps) {
  for (int k = 0; k < steps; ++k) impl_->time += impl_->opt.time_step;  // as Step() counts
}
int ClothWorld::NodeCount() const { return impl_->cloth->m_nodes.size(); }

std::vector<Eigen::Vector3f> ClothWorld::NodePositions() const {
  std::vector<Eigen::Vector3f> p;
  p.reserve(NodeCount());
  for (int k = 0; k < NodeCount(); ++k) {
    const btVector3& x = impl_->cloth->m_nodes[k].m_x;
    p.emplace_back(x.x(), x.y(), x.z());
  }
  return p;
}

std::vector<Eigen::Vector3f> ClothWorld::NodeVelocities() const {
  std::vector<Eigen::Vector3f> p;
  p.reserve(NodeCount());
  for (int k = 0; k < NodeCount(); ++k) {
    const btVector3& v = impl_->cloth->m_nodes[k].m_v;
    p.emplace_back(v.x(), v.y(), v.z());
  }
  return p;
}

double ClothWorld::MaxNodeSpeed() const { return impl_->max_speed; }
ClothHealth ClothWorld::Health() const { return impl_->health; }

std::vector<std::array<uint32_t, 3>> ClothWorld::Triangles() const { return impl_->topo.triangles; }

TriangleMesh ClothWorld::ClothMesh() const {
  TriangleMesh m;
  m.label = MeshLabel::kCloth;
  m.color = {70, 110, 200};
  m.vertices = NodePositions();
  m.triangles = Triangles();
  return m;
}

TriangleMesh ClothWorld::TableMesh() const {
  const auto& o = impl_->opt;
  TriangleMesh m =
      MakeBox(Eigen::Vector3f(0, 0, -kTableThickness / 2),
              Eigen::Vector3f(o.table_size_x, o.table_size_y, kTableThickness), MeshLabel::kTable);
  m.color = {150, 120, 90};
  return m;
}

int ClothWorld::Grasp(const Eigen::Vector2d& xy, double radius) {
  const std::vector<int> nodes = NodesUnder(xy, radius);
  Release();
  if (nodes.empty()) return 0;
  return HoldNodes(0, nodes);
}

std::vector<int> ClothWorld::NodesUnder(const Eigen::Vector2d& xy, double radius) const {
  const Impl& w = *impl_;
  const int n = NodeCount();
  int top = -1;
  const double r2 = radius * radius;
  for (int k = 0; k < n; ++k) {
    const btVector3& x = w.cloth->m_nodes[k].m_x;
    const double dx = x.x() - xy.x(), dy = x.y() - xy.y();
    if (dx * dx + dy * dy <= r2 && (top < 0 || x.z() > w.cloth->m_nodes[top].m_x.z())) top = k;
  }
  std::vector<int> nodes;
  if (top < 0) return nodes;
  const btVector3 c = w.cloth->m_nodes[top].m_x;
  for (int k = 0; k < n; ++k)
    if ((w.cloth->m_nodes[k].m_x - c).length2() <= r2) nodes.push_back(k);
  return nodes;
}

void ClothWorld::MoveGrasped(const Eigen::Vector3d& delta) {
  Impl& w = *impl_;
  const btVector3 v(delta.x() / w.opt.time_step, delta.y() / w.opt.time_step,
                    delta.z() / w.opt.time_step);
  for (int k : w.held) w.cloth->m_nodes[k].m_v = v;
}

void ClothWorld::Release() {
  for (int h = 0; h < kMaxHands; ++h) ReleaseHand(h);
}

int ClothWorld::HoldNodes(int hand, const std::vector<int>& nodes) {
  Impl& w = *impl_;
  if (hand < 0 || hand >= kMaxHands)
    throw Error("cloth world: hand " + std::to_string(hand) + " out of range");
  ReleaseHand(hand);
  const int n = NodeCount();
  std::vector<int>& mine = w.hands[hand];
  w.slipped[hand] = 0;
  w.lost[hand] = false;
  w.hold_force[hand].setZero();
  for (int k : nodes) {
    if (k < 0 || k >= n) throw Error("cloth world: node " + std::to_string(k) + " out of range");
    // a node already held (by the other hand, or listed twice) stays where it is
    if (std::find(w.held.begin(), w.held.end(), k) != w.held.end()) continue;
    mine.push_back(k);
    w.held.push_back(k);
    w.cloth->m_nodes[k].m_im = 0;  // kinematic: follows the gripper exactly
    w.cloth->m_nodes[k].m_v.setZero();
  }
  if (!mine.empty()) w.cloth->updateLinkConstants();
  w.gripped[hand] = static_cast<int>(mine.size());
  return static_cast<int>(mine.size());
}

void ClothWorld::MoveHeldNodesTo(int hand, const std::vector<Eigen::Vector3f>& targets) {
  Impl& w = *impl_;
  if (hand < 0 || hand >= kMaxHands)
    throw Error("cloth world: hand " + std::to_string(hand) + " out of range");
  const std::vector<int>& mine = w.hands[hand];
  if (targets.size() != mine.size())
    throw Error("cloth world: " + std::to_string(targets.size()) + " targets for " +
                std::to_string(mine.size()) + " held nodes");
  const btScalar inv_dt = static_cast<btScalar>(1.0 / w.opt.time_step);
  for (size_t i = 0; i < mine.size(); ++i) {
    btSoftBody::Node& nd = w.cloth->m_nodes[mine[i]];
    nd.m_v = (btVector3(targets[i].x(), targets[i].y(), targets[i].z()) - nd.m_x) * inv_dt;
  }
}

void ClothWorld::ReleaseHand(int hand) {
  Impl& w = *impl_;
  if (hand < 0 || hand >= kMaxHands) return;
  std::vector<int>& mine = w.hands[hand];
  if (mine.empty()) return;
  for (int k : mine) {
    w.cloth->m_nodes[k].m_im = w.node_im[k];
    w.cloth->m_nodes[k].m_v.setZero();
    w.held.erase(std::find(w.held.begin(), w.held.end(), k));
  }
  mine.clear();
  w.hold_force[hand].setZero();
  w.cloth->updateLinkConstants();
}

const std::vector<int>& ClothWorld::HeldNodes(int hand) const {
  static const std::vector<int> kNone;
  if (hand < 0 || hand >= kMaxHands) return kNone;
  return impl_->hands[hand];
}

bool ClothWorld::Holding() const { return !impl_->held.empty(); }

Eigen::Vector3d ClothWorld::HoldForce(int hand) const {
  if (hand < 0 || hand >= kMaxHands) return Eigen::Vector3d::Zero();
  return impl_->hold_force[hand];
}

void ClothWorld::SetGripLimit(int hand, double max_force) {
  if (hand < 0 || hand >= kMaxHands)
    throw Error("cloth world: hand " + std::to_string(hand) + " out of range");
  if (!(max_force > 0))
    throw Error("cloth world: grip limit must be positive (infinity = rigid), got " +
                std::to_string(max_force));
  impl_->grip_limit[hand] = max_force;
}

double ClothWorld::GripLimit(int hand) const {
  return hand < 0 || hand >= kMaxHands ? 0.0 : impl_->grip_limit[hand];
}

int ClothWorld::SlippedNodes(int hand) const {
  return hand < 0 || hand >= kMaxHands ? 0 : impl_->slipped[hand];
}

bool ClothWorld::GraspLost(int hand) const {
  return hand >= 0 && hand < kMaxHands && impl_->lost[hand];
}

ClothState ClothWorld::State() const {
  ClothState s;
  s.time = Time();
  s.positions = NodePositions();
  s.velocities = NodeVelocities();
  return s;
}

void ClothWorld::SetState(const ClothState& s) {
  Impl& w = *impl_;
  const size_t n = NodeCount();
  if (s.positions.size() != n || s.velocities.size() != n)
    throw Error("cloth state has " + std::to_string(s.positions.size()) + " positions and " +
                std::to_string(s.velocities.size()) + " velocities; the material has " +
                std::to_string(n) + " nodes");
  Release();
  const btScalar margin = w.cloth->getCollisionShape()->getMargin();
  for (size_t k = 0; k < n; ++k) {
    btSoftBody::Node& nd = w.cloth->m_nodes[k];
    nd.m_x = btVector3(s.positions[k].x(), s.positions[k].y(), s.positions[k].z());
    nd.m_q = nd.m_x;
    nd.m_v = btVector3(s.velocities[k].x(), s.velocities[k].y(), s.velocities[k].z());
    nd.m_f.setZero();
    btDbvtVolume vol = btDbvtVolume::FromCR(nd.m_x, margin);
    w.cloth->m_ndbvt.update(nd.m_leaf, vol);
  }
  w.cloth->updateBounds();
  w.time = s.time;
  w.health = w.CheckHealth();
}

double LayerPenetration(const ClothMaterial& m, const std::vector<Eigen::Vector3f>& p,
                        double distance) {
  const int n = static_cast<int>(p.size());
  if (n != m.NodeCount() || n == 0) return 0.0;
  if (m.pattern_mesh) return LayerPenetration(MakeTopology(m), p, distance);
  // sort by x so that candidate pairs are a sliding window (n log n, fine for a metric)
  std::vector<int> idx(n);
  for (int k = 0; k < n; ++k) idx[k] = k;
  std::sort(idx.begin(), idx.end(),
            [&p](int a, int b) { return p[a].x() < p[b].x() || (p[a].x() == p[b].x() && a < b); });
  std::vector<char> hit(n, 0);
  const float d = static_cast<float>(distance), d2 = d * d;
  for (int s = 0; s < n; ++s) {
    const int a = idx[s];
    for (int t = s + 1; t < n && p[idx[t]].x() - p[a].x() < d; ++t) {
      const int b = idx[t];
      if (std::abs(a % m.nodes_x - b % m.nodes_x) <= 3 &&
          std::abs(a / m.nodes_x - b / m.nodes_x) <= 3)
        continue;
      if ((p[a] - p[b]).squaredNorm() < d2) hit[a] = hit[b] = 1;
    }
  }
  int count = 0;
  for (char h : hit) count += h;
  return static_cast<double>(count) / n;
}

double MeanStretch(const ClothMaterial& m, const std::vector<Eigen::Vector3f>& p) {
  if (static_cast<int>(p.size()) != m.NodeCount()) return 0.0;
  if (m.pattern_mesh) return MeanStretch(MakeTopology(m), p);
  double sum = 0;
  int links = 0;
  for (int j = 0; j < m.nodes_y; ++j)
    for (int i = 0; i < m.nodes_x; ++i) {
      const int a = j * m.nodes_x + i;
      if (i + 1 < m.nodes_x) {
        sum += std::max(0.0, (p[a + 1] - p[a]).norm() / m.SpacingX() - 1.0);
        ++links;
      }
      if (j + 1 < m.nodes_y) {
        sum += std::max(0.0, (p[a + m.nodes_x] - p[a]).norm() / m.SpacingY() - 1.0);
        ++links;
      }
    }
  return links ? sum / links : 0.0;
}

double LayerPenetration(const ClothTopology& t, const std::vector<Eigen::Vector3f>& p,
                        double distance) {
  const int n = static_cast<int>(p.size());
  if (n != t.NodeCount() || n == 0) return 0.0;
  std::vector<int> idx(n);
  for (int k = 0; k < n; ++k) idx[k] = k;
  std::sort(idx.begin(), idx.end(),
            [&p](int a, int b) { return p[a].x() < p[b].x() || (p[a].x() == p[b].x() && a < b); });
  std::vector<char> hit(n, 0);
  const float d = static_cast<float>(distance), d2 = d * d;
  for (int s = 0; s < n; ++s) {
    const int a = idx[s];
    for (int u = s + 1; u < n && p[idx[u]].x() - p[a].x() < d; ++u) {
      const int b = idx[u];
      if (t.Near(a, b, 3)) continue;
      if ((p[a] - p[b]).squaredNorm() < d2) hit[a] = hit[b] = 1;
    }
  }
  int count = 0;
  for (char h : hit) count += h;
  return static_cast<double>(count) / n;
}

double MeanStretch(const ClothTopology& t, const std::vector<Eigen::Vector3f>& p) {
  if (static_cast<int>(p.size()) != t.NodeCount() || t.structural.empty()) return 0.0;
  double sum = 0;
  for (const auto& l : t.structural) {
    const double rest = (t.rest[l[1]] - t.rest[l[0]]).norm();
    sum += std::max(0.0, (p[l[1]] - p[l[0]]).cast<double>().norm() / rest - 1.0);
  }
  return sum / static_cast<double>(t.structural.size());
}

}  // namespace cb::sim
