# Timing of the stereo matcher (perception/stereo) at VGA and larger sizes: a small timing
# program reporting wall and CPU time (docs/stereo.md, "Speed").
add_executable(stereo_speed stereo_speed.cpp)
target_link_libraries(stereo_speed PRIVATE cb_perception_stereo CLI11::CLI11)
target_include_directories(stereo_speed PRIVATE ${CB_SOURCE_ROOT})
cb_warnings(stereo_speed)
