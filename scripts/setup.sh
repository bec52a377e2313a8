#!/usr/bin/env bash
# Installs every build and test dependency of clothbench from Debian packages.
# Safe to run again: apt-get skips what is already there. Needs root (or sudo).
set -euo pipefail

packages=(
  build-essential cmake pkg-config ninja-build git
  libbullet-dev                      # soft-body cloth physics (float build: bullet.pc)
  libosmesa6-dev libgl-dev           # off-screen software OpenGL for the virtual depth camera
  libeigen3-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  liburdfdom-dev liburdfdom-tools    # URDF parsing and check_urdf
  libassimp-dev                      # garment meshes (OBJ/STL)
  libyaml-cpp-dev nlohmann-json3-dev libspdlog-dev libfmt-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  librsvg2-bin                       # rsvg-convert: PNG copies of the report's SVG plots
  libmujoco-dev                      # benchmarks/speed/sim/mujoco_peer: the same cloth stepped in MuJoCo
  python3                            # urdf/make_clopema_urdf.py (a test checks the URDF is its output)
  python3-dev python3-pybind11 pybind11-dev python3-numpy   # the Python module (docs/python.md)
  python3-pytest                     # its tests (CTest: python_binding)
  clang libclang-rt-14-dev           # scripts/fuzz.sh: libFuzzer, ASan and UBSan runtimes
  slurmctld slurmd slurm-client munge  # the single-node Slurm cluster of the cluster test
  libopencv-calib3d-dev              # StereoSGBM (the matcher's peer), stereo and hand-eye calibration
  libopencv-ml-dev                   # random forest (recognition)
  libsvm-dev                         # SVM (recognition)
  libvlfeat-dev                      # vl/lbp.h: the reference uniform-LBP set (recognition tests)
  libgphoto2-dev                     # the hardware stereo head (two DSLRs)
  zlib1g-dev                         # reading NumPy .npz ground truth (Motorcycle)
  opencv-doc                         # test data: Middlebury Aloe pair, 13 chessboard stereo pairs
  python3-skimage                    # test data: Middlebury 2014 Motorcycle (quarter size)
)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed" >&2
  exit 0
fi
echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
