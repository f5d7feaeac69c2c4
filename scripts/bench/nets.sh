#!/usr/bin/env bash
# nets: DDPG (256-256, batch 256) and PPO (64-64, batch 64) updates/s vs PyTorch CPU, 1 thread; sgemm peak; denormal weights, FTZ/DAZ off vs on
#
# Builds tests/nets/nets_bench into build/ (NETS_BENCH_BUILD overrides), then alternates rounds of
# nets_bench (sgemm peak, DDPG, PPO, batch-1 inference, DDPG with denormals) and
# scripts/bench/nets_torch.py (the same updates in PyTorch) so both see the same machine load.
# Every rate is the median over rounds of medians of repeats; the sgemm peak is the best round.
# ddpg_ratio_vs_torch compares against the PyTorch update that does the same work (critic frozen
# during the actor step); the CleanRL-style ratio is printed beside it.
# gflops_fraction_of_sgemm = GEMM flops of one DDPG update * updates/s / sgemm peak.
# Denormals (see core/runtime/float_environment.h): nets_bench also times the DDPG update with
# denormal weights planted (a quarter of the hidden units of every net;
# NETS_BENCH_DENORMAL_FRACTION overrides), with FTZ/DAZ off and on, alternating:
# ddpg_denormal_ftz_speedup = on / off (what flushing, as every process does, buys on this CPU).
set -euo pipefail
cd "$(dirname "$0")/../.."

build=${NETS_BENCH_BUILD:-build}
rounds=${NETS_BENCH_ROUNDS:-3}
seconds=${NETS_BENCH_SECONDS:-1}
denormal_fraction=${NETS_BENCH_DENORMAL_FRACTION:-0.25}
# Debian's python3-torch lives in the system interpreter, which a pyenv shim may hide.
python=/usr/bin/python3
[ -x "$python" ] || python=python3

export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1

log=$(mktemp /tmp/apprentice-nets-bench.XXXXXX.log)
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >"$log" 2>&1 ||
    { tail -n 20 "$log" >&2; echo "nets.sh: configure failed" >&2; exit 1; }
fi
cmake --build "$build" -j2 --target nets_bench >"$log" 2>&1 ||
  { grep -E "error" "$log" | head -n 20 >&2; echo "nets.sh: build failed, see $log" >&2; exit 1; }
rm -f "$log"
"$python" -c "import torch" 2>/dev/null ||
  { echo "nets.sh: PyTorch missing (scripts/setup.sh --bench installs python3-torch)" >&2; exit 1; }

out=$(mktemp -d /tmp/apprentice-nets-bench.XXXXXX)
trap 'rm -rf "$out"' EXIT
cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1)
echo "nets: $rounds rounds, single thread (OPENBLAS_NUM_THREADS=1, torch.set_num_threads(1))," \
  "OPENBLAS_CORETYPE=${OPENBLAS_CORETYPE:-unset}, ${cpu:-unknown CPU}, $(getconf _NPROCESSORS_ONLN) cores," \
  "load $(cut -d' ' -f1 /proc/loadavg)"
for ((r = 1; r <= rounds; r++)); do
  "$build/bin/nets_bench" --seconds "$seconds" --repeats 3 --denormal-fraction "$denormal_fraction" \
    >>"$out/apprentice.txt"
  "$python" scripts/bench/nets_torch.py --seconds "$seconds" --repeats 3 >>"$out/torch.txt"
done

"$python" - "$out/apprentice.txt" "$out/torch.txt" <<'PY'
import statistics, sys
vals = {}
for path in sys.argv[1:]:
    for line in open(path):
        key, _, value = line.strip().partition("=")
        try:
            vals.setdefault(key, []).append(float(value))
        except ValueError:
            vals[key] = [value]
m = {k: statistics.median(v) if isinstance(v[0], float) else v[0] for k, v in vals.items()}
m["sgemm_gflops"] = max(vals["sgemm_gflops"])  # a peak: the best round
ddpg, ppo = m["ddpg_updates_per_s"], m["ppo_updates_per_s"]
t_ddpg, t_ddpg_cleanrl = m["torch_ddpg_frozen_critic_updates_per_s"], m["torch_ddpg_updates_per_s"]
t_ppo = m["torch_ppo_updates_per_s"]
fraction = m["ddpg_gflops"] / m["sgemm_gflops"]
d_off, d_on = m["ddpg_denormal_updates_per_s"], m["ddpg_denormal_ftz_updates_per_s"]
rows = [
    ("sgemm peak, 1024^3 single thread", f"{m['sgemm_gflops']:.1f} GFLOP/s"),
    ("apprentice DDPG update", f"{ddpg:.1f} /s ({m['ddpg_mflop_per_update']:.1f} MFLOP of GEMMs "
     f"each: {m['ddpg_gflops']:.1f} GFLOP/s, {fraction:.2f} of the sgemm peak)"),
    (f"torch {m['torch_version']} DDPG, same work", f"{t_ddpg:.1f} /s (ratio {ddpg / t_ddpg:.2f})"),
    (f"torch {m['torch_version']} DDPG, CleanRL style",
     f"{t_ddpg_cleanrl:.1f} /s (ratio {ddpg / t_ddpg_cleanrl:.2f}; its actor step also computes "
     f"the critic's weight gradients)"),
    ("apprentice PPO minibatch update", f"{ppo:.1f} /s"),
    (f"torch {m['torch_version']} PPO minibatch update", f"{t_ppo:.1f} /s (ratio {ppo / t_ppo:.2f})"),
    ("apprentice DDPG update, denormal weights",
     f"{d_off:.1f} /s FTZ/DAZ off, {d_on:.1f} /s on: speedup {d_on / d_off:.2f} "
     f"({m['ddpg_denormal_weight_fraction']:.0%} of the weights planted denormal; "
     f"on vs random weights {d_on / ddpg:.2f})"),
    ("actor inference, batch 1", f"DDPG 256-256 policy {m['act_ddpg_policy_us']:.1f} us, "
     f"PPO 64-64 policy + sample {m['act_ppo_policy_us']:.1f} us"),
]
for label, value in rows:
    print(f"{label + ':':<42} {value}")
print(f"RESULT nets ddpg_updates_per_s={ddpg:.1f} ddpg_ratio_vs_torch={ddpg / t_ddpg:.2f} "
      f"ppo_ratio_vs_torch={ppo / t_ppo:.2f} gflops_fraction_of_sgemm={fraction:.2f} "
      f"ddpg_denormal_updates_per_s={d_off:.1f} ddpg_denormal_ftz_updates_per_s={d_on:.1f} "
      f"ddpg_denormal_ftz_speedup={d_on / d_off:.2f}")
PY
