# Speed of the composed parse (docs/perception.md): geometry parse and clustering baseline at
# 640 x 480 (targets: median <= 30 ms each, one thread), 1280 x 960 and 2464 x 1632.
cb_add_benchmark(perception_parse_speed parse_speed.cpp)
target_link_libraries(perception_parse_speed PRIVATE cb_perception)
