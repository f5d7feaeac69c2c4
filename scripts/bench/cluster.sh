#!/usr/bin/env bash
# cluster: the real processes on loopback: replay-inserted steps/s with A = 1, 2, 4, 8 actors per core vs raw env steps/s; learner updates/s vs nets_bench; weights publish→acting latency
#
# Collection: actors → replay server, no learner (Hopper, 256-256 policy, 8 envs per actor,
# prioritized table). The rate is the replay server's own count (replay_inserts of its stats
# topic, read by apprentice-monitor) over a window after a warm-up. The baseline is the raw env
# step loop of the same cores: one actor per core stepping the same task with the same policy
# inference and no replay server to wait for (actor.wait_for_replay_s 0), measured just before
# and just after each point; collect_ratio_aA = inserted / mean(raw before, raw after).
# Training: the learner pinned to core 0 at a fixed replay ratio (uniform table,
# samples_per_insert 256: one 256-batch update per env step, the actors held back by the rate
# limiter), the replay server and two actors on the other cores; its updates/s against
# nets_bench's DDPG update (same shapes: 11 → 256-256 → 3, batch 256) on core 0 before and after.
# Weights latency: every actor logs, for each policy version it adopts, the time from the
# learner's publication (sample header stamp) to acting on them (actor/weights_follower.h); a
# version's latency is the slowest actor's, over the versions every actor adopted. It is measured
# in a third run of the training setup with the rate limiter off (throttled actors, blocked on the
# replay server, adopt only the few versions published while they step).
# On a machine shared with other work, wall-clock ratios measure the scheduler's shares as much as
# the code (16 actor processes get more of a loaded machine than 2): the CPU ratios beside them
# divide CPU time per step instead (collect_cpu_ratio_aA = raw actor CPU per step / (actors' +
# replay server's CPU per inserted step); train_cpu_ratio = nets_bench CPU per update / the
# learner's), and the involuntary context switches per actor show what oversubscription costs.
# Usage: bench.sh cluster [SECONDS]  (measured window per point, default 10)
set -euo pipefail
cd "$(dirname "$0")/../.."
window=${1:-10}
warmup=${CLUSTER_BENCH_WARMUP_S:-5}
cores=$(nproc)
[[ "$window" =~ ^[1-9][0-9]*$ ]] || { echo "cluster.sh: SECONDS must be a positive integer" >&2; exit 2; }
log=$(mktemp /tmp/apprentice-cluster-bench.XXXXXX.log)
cmake --build build -j2 --target apprentice-actor apprentice-replay-server apprentice-learner \
  apprentice-monitor nets_bench >"$log" 2>&1 || { tail -n 20 "$log" >&2; echo "cluster.sh: build failed" >&2; exit 1; }
