#pragma once
// ClothWorld: a Bullet soft-body cloth on a static table under gravity. Bullet stays behind a
// pimpl: nothing here includes a Bullet header. One world per trial; worlds share no state, so
// trials may run in parallel threads.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cell/outcome.h"
#include "sim/cloth_material.h"
#include "sim/render/triangle_mesh.h"

namespace cb::sim {

/// Layer contact model of ClothWorldOptions::self_collision.
enum class SelfCollision { kOff, kNodeNode, kNodeTriangle };

/// Numerical and scene options of the world (not properties of the cloth).
struct ClothWorldOptions {
  double time_step = 1.0 / 240.0;  ///< [s] fixed step (240 Hz classic world, docs/simulation.md)
  /// Bullet position-solver iterations. Position-based links pass a pull's tension only a few
  /// nodes per iteration: with table friction, 4 iterations let a pulled corner stretch and
  /// snap back ~6 cm after release, 10 iterations ~2.5 cm, 20 ~1.4 cm (docs/simulation.md).
  int solver_iterations = 10;
  /// How fold layers are kept apart (docs/simulation.md "Self-collision"; Bullet 3.24's
  /// classic CL_SELF had no effect). kNodeTriangle: node-face contact with the cloth's
  /// thickness (sim/layer_contact.h). kNodeNode: the earlier node-node spheres of
  /// `self_collision_distance`, whose piles creep and do not settle. Off: layers pass through
  /// each other.
  SelfCollision self_collision = SelfCollision::kOff;
  /// [m] node-face contact distance = the cloth's total thickness + this (robustness margin:
  /// the position iterations leave small residual overlaps).
  double layer_margin = 0.001;
  /// Bullet kKHR, contact hardness against static bodies; 1.0 jitters +-0.5 mm forever,
  /// ~0.1 rests cleanly (measured on a prototype).
  double contact_hardness = 0.1;
  /// [m] sparse SDF cell; Bullet's 0.25 m default lets nodes sink ~2 cm (measured on a prototype).
  double sdf_cell = 0.05;
  double gravity = 9.81;      ///< [m/s^2] along -z
  double table_size_x = 1.6;  ///< [m] table top, centred at the origin (camera sees 1.15 m)
  double table_size_y = 1.2;  ///< [m]
  /// Health limits (docs/simulation.md): any node faster than this means the solver exploded.
  double max_node_speed = 30.0;  ///< [m/s]; a dropped cloth reaches ~2.5 m/s from 0.3 m
  /// Nodes this far below the table top have left the table (fell over its edge or through it).
  double below_table = 0.05;  ///< [m]
  /// Friction-limited grasps (docs/simulation.md "Grasps with friction"). 0 (the default, every
  /// committed result): a hand holds its nodes rigidly, whatever the cloth's tension. > 0: the
  /// fingers squeeze the cloth with this normal force [N]; a hand can hold at most
  /// 2 x grip_friction x grip_normal_force (two finger pads), shared equally by the nodes it
  /// still holds, and a node whose pull (the cloth's tension on it plus its weight) exceeds
  /// its share slips out of the fingers.
  double grip_normal_force = 0.0;
  /// Coulomb coefficient between finger pad and cloth (rubber-coated pad on cotton).
  double grip_friction = 0.5;

  bool IsValid(std::string* why) const;
};

/// Health of the cloth after a step (docs/simulation.md "Health checks").
struct ClothHealth {
  bool ok = true;
  std::string reason;  ///< "nan position", "exploding velocity ...", "cloth left the table ..."
};

/// Rest criterion (docs/simulation.md): every node's displacement over a window of `hold`
/// seconds, divided by `hold`, is below `speed`; at most `max_time` of simulated time.
struct SettleOptions {
  double speed = 0.005;   ///< [m/s] our rest criterion: every node slower than 5 mm/s
  double hold = 0.1;      ///< [s] window over which node speed is averaged
  double max_time = 3.0;  ///< [s] time cap
  bool IsValid(std::string* why) const;
};

/// The mutable state of a cloth: enough to continue a simulation bit for bit.
struct ClothState {
  double time = 0.0;                        ///< [s] simulated
  std::vector<Eigen::Vector3f> positions;   ///< [m] per node (grid: row-major, x fastest)
  std::vector<Eigen::Vector3f> velocities;  ///< [m/s]
};

/// The cloth world. Grid: node (i, j), i along x, j along y, has index j * nodes_x + i. Pattern
/// material: node k is the pattern's vertex k (docs/simulation.md, "Garments").
class ClothWorld {
 public:
  /// A flat cloth (grid or pattern, its bounding box centred) over the table origin at height
  /// `drop_height` [m] (of its mid-plane above the table top). Throws cb::Error when the
  /// material or options are invalid.
  explicit ClothWorld(const ClothMaterial& material, const ClothWorldOptions& options = {},
                      double drop_height = 0.0);
  ~ClothWorld();
  ClothWorld(const ClothWorld&) = delete;
  ClothWorld& operator=(const ClothWorld&) = delete;

  const ClothMaterial& material() const;
  const ClothWorldOptions& options() const;

  /// Advances `steps` fixed steps. Returns the health after the last one; stops at the first
  /// unhealthy step (the state is then not usable any more).
  ClothHealth Step(int steps = 1);
  /// Steps until the rest criterion holds or the cap is reached (or health fails: `health`).
  SettleStatus Settle(const SettleOptions& options, ClothHealth* health = nullptr);

