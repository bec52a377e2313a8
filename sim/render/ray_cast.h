#pragma once
// Reference CPU ray caster: exact ray-triangle intersection through the pinhole model, used as
// ground truth for the OpenGL renderer (and usable anywhere a few frames are enough).

#include <opencv2/core.hpp>
#include <vector>

#include "cell/camera_model.h"
#include "sim/render/triangle_mesh.h"

namespace cb::sim {

/// Images produced by RayCastDepth.
struct RayCastResult {
  cv::Mat depth;       ///< CV_32F camera z [m] of the nearest hit, NaN where none
  cv::Mat mask;        ///< CV_8U, 255 where the nearest hit belongs to a kCloth mesh
  cv::Mat mesh_index;  ///< CV_32S index into `meshes` of the nearest hit, -1 where none
};

/// Casts one ray per pixel centre (pixel (u, v) at integer coordinates, direction
/// ((u - cx) / fx, (v - cy) / fy, 1) in the camera frame) against every triangle, in double
/// precision (Moller-Trumbore), keeping hits with near <= z <= far. Triangles with non-finite
/// vertices or out-of-range indices are skipped. Distortion in `camera` is ignored. Cost: one
/// ray-triangle test per pixel of each triangle's projected bounding box.
RayCastResult RayCastDepth(const CameraModel& camera,
                           const std::vector<const TriangleMesh*>& meshes, double near_clip = 0.0,
                           double far_clip = 1e30);

}  // namespace cb::sim
