# No tests at the root of benchmarks/: each folder's tests sit in its mirror folder
# (tests/benchmarks/<folder>/, listed in tests/CMakeLists.txt).
