#!/usr/bin/env bash
# The format check CI runs: every tracked C and C++ file must be as clang-format (.clang-format at
# the root) writes it, except the files in tools/format_pending.txt, written before the check
# existed. That list only shrinks: format a file listed there (clang-format -i FILE), remove its
# line, commit both. A listed file that is already clean is reported, so the list stays honest.
#   tools/check_format.sh          check (exit 1 on any unformatted file)
#   tools/check_format.sh --fix    format every file not on the pending list
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
fix=${1:-}
pending=tools/format_pending.txt
if ! command -v clang-format >/dev/null; then
  echo "check_format: clang-format is missing (tools/install_deps.sh installs it)" >&2
  exit 2
fi
bad=0
stale=0
while IFS= read -r f; do
  listed=0
  grep -qxF "$f" "$pending" && listed=1
  if clang-format --dry-run -Werror "$f" >/dev/null 2>&1; then
    if [ "$listed" = 1 ]; then
      echo "check_format: $f is formatted now; remove it from $pending" >&2
      stale=$((stale + 1))
    fi
  elif [ "$listed" = 0 ]; then
    if [ "$fix" = "--fix" ]; then
      clang-format -i "$f"
      echo "check_format: formatted $f"
    else
      echo "check_format: $f is not formatted (run: clang-format -i $f)" >&2
      bad=$((bad + 1))
    fi
  fi
done < <(git ls-files '*.cc' '*.h' '*.c')
while IFS= read -r f; do
  [ -e "$f" ] || { echo "check_format: $pending lists $f, which does not exist" >&2; stale=$((stale + 1)); }
done < "$pending"
total=$(git ls-files '*.cc' '*.h' '*.c' | wc -l)
echo "check_format: $((total - $(wc -l < "$pending"))) of $total files checked, $(wc -l < "$pending") pending," \
  "$bad unformatted, $stale stale entries"
[ "$bad" = 0 ] && [ "$stale" = 0 ]
