# cb_cell: the interface both backends implement, and the file formats of its data.
add_library(cb_cell
  camera_model.cpp
  cell.cpp
  cell_spec.cpp
  hardware_spec.cpp
  data_dir.cpp
  frame.cpp
  io/camera_yaml.cpp
  io/cell_yaml.cpp
  io/hardware_yaml.cpp
  io/depth_png.cpp
  io/frame_io.cpp
  io/ply.cpp
)
target_include_directories(cb_cell PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_cell PUBLIC Eigen3::Eigen opencv_core opencv_imgcodecs PRIVATE yaml-cpp)
cb_warnings(cb_cell)
