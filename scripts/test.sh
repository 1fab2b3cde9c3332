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

step "cargo test (workspace: unit, integration, property and doc tests)"
cargo test --workspace --locked

step "cargo doc (no warnings)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --locked --quiet

if [ -x scripts/test-browser.sh ]; then
  step "web: wasm build, clippy for wasm32, browser test"
  scripts/test-browser.sh
fi

step "all tests passed"
