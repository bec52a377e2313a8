# Stereo matcher evaluation on real ground truth (Middlebury Aloe and Motorcycle, beside
# OpenCV's StereoSGBM) (timing: benchmarks/speed/stereo). docs/stereo.md.
add_library(cb_stereo_metrics disparity_metrics.cpp)
target_link_libraries(cb_stereo_metrics PUBLIC cb_cell opencv_core)
cb_warnings(cb_stereo_metrics)

add_executable(stereo_eval stereo_eval.cpp)
target_link_libraries(stereo_eval PRIVATE cb_stereo_metrics cb_perception_stereo opencv_calib3d
                      opencv_imgcodecs nlohmann_json::nlohmann_json CLI11::CLI11)
cb_warnings(stereo_eval)


# The simulated stereo head against the renderer's ground truth (results/stereo/rendered.*).
if(TARGET cb_sim_cell)
  add_executable(rendered_stereo_eval rendered_stereo_eval.cpp)
  target_compile_definitions(rendered_stereo_eval PRIVATE CB_SOURCE_DIR="${CB_SOURCE_ROOT}")
  target_link_libraries(rendered_stereo_eval PRIVATE cb_sim_cell opencv_imgcodecs opencv_imgproc
                        nlohmann_json::nlohmann_json CLI11::CLI11)
  cb_warnings(rendered_stereo_eval)
endif()
