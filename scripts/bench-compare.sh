#!/usr/bin/env bash
# Side-by-side timing of the fast residue-class walk against the slow reference (ratio per preset).
# Usage: scripts/bench-compare.sh [K] [--fast-only]   (default K = 12)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --quiet --release -p subdepth-tests --bin compare-reference -- "${@:-12}"
