#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs from Debian's archive whatever headkit needs and the machine lacks. Run as root
# (or with sudo available). Quiet and quick when everything is already there.
#   tools/install-deps.sh            build, test and cross-build dependencies
set -euo pipefail

packages=(
  cmake g++ make pkg-config               # build
  libeigen3-dev                           # host math
  libcli11-dev nlohmann-json3-dev         # the CLI's argument parsing and JSON
  libserialport-dev                       # the device client's real serial ports
  libgtest-dev libbenchmark-dev           # tests and benchmarks
  libyaml-cpp-dev                         # camera calibration files: OpenCV's and ROS's YAML (host/src/camera_file.cpp)
  qemu-system-arm                         # runs the Cortex-M4 images (golden vectors, costs)
  libunicorn-dev                          # the STM32F405 emulator: the flashed ELF on Unicorn's Cortex-M4 (tests/stm32)
  clang libclang-rt-14-dev                # libFuzzer (with ASan + UBSan) for the protocol fuzz target
  clang-format clang-tidy                 # the house checks: tools/check-format.sh, tools/run-clang-tidy.sh
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib  # Cortex-M builds
  pybind11-dev python3-dev python3-numpy python3-pytest  # the Python bindings and their tests
  stm32flash                              # the ROM-bootloader recovery path (tools/recover-stm32.sh) and its test
  libopencv-calib3d-dev                   # the yardstick the camera model is tested against (projectPoints, FileStorage)
  libopencv-imgproc-dev libopencv-videoio-dev libopencv-imgcodecs-dev  # headkit::vision: blob detection, VideoCapture for real cameras and video files, image files
  liburdfdom-dev liburdfdom-tools liborocos-kdl-dev  # the URDF's yardsticks: urdfdom's parser and check_urdf, Orocos KDL's chains
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then exit 0; fi

echo "installing from Debian: ${missing[*]}"
sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
