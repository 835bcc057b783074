#!/usr/bin/env bash
# Installs legd's build and test dependencies from Debian's packages.
# Idempotent: runs `apt-get update` once, and only when something is missing.
# Usage (as root on Debian 12): tools/install-deps.sh
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev
  liblcm-dev liblcm-bin libglib2.0-dev
  libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev
  liburdfdom-dev
  libcli11-dev
  libsystemd-dev
  # libqhull-dev: the mujoco::mujoco CMake target lists /usr/include/libqhull_r
  libmujoco-dev libqhull-dev
  can-utils
  user-mode-linux kmod iproute2
  gnuplot-nox
  # packaging (issue 13): the .deb (dpkg-shlibdeps: dpkg-dev, file), man pages, the unit's
  # checks (systemd-analyze, systemd-sysusers; man for Documentation=)
  dpkg-dev file help2man man-db systemd
  # legd-lcm-spy: Java classes of legd's types (javac), lcm-spy's own jar and its charts
  default-jdk-headless liblcm-java libjchart2d-java
  # the extra configurations of `legd.sh test --all`: ASan+UBSan with libFuzzer, TSan
  clang-14 libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run this script as root (or install them with sudo apt-get install)" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
