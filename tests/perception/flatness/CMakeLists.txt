cb_add_test(perception_flatness_test flatness_test.cpp)
target_link_libraries(perception_flatness_test PRIVATE cb_perception_flatness)
# The response table of docs/perception.md ("Global flatness"): not a test, an analysis tool.
add_executable(flatness_response flatness_response.cpp)
target_link_libraries(flatness_response PRIVATE cb_perception)
target_include_directories(flatness_response PRIVATE ${CB_SOURCE_ROOT})
cb_warnings(flatness_response)
