#!/usr/bin/env bash
# DDS throughput between two processes (chunk ~4 KiB, weights ~300 KiB) beside ddsperf.
# Both run over the loopback profile with reliable keep-all QoS, in the same script, so the
# ratios compare like with like on this machine at this moment. Usage: bench.sh dds [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-5}
bin=build/bin/dds_throughput
cmake --build build -j2 --target dds_throughput >/dev/null
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/deploy/cyclonedds-loopback.xml}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

median() { sort -g | awk '{a[NR]=$1} END {if (NR == 0) print 0; else print (NR % 2 ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2)}'; }

# ours KIND -> "msgs_per_s mb_per_s"
ours() {
  local run="bench-dds-$$-$1"
  "$bin" sub --run "$run" --kind "$1" --seconds "$seconds" >"$tmp/sub.$1" &
  local sub=$!
  sleep 0.5
  "$bin" pub --run "$run" --kind "$1" --seconds "$seconds" 2>/dev/null
  wait "$sub"
  sed -E 's/msgs_per_s=([0-9.]+) mb_per_s=([0-9.]+).*/\1 \2/' "$tmp/sub.$1"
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

echo "dds: ${seconds}s per measurement, profile $CYCLONEDDS_URI"
read -r chunk_msgs chunk_mb < <(ours chunk)
read -r perf_chunk_msgs perf_chunk_mb < <(ddsperf_rate 4k)
read -r weights_msgs weights_mb < <(ours weights)
read -r perf_weights_msgs perf_weights_mb < <(ddsperf_rate 300k)

printf '%-26s %14s %12s\n' "" "msgs/s" "MB/s"
printf '%-26s %14.0f %12.1f\n' "apprentice chunk (4 KiB)" "$chunk_msgs" "$chunk_mb"
printf '%-26s %14.0f %12.1f\n' "ddsperf 4 KiB" "$perf_chunk_msgs" "$perf_chunk_mb"
printf '%-26s %14.0f %12.1f\n' "apprentice weights (300K)" "$weights_msgs" "$weights_mb"
printf '%-26s %14.0f %12.1f\n' "ddsperf 300 KiB" "$perf_weights_msgs" "$perf_weights_mb"
chunk_ratio=$(awk -v a="$chunk_msgs" -v b="$perf_chunk_msgs" 'BEGIN {printf "%.2f", (b > 0 ? a / b : 0)}')
weights_ratio=$(awk -v a="$weights_mb" -v b="$perf_weights_mb" 'BEGIN {printf "%.2f", (b > 0 ? a / b : 0)}')
echo "RESULT dds chunk_msgs_per_s=$(printf '%.0f' "$chunk_msgs") chunk_ratio_vs_ddsperf=$chunk_ratio weights_mb_per_s=$(printf '%.1f' "$weights_mb") weights_ratio_vs_ddsperf=$weights_ratio"
