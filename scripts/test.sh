#!/usr/bin/env bash
# README command 2: set up a fresh machine, build, and pass the tests; then the library as
# others use it: installed (cmake --install) and found by examples/downstream, and the core
# built and tested without Bullet and OSMesa (-DCLOTHBENCH_WITH_SIM=OFF).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 600

echo "test: install and the downstream example" >&2
rm -rf build/install build/downstream
cmake --install build --prefix build/install >/dev/null
cmake -S examples/downstream -B build/downstream -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$PWD/build/install" >/dev/null
cmake --build build/downstream -j "$(nproc)"
CLOTHBENCH_DATA_DIR="$PWD/build/install/share/clothbench" \
  build/downstream/downstream build/downstream/out

if [ -d build/install/lib/python3/dist-packages/clothbench ]; then
  echo "test: the installed Python module (docs/python.md)" >&2
  py=python3; [ -x /usr/bin/python3 ] && py=/usr/bin/python3   # the Debian packages' interpreter
  (cd build && PYTHONPATH="$PWD/install/lib/python3/dist-packages" "$py" -c '
import clothbench as cb
f = cb.make_cell().capture()
assert f.depth.dtype.name == "float32" and f.depth.shape == (480, 640), f.depth.shape
assert cb.parse(f).flatness.global_percent > 99
print("installed clothbench module: capture and parse ok")')
fi

echo "test: the core without the simulator (CLOTHBENCH_WITH_SIM=OFF)" >&2
cmake -S . -B build-nosim -G Ninja -DCMAKE_BUILD_TYPE=Release -DCLOTHBENCH_WITH_SIM=OFF \
      -DCB_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-nosim -j "$(nproc)"
ctest --test-dir build-nosim --output-on-failure -j "$(nproc)" --timeout 600
echo "test: all passed" >&2
