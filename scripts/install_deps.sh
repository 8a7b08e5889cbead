#!/usr/bin/env bash
# Installs every Debian package Tandem needs to build, test and run.
# Idempotent: when everything is present it installs nothing and touches no
# package list. Run as root (no sudo needed) on Debian 12.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake pkg-config git
  # middleware: Fast DDS 2.9 with its code generator (pulls in Java)
  libfastrtps-dev libfastcdr-dev fastddsgen
  # a second DDS vendor: the interoperability test's client (tests/interop)
  # and the IDL check with Cyclone DDS's idlc
  cyclonedds-dev cyclonedds-tools
  # numerics, vision, planning, optimisation
  libeigen3-dev libopencv-dev libompl-dev libnlopt-dev libnlopt-cxx-dev
  # geodesy: latitude/longitude <-> the local plane (shared/core/geodesy.cpp)
  libgeographiclib-dev
  # OMPL's CMake config links these Boost libraries by file name, but its
  # package does not depend on their -dev packages
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  # configuration, command line, logging, json
  libyaml-cpp-dev libcli11-dev libspdlog-dev nlohmann-json3-dev
  # tests and benchmarks; clang for the libFuzzer targets; clang-format for
  # the layout check (.clang-format)
  libgtest-dev libgmock-dev libbenchmark-dev clang clang-format
  # tools the tests use: ss (socket check), unshare and ip (network
  # namespaces), openssl (the DDS Security test PKI)
  iproute2 util-linux procps openssl
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install_deps: missing packages (${missing[*]}); run this script as root" >&2
  exit 1
fi

echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends "${missing[@]}"
