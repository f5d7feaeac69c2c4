#!/usr/bin/env bash
# Replay server over loopback DDS: inserts/s from 2 actor-like processes while a learner samples, 256x11 batches/s and latency with and without inserts, memory per transition.
# Processes: apprentice-replay-server (Hopper dims from task.name, capacity 1M, SERVE_THREADS
# serving threads), 2 publishers of Hopper-sized chunks (obs 11, act 3, --chunk steps each), one
# learner with --inflight requests outstanding, one stats watcher. Two phases of SECONDS each:
#   concurrent  publishers and learner at once (the learner's figures count only its replies
#               while the publishers ran: it stops with them);
#   idle        the learner alone on the full table (the baseline for the sampling figures).
# Inserts/s is what the server counted (ReplayStats, steady windows), not what was sent; the
# learner's NOT_READY replies (before the table holds min_size_to_sample) are not batches.
# Memory: VmRSS of the server when full minus VmRSS when empty, per stored transition, against
# the raw payload of 65 bytes (obs + action + reward + dense reward + flags).
# Usage: bench.sh replay [SECONDS] [CHUNK_STEPS] [INFLIGHT] [SERVE_THREADS]
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-5}
chunk=${2:-128}
inflight=${3:-2}
serve_threads=${4:-2}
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
  serve_threads: $serve_threads
  checkpoint: {path: "", every_s: 0}
  tables:
    prioritized: {capacity: $capacity, min_size_to_sample: 1000, max_chunk_steps: $chunk, max_batch_size: 256, max_sequence_length: 11}
EOF
"$bin/apprentice-replay-server" --config "$tmp/config.yaml" --id replay --log-level warn >"$tmp/server.log" 2>&1 &
server=$!
# Ready once it publishes stats.
"$bin/replay_bench_peer" stats --run "$run" --seconds 2 >/dev/null
rss_empty=$(rss_kib "$server")

cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1)
cyclone=$(pkg-config --modversion CycloneDDS 2>/dev/null || echo unknown)
echo "machine: $cpu, $(nproc) cores; load: $(uptime | sed 's/.*load average: //')"
echo "Cyclone DDS $cyclone, profile $CYCLONEDDS_URI"
echo "replay: ${seconds}s per phase, chunks of $chunk steps, capacity $capacity, learner inflight $inflight, serve_threads $serve_threads"

# Phase 1: inserts and sampling at once. The learner's warm-up (500 ms) starts with the
# publishers, so it measures only while they publish.
"$bin/replay_bench_peer" stats --run "$run" --seconds $((seconds + 4)) >"$tmp/stats" &
watcher=$!
sleep 0.5
"$bin/replay_bench_peer" publish --run "$run" --id actor-0 --actor 0 --chunk "$chunk" --seconds "$seconds" >"$tmp/pub0" &
p0=$!
"$bin/replay_bench_peer" publish --run "$run" --id actor-1 --actor 1 --chunk "$chunk" --seconds "$seconds" >"$tmp/pub1" &
p1=$!
"$bin/replay_bench_peer" learn --run "$run" --id learner --seconds "$(awk -v s="$seconds" 'BEGIN {print s - 1}')" \
  --batch 256 --seq 11 --inflight "$inflight" >"$tmp/learn_concurrent" &
l0=$!
wait "$p0" "$p1" "$l0" "$watcher"
rss_full=$(rss_kib "$server")
# Phase 2: the learner alone. The learner id is dds.learner_id's default: the server serves only it.
"$bin/replay_bench_peer" learn --run "$run" --id learner --seconds "$seconds" --batch 256 --seq 11 --inflight "$inflight" >"$tmp/learn_idle"

val() { sed -nE "s/.*(^| )$2=([^ ]+).*/\2/p" "$1" | tail -n 1; }
inserts=$(val "$tmp/stats" inserts_per_s)
size=$(val "$tmp/stats" size)
sent0=$(val "$tmp/pub0" published_steps_per_s)
sent1=$(val "$tmp/pub1" published_steps_per_s)
batches_c=$(val "$tmp/learn_concurrent" batches_per_s)
p50_c=$(val "$tmp/learn_concurrent" p50_ms)
p99_c=$(val "$tmp/learn_concurrent" p99_ms)
batches_i=$(val "$tmp/learn_idle" batches_per_s)
p50_i=$(val "$tmp/learn_idle" p50_ms)
p99_i=$(val "$tmp/learn_idle" p99_ms)
ratio=$(awk -v a="$rss_empty" -v b="$rss_full" -v n="$size" 'BEGIN {printf "%.3f", (n > 0 ? (b - a) * 1024 / n / 65 : 0)}')

printf '%-48s %s\n' "inserts/s (server-counted, learner sampling)" "$inserts"
printf '%-48s %s + %s\n' "steps/s published (2 publishers)" "$sent0" "$sent1"
printf '%-48s %s (capacity %s)\n' "stored transitions" "$size" "$capacity"
printf '%-48s %s\n' "batches/s (256 x 11) with inserts running" "$batches_c"
printf '%-48s %s / %s\n' "  sample latency p50 / p99 (ms)" "$p50_c" "$p99_c"
printf '%-48s %s\n' "batches/s (256 x 11) without inserts" "$batches_i"
printf '%-48s %s / %s\n' "  sample latency p50 / p99 (ms)" "$p50_i" "$p99_i"
printf '%-48s %s KiB -> %s KiB\n' "server VmRSS empty -> full" "$rss_empty" "$rss_full"
printf '%-48s %s\n' "memory ratio (RSS / raw 65 B)" "$ratio"
for f in stats pub0 pub1 learn_concurrent learn_idle; do sed "s/^/  # $f: /" "$tmp/$f"; done
echo "RESULT replay inserts_per_s=$inserts batches_per_s_concurrent=$batches_c p50_ms_concurrent=$p50_c" \
  "p99_ms_concurrent=$p99_c batches_per_s_idle=$batches_i p50_ms_idle=$p50_i p99_ms_idle=$p99_i" \
  "batches_per_s=$batches_i p99_ms=$p99_i memory_ratio=$ratio"
