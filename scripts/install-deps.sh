#!/usr/bin/env bash
# Installs, from Debian's packages, whatever pgolog needs that is missing.
# Idempotent: installs nothing when everything is there.
set -euo pipefail
pkgs=(g++ cmake ninja-build ccache python3 libboost-dev libboost-program-options-dev
      catch2 nlohmann-json3-dev libfmt-dev libedit-dev tmux python3-matplotlib)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
