# cb_render: the off-screen virtual depth camera (OSMesa / llvmpipe) and a reference CPU ray
# caster. No Bullet here: the physics (cb_sim) hands plain triangle meshes over.
add_library(cb_render
  depth_renderer.cpp
  ray_cast.cpp
  stereo_renderer.cpp
  triangle_mesh.cpp
)
target_link_libraries(cb_render PUBLIC cb_cell Eigen3::Eigen opencv_core PRIVATE opencv_imgproc PkgConfig::OSMESA)
cb_warnings(cb_render)
