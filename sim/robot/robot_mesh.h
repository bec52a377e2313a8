#pragma once
// Triangle meshes of the robot's visual primitives, for the virtual depth camera (label kRobot:
// the depth shows the arms, the cloth mask does not).

#include <Eigen/Geometry>
#include <vector>

#include "robot/robot_model.h"
#include "sim/render/triangle_mesh.h"

namespace cb::sim {

/// Sides of a tessellated cylinder (and meridians / 2 parallels of a sphere). 32: the largest
/// gap between a chord and the true surface is r (1 - cos(pi / 32)) = 0.5 % of the radius
/// (0.25 mm on a 5 cm link).
constexpr int kShapeSegments = 32;

/// A visual primitive as a closed triangle mesh in the world frame (box: 12 triangles; cylinder
/// along its local z with `segments` sides and two caps; sphere: a UV sphere), label kRobot,
/// outward counter-clockwise winding.
TriangleMesh ShapeMesh(const robot::VisualShape& shape, int segments = kShapeSegments);

/// Appends `part` to `mesh` (vertices and re-indexed triangles; the label and colour of `mesh`
/// stay).
void AppendMesh(const TriangleMesh& part, TriangleMesh* mesh);

/// Whether `point` (world frame) lies inside the shape grown by `margin` [m].
bool ShapeContains(const robot::VisualShape& shape, const Eigen::Vector3d& point, double margin);

/// Every visual primitive of the robot (the arms at `joints` with grippers at `openings`, and
/// the fixed parts) merged into one kRobot mesh. Shapes that contain `camera_centre` (grown by
/// `camera_margin`) are left out: a camera does not see the inside of its own housing (the head
/// of the URDF carries the camera).
TriangleMesh RobotMesh(const robot::RobotModel& model, const std::vector<ArmJoints>& joints,
                       const std::vector<double>& openings, const Eigen::Vector3d& camera_centre,
                       double camera_margin);

}  // namespace cb::sim
