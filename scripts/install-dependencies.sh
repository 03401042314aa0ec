#!/usr/bin/env bash
# Installs bsnormal's build and test dependencies from Debian 12's archive (skips what is there).
set -euo pipefail
# libembree-dev (with libtbb-dev for its CMake config) and libstb-dev: the example ray tracer;
# python3-matplotlib: the report's plot and the paper-table script; clang and libclang-rt-14-dev:
# the sanitizer and libFuzzer builds of scripts/check-robustness.sh.
packages=(cmake g++ make libglm-dev libopenmesh-dev catch2 libbenchmark-dev libembree-dev libtbb-dev libstb-dev
          python3 python3-matplotlib clang libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
