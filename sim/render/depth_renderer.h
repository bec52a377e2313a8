#pragma once
// Off-screen virtual depth camera (OSMesa, software OpenGL: no display, no GPU).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cell/frame.h"
#include "sim/render/triangle_mesh.h"

namespace cb::sim {

/// Where the metric depth comes from (docs/rendering.md compares them with numbers).
enum class DepthSource : uint8_t {
  /// Camera-frame z written by the fragment shader into a 32-bit float colour attachment:
  /// exact perspective-correct interpolation, error ~1e-6 relative at any distance (default).
  kEyeZFloat = 0,
  /// The window-space depth buffer (GL_DEPTH_COMPONENT32F) read back and linearised with
  /// z = 2nf / (f + n - (2d - 1)(f - n)); kept to measure the choice, not for normal use.
  kDepthBuffer32F = 1,
  /// As kDepthBuffer32F with a 24-bit fixed-point depth buffer (what OSMesa's own buffer has).
  kDepthBuffer24 = 2,
};

/// A procedural surface texture for the colour image: a stereo matcher needs texture on the
/// cloth and the table (thesis 2.1.5; docs/stereo.md "Rendered stereo pairs"). A solid texture
/// in world coordinates, so that every camera sees the same pattern on the same surface point.
/// Cloth meshes get a woven pattern (warp and weft at `weave_period`) over multi-octave value
/// noise; the table gets isotropic noise on its own lattice, its finest octave 1.25 x coarser.
struct SurfaceTexture {
  bool enabled = false;       ///< off: plain Lambert colour (the default, unchanged images)
  std::uint32_t seed = 0;     ///< seed of the value-noise lattice (same seed: same pattern)
  double scale = 0.004;       ///< [m] lattice spacing of the finest noise octave on the cloth
  double weave_period = 0.008;  ///< [m] period of the cloth's warp / weft modulation
  double contrast = 0.6;      ///< modulation depth in [0, 1]: albedo in [1 - contrast, 1]
  /// True when scale and weave_period are positive and finite and contrast is in [0, 1].
  bool IsValid(std::string* why) const;
};

/// Options of the virtual depth camera (thesis 3.3: a depth camera over the table).
struct DepthRendererOptions {
  /// [m] near clipping plane; surfaces closer read as no data. 5 cm: nothing in the cell comes
  /// closer to the overhead camera (1 m above the table) than that.
  double near_clip = 0.05;
  /// [m] far clipping plane; farther surfaces read as no data (NaN). 5 m covers the cell.
  double far_clip = 5.0;
  /// Also produce a shaded colour image (Lambert, camera headlight); costs a little.
  bool render_rgb = true;
  /// See DepthSource; the default is the precise one.
  DepthSource depth_source = DepthSource::kEyeZFloat;
  /// Texture of the colour image (used when render_rgb); off by default.
  SurfaceTexture texture;

  /// True when 0 < near_clip < far_clip, both finite.
  bool IsValid(std::string* why) const;
};

/// What the last Render() call did (for tests of buffer reuse and for benchmarks).
struct RenderStats {
  int64_t triangles_drawn = 0;    ///< triangles sent to GL
  int64_t triangles_skipped = 0;  ///< triangles dropped for a non-finite vertex
  int64_t bytes_uploaded = 0;     ///< vertex + index bytes copied to GL buffers this frame
};

/// Renders triangle meshes through a pinhole CameraModel into a Frame: metric z-depth (CV_32F
/// metres, NaN = no surface), a cloth mask (CV_8U, 255 where the nearest visible surface belongs
/// to a kCloth mesh, else 0) and shaded RGB (CV_8UC3 BGR, when options.render_rgb).
/// The projection reproduces CameraModel exactly (fx != fy, any principal point; pixel centres at
/// integer coordinates). Triangles with a non-finite vertex are skipped (counted in
/// last_stats()). GL buffers are kept between frames (mesh i of one call reuses the buffers of
/// mesh i of the previous call) and only the changed range of vertices is uploaded.
/// One renderer owns one OSMesa context; several renderers may work in different threads at the
/// same time. Calls on one renderer are serialised by an internal mutex.
class DepthRenderer {
 public:
  /// Throws cb::Error when the camera or options are invalid (including a distorted camera, or
  /// an image larger than GL allows) or OSMesa cannot make a context.
  DepthRenderer(const CameraModel& camera, const DepthRendererOptions& options = {});
  ~DepthRenderer();
  DepthRenderer(const DepthRenderer&) = delete;
  DepthRenderer& operator=(const DepthRenderer&) = delete;

  /// Renders the meshes. `timestamp` is copied into the frame. Null pointers are ignored.
  /// Throws cb::Error when a triangle refers to a vertex that does not exist.
  Frame Render(const std::vector<const TriangleMesh*>& meshes, double timestamp = 0.0);

  /// Moves the camera (intrinsics stay) for the next Render(); frames carry the new pose.
  /// Throws cb::Error for a pose that is not rigid.
  void SetCameraPose(const Eigen::Isometry3d& world_T_camera);
  /// The camera: as given at construction, at the pose of the last SetCameraPose.
  const CameraModel& camera() const;
  /// The options given at construction.
  const DepthRendererOptions& options() const;
  /// Counters of the last Render() call.
  const RenderStats& last_stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cb::sim
