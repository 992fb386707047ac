#!/usr/bin/env bash
# Screenshot of the Corail's report.html in headless Chromium.
#
#   scripts/report_screenshot.sh [OUT.png] [ENGINE]
#
# Runs `engine run models/corail.yaml` into a temporary directory and takes a 1400 × 4000
# screenshot of its report.html (default OUT.png: report.png in the current directory;
# default ENGINE: target/release/engine of this repository). Needs chromium (Debian package
# `chromium`) or chromium-browser / google-chrome on the PATH.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
out=$(realpath -m "${1:-report.png}")
engine=$(realpath -m "${2:-$root/target/release/engine}")

browser=""
for b in chromium chromium-browser google-chrome; do
    if command -v "$b" >/dev/null 2>&1; then
        browser=$(command -v "$b")
        break
    fi
done
if [ -z "$browser" ]; then
    echo "report_screenshot: no chromium on the PATH (apt-get install chromium)" >&2
    exit 2
fi
if [ ! -x "$engine" ]; then
    echo "report_screenshot: no engine binary at $engine (cargo build --release -p engine-cli)" >&2
    exit 2
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
(cd "$root" && "$engine" run models/corail.yaml --out "$tmp/corail" >/dev/null)
# --no-sandbox: Chromium refuses to run as root otherwise
"$browser" --headless --no-sandbox --disable-gpu --hide-scrollbars \
    --user-data-dir="$tmp/profile" --window-size=1400,4000 \
    --screenshot="$out" "file://$tmp/corail/report.html" >/dev/null 2>&1
[ -s "$out" ] || { echo "report_screenshot: no screenshot written" >&2; exit 1; }
echo "$out"
