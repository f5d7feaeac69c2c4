#!/usr/bin/env bash
# Installs every Debian package that apprentice's build, tests and benchmarks need, then
# configures and builds into build/. Idempotent: a second run installs nothing and only
# rebuilds what changed. Quiet on success; on failure it says which step failed.
#
#   scripts/setup.sh            build dependencies + build
#   scripts/setup.sh --bench    also the packages only the benchmarks use (PyTorch for comparisons)
#   scripts/setup.sh --no-build only install packages
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  cmake g++ make pkg-config git
  libeigen3-dev libopenblas-dev
  libmujoco-dev libqhull-dev  # mujoco's CMake target names qhull's include dir
  cyclonedds-dev cyclonedds-tools
  libceres-dev
  libopencv-dev libosmesa6-dev
  libhdf5-dev
  libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  iproute2 procps python3
)
bench_packages=(python3-torch python3-numpy)

build=1
for arg in "$@"; do
  case "$arg" in
    --bench) packages+=("${bench_packages[@]}") ;;
    --no-build) build=0 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown argument '$arg' (see --help)" >&2; exit 2 ;;
  esac
done

fail() { echo "setup.sh: $1 failed; see $2" >&2; tail -n 20 "$2" >&2; exit 1; }

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=""
  [ "$(id -u)" = 0 ] || sudo="sudo"
  log=$(mktemp /tmp/apprentice-apt.XXXXXX.log)
  echo "setup.sh: installing ${#missing[@]} Debian packages: ${missing[*]}"
  $sudo apt-get update >"$log" 2>&1 || fail "apt-get update" "$log"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}" \
    >>"$log" 2>&1 || fail "apt-get install" "$log"
  rm -f "$log"
fi

((build)) || exit 0
log=build/setup.log
mkdir -p build
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >"$log" 2>&1 || fail "cmake configure" "$log"
fi
cmake --build build -j2 >"$log" 2>&1 || { grep -E "error|Error" "$log" | head -n 30 >&2; fail "build" "$log"; }
