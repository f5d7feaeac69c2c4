#!/usr/bin/env bash
# Env steps/s of the task library against raw mj_step on the same states (hopper, halfcheetah, walker2d, humanoid).
# Usage: bench.sh envs [SECONDS per measurement]
set -euo pipefail
cd "$(dirname "$0")/../.."
cmake --build build -j2 --target envs_bench >/dev/null
exec build/bin/envs_bench "${1:-1.0}"
