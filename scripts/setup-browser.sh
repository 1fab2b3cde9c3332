#!/usr/bin/env bash
# Installs what the browser test needs, only what is missing: Debian's Chromium and
# playwright-core (from tests/browser/package-lock.json). Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ ! -x /usr/bin/chromium ]; then
  echo "setup-browser: installing Debian's chromium"
  export DEBIAN_FRONTEND=noninteractive
  if ! apt-get install -y chromium; then
    apt-get update
    apt-get install -y chromium
  fi
fi

if [ ! -d tests/browser/node_modules/playwright-core ]; then
  echo "setup-browser: installing playwright-core"
  (cd tests/browser && if [ -f package-lock.json ]; then npm ci --no-audit --no-fund; else npm install --no-audit --no-fund; fi)
fi
