#!/usr/bin/env bash
# Renders the bundled scenes into docs/gallery/ (the pictures the README and docs show).
#   tools/render_gallery.sh [build-dir] [spp]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
spp="${2:-256}"
mkdir -p docs/gallery
for scene in cornell-box cornell-spheres teapot furnace bunny dragon sponza cornell-obj; do
  [ -f "scenes/$scene.json" ] || continue
  if ! "$build/neumann" render "scenes/$scene.json" -o "docs/gallery/$scene.png" --spp "$spp" --quiet; then
    echo "skipped $scene (its meshes are not available?)" >&2
  fi
done
ls -l docs/gallery
