# cb_sensors: depth sensors other than the ideal renderer (docs/sensors.md). Pure functions on a
# depth image and its camera (no Bullet, no OpenGL), and DepthSensor wrappers applying them.
add_library(cb_sensors
  xtion.cpp
)
target_include_directories(cb_sensors PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_sensors PUBLIC cb_cell Eigen3::Eigen opencv_core)
cb_warnings(cb_sensors)

# The simulated stereo head (stereo_head.h): the textured pair of sim/render, the matcher and
# triangulation of perception/stereo.
if(TARGET cb_render)
  add_library(cb_stereo_head stereo_head.cpp)
  target_include_directories(cb_stereo_head PUBLIC ${CB_INCLUDE})
  target_link_libraries(cb_stereo_head PUBLIC cb_cell cb_render cb_perception_stereo Eigen3::Eigen
                        opencv_core)
  cb_warnings(cb_stereo_head)
endif()
