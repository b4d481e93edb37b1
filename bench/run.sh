#!/usr/bin/env bash
# Regenerates the whole quality benchmark: scenes, optcorner (default and
# paper presets), the OpenCV / scikit-image peers, the side-by-side tables,
# results JSON and plots.
#
#   bench/run.sh [DIR]          (DIR defaults to target/bench)
#   BACKEND=reference bench/run.sh
set -euo pipefail
cd "$(dirname "$0")/.."
DIR=${1:-target/bench}
BACKEND=${BACKEND:-gpu}
cargo build --release --example bench
B=target/release/examples/bench
rm -rf "$DIR"
$B generate "$DIR"
$B evaluate "$DIR" --preset default --backend "$BACKEND" --results "$DIR/results-optcorner-default.json" > "$DIR/optcorner-default.md"
$B evaluate "$DIR" --preset paper --backend "$BACKEND" --results "$DIR/results-optcorner-paper.json" > "$DIR/optcorner-paper.md"
python3 bench/peers.py run "$DIR"
D="$DIR/detections"
$B score "$DIR" "$D/optcorner-default.json" "$D/optcorner-paper.json" \
  "$D/opencv-harris.json" "$D/opencv-shi-tomasi.json" "$D/opencv-shi-tomasi-subpix.json" "$D/opencv-fast.json" \
  "$D/skimage-kr.json" "$D/skimage-kr-s1.json" --results "$DIR/results.json" | tee "$DIR/tables.md"
$B score "$DIR" "$D/optcorner-default.json" "$D/opencv-harris.json" "$D/opencv-shi-tomasi.json" "$D/opencv-shi-tomasi-subpix.json" \
  "$D/opencv-fast.json" "$D/skimage-kr.json" "$D/skimage-kr-s1.json" --tolerance 4 \
  --results "$DIR/results-tol4.json" > "$DIR/tables-tol4.md"
if python3 -c "import matplotlib" 2>/dev/null; then
  python3 bench/peers.py plot "$DIR/results.json" bench --images "$DIR"
  python3 bench/peers.py plot "$DIR/results-tol4.json" "$DIR/plots-tol4"
  cp "$DIR/plots-tol4/pr_curves.png" bench/pr_curves_tol4.png
else
  echo "matplotlib not installed: no plots" >&2
fi
echo "tables: $DIR/tables.md, $DIR/tables-tol4.md; results: $DIR/results.json" >&2
# Repeatability on warped photographs (BENCHMARKS.md): DIR/repeatability/repeatability.md
python3 bench/repeatability.py all "$DIR/repeatability" --backend "$BACKEND"
