#!/usr/bin/env bash
# DDS throughput between two processes (chunk ~4 KiB, weights ~300 KiB) beside ddsperf.
# Both run over the loopback profile with reliable keep-all QoS, in the same script, so the
# ratios compare like with like on this machine at this moment.
# Usage: bench.sh dds [--secure] [SECONDS] [ROUNDS]
#
# --secure: each round also measures our chunk and weights rates with DDS Security on (a run's
# certificates from scripts/make_certs.sh; publisher and subscriber each with the identity of the
# role that uses the topic: actor -> replay server for chunks, learner -> actor for weights), so
# the cost of authentication, access control and payload encryption (governance.xml: chunks and
# weights ENCRYPT) is its ratio to the plain figure of the same rounds: secure_chunk_ratio and
# secure_weights_ratio.
#
# How both sides are measured (the same way): each subscriber counts what arrives per second;
# a measurement's rate is the median of its per-second rates with the first and the last
# interval dropped (start-up/warm-up and the partial tail). ddsperf prints those per-second rates
# itself; dds_throughput computes them the same way from its first received sample on. The
# machine is shared and noisy, so the script runs ROUNDS alternating rounds (ours, ddsperf, ours,
# ddsperf, ... for each size) and each side's figure is the median over its rounds.
#
# Endpoint settings, like for like with ddsperf's defaults (ddsperf.c, Cyclone 0.10):
#  - its publisher enables write batching (dds_write_set_batch(true)): writes are packed into
#    full packets (about 3 chunks per sendmsg instead of 1). Our chunk writer uses the same
#    Cyclone feature through QosOptions::write_batching and, like ddsperf, sends when packets
#    fill (--flush-every 0; --no-batch turns batching off). The actor batches too but flushes
#    once per env step (every K = 8 chunks), as the production figure below does.
#  - its subscriber takes on Cyclone's receive thread (a DATA_AVAILABLE listener), not on a
#    waitset in a thread of its own; ours uses Reader::Listen, the same thing (--waitset for the
#    other way). ddsperf's own "sub waitset" mode reaches about half its default rate here.
#  - reliable, KEEP_ALL on both sides; ours keeps the production resource limits (512 samples).
# Each round also reports our chunk rate as the processes use it — the actor batches its chunk
# writes (flushing once per env step), the replay server takes chunks on a waitset in its own
# thread, because its rate limiter blocks while taking and must not hold Cyclone's receive thread
# — and with neither (unbatched + waitset), so the figures of every path stay visible:
# chunk_production_ratio_vs_ddsperf is the first. The production path once more with the
# replay server's own reader limits (replay.chunk_backlog 32 held, takes of 8) is
# chunk_server_reader_ratio_vs_ddsperf; its publisher, unlike an actor, does not stop at 16
# chunks in flight, so only the bulk domain's WhcHigh keeps it from overrunning that reader.
#
# Where the production path lost against ddsperf (perf stat / perf record -g on both processes):
#  - the waitset reader was woken for nearly every chunk (~1 futex wake on the receive thread
#    and ~0.4-0.9 context switches per chunk, plus contention on the reader's lock); the reader
#    now coalesces wake-ups on bulk topics (core/dds/reader.h);
#  - batches freed on the taking thread then made glibc trim and regrow the receive thread's
#    arena (~0.4 page faults per chunk, madvise with TLB shoot-downs); a coalescing reader makes
#    the process keep freed memory (core/dds/heap_retention.h).
# What remains on both of our paths is the bulk domain's WhcHigh (128 kB, core/dds/node.h): the
# writer stops every ~30 chunks until acknowledged, where ddsperf, on Cyclone's 500 kB, streams.
#
# The machine is part of the figure: the script prints the CPU model, cores, load (before and
# after), the Cyclone version, and the Cyclone settings in effect on the bulk (chunk) domain as
# Cyclone itself reports them (its "config" trace: profile, watermarks, heartbeats, delivery
# queue, message size, socket buffers), and puts the short ones into the RESULT line.
set -euo pipefail
cd "$(dirname "$0")/../.."
secure=0 positional=()
for arg in "$@"; do
  case "$arg" in
    --secure) secure=1 ;;
    *) positional+=("$arg") ;;
  esac
