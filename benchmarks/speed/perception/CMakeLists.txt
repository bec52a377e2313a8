# Speed of the surface stages (docs/perception.md): B-spline fit and the whole chain at 640 x 480,
# 1280 x 960 and 2464 x 1632, single-threaded.
cb_add_benchmark(surface_benchmark surface_benchmark.cpp)
target_link_libraries(surface_benchmark PRIVATE cb_perception_surface)
