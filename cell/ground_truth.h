#pragma once
// What only a simulator knows about the cloth: node positions, which nodes a gripper holds, the
// cloth's flat area, simulated time. A cell may offer it (Cell::ground_truth()); a hardware cell
// does not, and every user copes with its absence. Referees and records read it; policies never
// do (they see what a real robot can know: frames, robot state, touch signals).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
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
  /// The cloth's triangles (indices into NodePositions(); constant topology). Empty when the
  /// cell cannot say: the referee (benchmarks/referee/) then has nothing to judge.
  virtual std::vector<std::array<uint32_t, 3>> Triangles() const { return {}; }
  /// [m] thickness of the simulated sheet: a layer resting on the table has its nodes at half
  /// of it, and layers resting on each other are this far apart. NaN when unknown.
  virtual double Thickness() const { return std::numeric_limits<double>::quiet_NaN(); }
};

}  // namespace cb
