#!/usr/bin/env bash
# Replay server over loopback DDS: inserts/s from 2 actor-like processes, 256x11 batches/s, latency, memory per transition.
# Processes: apprentice-replay-server (Hopper dims from task.name, capacity 1M), 2 publishers of
# Hopper-sized chunks (obs 11, act 3, --chunk steps each), one learner with --inflight requests
# outstanding, one stats watcher. Inserts/s is what the server counted (ReplayStats), not what
# was sent. Memory: VmRSS of the server when full minus VmRSS when empty, per stored transition,
# against the raw payload of 65 bytes (obs + action + reward + dense reward + flags).
# Usage: bench.sh replay [SECONDS] [CHUNK_STEPS] [INFLIGHT]
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-5}
chunk=${2:-128}
inflight=${3:-1}
capacity=1000000
build=${APPRENTICE_BUILD_DIR:-build}  # bench.sh builds in build/; override to iterate elsewhere
cmake --build "$build" -j2 --target apprentice-replay-server replay_bench_peer >/dev/null
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/deploy/cyclonedds-loopback.xml}
bin=$build/bin
run="bench-replay-$$"
tmp=$(mktemp -d)
server=""
cleanup() {
  [ -n "$server" ] && kill "$server" 2>/dev/null && wait "$server" 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT

rss_kib() { awk '/^VmRSS:/ {print $2}' "/proc/$1/status"; }

cat >"$tmp/config.yaml" <<EOF
run: {name: $run, dir: $tmp/run}
task: {name: hopper}
replay:
  checkpoint: {path: "", every_s: 0}
  tables:
    prioritized: {capacity: $capacity, min_size_to_sample: 1000, max_chunk_steps: $chunk, max_batch_size: 256, max_sequence_length: 11}
EOF
"$bin/apprentice-replay-server" --config "$tmp/config.yaml" --id replay-0 --log-level warn >"$tmp/server.log" 2>&1 &
server=$!
# Ready once it publishes stats.
"$bin/replay_bench_peer" stats --run "$run" --seconds 2 >/dev/null
rss_empty=$(rss_kib "$server")

echo "replay: ${seconds}s per phase, chunks of $chunk steps, capacity $capacity, profile $CYCLONEDDS_URI"
"$bin/replay_bench_peer" stats --run "$run" --seconds $((seconds + 4)) >"$tmp/stats" &
watcher=$!
sleep 0.5
"$bin/replay_bench_peer" publish --run "$run" --id actor-0 --actor 0 --chunk "$chunk" --seconds "$seconds" >"$tmp/pub0" &
p0=$!
"$bin/replay_bench_peer" publish --run "$run" --id actor-1 --actor 1 --chunk "$chunk" --seconds "$seconds" >"$tmp/pub1" &
p1=$!
wait "$p0" "$p1" "$watcher"
rss_full=$(rss_kib "$server")
"$bin/replay_bench_peer" learn --run "$run" --id learner-0 --seconds "$seconds" --batch 256 --seq 11 --inflight "$inflight" >"$tmp/learn"

val() { sed -nE "s/.*(^| )$2=([^ ]+).*/\2/p" "$1" | tail -n 1; }
inserts=$(val "$tmp/stats" inserts_per_s)
size=$(val "$tmp/stats" size)
sent0=$(val "$tmp/pub0" published_steps_per_s)
sent1=$(val "$tmp/pub1" published_steps_per_s)
batches=$(val "$tmp/learn" batches_per_s)
p50=$(val "$tmp/learn" p50_ms)
p99=$(val "$tmp/learn" p99_ms)
ratio=$(awk -v a="$rss_empty" -v b="$rss_full" -v n="$size" 'BEGIN {printf "%.3f", (n > 0 ? (b - a) * 1024 / n / 65 : 0)}')

printf '%-40s %s\n' "inserts/s (server-counted)" "$inserts"
printf '%-40s %s + %s\n' "steps/s published (2 publishers)" "$sent0" "$sent1"
printf '%-40s %s (capacity %s)\n' "stored transitions" "$size" "$capacity"
printf '%-40s %s\n' "batches/s (256 x 11, inflight $inflight)" "$batches"
printf '%-40s %s / %s\n' "sample latency p50 / p99 (ms)" "$p50" "$p99"
printf '%-40s %s KiB -> %s KiB\n' "server VmRSS empty -> full" "$rss_empty" "$rss_full"
printf '%-40s %s\n' "memory ratio (RSS / raw 65 B)" "$ratio"
cat "$tmp/stats" "$tmp/pub0" "$tmp/pub1" "$tmp/learn" | sed 's/^/  # /'
echo "RESULT replay inserts_per_s=$inserts batches_per_s=$batches p99_ms=$p99 memory_ratio=$ratio"
