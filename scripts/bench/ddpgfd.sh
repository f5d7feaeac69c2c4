#!/usr/bin/env bash
# DDPGfD vs DDPG on sparse peg insertion from five imperfect demonstrations (demos/ddpgfd/): the
# smoke version of the insertion study (results/ddpgfd/, scripts/reproduce.sh ddpgfd) from the
# same code: the same harness, configs (configs/insertion-ddpgfd.yaml and its baseline
# configs/insertion-ddpg.yaml, which differ only in the demonstrations), fixed-cadence
# evaluation and report, with one task, two seeds and 24k env steps per run
# (scripts/bench/ddpgfd-smoke.tsv). final = a run's mean over its last 5 evaluations (10
# deterministic fixed-seed episodes each), then the mean over the two seeds: never the best
# evaluation. Also times the learner in the pipeline: its mean updates/s over the DDPGfD runs
# (held at 2 updates per env step by the replay server's rate limiter, sharing 2 cores with the
# actors) next to nets_bench's DDPG update alone on one core on the same shapes (obs 26, act 7,
# 128-128, batch 256; the learner's update also does twin critics and the n-step loss).
# Writes runs/bench-ddpgfd/ (CSVs, README.md, curves PNG); about 10-15 min on 2 cores. Ends with
#   RESULT ddpgfd peg_ddpgfd_success=.. peg_ddpg_success=.. peg_ddpgfd_return=.. peg_ddpg_return=..
#          seeds=2 steps=24000 learner_updates_per_s=.. nets_bench_ddpg_updates_per_s=.. learner_vs_nets_bench=..
set -euo pipefail
cd "$(dirname "$0")/../.."
build=build  # the launcher and the harness run build/bin
cmake --build "$build" -j2 --target apprentice-learner apprentice-actor apprentice-replay-server \
  apprentice-monitor apprentice-ctl apprentice-demos nets_bench >/dev/null
# The learner's update alone, on the same shapes, before anything else of this script runs.
nb=$(OPENBLAS_NUM_THREADS=1 "$build/bin/nets_bench" ddpg --ddpg-shape 26,7,128,256 --seconds 1 --repeats 3 |
  sed -n 's/^ddpg_updates_per_s=//p' || true)
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/deploy/cyclonedds-loopback.xml}
out=runs/bench-ddpgfd
rm -rf "$out" runs/bench-ddpgfd-*
mkdir -p "$out"
cp scripts/bench/ddpgfd-smoke.tsv "$out/protocol.tsv"
scripts/reproduce.sh bench-ddpgfd --out "$out"
success=$(python3 scripts/reproduce/report.py bench-ddpgfd --out "$out" --summary --summary-field eval_success | grep '^final ' || true)
returns=$(python3 scripts/reproduce/report.py bench-ddpgfd --out "$out" --summary | grep '^final ' || true)
echo "final success: $success"
echo "final return: $returns"
value() { awk -v m="$1" '$3 == m { print $4 }' <<<"$2"; }
# Mean learner updates/s over the DDPGfD runs' monitor rows once training runs (past the 2000
# pretraining updates of configs/insertion-ddpgfd.yaml, which the rate limiter does not hold).
ups=$(cat runs/bench-ddpgfd-peg-insertion-ddpgfd-s*/monitor.csv 2>/dev/null | awk -F, '
  /^wall_s/ { for (i = 1; i <= NF; i++) { if ($i == "updates_per_s") c = i; if ($i == "learner_updates") u = i }; next }
  c && u && $u > 2500 && $c > 0 { s += $c; n++ } END { printf "%.1f", n ? s / n : 0 }' || true)
vs=$(awk -v u="$ups" -v b="${nb:-0}" 'BEGIN { if (b > 0 && u > 0) printf "%.2f", u / b; else print "nan" }')
echo "learner updates/s in the DDPGfD runs: $ups; nets_bench DDPG update alone on the same shapes: ${nb:-nan} (ratio $vs)"
echo "curves: $out/peg-insertion.png; table: $out/README.md"
echo "RESULT ddpgfd peg_ddpgfd_success=$(value ddpgfd "$success") peg_ddpg_success=$(value ddpg "$success") peg_ddpgfd_return=$(value ddpgfd "$returns") peg_ddpg_return=$(value ddpg "$returns") seeds=2 steps=24000 learner_updates_per_s=$ups nets_bench_ddpg_updates_per_s=${nb:-nan} learner_vs_nets_bench=$vs"
