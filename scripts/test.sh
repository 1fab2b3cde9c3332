#!/usr/bin/env bash
# Every test of the project, as CI runs it (`.ci/run` calls this through the README).
# Installs what it needs (idempotent); exits non-zero on the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "toolchain components"
rustup component list --installed 2>/dev/null | grep -q '^rustfmt' || rustup component add rustfmt
rustup component list --installed 2>/dev/null | grep -q '^clippy' || rustup component add clippy

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy (native, all targets, -D warnings)"
cargo clippy --workspace --all-targets --locked -- -D warnings

step "pdflatex for the LaTeX export tests"
scripts/setup-tex.sh

step "cargo test (workspace: unit, integration, property and doc tests)"
LOG="$(mktemp)"
trap 'rm -f "$LOG"' EXIT
cargo test --workspace --locked 2>&1 | tee "$LOG"
passed=$(sed -n 's/^test result: [a-zA-Z]*\. \([0-9]*\) passed; \([0-9]*\) failed.*/\1/p' "$LOG" | awk '{s+=$1} END {print s+0}')
failed=$(sed -n 's/^test result: [a-zA-Z]*\. \([0-9]*\) passed; \([0-9]*\) failed.*/\2/p' "$LOG" | awk '{s+=$1} END {print s+0}')

step "cargo doc (no warnings)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --locked --quiet

step "cargo package: subdepth-core builds alone from its .crate (data, licenses, README inside)"
cargo package -p subdepth-core --allow-dirty --locked --quiet
listing=$(cargo package -p subdepth-core --allow-dirty --locked --list 2>/dev/null)
for f in tables/table01.toml tables/table12.toml LICENSE-MIT LICENSE-APACHE README.md CHANGELOG.md; do
  grep -qx "$f" <<<"$listing" || { echo "cargo package: $f is missing from the crate" >&2; exit 1; }
done

if [ -x scripts/test-browser.sh ]; then
  step "web: wasm build, clippy for wasm32, browser test"
  scripts/test-browser.sh 2>&1 | tee "$LOG"
  line=$(grep -E '^[0-9]+ passed, [0-9]+ failed' "$LOG" | tail -n 1)
  if [ -n "$line" ]; then passed=$((passed + ${line%% passed*})); fi
fi

step "all tests passed"
echo "${passed} passed, ${failed} failed"
