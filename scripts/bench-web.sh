#!/usr/bin/env bash
# Benchmark of issue 10 (not a test; prints numbers): the web page in headless Chromium against
# the native CLI on the same request. Builds the page and the CLI (release), serves the page on
# a free port, and runs tests/browser/bench.mjs: K is set through the UI's K field (input
# events) for weissman6 with w = 3/256; it reports the time until the full D_k0 table and the
# full depth table are shown, the CLI's time for the same requests in the same run and their
# ratio, and requestAnimationFrame gaps idle, while drawing, and during the walk.
# Usage: scripts/bench-web.sh [K]   (default 20; BENCH_WORKERS=N sets the page's ?workers=N)
set -euo pipefail
cd "$(dirname "$0")/.."
K="${1:-20}"
scripts/setup-browser.sh
scripts/build-web.sh
cargo build --release -p subdepth-cli --locked

LOG="$(mktemp)"
python3 scripts/serve.py 0 web -q >"$LOG" 2>&1 &
SERVER=$!
trap 'kill "$SERVER" 2>/dev/null || true; rm -f "$LOG"' EXIT
PORT=""
for _ in $(seq 1 100); do
  PORT="$(sed -n 's/^port \([0-9]*\)$/\1/p' "$LOG")"
  [ -n "$PORT" ] && break
  sleep 0.1
done
[ -n "$PORT" ] || { echo "bench-web: the server did not start" >&2; cat "$LOG" >&2; exit 1; }
echo "bench-web: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
node tests/browser/bench.mjs "http://127.0.0.1:$PORT/" "$PWD/target/release/subdepth" "$K"