done
seconds=${positional[0]:-5}
rounds=${positional[1]:-3}
build=${APPRENTICE_BUILD_DIR:-build}  # bench.sh builds in build/; override to iterate elsewhere
bin=$build/bin/dds_throughput
cmake --build "$build" -j2 --target dds_throughput >/dev/null
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/deploy/cyclonedds-loopback.xml}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
unset APPRENTICE_DDS_SECURITY APPRENTICE_DDS_IDENTITY  # the plain figures are plain
if [ "$secure" = 1 ]; then
  scripts/make_certs.sh "$tmp/run" >/dev/null
  certs=$tmp/run/certs
fi

median() { sort -g | awk '{a[NR]=$1} END {if (NR == 0) print 0; else print (NR % 2 ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2)}'; }

# ours KIND -> "msgs_per_s mb_per_s"
ours() {
  local run="bench-dds-$$-$1-$RANDOM"
  local kind=$1; shift
  "$bin" sub --run "$run" --kind "$kind" --seconds "$seconds" "$@" >"$tmp/sub.$kind" 2>"$tmp/sub.$kind.err" &
  local sub=$!
  sleep 0.5
  "$bin" pub --run "$run" --kind "$kind" --seconds "$seconds" "$@" 2>/dev/null
  wait "$sub"
  sed -E 's/msgs_per_s=([0-9.]+) mb_per_s=([0-9.]+).*/\1 \2/' "$tmp/sub.$kind"
}

# ours_secure KIND ARGS... -> as ours, with each side's identity (see --secure above)
ours_secure() {
  local kind=$1; shift
  local run="bench-dds-secure-$$-$kind-$RANDOM" pub_role=actor sub_role=replay
  [ "$kind" = weights ] && pub_role=learner sub_role=actor
  APPRENTICE_DDS_SECURITY=$certs APPRENTICE_DDS_IDENTITY=$sub_role \
    "$bin" sub --run "$run" --kind "$kind" --seconds "$seconds" "$@" >"$tmp/ssub.$kind" 2>"$tmp/ssub.$kind.err" &
  local sub=$!
  sleep 0.5
  APPRENTICE_DDS_SECURITY=$certs APPRENTICE_DDS_IDENTITY=$pub_role \
    "$bin" pub --run "$run" --kind "$kind" --seconds "$seconds" "$@" 2>/dev/null
  wait "$sub"
  sed -E 's/msgs_per_s=([0-9.]+) mb_per_s=([0-9.]+).*/\1 \2/' "$tmp/ssub.$kind"
}

# ddsperf SIZE -> "msgs_per_s mb_per_s": median of its per-second rates, first and last dropped.
ddsperf_rate() {
  local size=$1
  timeout $((seconds + 15)) ddsperf -D $((seconds + 2)) -k all sub >"$tmp/perf.$size" 2>&1 &
  local sub=$!
  sleep 0.5
  timeout $((seconds + 15)) ddsperf -D "$seconds" -k all pub size "$size" >/dev/null 2>&1 || true
  wait "$sub" || true
  grep -E 'size [0-9]+ total' "$tmp/perf.$size" | sed -E 's/.* rate ([0-9.]+) kS\/s ([0-9.]+) Mb\/s.*/\1 \2/' \
    | awk '$1 > 0' | sed '1d;$d' >"$tmp/rates.$size"
  local k mb
  k=$(cut -d' ' -f1 "$tmp/rates.$size" | median)
  mb=$(cut -d' ' -f2 "$tmp/rates.$size" | median)
  awk -v k="$k" -v mb="$mb" 'BEGIN {printf "%.1f %.2f\n", k * 1000, mb / 8}'
}

