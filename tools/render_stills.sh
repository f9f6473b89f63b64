#!/usr/bin/env bash
# Renders the still of every scene into docs/images/ with the project's own ray tracer (the last
# frame of each scene's run). Run after a build:
#   tools/render_stills.sh [build folder] [scene name ...]
# With scene names (pendulum_chain ragdoll_drop), only those scenes are rendered.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build/release}
shift || true
mkdir -p "$root/docs/images"
if [ "$#" -gt 0 ]; then
  scenes=()
  for name in "$@"; do scenes+=("$root/scenes/$name.py"); done
else
  scenes=("$root"/scenes/*.py)
fi
for scene in "${scenes[@]}"; do
  name=$(basename "$scene" .py)
  echo "== $name"
  "$build/bin/choreo" run "$scene" --quiet --render "$root/docs/images/$name.png" --size 960x540 \
    --samples 16 --fps 1
done
