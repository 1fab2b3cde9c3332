#!/usr/bin/env bash
# Builds the web calculator (installing what it lacks) and serves web/ on 127.0.0.1.
# Usage: scripts/serve.sh [PORT]   (default 8080). Opens with the Chaikin preset.
set -euo pipefail
cd "$(dirname "$0")/.."
PORT="${1:-8080}"
scripts/build-web.sh
echo "Serving the subdepth calculator at:"
echo "http://127.0.0.1:$PORT/"
exec python3 scripts/serve.py "$PORT" web