# The machine and the Cyclone settings in effect (see the top).
cpu=$(lscpu | sed -n 's/^Model name: *//p' | head -1)
cores=$(nproc)
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
cyclone=$(dpkg-query -W -f='${Version}' libddsc0debian 2>/dev/null || echo unknown)
settings_trace="<Tracing><Category>config</Category><OutputFile>$tmp/cyclone-\${CYCLONEDDS_DOMAIN_ID}.log</OutputFile></Tracing>"
CYCLONEDDS_URI="$CYCLONEDDS_URI,$settings_trace" "$bin" settings --run "bench-dds-settings-$$" >"$tmp/settings" 2>&1 || true
bulk_log=$tmp/cyclone-1.log plain_log=$tmp/cyclone-0.log  # the run's domain 0 and its bulk domain 1
setting() {  # setting PATH-REGEX [LOG] -> Cyclone's value (units kept, spaces removed), or ?
  local log=${2:-$bulk_log} v=""
  [ -f "$log" ] && v=$(grep -E "config: Domain/$1: " "$log" | tail -1 | sed -E "s|.*config: Domain/$1: (.*) [{].*|\1|; s/ //g" || true)
  echo "${v:-?}"
}
whc_high=$(setting 'Internal/Watermarks/WhcHigh/#text')
whc_low=$(setting 'Internal/Watermarks/WhcLow/#text')
hb=$(setting 'Internal/HeartbeatInterval/#text')
dq=$(setting 'Internal/DeliveryQueueMaxSamples/#text')
msg_size=$(setting 'General/MaxMessageSize/#text')
rcvbuf=$( { [ -f "$bulk_log" ] && sed -n 's/.*socket receive buffer size set to \([0-9]*\) bytes.*/\1/p' "$bulk_log" | sort -n | tail -1; } || true)
echo "machine: $cpu, $cores cores, load $load_before; Cyclone DDS $cyclone"
echo "profile: $CYCLONEDDS_URI"
echo "bulk (chunk) domain, as Cyclone reports it: WhcHigh $whc_high, WhcLow $whc_low, heartbeat $hb, delivery queue $dq, MaxMessageSize $msg_size, socket receive buffer ${rcvbuf:-?} bytes (kernel rmem_max $(cat /proc/sys/net/core/rmem_max))"
sed -n 's/^bulk_domain_config=/bulk domain settings appended to the profile: /p' "$tmp/settings"
echo "ddsperf runs on the profile alone: WhcHigh $(setting 'Internal/Watermarks/WhcHigh/#text' "$plain_log"), heartbeat $(setting 'Internal/HeartbeatInterval/#text' "$plain_log"), delivery queue $(setting 'Internal/DeliveryQueueMaxSamples/#text' "$plain_log")"
echo "dds: ${seconds}s per measurement, $rounds alternating rounds"
: >"$tmp/chunk" >"$tmp/chunk_prod" >"$tmp/chunk_plain" >"$tmp/chunk_server" >"$tmp/perf4k" >"$tmp/weights" >"$tmp/perf300k"
: >"$tmp/schunk" >"$tmp/sweights"
for ((i = 1; i <= rounds; i++)); do
  ours chunk --flush-every 0 >>"$tmp/chunk"
  ours chunk --waitset --flush-every 8 >>"$tmp/chunk_prod"
  ours chunk --no-batch --waitset >>"$tmp/chunk_plain"
  ours chunk --waitset --flush-every 8 --max-samples 32 --max-take 8 >>"$tmp/chunk_server"
  ddsperf_rate 4k >>"$tmp/perf4k"
  ours weights >>"$tmp/weights"
  ddsperf_rate 300k >>"$tmp/perf300k"
  printf 'round %d: chunk %s msgs/s (batched+waitset %s, unbatched+waitset %s, server reader %s), ddsperf 4k %s msgs/s, weights %s MB/s, ddsperf 300k %s MB/s\n' "$i" \
    "$(tail -1 "$tmp/chunk" | cut -d' ' -f1)" "$(tail -1 "$tmp/chunk_prod" | cut -d' ' -f1)" "$(tail -1 "$tmp/chunk_plain" | cut -d' ' -f1)" "$(tail -1 "$tmp/chunk_server" | cut -d' ' -f1)" "$(tail -1 "$tmp/perf4k" | cut -d' ' -f1)" \
    "$(tail -1 "$tmp/weights" | cut -d' ' -f2)" "$(tail -1 "$tmp/perf300k" | cut -d' ' -f2)"
  if [ "$secure" = 1 ]; then
    ours_secure chunk --flush-every 0 >>"$tmp/schunk"
    ours_secure weights >>"$tmp/sweights"
    printf 'round %d secure: chunk %s msgs/s, weights %s MB/s\n' "$i" "$(tail -1 "$tmp/schunk" | cut -d' ' -f1)" "$(tail -1 "$tmp/sweights" | cut -d' ' -f2)"
  fi
done
col() { cut -d' ' -f"$2" "$tmp/$1" | median; }
chunk_msgs=$(col chunk 1) chunk_mb=$(col chunk 2) prod_msgs=$(col chunk_prod 1) prod_mb=$(col chunk_prod 2) plain_msgs=$(col chunk_plain 1) plain_mb=$(col chunk_plain 2)
server_msgs=$(col chunk_server 1) server_mb=$(col chunk_server 2)
perf_chunk_msgs=$(col perf4k 1) perf_chunk_mb=$(col perf4k 2)
weights_msgs=$(col weights 1) weights_mb=$(col weights 2)
perf_weights_msgs=$(col perf300k 1) perf_weights_mb=$(col perf300k 2)

