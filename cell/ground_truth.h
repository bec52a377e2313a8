#pragma once
// What only a simulator knows about the cloth: node positions, which nodes a gripper holds, the
// cloth's flat area, simulated time. A cell may offer it (Cell::ground_truth()); a hardware cell
// does not, and every user copes with its absence. Referees and records read it; policies never
// do (they see what a real robot can know: frames, robot state, touch signals).

#include <Eigen/Core>
#include <vector>

namespace cb {

class GroundTruth {
 public:
  virtual ~GroundTruth() = default;
  /// World positions [m] of the cloth's nodes, in the cloth's node order.
  virtual std::vector<Eigen::Vector3d> NodePositions() const = 0;
  /// Indices of the nodes gripper `arm` holds (empty: none, or no such arm).
  virtual std::vector<int> HeldNodes(int arm) const = 0;
  /// [m^2] area of the cloth laid flat (its rest shape).
  virtual double FlatArea() const = 0;
  /// [s] simulated time since the cell was made.
  virtual double SimTime() const = 0;
};

}  // namespace cb
