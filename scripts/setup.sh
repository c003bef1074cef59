#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the Debian packages tessera needs, only those that are missing. Safe to run twice.
#   GMP, MPFR (exact predicates, constructions), Eigen (small linear algebra), doctest (tests),
#   CMake + Ninja + g++ (build), CGAL (reference tests and tessera-bench only, never linked into
#   the library), CLI11 + nlohmann-json (tool flags and JSON), muParser (implicit expressions),
#   zlib (gzip NRRD/INR), python3-meshio (independent reader in the io tests).
set -euo pipefail

packages=(
  g++ cmake ninja-build make pkg-config
  libgmp-dev libmpfr-dev libeigen3-dev doctest-dev
  libcgal-dev libboost-dev
  libcli11-dev nlohmann-json3-dev libmuparser-dev zlib1g-dev
  python3 python3-meshio
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO=sudo; else
    echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1
  fi
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
