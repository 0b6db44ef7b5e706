#!/usr/bin/env bash
# Install what wmr-asmc needs on a fresh Debian machine, only what is missing:
# the ARM toolchain, QEMU, clang with its sanitizer and libFuzzer runtimes, and
# valgrind from Debian, then a Python venv
# with the project and its test/plot/cluster extras.  Safe to run repeatedly.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=()
for package in gcc make gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm clang libclang-rt-14-dev valgrind; do
  dpkg -s "$package" >/dev/null 2>&1 || packages+=("$package")
done
if [ ${#packages[@]} -gt 0 ]; then
  echo "setup: installing ${packages[*]} from Debian" >&2
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${packages[@]}"
fi

python=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$python" -m venv .venv
fi
stamp=.venv/.installed
if [ ! -f "$stamp" ] || [ pyproject.toml -nt "$stamp" ]; then
  .venv/bin/python -m pip install -q --upgrade pip
  .venv/bin/python -m pip install -q -e ".[test,plot,cluster]"
  touch "$stamp"
fi
