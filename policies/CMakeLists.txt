# cb_policies: manipulation policies. They see Frames and perception results, never Bullet.
add_library(cb_policies
  flattening/cloth_region.cpp
  flattening/single_arm.cpp
  flattening/table_geometry.cpp
  flattening/single_arm_policy.cpp
  policy.cpp
)
target_include_directories(cb_policies PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_policies PUBLIC cb_cell cb_perception nlohmann_json::nlohmann_json opencv_imgproc)
cb_warnings(cb_policies)

# one folder per further policy family, each its own library (added when it has a CMakeLists.txt)
cb_add_subdirs(grasping dual_arm)
