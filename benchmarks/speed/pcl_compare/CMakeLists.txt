# Side-by-side comparison of our normal + curvature estimation (cb_perception_surface, stopped
# after the curvature stage) with PCL's NormalEstimation + PrincipalCurvaturesEstimation on the
# same organised cloud of a synthetic sphere cap (docs/perception.md "PCL comparison").
# PCL is heavy: it stays out of the default set-up and out of CI. Configure with
# -DCB_WITH_PCL=ON on a machine with libpcl-dev installed by hand.
option(CB_WITH_PCL "Build the PCL comparison benchmark (needs libpcl-dev)" OFF)

if(CB_WITH_PCL)
  find_package(PCL QUIET COMPONENTS common features search kdtree)
  if(PCL_FOUND)
    cb_add_benchmark(pcl_compare pcl_compare.cpp)
    target_include_directories(pcl_compare SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_compile_definitions(pcl_compare PRIVATE ${PCL_DEFINITIONS})
    target_link_libraries(pcl_compare PRIVATE ${PCL_LIBRARIES} cb_perception_surface cb_cell)
  else()
    message(STATUS "CB_WITH_PCL is ON but PCL (common features search kdtree) was not found: "
                   "pcl_compare is not built (install libpcl-dev)")
  endif()
else()
  message(STATUS "pcl_compare left out (configure with -DCB_WITH_PCL=ON, needs libpcl-dev)")
endif()
