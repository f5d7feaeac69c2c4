#!/usr/bin/env bash
# The DDPGfD learner's update on the arm insertion shapes, twin critics on two threads vs one.
# ddpgfd_update_bench (tests/learner/ddpgfd_update_bench.cc) times the update of
# configs/insertion-ddpgfd.yaml's learner (obs 26, act 7, 128-128, batch 256, n = 10, BC, target
# smoothing, policy delay 2) with learner.parallel_critics on and off, in alternating repeats in
# one process, so the ratio compares like with like on this machine at this moment. The
# parallel figure needs a second free physical core: where the second vCPU is busy or shares
# the first one's execution units, the hand-over between the threads costs more than it saves
# (0.80-1.00 on a 2-vCPU AMD EPYC VM; learner.parallel_critics is off by default for that).
# Usage: bench.sh learner [SECONDS] [REPEATS]
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-2}
repeats=${2:-5}
build=${APPRENTICE_BUILD_DIR:-build}
cmake --build "$build" -j2 --target ddpgfd_update_bench >/dev/null
cpu=$(lscpu | sed -n 's/^Model name: *//p' | head -1)
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
echo "machine: $cpu, $(nproc) cores; load before: $load_before"
out=$(OPENBLAS_NUM_THREADS=1 "$build/bin/ddpgfd_update_bench" --seconds "$seconds" --repeats "$repeats")
echo "$out"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
val() { sed -n "s/^$1=//p" <<<"$out"; }
echo "RESULT learner updates_per_s_parallel_critics=$(val updates_per_s_parallel_critics)" \
  "updates_per_s_sequential_critics=$(val updates_per_s_sequential_critics)" \
  "parallel_vs_sequential=$(val parallel_vs_sequential) cores=$(nproc) load1_before=${load_before%% *}"
