#!/usr/bin/env bash
# Starts an apprentice cluster on this machine: replay server, discriminator (POfD/GAIL, or
# learner.shaping.lambda1 > 0), learner, an evaluator and A pinned actors per core, from one config.
# Logs, stats and checkpoints go under runs/<name>/. Ctrl-C (or the step/time budget) stops
# everything cleanly after a checkpoint; a process that dies is restarted (with backoff, from its
# checkpoint), and every process stops by itself within seconds if this script is killed.
#
#   scripts/launch_cluster.sh                       the default job (see DEFAULT_CONFIG below)
#   scripts/launch_cluster.sh --config configs/hopper-sparse3-ddpgfd.yaml --actors-per-core 2
#   scripts/launch_cluster.sh --resume runs/hopper-sparse3-ddpgfd
#   scripts/launch_cluster.sh --hosts deploy/hosts.example --config ...   actors on other hosts too
#
# Options:
#   --config FILE          experiment config (default: DEFAULT_CONFIG)
#   --name NAME            run name (default: run.name of the config)
#   --actors-per-core A    actor processes per core (default 1)
#   --cores N              cores to use for actors (default: all, nproc)
#   --steps N              stop after N env steps (default: budget.env_steps of the config)
#   --seconds S            stop after S seconds (default: budget.wall_s of the config)
#   --set key=value        config override (repeatable)
#   --replay-shards N      N replay servers, each owning one shard (replay.shards; default: the
#                          config's, 1): actor i feeds shard i mod N, the learner samples them all
#   --resume DIR           continue runs/<name> from its checkpoints (a missing one is an error)
#   --allow-fresh ROLE     with --resume: start ROLE (replay, learner, discriminator) fresh when its
#                          checkpoint is missing (repeatable; replay: every shard)
#   --hosts FILE           also start actors on remote hosts over ssh (deploy/README.md); implies --secure.
#                          APPRENTICE_SSH_OPTIONS: options for every ssh and scp it runs (split on
#                          spaces), e.g. "-F ssh_config" or "-i KEY -o UserKnownHostsFile=FILE";
#                          REMOTE_CYCLONEDDS_URI: the DDS profile on the actor hosts (default: the
#                          local CYCLONEDDS_URI)
#   --secure               DDS Security: make (or reuse) the run's certificates in <run dir>/certs
#                          (scripts/make_certs.sh) and start every process with its role's identity;
#                          the default with --hosts
#   --insecure             no DDS Security, also with --hosts (every participant on the DDS domain
#                          and partition is trusted: README "Security")
#   --quiet                no live progress lines
#   --no-video             at the end, no video of the final policy (runs/<name>/final.mp4)
#   --no-setup             skip scripts/setup.sh (the build must exist)
#   --bin DIR              the local processes' binaries (default: build/bin; implies --no-setup),
#                          e.g. a second build tree while a study runs on build/
# Exit codes: 0 finished (budget reached or Ctrl-C, after a clean stop); 1 a component failed
# to start or the run failed; 2 usage, a config that a process rejects, or a checkpoint that
# --resume cannot use.
set -uo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
DEFAULT_CONFIG=configs/default.yaml
launch_command=$(printf '%q ' "$0" "$@")  # as typed, for provenance.json

usage() { awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; }
config=$DEFAULT_CONFIG name="" replay_shards_opt="" actors_per_core=1 cores=$(nproc) steps="" seconds="" resume="" hosts="" quiet=0 setup=1 secure="" video=1
overrides=() allow_fresh=() bin_dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --config) config=$2; shift 2 ;;
    --name) name=$2; shift 2 ;;
    --actors-per-core) actors_per_core=$2; shift 2 ;;
    --cores) cores=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --set) overrides+=("$2"); shift 2 ;;
    --replay-shards) replay_shards_opt=$2; shift 2 ;;
    --resume) resume=$2; shift 2 ;;
    --allow-fresh)
      case "$2" in replay|learner|discriminator) allow_fresh+=("$2") ;;
        *) echo "launch_cluster.sh: --allow-fresh takes replay, learner or discriminator, not '$2'" >&2; exit 2 ;; esac
      shift 2 ;;
    --hosts) hosts=$2; shift 2 ;;
    --secure) secure=1; shift ;;
    --insecure) secure=0; shift ;;
    --quiet) quiet=1; shift ;;
    --no-video) video=0; shift ;;
    --no-setup) setup=0; shift ;;
    --bin) bin_dir=$(realpath -m -- "$2"); setup=0; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "launch_cluster.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$actors_per_core" =~ ^[1-9][0-9]*$ ]] || { echo "launch_cluster.sh: --actors-per-core must be a positive integer" >&2; exit 2; }