rm -f "$log"
bin=build/bin
tmp=$(mktemp -d /tmp/apprentice-cluster-bench.XXXXXX)
pids=() pid_roles=()
stop_pids() {
  [ ${#pids[@]} -eq 0 ] && return 0
  kill -TERM "${pids[@]}" 2>/dev/null || true
  local deadline=$((SECONDS + 15)) p
  for p in "${pids[@]}"; do
    while kill -0 "$p" 2>/dev/null && [ $SECONDS -lt $deadline ]; do sleep 0.2; done
    kill -KILL "$p" 2>/dev/null || true
    wait "$p" 2>/dev/null || true
  done
  pids=() pid_roles=()
}
# CLUSTER_BENCH_KEEP=DIR keeps every process's log, config and monitor CSV there.
trap 'stop_pids; [ -n "${CLUSTER_BENCH_KEEP:-}" ] && mkdir -p "$CLUSTER_BENCH_KEEP" && cp -r "$tmp"/. "$CLUSTER_BENCH_KEEP"/; rm -rf "$tmp"' EXIT
export OPENBLAS_NUM_THREADS=1

cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1)
echo "cluster: ${cpu:-unknown CPU}, $cores cores, load $(cut -d' ' -f1-3 /proc/loadavg)," \
  "Cyclone profile ${CYCLONEDDS_URI:-compiled-in loopback}, window ${window} s after ${warmup} s warm-up"

config() {  # name table spi -> config file
  local name=$1 table=$2 spi=$3 other=uniform
  [ "$table" = uniform ] && other=prioritized
  cat >"$tmp/$name.yaml" <<YAML
run: {name: $name, seed: 1, dir: $tmp/$name}
task: {name: hopper}
algorithm: ddpg
policy: {hidden: [256, 256]}
actor: {envs: 8, chunk_length: 32, initial: initial, stats_period_s: 0.5, noise: {type: gaussian, scale: 0.1}}
replay:
  checkpoint: {every_s: 0}
  tables:
    $other: {enabled: false}
    $table: {enabled: true, capacity: 1000000, min_size_to_sample: 2000, max_chunk_steps: 32,
             samples_per_insert: $spi, error_buffer: 20000, max_batch_size: 256}
learner: {batch_size: 256, publish_every: 10, stats_period_s: 0.5, critic: {hidden: [256, 256]}, table: $table}
YAML
  echo "$tmp/$name.yaml"
}
raw_config=$(config "bench-cluster-raw-$$" prioritized 0)
sed -i 's/stats_period_s: 0.5, noise/stats_period_s: 0.5, wait_for_replay_s: 0, noise/' "$raw_config"

start() {  # role log command...: a process of the point, stopped by stop_pids
  local role=$1 out=$2; shift 2
  "$@" >"$out" 2>&1 &
  pids+=($!)
  pid_roles+=("$role")
}
cpu_snapshot() {  # -> "role cpu_s" and "role.ctxsw involuntary context switches" per process
  local i tick
  tick=$(getconf CLK_TCK)
  for i in "${!pids[@]}"; do
    awk -v r="${pid_roles[$i]}" -v t="$tick" '{ sub(/.*\) /, ""); print r, ($12 + $13) / t }' "/proc/${pids[$i]}/stat" 2>/dev/null || true
    awk -v r="${pid_roles[$i]}.ctxsw" '/^nonvoluntary_ctxt_switches/ { print r, $2 }' "/proc/${pids[$i]}/status" 2>/dev/null || true
  done
}
last_row() {  # csv column... -> wall_s and the columns of the newest row
  local csv=$1; shift
  awk -F, -v cols="$*" 'NR == 1 { n = split(cols, c, " "); for (i = 1; i <= NF; i++) k[$i] = i; next }
    { line = $k["wall_s"]; for (j = 1; j <= n; j++) line = line " " $k[c[j]] } END { print line }' "$csv"
}
# A point: warm-up, then a window between two readings of the counters (the monitor's newest CSV
# row) and of every process's CPU time. measure CSV COLUMN... writes "seconds delta..." to
# $tmp/delta and the CPU seconds per role over the window to $tmp/cpu.
wait_until() {  # csv column value: until the newest row's column reaches value (at most 180 s)
  local deadline=$((SECONDS + 180))
  while [ $SECONDS -lt $deadline ]; do
    [ -s "$1" ] && awk -F, -v c="$2" -v v="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i; next }
      { x = $k } END { exit !(k && x + 0 >= v + 0) }' "$1" && return 0
    sleep 0.5
  done
  echo "cluster.sh: $2 did not reach $3 within 180 s (see the logs: CLUSTER_BENCH_KEEP=DIR keeps them)" >&2
  return 1
}
measure() {
  local csv=$1; shift
  sleep "$warmup"
  local a b
  a=$(last_row "$csv" "$@"); cpu_snapshot >"$tmp/cpu0"; date +%T.%3N >"$tmp/window"
  sleep "$window"
  b=$(last_row "$csv" "$@"); cpu_snapshot >"$tmp/cpu1"; date +%T.%3N >>"$tmp/window"
  awk 'FNR == NR { s[$1] -= $2; next } { s[$1] += $2 } END { for (r in s) print r, s[r] }' "$tmp/cpu0" "$tmp/cpu1" >"$tmp/cpu"
  awk -v a="$a" -v b="$b" 'BEGIN { n = split(a, x, " "); split(b, y, " "); line = y[1] - x[1]
    for (i = 2; i <= n; i++) line = line " " y[i] - x[i]; print line }' >"$tmp/delta"
}
role_cpu() { awk -v r="$1" '$1 == r { s += $2 } END { print s + 0 }' "$tmp/cpu"; }
per() { awk -v a="$1" -v b="$2" -v k="${3:-1}" 'BEGIN { printf "%.2f\n", (b > 0 ? k * a / b : 0) }'; }

