#!/usr/bin/env bash
# Builds the web page into web/pkg (git-ignored): the wasm with the `web` profile (release with
# fat LTO and one codegen unit, see Cargo.toml), bound with wasm-bindgen --target web, then
# precompressed (.gz, and .br when the brotli tool is there) for scripts/serve.py.
# Fast when nothing changed (cargo and the file times skip the work).
#
# SUBDEPTH_WEB_PROFILE=release builds with the plain release profile instead (for comparing).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-web.sh

PROFILE="${SUBDEPTH_WEB_PROFILE:-web}"
t0=$(date +%s)
cargo build --profile "$PROFILE" --target wasm32-unknown-unknown -p subdepth-web --locked
WASM="target/wasm32-unknown-unknown/$PROFILE/subdepth_web.wasm"
OUT="web/pkg/subdepth_web_bg.wasm"
JS="web/pkg/subdepth_web.js"
STAMP="web/pkg/.profile"
if [ ! -f "$OUT" ] || [ "$WASM" -nt "$OUT" ] || [ "$JS" -ot "$WASM" ] || [ "$(cat "$STAMP" 2>/dev/null)" != "$PROFILE" ]; then
  wasm-bindgen --target web --no-typescript --out-dir web/pkg "$WASM"
  echo "$PROFILE" >"$STAMP"
  touch "$OUT" "$JS"
fi

# Precompressed copies, served with Content-Encoding by scripts/serve.py.
for f in "$OUT" "$JS"; do
  if [ ! -f "$f.gz" ] || [ "$f" -nt "$f.gz" ]; then
    gzip -9 -n -c "$f" >"$f.gz.tmp" && mv "$f.gz.tmp" "$f.gz"
  fi
  if command -v brotli >/dev/null 2>&1; then
    if [ ! -f "$f.br" ] || [ "$f" -nt "$f.br" ]; then
      brotli -q 11 -f -o "$f.br" "$f"
    fi
  else
    rm -f "$f.br"
  fi
done

raw=$(stat -c %s "$OUT")
gz=$(stat -c %s "$OUT.gz")
br="n/a"
[ -f "$OUT.br" ] && br="$(stat -c %s "$OUT.br") bytes"
echo "build-web: web/pkg ready ($PROFILE profile, $(($(date +%s) - t0)) s); wasm $raw bytes, $gz bytes gzip -9, brotli $br"