[[ "$cores" =~ ^[1-9][0-9]*$ ]] || { echo "launch_cluster.sh: --cores must be a positive integer" >&2; exit 2; }
[ -z "$replay_shards_opt" ] || [[ "$replay_shards_opt" =~ ^[1-9][0-9]*$ ]] || { echo "launch_cluster.sh: --replay-shards must be a positive integer" >&2; exit 2; }
# The hosts file (--hosts) is read here, before anything is made: a bad line stops the launch.
remote_actors=0
if [ -n "$hosts" ]; then
  [ -r "$hosts" ] || { echo "launch_cluster.sh: --hosts $hosts: cannot read the file" >&2; exit 2; }
  while read -r host per_core host_cores dir; do
    [[ -z "$host" || "$host" == \#* ]] && continue
    [[ "$per_core" =~ ^[1-9][0-9]*$ && "$host_cores" =~ ^[1-9][0-9]*$ ]] || {
      echo "launch_cluster.sh: $hosts: '$host' needs ACTORS_PER_CORE and CORES (positive integers; deploy/hosts.example)" >&2
      exit 2; }
    remote_actors=$((remote_actors + per_core * host_cores))
  done <"$hosts"
fi
# A run that leaves this machine is secure unless told otherwise.
[ -n "$secure" ] || { [ -n "$hosts" ] && secure=1 || secure=0; }

if [ "$setup" = 1 ]; then
  scripts/setup.sh || { echo "launch_cluster.sh: setup failed" >&2; exit 1; }
fi
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$ROOT/deploy/cyclonedds-loopback.xml}
# Children stop by themselves (SIGTERM, then their normal checkpointing path) if this script dies.
export APPRENTICE_DIE_WITH_PARENT=$$
BIN=${bin_dir:-$ROOT/build/bin}
[[ -x $BIN/apprentice-learner ]] || { echo "launch_cluster.sh: no apprentice binaries in $BIN (build first, or see --bin)" >&2; exit 2; }

# Every process checks the config with its own settings readers (`--plan`) before anything
# starts: an unknown, misspelt or out-of-family field, or a value out of range, stops the launch
# with exit 2 and the field named. The learner's plan also says what must run beside it (a
# discriminator for POfD/GAIL, or for DDPGfD with a λ1 > 0 anywhere in its schedule) and
# resolves run.name and budget.* through the same config code, so --set works for every key.
if [ -n "$resume" ]; then
  [ -f "$resume/config.yaml" ] || { echo "launch_cluster.sh: $resume/config.yaml not found: nothing to resume" >&2; exit 2; }
  config=$resume/config.yaml
  [ -n "$name" ] || name=$(cat "$resume/run_name" 2>/dev/null)
  # The first launch's --set overrides come first; this command line's apply on top.
  if [ -f "$resume/overrides" ]; then
    mapfile -t earlier <"$resume/overrides"
    overrides=("${earlier[@]}" "${overrides[@]}")
  fi
else
  [ -f "$config" ] || { echo "launch_cluster.sh: config file '$config' not found" >&2; exit 2; }
fi
# --replay-shards is the config key replay.shards for every process (and kept for --resume).
[ -n "$replay_shards_opt" ] && overrides+=("replay.shards=$replay_shards_opt")
plan_args=(--config "$config")
[ -n "$name" ] && plan_args+=(--set "run.name=$name")
for o in "${overrides[@]}"; do plan_args+=(--set "$o"); done
plan_log=$(mktemp /tmp/apprentice-plan.XXXXXX)
plan() {  # role binary [options]: the process checks the config or the launch stops
  local role=$1 binary=$2; shift 2
  echo "# $role" >>"$plan_log"
  "$BIN/$binary" "${plan_args[@]}" "$@" --plan --log-level warn >>"$plan_log" 2>&1 || {
    echo "launch_cluster.sh: the $role rejects the config:" >&2
    sed -n '/^# '"$role"'$/,$p' "$plan_log" | tail -n +2 >&2
    rm -f "$plan_log"
    exit 2
  }
}
plan_value() { sed -n "s/^$1=//p" "$plan_log" | head -n 1; }
plan learner apprentice-learner
algorithm=$(plan_value algorithm)
with_discriminator=$(plan_value discriminator)
[ -n "$name" ] || name=$(plan_value run.name)
[ -n "$steps" ] || steps=$(plan_value budget.env_steps)
[ -n "$seconds" ] || seconds=$(plan_value budget.wall_s)
target_metric=$(plan_value budget.target.metric) target_value=$(plan_value budget.target.value)
target_rounds=$(plan_value budget.target.rounds)
plan replay-server apprentice-replay-server
replay_shards=$(plan_value replay.shards)
replay_shards=${replay_shards:-1}
# One replay server per shard: key "replay" (id replay, logs/replay.log, checkpoints/replay.ckpt)
# for one shard, else "replay-K" (--shard K, id replay-K, logs/replay-K.log, replay-K.ckpt).
replay_keys=(replay)
if [ "$replay_shards" -gt 1 ]; then
  replay_keys=()
  for ((k = 0; k < replay_shards; k++)); do replay_keys+=("replay-$k"); done
fi
plan actor apprentice-actor
[ "$with_discriminator" = 1 ] && plan discriminator apprentice-discriminator

if [ -n "$resume" ]; then
  run_dir=$resume
else
  run_dir=runs/$name
  mkdir -p "$run_dir"
  cp "$config" "$run_dir/config.yaml"
  echo "$name" >"$run_dir/run_name"  # --name may differ from run.name: --resume keeps it
  : >"$run_dir/overrides"  # --resume applies them again
  for o in "${overrides[@]}"; do printf '%s\n' "$o" >>"$run_dir/overrides"; done
  config=$run_dir/config.yaml
fi
mkdir -p "$run_dir/logs" "$run_dir/checkpoints"
if [ "$secure" = 1 ]; then
  # Every process (this script's apprentice-ctl and monitor too) finds the certificates here and
  # presents its own role's identity (core/dds/security.h); a resumed run reuses them.
  scripts/make_certs.sh "$run_dir" >"$run_dir/logs/make_certs.log" 2>&1 || {
    echo "launch_cluster.sh: cannot make the run's certificates:" >&2; cat "$run_dir/logs/make_certs.log" >&2; exit 1; }
  APPRENTICE_DDS_SECURITY=$(cd "$run_dir" && pwd)/certs
  export APPRENTICE_DDS_SECURITY
  unset APPRENTICE_DDS_IDENTITY
else
  unset APPRENTICE_DDS_SECURITY APPRENTICE_DDS_IDENTITY
fi
mv "$plan_log" "$run_dir/logs/plan.log"
plan_log=$run_dir/logs/plan.log  # plan_value reads it at the end too
common=(--config "$config" --set "run.name=$name" --set "run.dir=$run_dir")
for o in "${overrides[@]}"; do common+=(--set "$o"); done
# provenance.json: build (version, git commit), resolved config, this command line, host, CPU,
# BLAS, library versions, start time. A resumed run keeps the earlier launches' records.
[ -f "$run_dir/provenance.json" ] && mv "$run_dir/provenance.json" "$run_dir/provenance.$(date -r "$run_dir/provenance.json" +%Y%m%dT%H%M%S).json"
"$BIN/apprentice-ctl" provenance "${common[@]}" --command "${launch_command% }" --out "$run_dir/provenance.json" \
  >"$run_dir/logs/provenance.log" 2>&1 || {
  rc=$?; echo "launch_cluster.sh: cannot write $run_dir/provenance.json:" >&2; cat "$run_dir/logs/provenance.log" >&2; exit $rc; }

declare -A pids roles logs exit_codes
stopping=0
start() {  # key role log command...
  local key=$1 role=$2 log=$3; shift 3
  "$@" >>"$log" 2>&1 &
  pids[$key]=$!
  roles[$key]=$role
  logs[$key]=$log
}
alive() { kill -0 "${pids[$1]}" 2>/dev/null; }
check_started() {  # key: fail the launch if the component died at start
  sleep "${2:-1}"
  if ! alive "$1"; then
    wait "${pids[$1]}" 2>/dev/null
    local code=$?  # 2: its config, data or checkpoint is bad (e.g. --resume without a checkpoint)
    # A learner with little to do (behaviour cloning for a few iterations) may already be done:
    # the main loop reports it as finished.
    if [ "$code" = 0 ] && [ "$1" = learner ]; then exit_codes[$1]=0; return; fi
    echo "launch_cluster.sh: the ${roles[$1]} failed to start; last lines of ${logs[$1]}:" >&2
    tail -n 15 "${logs[$1]}" >&2
    stop_all
    [ "$code" = 2 ] && exit 2
    exit 1
  fi
}
# An imitator's run ends with its learner: its last policy is scored before everything stops
# (the evaluator scores the newest weights whenever it is free, so it may still be on an older one).
wait_final_evaluation() {
  local v t=$SECONDS
  v=$(grep -o "policy v[0-9]*" "${logs[learner]}" 2>/dev/null | tail -n 1 | sed 's/policy v//')
  [ -n "$v" ] || return 0
  while [ $((SECONDS - t)) -lt 60 ] && alive evaluator; do
    grep -q "evaluation of policy v$v " "${logs[evaluator]}" 2>/dev/null && return 0
    sleep 0.5
  done
  echo "apprentice: warning: the evaluator did not score the final policy v$v" >&2
}
stop_all() {
  stopping=1
  "$BIN/apprentice-ctl" --run "$name" checkpoint --timeout 3 >/dev/null 2>&1 || true
  sleep 1
  "$BIN/apprentice-ctl" --run "$name" stop --timeout 3 >/dev/null 2>&1 || true
  local deadline=$((SECONDS + 20))
  for key in "${!pids[@]}"; do
    [ "$key" = monitor ] && continue  # it only watches: it stops once the others have
    while alive "$key" && [ $SECONDS -lt $deadline ]; do sleep 0.2; done
    alive "$key" && kill -TERM "${pids[$key]}" 2>/dev/null
  done
  # one more row of the final stats, then the monitor goes too
  [ -n "${pids[monitor]:-}" ] && alive monitor && { sleep 1.5; kill -TERM "${pids[monitor]}" 2>/dev/null; }
  deadline=$((SECONDS + 10))
  for key in "${!pids[@]}"; do
    while alive "$key" && [ $SECONDS -lt $deadline ]; do sleep 0.2; done
    alive "$key" && { echo "launch_cluster.sh: killing ${roles[$key]} (no clean stop)" >&2; kill -KILL "${pids[$key]}" 2>/dev/null; }
    wait "${pids[$key]}" 2>/dev/null
  done
}
interrupted=0
trap 'interrupted=1' INT TERM
# Whatever happens to this script, none of its processes outlive it.
trap 'for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done' EXIT

# Behaviour cloning learns from the demonstrations alone: no actors (the evaluator still runs).
num_actors=$((actors_per_core * cores))
[ "$algorithm" = bc ] && num_actors=0
# Remote actors (--hosts) go on from the local actors' numbers: every actor of the run has its own
# index, which sets its env seeds, its exploration noise and its replay shard.
[ "$num_actors" -gt 0 ] || remote_actors=0
all_actors=$((num_actors + remote_actors))
echo "apprentice: run '$name' ($algorithm) in $run_dir, $num_actors actors on $cores cores$([ "$remote_actors" -gt 0 ] && echo " and $remote_actors on the hosts of $hosts")"
[ "$secure" = 1 ] && echo "apprentice: DDS Security on: identities, permissions and encryption from $APPRENTICE_DDS_SECURITY"
# How each role starts; a supervised restart passes "--resume --allow-fresh" so it continues from
# its own checkpoint (or starts fresh when it died before writing one).
start_role() {  # key [resume flags...]
  local key=$1; shift
  case "$key" in
    replay) start replay replay-server "$run_dir/logs/replay.log" "$BIN/apprentice-replay-server" "${common[@]}" --id replay "$@" ;;
    replay-*) start "$key" "replay server ${key#replay-}" "$run_dir/logs/$key.log" "$BIN/apprentice-replay-server" "${common[@]}" \
                --shard "${key#replay-}" --id "$key" "$@" ;;
    discriminator) start discriminator discriminator "$run_dir/logs/discriminator.log" "$BIN/apprentice-discriminator" "${common[@]}" --id discriminator "$@" ;;
    learner) start learner learner "$run_dir/logs/learner.log" "$BIN/apprentice-learner" "${common[@]}" --id learner "$@" ;;
    evaluator) start evaluator evaluator "$run_dir/logs/evaluator.log" "$BIN/apprentice-actor" "${common[@]}" --eval --id evaluator ;;
    actor-*) start_actor "${key#actor-}" "$@" ;;
  esac
}
resume_flags() {  # role: the flags of its first start
  [ -n "$resume" ] || return 0
  echo --resume
  [[ " ${allow_fresh[*]} " == *" $1 "* ]] && echo --allow-fresh
  return 0
}
# The monitor is the run's recorder: monitor.csv holds one row of headline figures per second,
# stats.csv every field of every stats sample (extras included, long format). It runs whether or
# not anyone watches, and starts first, so that it records from the first sample on (stats are
# best effort: what is published before it listens is not kept). A restarted monitor writes new
# files (below); monitor_csv follows them.
monitor_csv=$run_dir/monitor.csv
start monitor monitor "$run_dir/logs/monitor.log" "$BIN/apprentice-monitor" --run "$name" --plain \
  --csv "$monitor_csv" --jsonl "$run_dir/stats.jsonl" --record "$run_dir/stats.csv"
