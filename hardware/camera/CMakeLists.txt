# cb_hardware_camera: the stereo head's two still cameras through libgphoto2 (Debian
# libgphoto2-dev), the pair capture and the head as a DepthSensor (docs/hardware.md, "Cameras").
pkg_check_modules(GPHOTO2 REQUIRED IMPORTED_TARGET libgphoto2)
add_library(cb_hardware_camera
  gphoto_camera.cpp
  stereo_head.cpp
  camera_double.cpp
)
target_include_directories(cb_hardware_camera PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_hardware_camera PUBLIC cb_cell cb_perception_stereo
                      PRIVATE PkgConfig::GPHOTO2 opencv_imgcodecs opencv_imgproc)
cb_warnings(cb_hardware_camera)
