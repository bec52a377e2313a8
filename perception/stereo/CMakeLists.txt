# cb_perception_stereo: the C3D-style matcher (thesis 2.1.5), stereo calibration data and
# triangulation (2.1.4), and .npy/.npz readers for ground truth. docs/stereo.md.
# OpenCV calib3d (cv::filterSpeckles, cv::undistortPoints; StereoSGBM for the evaluation) is
# imported here like core/imgproc/imgcodecs in the top CMakeLists (Debian ships no config).
if(NOT TARGET opencv_calib3d)
  find_library(CB_OPENCV_calib3d_LIBRARY opencv_calib3d REQUIRED)
  add_library(opencv_calib3d SHARED IMPORTED GLOBAL)
  set_target_properties(opencv_calib3d PROPERTIES
    IMPORTED_LOCATION ${CB_OPENCV_calib3d_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${CB_OPENCV_INCLUDE_DIR})
endif()
find_package(ZLIB REQUIRED)

add_library(cb_perception_stereo
  calibration.cpp
  chessboard_calibration.cpp
  hand_eye.cpp
  matcher.cpp
  npy.cpp
  stereo_frame.cpp
)
target_link_libraries(cb_perception_stereo PUBLIC cb_cell opencv_core opencv_imgproc
                      PRIVATE opencv_calib3d opencv_imgcodecs ZLIB::ZLIB)
cb_warnings(cb_perception_stereo)