raw_rate() {  # -> env steps/s of one actor per core, no replay server; CPU us per step in $tmp/raw-cpu
  # Measured like the collection points (the same window, counters and CPU readings), so start-up
  # costs stay out of both.
  local name="bench-cluster-raw-$RANDOM-$$" c dt steps
  sed "s/name: bench-cluster-raw-$$/name: $name/" "$raw_config" >"$tmp/$name.yaml"
  start monitor "$tmp/$name-monitor.log" "$bin/apprentice-monitor" --run "$name" --plain --period 0.5 --csv "$tmp/$name.csv"
  for ((c = 0; c < cores; c++)); do
    start actor "$tmp/$name-actor-$c.log" "$bin/apprentice-actor" --config "$tmp/$name.yaml" --id "raw-$c" --cpu "$c"
  done
  wait_until "$tmp/$name.csv" actors "$cores"
  measure "$tmp/$name.csv" env_steps
  stop_pids
  read -r dt steps <"$tmp/delta"
  per "$(role_cpu actor)" "$steps" 1e6 >>"$tmp/raw-cpu"
  per "$steps" "$dt"
}

# CLUSTER_BENCH_PHASES: a subset of "collect train weights" (default: all three).
phases=" ${CLUSTER_BENCH_PHASES:-collect train weights} "
declare -A ratio cpu_ratio
for a in 1 2 4 8; do
  [[ "$phases" == *" collect "* ]] || { ratio[$a]=nan cpu_ratio[$a]=nan; continue; }
  : >"$tmp/raw-cpu"
  before=$(raw_rate)
  name="bench-cluster-a$a-$$" n=$((a * cores))
  cfg=$(config "$name" prioritized 0)
  start monitor "$tmp/$name-monitor.log" "$bin/apprentice-monitor" --run "$name" --plain --period 0.5 --csv "$tmp/$name.csv"
  start replay "$tmp/$name-replay.log" "$bin/apprentice-replay-server" --config "$cfg" --id replay
  sleep 1
  for ((i = 0; i < n; i++)); do
    start actor "$tmp/$name-actor-$i.log" "$bin/apprentice-actor" --config "$cfg" --id "actor-$i" --index "$i" \
      --num-actors "$n" --cpu $((i / a))
  done
  # Processes start slowly on a loaded machine: the warm-up begins once every actor reports.
  wait_until "$tmp/$name.csv" actors "$n"
  measure "$tmp/$name.csv" replay_inserts
  stop_pids
  read -r dt inserts <"$tmp/delta"
  inserted=$(per "$inserts" "$dt")
  actor_us=$(per "$(role_cpu actor)" "$inserts" 1e6) replay_us=$(per "$(role_cpu replay)" "$inserts" 1e6)
  monitor_pct=$(per "$(role_cpu monitor)" "$dt" 100)
  ctxsw=$(per "$(role_cpu actor.ctxsw)" "$(awk -v d="$dt" -v n="$n" 'BEGIN { print d * n }')")
  after=$(raw_rate)  # (it reuses the files of measure)
  ratio[$a]=$(awk -v i="$inserted" -v b="$before" -v c="$after" 'BEGIN { printf "%.2f", (b + c > 0 ? 2 * i / (b + c) : 0) }')
  raw_us=$(awk '{ s += $1; n++ } END { printf "%.2f", n ? s / n : 0 }' "$tmp/raw-cpu")
  cpu_ratio[$a]=$(awk -v r="$raw_us" -v a="$actor_us" -v p="$replay_us" 'BEGIN { printf "%.2f", (a + p > 0 ? r / (a + p) : 0) }')
  echo "collect A=$a ($n actors): replay inserted $inserted steps/s; raw env steps/s of $cores cores $before before," \
    "$after after: ratio ${ratio[$a]}"
  echo "  CPU per inserted step: actors $actor_us us + replay server $replay_us us against $raw_us us per raw step:" \
    "cpu ratio ${cpu_ratio[$a]}; monitor $monitor_pct % of a core; involuntary context switches $ctxsw /s per actor" \
    "(load $(cut -d' ' -f1 /proc/loadavg))"