sleep 0.5  # its readers join the DDS domain before anyone publishes
for key in "${replay_keys[@]}"; do start_role "$key" $(resume_flags replay); done
for key in "${replay_keys[@]}"; do check_started "$key" 1; done
[ "$replay_shards" -gt 1 ] && echo "apprentice: $replay_shards replay shards (actor i feeds shard i mod $replay_shards; demonstrations in shard 0)"
if [ "$with_discriminator" = 1 ]; then
  start_role discriminator $(resume_flags discriminator)
  check_started discriminator 1
fi
# An imitator may finish within seconds: its evaluator must be listening before the first weights.
[ "$algorithm" = bc ] && start_role evaluator
start_role learner $(resume_flags learner)
check_started learner 1
[ "$algorithm" = bc ] || start_role evaluator
start_actor() {  # index [--resume]: actor i runs on core i / actors_per_core
  local i=$1; shift
  # Its step counters outlive it (--counters); a restarted actor goes on from them (--resume).
  start "actor-$i" "actor $i" "$run_dir/logs/actor-$i.log" "$BIN/apprentice-actor" "${common[@]}" \
    --index "$i" --num-actors "$all_actors" --cpu "$((i / actors_per_core))" --id "actor-$i" \
    --counters "$run_dir/checkpoints/actor-$i.counters" "$@"
}
for ((i = 0; i < num_actors; i++)); do start_actor "$i" $([ -n "$resume" ] && echo --resume); done
check_started evaluator 1
if [ -n "$hosts" ] && [ "$num_actors" = 0 ]; then
  echo "apprentice: $algorithm runs no actors; none started on the hosts of $hosts"
