#pragma once
// Off-screen virtual depth camera (OSMesa, software OpenGL: no display, no GPU).

#include <memory>
#include <vector>

#include "cell/frame.h"
#include "sim/render/triangle_mesh.h"

namespace cb::sim {

struct DepthRendererOptions {
  double near_clip = 0.05;  ///< [m]
  double far_clip = 5.0;    ///< [m]; farther surfaces read as no data (NaN)
  bool render_rgb = true;   ///< also produce a shaded colour image (costs a little)

  bool IsValid(std::string* why) const;
};

/// Renders triangle meshes through a pinhole CameraModel into a Frame: metric z-depth (NaN = no
/// surface), a cloth mask (pixels whose nearest surface is a kCloth mesh) and shaded RGB.
/// One renderer owns one OSMesa context; use one per thread.
class DepthRenderer {
 public:
  /// Throws cb::Error when the camera or options are invalid or OSMesa cannot make a context.
  DepthRenderer(const CameraModel& camera, const DepthRendererOptions& options = {});
  ~DepthRenderer();
  DepthRenderer(const DepthRenderer&) = delete;
  DepthRenderer& operator=(const DepthRenderer&) = delete;

  /// Renders the meshes. `timestamp` is copied into the frame.
  Frame Render(const std::vector<const TriangleMesh*>& meshes, double timestamp = 0.0);

  const CameraModel& camera() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cb::sim
