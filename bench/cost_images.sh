#!/usr/bin/env bash
# The traversal-cost heat maps of docs/acceleration_costs.md: each scene rendered with
# --integrator cost through every structure, on one colour scale per scene and counter, and a
# table of the image means (from --stats). Writes docs/acceleration_costs/*.png and prints the
# table in Markdown.
#   bench/cost_images.sh [build-dir] [out-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
out="${2:-docs/acceleration_costs}"
exe="$build/neumann"
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
accels=(bvh bvh-sbvh kdtree bruteforce)
# scene and resolution (its aspect). Every picture of a counter has the same scale, so they
# compare: 64 triangle tests, 48 nodes (brute force saturates the triangle scale everywhere).
scenes=("teapot 240x180" "bunny 200x200" "sponza 240x160")
tri_max=64
node_max=48
mean() { sed -n "s/.*\"mean_$1\": \([0-9.e+-]*\).*/\1/p" "$2"; }
echo "| scene | structure | triangles/ray | nodes/ray | boxes/ray | cells/ray |"
echo "|---|---|---:|---:|---:|---:|"
for entry in "${scenes[@]}"; do
  read -r scene res <<< "$entry"
  for a in "${accels[@]}"; do
    "$exe" render "scenes/$scene.json" --integrator cost --accel "$a" --spp 1 --resolution "$res" --threads 0 -q \
      --param scale_max="$tri_max" -o "$out/$scene-$a-triangles.png" --stats "$tmp/$scene-$a.json" 2>/dev/null
    if [ "$a" != bruteforce ]; then
      "$exe" render "scenes/$scene.json" --integrator cost --accel "$a" --spp 1 --resolution "$res" --threads 0 -q \
        --param counter=nodes --param scale_max="$node_max" -o "$out/$scene-$a-nodes.png" 2>/dev/null
    fi
    s="$tmp/$scene-$a.json"
    printf '| %s | %s | %.1f | %.1f | %.1f | %.1f |\n' "$scene" "$a" "$(mean triangles "$s")" "$(mean nodes "$s")" \
      "$(mean boxes "$s")" "$(mean cells "$s")"
  done
done