done

# Training: the learner on core 0; the replay server and the actors on the other cores (on core 0
# too when there is only one).
other=$((cores > 1 ? 1 : 0))
nets_rate() {  # -> DDPG updates/s of nets_bench on core 0; its CPU ms per update appended to $tmp/nets-cpu
  local rate
  TIMEFORMAT='%R %U %S'
  { time taskset -c 0 "$bin/nets_bench" ddpg --seconds 1 --repeats 3 >"$tmp/nets.out"; } 2>"$tmp/nets.time"
  rate=$(sed -n 's/^ddpg_updates_per_s=//p' "$tmp/nets.out")
  # CPU per update = the share of a core it had (over its whole run) / its rate.
  awk -v u="$rate" '{ printf "%.3f\n", (u > 0 && $1 > 0 ? 1e3 * ($2 + $3) / $1 / u : 0) }' "$tmp/nets.time" >>"$tmp/nets-cpu"
  echo "$rate"
}
actors=2 train_ratio=nan train_cpu_ratio=nan p50=nan p99=nan
if [[ "$phases" == *" train "* ]]; then
  : >"$tmp/nets-cpu"
  nets_before=$(nets_rate)
  name="bench-cluster-train-$$"
  cfg=$(config "$name" uniform 256)
  start monitor "$tmp/$name-monitor.log" "$bin/apprentice-monitor" --run "$name" --plain --period 0.5 --csv "$tmp/$name.csv"
  start replay "$tmp/$name-replay.log" taskset -c "$other-$((cores - 1))" "$bin/apprentice-replay-server" --config "$cfg" --id replay
  sleep 1
  for ((i = 0; i < actors; i++)); do
    start actor "$tmp/$name-actor-$i.log" "$bin/apprentice-actor" --config "$cfg" --id "actor-$i" --index "$i" \
      --num-actors "$actors" --cpu "$other" --log-level debug
  done
  start learner "$tmp/$name-learner.log" taskset -c 0 "$bin/apprentice-learner" --config "$cfg" --id learner
  wait_until "$tmp/$name.csv" learner_updates 1
  window=$((2 * window)) warmup=$((2 * warmup)) measure "$tmp/$name.csv" learner_updates replay_inserts
  stop_pids
  read -r dt dupdates dinserts <"$tmp/delta"
  updates=$(per "$dupdates" "$dt") inserts=$(per "$dinserts" "$dt")
  nets_after=$(nets_rate)
  train_ratio=$(awk -v u="$updates" -v b="$nets_before" -v c="$nets_after" 'BEGIN { printf "%.2f", (b + c > 0 ? 2 * u / (b + c) : 0) }')
  learner_ms=$(per "$(role_cpu learner)" "$dupdates" 1e3)
  nets_ms=$(awk '{ s += $1; n++ } END { printf "%.3f", n ? s / n : 0 }' "$tmp/nets-cpu")
  train_cpu_ratio=$(awk -v a="$nets_ms" -v b="$learner_ms" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }')
  echo "train: learner $updates updates/s (batch 256, 256-256, one update per inserted step: $inserts steps/s inserted);" \
    "nets_bench DDPG on the same core $nets_before before, $nets_after after: ratio $train_ratio;" \
    "CPU per update: learner $learner_ms ms against nets_bench $nets_ms ms: cpu ratio $train_cpu_ratio;" \
    "replay server per 256-sample batch (with the inserts) $(per "$(role_cpu replay)" "$dupdates" 1e3) ms"