printf '%-26s %14s %12s   (median of %d rounds)\n' "" "msgs/s" "MB/s" "$rounds"
printf '%-26s %14.0f %12.1f\n' "apprentice chunk (4 KiB)" "$chunk_msgs" "$chunk_mb"
printf '%-26s %14.0f %12.1f\n' "  batched, waitset (prod.)" "$prod_msgs" "$prod_mb"
printf '%-26s %14.0f %12.1f\n' "  unbatched, waitset" "$plain_msgs" "$plain_mb"
printf '%-26s %14.0f %12.1f\n' "  prod., server's reader" "$server_msgs" "$server_mb"
printf '%-26s %14.0f %12.1f\n' "ddsperf 4 KiB" "$perf_chunk_msgs" "$perf_chunk_mb"
printf '%-26s %14.0f %12.1f\n' "apprentice weights (300K)" "$weights_msgs" "$weights_mb"
printf '%-26s %14.0f %12.1f\n' "ddsperf 300 KiB" "$perf_weights_msgs" "$perf_weights_mb"
chunk_ratio=$(awk -v a="$chunk_msgs" -v b="$perf_chunk_msgs" 'BEGIN {printf "%.2f", (b > 0 ? a / b : 0)}')
prod_ratio=$(awk -v a="$prod_msgs" -v b="$perf_chunk_msgs" 'BEGIN {printf "%.2f", (b > 0 ? a / b : 0)}')
server_ratio=$(awk -v a="$server_msgs" -v b="$perf_chunk_msgs" 'BEGIN {printf "%.2f", (b > 0 ? a / b : 0)}')
weights_ratio=$(awk -v a="$weights_mb" -v b="$perf_weights_mb" 'BEGIN {printf "%.2f", (b > 0 ? a / b : 0)}')
secure_result=""
if [ "$secure" = 1 ]; then
  schunk_msgs=$(col schunk 1) schunk_mb=$(col schunk 2) sweights_msgs=$(col sweights 1) sweights_mb=$(col sweights 2)
  printf '%-26s %14.0f %12.1f\n' "secure chunk (4 KiB)" "$schunk_msgs" "$schunk_mb"
  printf '%-26s %14.0f %12.1f\n' "secure weights (300K)" "$sweights_msgs" "$sweights_mb"
  secure_chunk_ratio=$(awk -v a="$schunk_msgs" -v b="$chunk_msgs" 'BEGIN {printf "%.2f", (b > 0 ? a / b : 0)}')
  secure_weights_ratio=$(awk -v a="$sweights_mb" -v b="$weights_mb" 'BEGIN {printf "%.2f", (b > 0 ? a / b : 0)}')
  secure_result=" secure_chunk_msgs_per_s=$(printf '%.0f' "$schunk_msgs") secure_chunk_ratio=$secure_chunk_ratio secure_weights_mb_per_s=$(printf '%.1f' "$sweights_mb") secure_weights_ratio=$secure_weights_ratio"
fi
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
echo "load after: $load_after"
machine_result=" cpu=$(echo "$cpu" | tr -c 'A-Za-z0-9.\n-' '_' | sed 's/__*/_/g; s/_$//') cores=$cores load1_before=${load_before%% *} load1_after=${load_after%% *} cyclone=$cyclone whc_high=$whc_high heartbeat=$hb delivery_queue=$dq rcvbuf_bytes=${rcvbuf:-unknown} rounds=$rounds"
echo "RESULT dds chunk_msgs_per_s=$(printf '%.0f' "$chunk_msgs") chunk_ratio_vs_ddsperf=$chunk_ratio chunk_production_msgs_per_s=$(printf '%.0f' "$prod_msgs") chunk_production_ratio_vs_ddsperf=$prod_ratio chunk_server_reader_ratio_vs_ddsperf=$server_ratio ddsperf_4k_msgs_per_s=$(printf '%.0f' "$perf_chunk_msgs") weights_mb_per_s=$(printf '%.1f' "$weights_mb") weights_ratio_vs_ddsperf=$weights_ratio$secure_result$machine_result"
