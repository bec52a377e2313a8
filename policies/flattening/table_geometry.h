#pragma once
// Pixels to the table plane and back: the link between image-space decisions and world actions.

#include <Eigen/Core>
#include <optional>

#include "cell/camera_model.h"

namespace cb::policies {

/// The world point where the ray through pixel (u, v) meets the horizontal plane z = `plane_z`
/// [m]; empty when the ray is parallel to the plane or the plane is behind the camera.
std::optional<Eigen::Vector3d> PixelOnPlane(const CameraModel& camera, const Eigen::Vector2d& px,
                                            double plane_z = 0.0);

}  // namespace cb::policies