elif [ -n "$hosts" ]; then
  # Remote actors need only the run name: they read the config from the run config topic.
  read -r -a ssh_options <<<"${APPRENTICE_SSH_OPTIONS:-}"
  # An ssh client outlives a launcher killed with -9 unless told otherwise: it gets SIGTERM
  # when this script dies, and its remote actor follows (below).
  remote_ssh=(ssh "${ssh_options[@]}")
  command -v setpriv >/dev/null && remote_ssh=(setpriv --pdeathsig TERM "${remote_ssh[@]}")
  next_index=$num_actors
  while read -r host per_core host_cores dir; do
    [[ -z "$host" || "$host" == \#* ]] && continue
    remote_security=""
    if [ "$secure" = 1 ]; then
      # An actor host gets the actor's identity and the public run material only, never the CA
      # key or another role's key (deploy/README.md).
      remote_certs="${dir:-$ROOT}/runs/$name/certs"
      ssh "${ssh_options[@]}" "$host" "mkdir -p '$remote_certs' && chmod 700 '$remote_certs'" </dev/null &&
        scp "${ssh_options[@]}" -q -p "$APPRENTICE_DDS_SECURITY"/{ca.pem,governance.p7s,permissions.p7s,actor.pem,actor.key} "$host:$remote_certs/" </dev/null || {
        echo "launch_cluster.sh: cannot copy the actor's certificates to $host:$remote_certs" >&2; stop_all; exit 1; }
      remote_security="APPRENTICE_DDS_SECURITY='$remote_certs' APPRENTICE_DDS_IDENTITY=actor "
    fi
    for ((c = 0; c < host_cores; c++)); do
      for ((a = 0; a < per_core; a++)); do
        # exec: the actor's parent is the ssh session on that host; when the session ends
        # (this script stopped or died, the connection broke) the actor stops as on SIGTERM.
        start "remote-$host-$c-$a" "actor on $host" "$run_dir/logs/actor-$host-$c-$a.log" \
          "${remote_ssh[@]}" "$host" "cd '${dir:-$ROOT}' && ${remote_security}APPRENTICE_DIE_WITH_PARENT=\$PPID CYCLONEDDS_URI='${REMOTE_CYCLONEDDS_URI:-$CYCLONEDDS_URI}' exec build/bin/apprentice-actor --run '$name' --index $next_index --num-actors $all_actors --cpu $c --id actor-$host-$c-$a"
        next_index=$((next_index + 1))
      done
    done
  done <"$hosts"
fi

last_row() { [ -s "$monitor_csv" ] && tail -n 1 "$monitor_csv"; }
col() {  # column name -> value from the last row
  [ -s "$monitor_csv" ] || { echo 0; return; }
  awk -F, -v c="$1" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i } END { if (k) print $k; else print 0 }' \
    <(head -n 1 "$monitor_csv"; tail -n 1 "$monitor_csv")
}
best_eval() { cat "$run_dir"/monitor.csv* 2>/dev/null | awk -F, '$1 == "wall_s" { for (i = 1; i <= NF; i++) { if ($i == "eval_return") r = i; if ($i == "eval_episodes") e = i } next } e && $e > 0 && (b == "" || $r > b) { b = $r } END { print (b == "" ? "nan" : b) }'; }

start_time=$SECONDS
restarts=0
# Supervision: a role that dies is restarted after a backoff (1, 2, 4, ... at most 30 s), the
# replay server, learner and discriminator from their checkpoints; each restart is logged with
# its cause. A role that exits with 2 (bad config or data) or dies more than max_restarts times
# ends the run with an error.
max_restarts=${APPRENTICE_MAX_RESTARTS:-5}
declare -A failures restart_at
next_report=$((SECONDS + 10))
reason="stopped"
# Rates on the progress line are over the last 30 s (a window of readings), not one interval.
rate_t=() rate_steps=() rate_updates=()
held=0 last_eval_episodes=0 data_steps=0
while :; do
  sleep 1
  [ $interrupted = 1 ] && { reason="interrupted (Ctrl-C)"; break; }
  for key in "${!pids[@]}"; do
    alive "$key" && continue
    case "$key" in
      remote-*)
        echo "apprentice: ${roles[$key]} exited (remote actors are not restarted from here)"
        unset "pids[$key]"; continue ;;
      monitor) monitor_csv=$run_dir/monitor.csv.$SECONDS
               echo "apprentice: the monitor died; restarting it, writing $monitor_csv"
               start monitor monitor "$run_dir/logs/monitor.log" "$BIN/apprentice-monitor" --run "$name" --plain \
                 --csv "$monitor_csv" --jsonl "$run_dir/stats.jsonl.$SECONDS" \
                 --record "$run_dir/stats.csv.$SECONDS"; continue ;;
    esac
    [ -n "${restart_at[$key]:-}" ] && continue  # already scheduled
    if [ -n "${exit_codes[$key]:-}" ]; then
      code=${exit_codes[$key]}  # collected at start (check_started)
    else
      wait "${pids[$key]}" 2>/dev/null
      code=$?
    fi
    cause="exit code $code"
    [ "$code" -gt 128 ] && cause="signal $(kill -l $((code - 128)) 2>/dev/null || echo $((code - 128)))"
    # A process that obeyed a stop command logs who sent it (without --secure, anyone on the
    # partition can): name that sender rather than blame a death.
    stopper=""
    [ "$code" = 0 ] && stopper=$(tail -n 40 "${logs[$key]}" 2>/dev/null | grep -o "control command stop from sender '[^']*'" | tail -n 1 | sed "s/.*from sender //") || true
    if [ -n "$stopper" ]; then
      reason="stopped by a stop command from sender $stopper (the ${roles[$key]} obeyed it)"; break 2
    fi
    if [ "$key" = learner ] && [ "$code" = 0 ]; then
      [ "$algorithm" = bc ] && wait_final_evaluation
      reason="the learner finished (learner.max_updates, or a stop command)"; break 2
    fi
    failed=$((${failures[$key]:-0} + 1))
    failures[$key]=$failed
    if [ "$code" = 2 ]; then
      # Its config or data is bad: a restart would fail the same way.
      echo "apprentice: the ${roles[$key]} exited with 2 (config or data error); last lines of ${logs[$key]}:" >&2
      tail -n 15 "${logs[$key]}" >&2
      reason="failed (${roles[$key]}: config or data error)"; break 2
    fi
    if [ "$failed" -gt "$max_restarts" ]; then
      echo "apprentice: the ${roles[$key]} keeps failing ($failed times, last: $cause); last lines of ${logs[$key]}:" >&2
      tail -n 15 "${logs[$key]}" >&2
      reason="failed (${roles[$key]} keeps failing)"; break 2
    fi
    backoff=$((1 << (failed - 1)))
    [ "$backoff" -gt 30 ] && backoff=30
    restarts=$((restarts + 1))
    restart_at[$key]=$((SECONDS + backoff))
    echo "apprentice: the ${roles[$key]} died ($cause); restarting it in ${backoff} s (restart $failed of at most $max_restarts)"
  done
  for key in "${!restart_at[@]}"; do
    [ "$SECONDS" -ge "${restart_at[$key]}" ] || continue
    unset "restart_at[$key]"
    case "$key" in
      replay|replay-*|learner|discriminator) start_role "$key" --resume --allow-fresh ;;
      actor-*) start_role "$key" --resume ;;
      *) start_role "$key" ;;
    esac
  done
  elapsed=$((SECONDS - start_time))
  env_steps=$(col env_steps)
  # Env steps are the ones that reached the learner's data: replay inserts for the off-policy
  # learners, the steps of the batches an on-policy learner trained on (chunks it dropped as
  # stale are not counted). The budget (--steps, budget.env_steps) counts them too.
  case "$algorithm" in
    ddpgfd|ddpg|td3) data_steps=$(col replay_inserts) ;;
    *) data_steps=$(col learner_env_steps) ;;
  esac
  if [ "$quiet" = 0 ] && [ $SECONDS -ge $next_report ]; then
    next_report=$((SECONDS + 10))
    rate_t+=("$SECONDS") rate_steps+=("$data_steps") rate_updates+=("$(col learner_updates)")
    while [ "${#rate_t[@]}" -gt 4 ]; do rate_t=("${rate_t[@]:1}") rate_steps=("${rate_steps[@]:1}") rate_updates=("${rate_updates[@]:1}"); done
    read -r steps_rate updates_rate < <(awk -v t0="${rate_t[0]}" -v t1="$SECONDS" -v s0="${rate_steps[0]}" -v s1="$data_steps" \
      -v u0="${rate_updates[0]}" -v u1="${rate_updates[-1]}" 'BEGIN { d = t1 - t0; if (d <= 0) print 0, 0; else print (s1 - s0) / d, (u1 - u0) / d }')
    printf 'apprentice: %4ds  env steps %-9.0f (%5.0f/s over %2ds)  updates %-8.0f (%4.0f/s)  replay %-8.0f  eval return %7.1f  success %4.2f  train return %7.1f\n' \
      "$elapsed" "$data_steps" "$steps_rate" "$((SECONDS - rate_t[0]))" "$(col learner_updates)" "$updates_rate" \
      "$(col replay_size)" "$(col eval_return)" "$(col eval_success)" "$(col train_return)"
  fi
  # Early stop: the evaluation target held for target_rounds consecutive evaluation readings.
  if [ -n "$target_metric" ]; then
    eval_episodes=$(col eval_episodes)
    if [ "${eval_episodes%.*}" -gt "${last_eval_episodes%.*}" ] 2>/dev/null; then
      last_eval_episodes=$eval_episodes
      if awk -v v="$(col "$target_metric")" -v t="$target_value" 'BEGIN { exit !(v + 0 >= t + 0) }'; then
        held=$((held + 1))
      else
        held=0
      fi
      if [ "$held" -ge "$target_rounds" ]; then
        reason="target reached: $target_metric >= $target_value in $target_rounds evaluation readings in a row"; break
      fi
    fi
  fi
  # Off-policy runs store every actor step in replay: each step the replay server acknowledged is
  # inserted, rejected or counted as lost to a restart. Beyond what is in transit (stats are a
  # second apart), a gap means steps vanish uncounted (warned at most every 30 s).
  case "$algorithm" in ddpgfd|ddpg|td3)
    acked=$(col actor_steps_acked) inserted=$(col replay_inserts)
    accounted=$(awk -v i="$inserted" -v r="$(col replay_rejected_steps)" -v l="$(col replay_lost)" 'BEGIN { print i + r + l }')
    if [ "$SECONDS" -ge "${next_loss_warning:-0}" ] && awk -v a="$acked" -v c="$accounted" -v r="$(col env_steps_per_s)" \
        'BEGIN { exit !(a - c > 20000 && a - c > 3 * r) }'; then
      next_loss_warning=$((SECONDS + 30))
      echo "apprentice: warning: the replay server acknowledged $acked steps of the actors but inserted, rejected or counted as lost only $accounted" >&2
    fi ;;
  esac
  if [ "${steps:-0}" != 0 ] && awk -v a="$data_steps" -v b="$steps" 'BEGIN { exit !(a + 0 >= b + 0) }'; then
    reason="step budget reached"; break
  fi
  if [ "${seconds:-0}" != 0 ] && [ "$elapsed" -ge "${seconds%.*}" ]; then reason="time budget reached"; break; fi
