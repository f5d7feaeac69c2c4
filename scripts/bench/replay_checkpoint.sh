#!/usr/bin/env bash
# Replay checkpoint cost vs capacity: a full copy against the incremental journal after 10k inserted steps and 10k priority updates.
# Capacities 100k and 1M Hopper steps (obs 11, act 3), full tables, median of 5 rounds each,
# written to a scratch directory under /tmp (fsync'ed, as the server writes them). The growth
# figures are the ratio of the 1M time to the 100k time: 10 for a cost proportional to capacity,
# 1 for one that does not depend on it.
# Usage: bench.sh replay_checkpoint [EXTRA ARGS of replay_checkpoint_bench, e.g. --updates 200000]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${APPRENTICE_BUILD_DIR:-build}
cmake --build "$build" -j2 --target replay_checkpoint_bench >/dev/null
exec "$build/bin/replay_checkpoint_bench" "$@"
