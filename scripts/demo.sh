#!/usr/bin/env bash
# Installs what the build needs, builds, and runs `unilips demo` on the built-in simulated world.
#   scripts/demo.sh [OUT]   (default OUT: out/demo)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
"${BUILD_DIR:-build}/apps/unilips/unilips" demo --out "${1:-out/demo}"