done
echo "apprentice: $reason; checkpointing and stopping"
# The final policy, for the video below (the learner publishes its newest weights to any reader).
snapshot=""
if [ "$video" = 1 ] && [[ "$reason" != failed* ]] &&
    "$BIN/apprentice-ctl" --run "$name" snapshot --out "$run_dir/final.snapshot" --timeout 10 \
      >>"$run_dir/logs/render.log" 2>&1; then
  snapshot=$run_dir/final.snapshot
fi
stop_all
status=0
[[ "$reason" == failed* ]] && status=1
echo "RESULT launch run=$name algorithm=$algorithm eval_return=$(col eval_return) best_eval_return=$(best_eval) env_steps=$(col env_steps) trained_env_steps=$data_steps learner_updates=$(col learner_updates) wall_s=$((SECONDS - start_time)) restarts=$restarts status=$reason"
# The demonstrations' level as lines: their mean dense return and, on a task whose evaluations
# report success (insertion, MountainCar, Reacher: success ends the episode), the share of them
# that succeeded (a Hopper that falls terminates too, so the run's own success rate decides).
references=()
demos_path=$(plan_value demos.path) demo_episodes=$(plan_value demos.episodes)
if [ -n "$demos_path" ] && [ -f "$demos_path" ]; then
  read -r demo_return demo_success < <("$BIN/apprentice-demos" info "$demos_path" 2>/dev/null | awk -v n="${demo_episodes:-0}" '
    /^ *[0-9]+ +[0-9]+ +[a-z]+ +-?[0-9.]+ +-?[0-9.]+ *$/ { if (n > 0 && k >= n) next; k++; r += $4; if ($3 == "terminated" && $5 > 0) s++ }
    END { if (k) printf "%.4g %.4g\n", r / k, s / k }') || true
  [ -n "${demo_return:-}" ] && references+=(--reference "eval_return:demonstrations=$demo_return")
  awk -v s="${demo_success:-0}" 'BEGIN { exit !(s > 0) }' || demo_success=""
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "eval_success") c = i; next }
           c && $c > 0 { found = 1 } END { exit !found }' "$monitor_csv" 2>/dev/null || demo_success=""
  [ -n "${demo_success:-}" ] && references+=(--reference "eval_success:demonstrations=$demo_success")
