#!/usr/bin/env bash
# Installs what the LaTeX export tests need, only if missing: pdflatex with amsmath and booktabs
# (Debian's texlive-latex-base and texlive-latex-recommended). Idempotent.
set -euo pipefail
if command -v pdflatex >/dev/null 2>&1 && kpsewhich booktabs.sty >/dev/null 2>&1 && kpsewhich amsmath.sty >/dev/null 2>&1; then
  exit 0
fi
echo "setup-tex: installing Debian's texlive-latex-base and texlive-latex-recommended"
export DEBIAN_FRONTEND=noninteractive
pkgs=(texlive-latex-base texlive-latex-recommended)
if ! apt-get install -y --no-install-recommends "${pkgs[@]}"; then
  apt-get update
  apt-get install -y --no-install-recommends "${pkgs[@]}"
fi
