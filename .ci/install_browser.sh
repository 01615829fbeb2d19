#!/usr/bin/env bash
# Install Debian's chromium (used by the browser tests of acausal.viz) when missing.
set -euo pipefail
if [ -x /usr/bin/chromium ]; then
  echo "chromium already present: $(/usr/bin/chromium --version 2>/dev/null || true)"
  exit 0
fi
SUDO=""
if [ "$(id -u)" != "0" ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends chromium fonts-dejavu-core
/usr/bin/chromium --version || true
