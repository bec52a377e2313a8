#pragma once
// Layer contact between a cloth's nodes and the faces of its other layers, inside the position
// iterations of ClothWorld (docs/simulation.md "Self-collision"). Internal to sim/: it works on
// Bullet's soft-body nodes directly.
//
// After Bridson, Fedkiw and Anderson 2002 ("Robust treatment of collisions, contact and
// friction for cloth animation"; thesis 3.3 cites it for friction): node-face proximity with a
// thickness, Coulomb friction bounded by the normal correction, and inelastic contact. In place
// of their continuous collision test, each pair keeps the side of the face the node was on at
// the start of the step: a node moving through a face within one step is put back on its side,
// so a fast layer cannot tunnel through another (edge-edge crossings are not handled).
// A node resting on a face is pushed along the face's normal, never sideways, which is what lets
// a pile of layers come to rest (a node-node sphere contact pushes a node on top of a layer
// off the spheres under it, and the pile creeps).

#include <BulletSoftBody/btSoftBody.h>

#include <vector>

#include "sim/cloth_topology.h"

namespace cb::sim {

struct LayerContactParams {
  float distance = 0.004f;  ///< [m] kept between a node and a face of another layer
  float mu_static = 0.6f;   ///< Coulomb coefficients between layers
  float mu_kinetic = 0.5f;
  float floor = 0.0015f;  ///< [m] height of a node resting on the table: not pushed below it
  /// [m/s] at most this fast are pairs that start a step closer than `distance` moved apart
  /// (an overlap is resolved over several steps, not thrown apart in one).
  float separation_speed = 0.1f;
  float time_step = 1.f / 240;  ///< [s]
};

class LayerContact {
 public:
  explicit LayerContact(const ClothTopology& topology);

  /// Once per step, after Bullet's prediction (m_q: start of step, m_x: predicted): the
  /// node-face pairs whose swept boxes come within `distance`, with the side of the face each
  /// node starts on. Pairs within two rings in the cloth are left to the links.
  void Collect(const btSoftBody& cloth, const LayerContactParams& params);
  /// One Gauss-Seidel sweep over the pairs: a node closer than its target to a face on its
  /// side (or through it) and over the face goes back to the target: `distance`, or for a pair
  /// that started the step closer, its start distance plus separation_speed x time_step.
  /// Position-based: the corrections become velocity with the rest of the step's motion.
  void Project(btSoftBody& cloth);
  /// After the iterations: position-based Coulomb friction between a node and the face it
  /// touched, bounded by the normal correction it received this step.
  void Friction(btSoftBody& cloth) const;
  /// After velocities are set, for every pair in contact: removes the approach velocity, and
  /// separating velocity beyond what the pair had before this step's contact (inelastic).
  void RemoveApproach(btSoftBody& cloth) const;
  /// Pairs of this step, and candidates of the last broad phase.
  size_t PairCount() const { return pairs_.size(); }
  size_t CandidateCount() const { return candidates_.size(); }

 private:
  struct Pair {
    int node;
    int face;
    float side;    // +1 or -1: the side of the face the node keeps
    float target;  // [m] distance to the face this step
    float push;  // [m] normal correction accumulated this step
    float vn0;   // [m/s] normal velocity of the node from the face before contact this step
  };
  // The pair's geometry now (layer_contact.cpp); false for a degenerate face.
  struct PairView;
  bool View(btSoftBody& cloth, const Pair& pair, PairView* view) const;
  // True when node p and a vertex of face f are within two rings (kept apart by the links).
  bool Neighbours(int p, int f) const;
  // Broad phase: every node-face pair within distance + margin (spatial grid of node cells).
  void FindCandidates(const btSoftBody& cloth);

  const ClothTopology& topo_;
  LayerContactParams params_;
  float cell_ = 0.01f;  // [m] spatial grid cell: about one node spacing
  std::vector<Pair> pairs_;
  struct Candidate {
    int node;
    int face;
    int side;  // the side the node keeps while near the face's plane; 0: not yet known
  };
  std::vector<Candidate> candidates_, old_;  // from the last broad phase, by (node, face)
  std::vector<btVector3> ref_;                   // start positions at the last broad phase
  std::vector<btVector3> box_lo_, box_hi_;
  std::vector<int> cell_start_, cell_of_, order_, fill_;
};

}  // namespace cb::sim
