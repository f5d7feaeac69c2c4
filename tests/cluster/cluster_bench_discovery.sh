#!/usr/bin/env bash
# DDS discovery traffic and memory per participant as participants grow (docs/scale.md). In a
# network namespace of its own (so its loopback counts only this run's packets), N idle actor
# processes join one run: each a participant with every endpoint an actor has, waiting for a
# replay server that never comes (actor.wait_for_replay_s), so no data flows, only discovery.
# For each N it prints the loopback bytes and packets of the first SETTLE seconds (joining:
# SPDP + SEDP), the steady rate afterwards (SPDP announcements, lease renewals), and the mean RSS
# of the processes. Needs root (a namespace); without it, runs on the shared loopback and says so.
#   tests/cluster/cluster_bench_discovery.sh BIN_DIR [N...]     (default N: 1 2 4 8 16)
set -uo pipefail
bin=$(cd "${1:?usage: cluster_bench_discovery.sh BIN_DIR [N...]}" && pwd)
shift
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(1 2 4 8 16)
settle=${DISCOVERY_SETTLE_S:-10} steady=${DISCOVERY_STEADY_S:-10}
root=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d /tmp/apprentice-discovery.XXXXXX)
ns=apdisc$$
pids=()
stop() {
  [ ${#pids[@]} -gt 0 ] && kill -TERM "${pids[@]}" 2>/dev/null
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  pids=()
}
trap 'stop; ip netns del "$ns" 2>/dev/null; rm -rf "$tmp"' EXIT
in_ns=()
if [ "$(id -u)" = 0 ] && ip netns add "$ns" 2>/dev/null && ip -n "$ns" link set lo up; then
  in_ns=(ip netns exec "$ns")
  where="namespace $ns (its own loopback)"
else
  where="the shared loopback (no namespace: not root): other DDS traffic on lo counts too"
fi
counters() { "${in_ns[@]}" cat /sys/class/net/lo/statistics/tx_bytes /sys/class/net/lo/statistics/tx_packets | tr '\n' ' '; }
profile=$root/deploy/cyclonedds-loopback.xml  # the profile of tests, benchmarks and the default launch
echo "discovery: $where; ${settle} s to join, then ${steady} s steady; $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"
printf '%6s %14s %12s %16s %14s %10s\n' N join_bytes join_pkts steady_bytes_s steady_pkts_s rss_mib
for n in "${counts[@]}"; do
  cat >"$tmp/run.yaml" <<YAML
run: {name: discovery-$$-$n, seed: 1}
task: {name: hopper}
algorithm: ddpg
policy: {hidden: [256, 256]}
actor: {envs: 8, wait_for_replay_s: $((settle + steady + 30))}
YAML
  read -r b0 p0 < <(counters)
  for ((i = 0; i < n; i++)); do
    "${in_ns[@]}" env CYCLONEDDS_URI="file://$profile" OPENBLAS_NUM_THREADS=1 "$bin/apprentice-actor" \
      --config "$tmp/run.yaml" --id "idle-$i" >"$tmp/actor-$n-$i.log" 2>&1 &
    pids+=($!)
  done
  sleep "$settle"
  read -r b1 p1 < <(counters)
  sleep "$steady"
  read -r b2 p2 < <(counters)
  rss=$(for p in "${pids[@]}"; do awk '/^VmRSS/ { print $2 }' "/proc/$p/status" 2>/dev/null; done |
    awk '{ s += $1; n++ } END { printf "%.1f", n ? s / n / 1024 : 0 }')
  stop
  printf '%6d %14d %12d %16.0f %14.1f %10s\n' "$n" $((b1 - b0)) $((p1 - p0)) \
    "$(awk -v a="$b1" -v b="$b2" -v t="$steady" 'BEGIN { print (b - a) / t }')" \
    "$(awk -v a="$p1" -v b="$p2" -v t="$steady" 'BEGIN { print (b - a) / t }')" "$rss"
  sleep 2  # the leaving participants' last messages stay out of the next count
done
