# cb_policy_dual_arm: the dual-arm flattening policy of thesis 4.5.2 (largest wrinkle by volume,
# grasps where the halves' perpendiculars meet the contour, the seven poses of Fig. 4.7, Alg. 7,
# single-arm fallback). The image geometry, Alg. 7 and the poses need no robot; the planning part
# (dual_arm_policy.cpp) needs the kinematic model and planner (cb_robot).
add_library(cb_policy_dual_arm
  wrinkle_geometry.cpp
  pose_exploration.cpp
  flattening_poses.cpp
)
target_include_directories(cb_policy_dual_arm PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_policy_dual_arm PUBLIC cb_cell cb_policies Eigen3::Eigen opencv_imgproc)
if(TARGET cb_robot)
  target_sources(cb_policy_dual_arm PRIVATE dual_arm_policy.cpp dual_arm_flattening_policy.cpp)
  target_link_libraries(cb_policy_dual_arm PUBLIC cb_robot)
  target_compile_definitions(cb_policy_dual_arm PUBLIC CB_WITH_DUAL_ARM_PLANNER=1)
endif()
cb_warnings(cb_policy_dual_arm)