fi
if "$BIN/apprentice-monitor" plot --csv "$monitor_csv" --label "$name" --field eval_return --field train_return \
    --field eval_success "${references[@]}" --out "$run_dir/curves.png" >>"$run_dir/logs/monitor.log" 2>&1; then
  level=""
  [ -n "${demo_return:-}" ] && level=" (dashed: the demonstrations' return $demo_return${demo_success:+, success $demo_success})"
  echo "apprentice: curves in $run_dir/curves.png$level"
else
  echo "apprentice: no curves drawn (see $run_dir/logs/monitor.log)"
fi
if [ -n "$snapshot" ]; then
  # A MuJoCo task's final policy as an H.264 MP4 (one episode, at most 20 s); other tasks have none.
  if "$BIN/apprentice-render" --config "$config" "${overrides[@]/#/--set=}" --policy "$snapshot" \
      --out "$run_dir/final.mp4" --max-frames 1000 --width 480 --height 360 \
      >>"$run_dir/logs/render.log" 2>&1; then
    echo "apprentice: video of the final policy in $run_dir/final.mp4"
  else
    echo "apprentice: no video of the final policy (see $run_dir/logs/render.log)"
  fi
fi
echo "apprentice: logs, stats (monitor.csv; every field in stats.csv) and checkpoints in $run_dir"
exit $status
