#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs the Debian packages tomp needs to build, test and benchmark.
# As root, missing packages are installed with apt-get; otherwise the missing
# ones are listed with the command that would install them.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libeigen3-dev          # linear algebra
  libgtest-dev libgmock-dev
  libbenchmark-dev
  libfmt-dev             # text formatting
  libtomlplusplus-dev    # problem files
  nlohmann-json3-dev     # JSON results
  libcli11-dev           # command line
  gnuplot-nox            # tomp solve --plot
  libnlopt-dev           # bench/ only: peer SLSQP
  libboost-dev           # bench/ only: peer integrators (Boost.Odeint)
  coinor-libipopt-dev    # the IPOPT NLP backend (cmake -DTOMP_WITH_IPOPT=OFF builds without)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: run as root, or: sudo apt-get install -y ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
