#!/usr/bin/env bash
# The browser test: builds the page, serves it on a free port, drives Debian's Chromium
# headless with playwright-core (tests/browser/test.mjs), stops the server. Also runs clippy for
# wasm32 (the web-only code is not seen by the native clippy).
# Prints `N passed, N failed` last; exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-browser.sh
scripts/build-web.sh
echo "test-browser: clippy for wasm32"
cargo clippy -p subdepth-web --target wasm32-unknown-unknown --locked -- -D warnings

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
if [ -z "$PORT" ]; then
  echo "test-browser: the server did not start" >&2
  cat "$LOG" >&2
  echo "0 passed, 1 failed"
  exit 1
fi
node tests/browser/test.mjs "http://127.0.0.1:$PORT/"
