#!/usr/bin/env bash
# The browser test: builds the page, serves it on a free port, drives Debian's Chromium
# headless with playwright-core (tests/browser/test.mjs: the UI; tests/browser/worker.mjs: the Web
# Workers, streaming rows, cancelling), stops the server. Also runs clippy for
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
# Every browser test prints `N passed, N failed` last; the sum is this script's last line.
total_passed=0
total_failed=0
status=0
for t in tests/browser/test.mjs tests/browser/worker.mjs tests/browser/explore.mjs tests/browser/arity.mjs; do
  echo "test-browser: $t"
  OUT="$(mktemp)"
  node "$t" "http://127.0.0.1:$PORT/" 2>&1 | tee "$OUT" || status=1
  line="$(grep -E '^[0-9]+ passed, [0-9]+ failed' "$OUT" | tail -n 1)"
  rm -f "$OUT"
  if [ -z "$line" ]; then
    echo "test-browser: $t did not finish"
    total_failed=$((total_failed + 1))
    status=1
    continue
  fi
  p="${line%% passed*}"
  f="${line#*passed, }"
  f="${f%% failed*}"
  total_passed=$((total_passed + p))
  total_failed=$((total_failed + f))
done
echo "${total_passed} passed, ${total_failed} failed"
[ "$status" -eq 0 ] && [ "$total_failed" -eq 0 ]
