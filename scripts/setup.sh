#!/usr/bin/env bash
# Installs every Debian package that apprentice's build, tests and benchmarks need, then
# configures and builds into build/. Idempotent: a second run installs nothing and only
# rebuilds what changed. Prints one line per step (packages, configure, build progress every
# 10 % or 30 s, total time); the full output goes to build/setup.log, and on failure the step
# that failed and the end of that log are printed.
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
  # multihost_netns_test: sshds of its own in network namespaces, for launch_cluster.sh --hosts
  # (on a machine with systemd, Debian also enables its own ssh service: see deploy/README.md)
  openssh-client openssh-server
  openssl  # scripts/make_certs.sh: DDS Security certificates (--secure, dds_security_test)
  clang-format  # scripts/check_format.sh
  ffmpeg  # ffprobe: video_test checks the H.264 MP4s apprentice-render writes
  clang libclang-rt-dev  # scripts/fuzz.sh: clang's libFuzzer, ASan and UBSan runtimes
  libfastrtps-dev fastddsgen  # interop_fastdds_test: a Fast-DDS 2.9 peer (proto/README.md)
)
bench_packages=(python3-torch python3-numpy)

build=1
for arg in "$@"; do
  case "$arg" in
    --bench) packages+=("${bench_packages[@]}") ;;
    --no-build) build=0 ;;
    -h|--help) sed -n '2,/^[^#]/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown argument '$arg' (see --help)" >&2; exit 2 ;;
  esac
done

start=$SECONDS
log=build/setup.log
mkdir -p build
: >"$log"
say() { echo "setup.sh: $*"; }
elapsed() { local s=$((SECONDS - start)); printf '%d:%02d' $((s / 60)) $((s % 60)); }
fail() {  # step [extra lines to show first]
  echo "setup.sh: $1 failed after $(elapsed); full log: $log" >&2
  [ -z "${2:-}" ] || printf '%s\n' "$2" >&2
  echo "--- last lines of $log:" >&2
  tail -n 20 "$log" >&2
  exit 1
}

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=""
  [ "$(id -u)" = 0 ] || sudo="sudo"
  say "packages: installing ${#missing[@]} of ${#packages[@]}: ${missing[*]}"
  say "packages: apt-get update"
  $sudo apt-get update >>"$log" 2>&1 || fail "apt-get update"
  say "packages: apt-get install"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}" \
    >>"$log" 2>&1 || fail "apt-get install"
  say "packages: installed ($(elapsed))"
else
  say "packages: all ${#packages[@]} installed"
fi

((build)) || { say "done in $(elapsed) (--no-build)"; exit 0; }
if [ -f build/CMakeCache.txt ]; then
  say "configure: build/ is configured"
else
  say "configure: cmake -S . -B build -DCMAKE_BUILD_TYPE=Release"
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >>"$log" 2>&1 || fail "cmake configure"
  say "configure: done ($(elapsed))"
fi

# Reads the build's output, appends it to the log and prints a progress line each time the
# build passes a multiple of 10 % (Makefile "[ 42%]" or Ninja "[12/345]" lines) and at least
# every 30 s. read -t returns early so the 30 s line comes even while one file compiles for
# long; what it read of an unfinished line is kept for the next read.
progress() {
  local line partial="" pct=0 shown=-1 last=$SECONDS compiled=0 rc
  while :; do
    if IFS= read -r -t 5 line; then
      line=$partial$line
      partial=""
    else
      rc=$?
      if ((rc > 128)); then  # timed out
        partial+=$line
      else
        [ -z "$partial$line" ] || printf '%s\n' "$partial$line" >>"$log"
        break
      fi
      line=""
    fi
    if [ -n "$line" ]; then
      printf '%s\n' "$line" >>"$log"
      if [[ $line =~ ^\[\ *([0-9]+)%\] ]]; then
        ((BASH_REMATCH[1] > pct)) && pct=${BASH_REMATCH[1]}
      elif [[ $line =~ ^\[([0-9]+)/([0-9]+)\] ]]; then
        local p=$((100 * BASH_REMATCH[1] / BASH_REMATCH[2]))
        ((p > pct)) && pct=$p
      fi
      [[ $line == *"Building "* || $line == *"Linking "* || $line == *"Generating "* ]] && compiled=$((compiled + 1))
    fi
    if ((compiled > 0 && (pct / 10 > shown / 10 || SECONDS - last >= 30))); then
      say "build: $pct % ($(elapsed))"
      shown=$pct
      last=$SECONDS
    fi
  done
  ((compiled > 0)) || say "build: up to date"
}

jobs=2
say "build: cmake --build build -j$jobs"
if ! cmake --build build -j"$jobs" 2>&1 | progress; then
  fail "build" "$(grep -E "error|Error" "$log" | head -n 30)"
fi
say "done in $(elapsed) (log: $log)"
