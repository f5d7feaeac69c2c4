#!/usr/bin/env bash
# Runs the whole test suite: installs and (re)builds what is missing or stale via setup.sh, then
# ctest. Exits non-zero on any failure. Extra arguments go to ctest (e.g. -R dds, -L unit).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
# The fuzz targets' clang tree (build-fuzz/, incremental), so that fuzz_smoke_test only fuzzes.
echo "run_tests: building the fuzz targets (scripts/fuzz.sh --build-only)"
scripts/fuzz.sh --build-only
scripts/check_format.sh  # the C++ files this branch changed are clang-formatted
export CYCLONEDDS_URI="file://$PWD/deploy/cyclonedds-loopback.xml"
ctest --test-dir build --output-on-failure -j "${APPRENTICE_TEST_JOBS:-2}" "$@" 2>&1 | tee build/ctest.log
status=${PIPESTATUS[0]}
exit "$status"
