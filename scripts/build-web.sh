#!/usr/bin/env bash
# Builds the web page into web/pkg (git-ignored): the wasm in release mode, bound with
# wasm-bindgen --target web. Fast when nothing changed (cargo and a stamp file skip the work).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-web.sh

cargo build --release --target wasm32-unknown-unknown -p subdepth-web --locked
WASM="target/wasm32-unknown-unknown/release/subdepth_web.wasm"
OUT="web/pkg/subdepth_web_bg.wasm"
if [ ! -f "$OUT" ] || [ "$WASM" -nt "$OUT" ] || [ web/pkg/subdepth_web.js -ot "$WASM" ]; then
  wasm-bindgen --target web --no-typescript --out-dir web/pkg "$WASM"
  touch "$OUT" web/pkg/subdepth_web.js
fi
raw=$(stat -c %s "$OUT")
gz=$(gzip -9 -c "$OUT" | wc -c)
echo "build-web: web/pkg ready; wasm $raw bytes, $gz bytes gzip -9"
