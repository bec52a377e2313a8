# The stereo matcher, triangulation and .npy/.npz readers (perception/stereo), on synthetic
# pairs with known disparity and, when installed, the Middlebury pairs (docs/stereo.md).
find_package(ZLIB REQUIRED)  # the tests write .npz files of their own
cb_add_test(perception_stereo_test matcher_test.cpp calibration_test.cpp npy_test.cpp
            chessboard_calibration_test.cpp hand_eye_test.cpp)
target_link_libraries(perception_stereo_test PRIVATE cb_perception_stereo opencv_imgcodecs ZLIB::ZLIB)
