#!/usr/bin/env bash
# Renders the still of every scene into docs/images/ with the project's own ray tracer (the last
# frame of each scene's run). Run after a build: tools/render_stills.sh [build folder]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build/release}
mkdir -p "$root/docs/images"
for scene in "$root"/scenes/*.py; do
  name=$(basename "$scene" .py)
  echo "== $name"
  "$build/bin/choreo" run "$scene" --quiet --render "$root/docs/images/$name.png" --size 960x540 \
    --samples 16 --fps 1
done
