#!/usr/bin/env bash
# Collection across simulated hosts (docs/scale.md): H network namespaces on one bridge (as in
# multihost_netns_test.sh), the replay server on host 1, A actors on each host (the same Hopper
# actors as scripts/bench/cluster.sh), DDS over the veth/bridge with a unicast peer profile. Prints
# the replay server's inserted steps/s over a window after a warm-up, the raw env steps/s of the
# machine's cores just before (one actor per core, no replay server) and the CPU per inserted
# step of the actors and of the replay server. Needs root.
#   tests/cluster/cluster_bench_netns.sh BIN_DIR [HOSTS [ACTORS_PER_HOST [SECONDS]]]   (default 4 4 10)
set -uo pipefail
bin=$(cd "${1:?usage: cluster_bench_netns.sh BIN_DIR [HOSTS [ACTORS_PER_HOST [SECONDS]]]}" && pwd)
nhosts=${2:-4} per_host=${3:-4} window=${4:-10} warmup=5
root=$(cd "$(dirname "$0")/../.." && pwd)
[ "$(id -u)" = 0 ] || { echo "cluster_bench_netns.sh: needs root (network namespaces)" >&2; exit 77; }
source "$root/tests/common/netns.sh"
tmp=$(mktemp -d /tmp/apprentice-netns-bench.XXXXXX)
net=10.79.$(($$ % 200 + 20)) switch=apbsw$$ iface=apn0 hosts=() peers=()
for ((h = 1; h <= nhosts; h++)); do hosts+=("apbh$h-$$"); peers+=("$net.$h"); done
pids=()
cleanup() {
  [ ${#pids[@]} -gt 0 ] && kill -TERM "${pids[@]}" 2>/dev/null
  netns_teardown "${hosts[@]}" "$switch"
  rm -rf "$tmp"
}
trap cleanup EXIT
netns_hosts "$switch" "$iface" "$net" "${hosts[@]}" || { echo "cannot create the namespaces" >&2; exit 1; }
netns_cyclone_profile "$tmp/dds.xml" "$iface" "${peers[@]}"
cores=$(nproc)
export OPENBLAS_NUM_THREADS=1
name=bench-netns-$$
cat >"$tmp/run.yaml" <<YAML
run: {name: $name, seed: 1, dir: $tmp/run}
task: {name: hopper}
algorithm: ddpg
policy: {hidden: [256, 256]}
actor: {envs: 8, chunk_length: 32, initial: initial, stats_period_s: 0.5, noise: {type: gaussian, scale: 0.1}}
replay:
  checkpoint: {every_s: 0}
  tables:
    prioritized: {enabled: true, capacity: 1000000, max_chunk_steps: 32}
YAML
sed 's/stats_period_s: 0.5, noise/stats_period_s: 0.5, wait_for_replay_s: 0, noise/' "$tmp/run.yaml" >"$tmp/raw.yaml"
for ((c = 0; c < cores; c++)); do
  "$bin/apprentice-actor" --config "$tmp/raw.yaml" --max-steps 40000 --id "raw-$c" --cpu "$c" 2>&1 |
    sed -nE 's/.*steps_per_s=([0-9.]+).*/\1/p' >"$tmp/raw-$c" &
done
wait
raw=$(cat "$tmp"/raw-* | awk '{ s += $1 } END { printf "%.1f", s }')
# (always run in the background: exec makes $! the process itself)
in_host() { local ns=${hosts[$(($1 - 1))]}; shift; exec ip netns exec "$ns" env CYCLONEDDS_URI="file://$tmp/dds.xml" "$@"; }
in_host 1 "$bin/apprentice-monitor" --run "$name" --plain --period 0.5 --csv "$tmp/monitor.csv" >"$tmp/monitor.log" 2>&1 &
pids+=($!)
in_host 1 "$bin/apprentice-replay-server" --config "$tmp/run.yaml" --id replay >"$tmp/replay.log" 2>&1 &
replay=$!
pids+=($replay)
sleep 1
n=$((nhosts * per_host)) i=0 actor_pids=()
for ((h = 1; h <= nhosts; h++)); do
  for ((a = 0; a < per_host; a++)); do
    in_host "$h" "$bin/apprentice-actor" --config "$tmp/run.yaml" --id "actor-$h-$a" --index "$i" --num-actors "$n" \
      --cpu $((i % cores)) >"$tmp/actor-$h-$a.log" 2>&1 &
    pids+=($!) actor_pids+=($!)
    i=$((i + 1))
  done
done
cpu() { for p in "$@"; do awk '{ sub(/.*\) /, ""); print ($12 + $13) }' "/proc/$p/stat" 2>/dev/null; done | awk -v t="$(getconf CLK_TCK)" '{ s += $1 } END { print s / t }'; }
row() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) k[$i] = i; next } { l = $k["wall_s"] " " $k["replay_inserts"] } END { print l }' "$tmp/monitor.csv"; }
sleep "$warmup"
read -r t0 s0 < <(row); a0=$(cpu "${actor_pids[@]}") r0=$(cpu "$replay")
sleep "$window"
read -r t1 s1 < <(row); a1=$(cpu "${actor_pids[@]}") r1=$(cpu "$replay")
awk -v h="$nhosts" -v p="$per_host" -v t0="$t0" -v t1="$t1" -v s0="$s0" -v s1="$s1" -v raw="$raw" \
  -v a0="$a0" -v a1="$a1" -v r0="$r0" -v r1="$r1" -v load="$(cut -d' ' -f1 /proc/loadavg)" 'BEGIN {
  rate = (t1 > t0 ? (s1 - s0) / (t1 - t0) : 0); d = s1 - s0
  printf "netns: %d hosts x %d actors: replay inserted %.1f steps/s; raw env steps/s of the cores %.1f: ratio %.2f;", h, p, rate, raw, rate / raw
  printf " CPU per inserted step: actors %.1f us, replay server %.2f us (load %s)\n", (d > 0 ? 1e6 * (a1 - a0) / d : 0), (d > 0 ? 1e6 * (r1 - r0) / d : 0), load
}'