  double Time() const;
  /// Advances the clock by `steps` fixed steps without simulating: for a cloth at rest that
  /// nothing touches (an arm moving through free space), stepping would change nothing that
  /// matters. The caller decides when that holds (SimRobotOptions::freeze_speed).
  void AdvanceClock(int steps);
  int NodeCount() const;
  std::vector<Eigen::Vector3f> NodePositions() const;
  std::vector<Eigen::Vector3f> NodeVelocities() const;
  double MaxNodeSpeed() const;
  /// Health of the current state, without stepping.
  ClothHealth Health() const;
  /// The cloth as a triangle mesh in world coordinates, label kCloth (grid: two triangles per
  /// cell; pattern: its triangles).
  TriangleMesh ClothMesh() const;
  /// The table top as a box mesh, label kTable (top face at z = 0).
  TriangleMesh TableMesh() const;
  /// Triangles of the cloth (constant topology), as in ClothMesh().
  std::vector<std::array<uint32_t, 3>> Triangles() const;

  /// Grasps the nodes under (x, y): the highest node within `radius` in the table plane, and
  /// every node within `radius` of it in 3D (a gripper pinches the top layer). Returns the
  /// number held; 0 when no cloth is under the point (nothing is grasped then).
  int Grasp(const Eigen::Vector2d& xy, double radius);
  /// The nodes Grasp(xy, radius) would hold, without holding them (empty: no cloth there).
  std::vector<int> NodesUnder(const Eigen::Vector2d& xy, double radius) const;
  /// Moves the held nodes rigidly by `delta` [m] over the next step (exactly: held nodes are
  /// kinematic, no anchor lag). Call once before each Step() while holding.
  void MoveGrasped(const Eigen::Vector3d& delta);
  /// Releases every held node at rest (the grippers stop, then open): all hands.
  void Release();
  /// True while any hand holds nodes.
  bool Holding() const;

  /// Independent holds for the robot's grippers (Grasp/MoveGrasped use hand 0).
  static constexpr int kMaxHands = 2;
  /// Pins `nodes` to `hand` (after releasing what that hand held): they become kinematic and
  /// follow MoveHeldNodesTo exactly. Nodes already held by the other hand are skipped. Returns
  /// the number now held by `hand`. Throws cb::Error for a hand or node index out of range.
  int HoldNodes(int hand, const std::vector<int>& nodes);
  /// Drives each node of `hand` to its target [m] over the next step (targets in the order of
  /// HeldNodes(hand)); call before each Step() while the hand moves. Throws cb::Error when the
  /// counts differ.
  void MoveHeldNodesTo(int hand, const std::vector<Eigen::Vector3f>& targets);
  /// Releases the nodes of one hand at rest; no-op when it holds nothing.
  void ReleaseHand(int hand);
  /// Node indices held by `hand` (empty for an unknown hand).
  const std::vector<int>& HeldNodes(int hand) const;
  /// [N] total force the held nodes of `hand` exerted on the gripper during the last step:
  /// the momentum the position solve passed through the links of the held nodes, divided by
  /// dt^2, plus the held nodes' weight (zero for an unknown hand or when nothing is held).
  /// Measured only while a hand with a finite grip limit holds nodes (else zero; the step is
  /// then Bullet's, bit for bit as with rigid grips).
  Eigen::Vector3d HoldForce(int hand) const;
  /// [N] the most `hand` can hold in total: 2 x grip_friction x grip_normal_force from the
  /// options, +infinity (rigid) when grip_normal_force is 0. Throws cb::Error for a hand out of
  /// range or a limit that is not positive (NaN included).
  void SetGripLimit(int hand, double max_force);
  double GripLimit(int hand) const;
  /// Nodes of `hand` that slipped out of its grip since it last took hold (HoldNodes / Grasp).
  int SlippedNodes(int hand) const;
  /// True when `hand` took hold of nodes and every one of them slipped out since: the grasp
  /// is lost (reset by the next HoldNodes / Grasp).
  bool GraspLost(int hand) const;

  /// The full mutable state; SetState continues from it bit for bit (no grasp may be held).
  ClothState State() const;
  /// Throws cb::Error when the node count does not match the material.
  void SetState(const ClothState& state);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct ClothTopology;

/// Fraction of nodes that have a node of another layer (more than 3 rings away in the cloth:
/// grid distance, or link hops on a pattern mesh, ClothTopology::Near) closer than `distance`
/// [m]: the interpenetration measure of docs/simulation.md "Self-collision".
double LayerPenetration(const ClothMaterial& material,
                        const std::vector<Eigen::Vector3f>& positions, double distance);
/// As above, for a topology made once (MakeTopology; cheaper when called often).
double LayerPenetration(const ClothTopology& topology,
                        const std::vector<Eigen::Vector3f>& positions, double distance);

/// Mean over all structural links of max(0, length / rest - 1): the average stretch (0 for an
/// unstretched cloth; compressed links count as 0). Rest lengths: the flat grid or pattern.
double MeanStretch(const ClothMaterial& material, const std::vector<Eigen::Vector3f>& positions);
/// As above, for a topology made once.
double MeanStretch(const ClothTopology& topology, const std::vector<Eigen::Vector3f>& positions);

}  // namespace cb::sim
