#!/usr/bin/env bash
# Render a .rrd in the real rerun viewer, headless, to a PNG: what a user sees on opening it.
# Needs Xvfb and Mesa's software Vulkan (Debian: apt-get install xvfb mesa-vulkan-drivers
# libvulkan1) and the rerun CLI of rerun-sdk==0.36.3 (default: the CI virtual environment).
# Usage: ci/rerun-screenshot.sh FILE.rrd OUT.png
set -euo pipefail
rerun="${RERUN:-$HOME/.cache/glidersim/venv-rerun-0.36.3/bin/rerun}"
[ $# -eq 2 ] || { echo "usage: $0 FILE.rrd OUT.png"; exit 2; }
"$rerun" analytics disable >/dev/null 2>&1 || true
# The viewer panics on quitting after the screenshot ("Failed to take store hub"): the PNG is
# what counts.
WGPU_BACKEND=vulkan xvfb-run -a -s "-screen 0 1600x1000x24" \
  "$rerun" "$1" --port auto --window-size 1600x1000 --screenshot-to "$2" >/dev/null 2>&1 || true
[ -s "$2" ] || { echo "no screenshot written to $2"; exit 1; }
echo "screenshot: $2"
