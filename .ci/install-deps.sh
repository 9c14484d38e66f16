#!/usr/bin/env bash
# install-deps.sh - installs, with apt-get, whatever vibroforce needs that
# is missing (Debian 12 package names; see docs/build.md), the Python
# package's build, tests and notebook included. Quiet if nothing is.
set -euo pipefail
pkgs=(meson ninja-build pkg-config gcc g++ libceres-dev libeigen3-dev libnlopt-dev
      libsuitesparse-dev libboost-dev libinih-dev libcmocka-dev libsundials-dev gnuplot-nox parallel
      clang libclang-rt-14-dev
      python3-dev python3-numpy python3-pytest python3-pandas python3-matplotlib
      python3-mesonpy python3-venv python3-pip jupyter-nbconvert python3-ipykernel)
missing=()
for p in "${pkgs[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
SUDO=""
[ "$(id -u)" = 0 ] || SUDO=sudo
echo "installing: ${missing[*]}" >&2
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
