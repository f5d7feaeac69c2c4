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
# chunk_production_ratio_vs_ddsperf is the first.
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

echo "dds: ${seconds}s per measurement, $rounds alternating rounds, profile $CYCLONEDDS_URI"
: >"$tmp/chunk" >"$tmp/chunk_prod" >"$tmp/chunk_plain" >"$tmp/perf4k" >"$tmp/weights" >"$tmp/perf300k"
: >"$tmp/schunk" >"$tmp/sweights"
for ((i = 1; i <= rounds; i++)); do
  ours chunk --flush-every 0 >>"$tmp/chunk"
  ours chunk --waitset --flush-every 8 >>"$tmp/chunk_prod"
  ours chunk --no-batch --waitset >>"$tmp/chunk_plain"
  ddsperf_rate 4k >>"$tmp/perf4k"
  ours weights >>"$tmp/weights"
  ddsperf_rate 300k >>"$tmp/perf300k"
  printf 'round %d: chunk %s msgs/s (batched+waitset %s, unbatched+waitset %s), ddsperf 4k %s msgs/s, weights %s MB/s, ddsperf 300k %s MB/s\n' "$i" \
    "$(tail -1 "$tmp/chunk" | cut -d' ' -f1)" "$(tail -1 "$tmp/chunk_prod" | cut -d' ' -f1)" "$(tail -1 "$tmp/chunk_plain" | cut -d' ' -f1)" "$(tail -1 "$tmp/perf4k" | cut -d' ' -f1)" \
    "$(tail -1 "$tmp/weights" | cut -d' ' -f2)" "$(tail -1 "$tmp/perf300k" | cut -d' ' -f2)"
  if [ "$secure" = 1 ]; then
    ours_secure chunk --flush-every 0 >>"$tmp/schunk"
    ours_secure weights >>"$tmp/sweights"
    printf 'round %d secure: chunk %s msgs/s, weights %s MB/s\n' "$i" "$(tail -1 "$tmp/schunk" | cut -d' ' -f1)" "$(tail -1 "$tmp/sweights" | cut -d' ' -f2)"
  fi
done
col() { cut -d' ' -f"$2" "$tmp/$1" | median; }
chunk_msgs=$(col chunk 1) chunk_mb=$(col chunk 2) prod_msgs=$(col chunk_prod 1) prod_mb=$(col chunk_prod 2) plain_msgs=$(col chunk_plain 1) plain_mb=$(col chunk_plain 2)
perf_chunk_msgs=$(col perf4k 1) perf_chunk_mb=$(col perf4k 2)
weights_msgs=$(col weights 1) weights_mb=$(col weights 2)
perf_weights_msgs=$(col perf300k 1) perf_weights_mb=$(col perf300k 2)

printf '%-26s %14s %12s   (median of %d rounds)\n' "" "msgs/s" "MB/s" "$rounds"
printf '%-26s %14.0f %12.1f\n' "apprentice chunk (4 KiB)" "$chunk_msgs" "$chunk_mb"
printf '%-26s %14.0f %12.1f\n' "  batched, waitset (prod.)" "$prod_msgs" "$prod_mb"
printf '%-26s %14.0f %12.1f\n' "  unbatched, waitset" "$plain_msgs" "$plain_mb"
printf '%-26s %14.0f %12.1f\n' "ddsperf 4 KiB" "$perf_chunk_msgs" "$perf_chunk_mb"
printf '%-26s %14.0f %12.1f\n' "apprentice weights (300K)" "$weights_msgs" "$weights_mb"
printf '%-26s %14.0f %12.1f\n' "ddsperf 300 KiB" "$perf_weights_msgs" "$perf_weights_mb"
chunk_ratio=$(awk -v a="$chunk_msgs" -v b="$perf_chunk_msgs" 'BEGIN {printf "%.2f", (b > 0 ? a / b : 0)}')
prod_ratio=$(awk -v a="$prod_msgs" -v b="$perf_chunk_msgs" 'BEGIN {printf "%.2f", (b > 0 ? a / b : 0)}')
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
echo "RESULT dds chunk_msgs_per_s=$(printf '%.0f' "$chunk_msgs") chunk_ratio_vs_ddsperf=$chunk_ratio chunk_production_ratio_vs_ddsperf=$prod_ratio weights_mb_per_s=$(printf '%.1f' "$weights_mb") weights_ratio_vs_ddsperf=$weights_ratio$secure_result"
