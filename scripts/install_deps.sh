#!/usr/bin/env bash
# Installs acuav's Debian 12 build dependencies when they are missing (apt-get; as root, or
# with sudo otherwise). Sourced or run by scripts/run_tests.sh and scripts/run_main_job.sh.
set -euo pipefail
ACUAV_PACKAGES=(cmake g++ make libeigen3-dev libsundials-dev catch2 nlohmann-json3-dev
                libcli11-dev libbenchmark-dev python3-matplotlib python3-numpy
                python3-dev pybind11-dev python3-scipy python3-pytest ${ACUAV_EXTRA_PACKAGES:-})
missing=()
for p in "${ACUAV_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "acuav: installing missing Debian packages: ${missing[*]}" >&2
  if [ "$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