fi

# Weights latency, with the rate limiter off (samples_per_insert 0): throttled actors block on the
# replay server and adopt only the versions published while they step (a few in the window
# above), so the latency runs on its own: same processes, same pinning, actors stepping freely.
if [[ "$phases" == *" weights "* ]]; then
  name="bench-cluster-weights-$$"
  cfg=$(config "$name" uniform 0)
  start replay "$tmp/$name-replay.log" taskset -c "$other-$((cores - 1))" "$bin/apprentice-replay-server" --config "$cfg" --id replay
  start monitor "$tmp/$name-monitor.log" "$bin/apprentice-monitor" --run "$name" --plain --period 0.5 --csv "$tmp/$name.csv"
  sleep 1
  for ((i = 0; i < actors; i++)); do
    start actor "$tmp/$name-actor-$i.log" "$bin/apprentice-actor" --config "$cfg" --id "actor-$i" --index "$i" \
      --num-actors "$actors" --cpu "$other" --log-level debug
  done
  start learner "$tmp/$name-learner.log" taskset -c 0 "$bin/apprentice-learner" --config "$cfg" --id learner
  wait_until "$tmp/$name.csv" learner_updates 1
  window=$((2 * window)) measure "$tmp/$name.csv" learner_updates
  stop_pids
  # Per version adopted by every actor, the slowest actor's publication → acting; only versions
  # adopted inside the window (the first weights reach actors still starting, the last ones actors
  # already stopping).
  from=$(sed -n 1p "$tmp/window") to=$(sed -n 2p "$tmp/window")
  for ((i = 0; i < actors; i++)); do
    sed -nE "s/^\[([0-9:.]+)\].*weights v([0-9]+) acting ([0-9.]+) ms after publication.*/\1 $i \2 \3/p" "$tmp/$name-actor-$i.log" |
      awk -v from="$from" -v to="$to" '$1 >= from && $1 <= to { print $2, $3, $4 }'
  done >"$tmp/latency"
  pct() {  # q: the q-quantile (nearest rank) of the numbers on stdin
    sort -g | awk -v q="$1" '{ a[NR] = $1 } END { if (NR == 0) print 0; else printf "%.2f\n", a[int(q * (NR - 1) + 0.5) + 1] }'
  }
  awk -v n="$actors" '{ seen[$2]++; if ($3 > worst[$2]) worst[$2] = $3 } END { for (v in seen) if (seen[v] == n) print worst[v] }' \
    "$tmp/latency" >"$tmp/latency-every"
  versions=$(wc -l <"$tmp/latency-every")
  p50=$(pct 0.5 <"$tmp/latency-every") p99=$(pct 0.99 <"$tmp/latency-every")
  all_p50=$(awk '{ print $3 }' "$tmp/latency" | pct 0.5) all_p99=$(awk '{ print $3 }' "$tmp/latency" | pct 0.99)
  echo "weights: $versions versions adopted by all $actors actors; publication → every actor acting p50 $p50 ms, p99 $p99 ms" \
    "(each actor alone: p50 $all_p50 ms, p99 $all_p99 ms; load $(cut -d' ' -f1 /proc/loadavg))"
fi
echo "RESULT cluster collect_ratio_a1=${ratio[1]} collect_ratio_a2=${ratio[2]} collect_ratio_a4=${ratio[4]}" \
  "collect_ratio_a8=${ratio[8]} train_ratio=$train_ratio weights_latency_p50_ms=$p50 weights_latency_p99_ms=$p99" \
  "collect_cpu_ratio_a1=${cpu_ratio[1]} collect_cpu_ratio_a2=${cpu_ratio[2]} collect_cpu_ratio_a4=${cpu_ratio[4]}" \
  "collect_cpu_ratio_a8=${cpu_ratio[8]} train_cpu_ratio=$train_cpu_ratio"
