#!/usr/bin/env bash
# Serves web/dist/ (made by web/build.sh) at http://localhost:${1:-8000}/
set -euo pipefail
cd "$(dirname "$0")/dist"
echo "relieflab at http://localhost:${1:-8000}/"
exec python3 -m http.server --bind 127.0.0.1 "${1:-8000}"
