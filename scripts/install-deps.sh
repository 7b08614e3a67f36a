#!/usr/bin/env bash
# Installs every Debian 12 package Saccade needs to build, test and run its demos.
# Idempotent: packages already present are left alone. Run as root (or through sudo).
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config ccache git
  # core host and CLI
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  # file I/O for `saccade node` (images, float maps, WAV)
  libopencv-dev libsndfile1-dev
  # tests and benchmarks
  doctest-dev libbenchmark-dev python3
  # the GStreamer side of the dispatch benchmark (fakesrc, identity, fakesink are core elements)
  gstreamer1.0-tools
  # test oracles (cv2 and numpy for /usr/bin/python3)
  python3-opencv python3-numpy
  # PCD source and writer (plugins/io, saccade_io_pcl)
  libpcl-dev
  # simulator (plugins/sim): Eigen geometry; espeak-ng synthesizes the simulated voices
  libeigen3-dev espeak-ng
  libsamplerate0-dev
  # test oracles for the systems (scipy, scikit-learn) and OpenCV's sample data
  python3-scipy python3-sklearn opencv-doc opencv-data
  # System 2: libsvm C-SVC (svm-train/svm-predict are the parity oracle), fuzzylite engine and CLI
  libsvm-dev libsvm-tools libfuzzylite-dev fuzzylite
  # device backends of the drivers: OpenNI2 (Asus Xtion), libdc1394 (Bumblebee), ALSA (microphones)
  libopenni2-dev libdc1394-dev libasound2-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
