#!/usr/bin/env bash
# Checks that the C++ files changed since BASE are formatted (.clang-format): runs
# clang-format --dry-run -Werror on each one changed between BASE and the work tree (committed,
# staged, unstaged, or new and not ignored) and names those that fail. Exit 0 when all pass (or
# none changed), 1 when some fail, 2 when it cannot run.
#   scripts/check_format.sh [BASE]
# BASE defaults to the merge-base with origin/main when there is one, else HEAD~1; on a clone
# of main itself that is HEAD, so nothing is checked. CLANG_FORMAT names the binary.
set -uo pipefail
cd "$(dirname "$0")/.."
clang_format=${CLANG_FORMAT:-clang-format}
command -v "$clang_format" >/dev/null 2>&1 || {
  echo "check_format: $clang_format not found (scripts/setup.sh installs it)" >&2
  exit 2
}
if [ $# -ge 1 ]; then
  base=$1
elif git rev-parse -q --verify origin/main >/dev/null; then
  base=$(git merge-base origin/main HEAD) || { echo "check_format: no merge-base with origin/main" >&2; exit 2; }
elif git rev-parse -q --verify HEAD~1 >/dev/null; then
  base=HEAD~1
else
  echo "check_format: no origin/main and no HEAD~1 (a single-commit clone): nothing to compare"
  exit 0
fi
git rev-parse -q --verify "$base^{commit}" >/dev/null || { echo "check_format: unknown BASE '$base'" >&2; exit 2; }

mapfile -t files < <({
  git diff --name-only --diff-filter=d "$base" --
  git ls-files --others --exclude-standard
} | grep -E '\.(cc|cpp|cxx|h|hh|hpp)$' | sort -u)
if [ ${#files[@]} -eq 0 ]; then
  echo "check_format: no C++ files changed since $(git rev-parse --short "$base")"
  exit 0
fi
failed=()
for f in "${files[@]}"; do
  [ -f "$f" ] || continue
  "$clang_format" --dry-run -Werror "$f" >/dev/null 2>&1 || failed+=("$f")
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "check_format: ${#failed[@]} of ${#files[@]} changed C++ files are not formatted (run: $clang_format -i FILE):"
  printf '  %s\n' "${failed[@]}"
  exit 1
fi
echo "check_format: ${#files[@]} changed C++ files formatted (since $(git rev-parse --short "$base"))"
