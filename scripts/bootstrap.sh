#!/bin/sh
# relmc's entry point on a bare Debian 12, as root: installs what is missing (scripts/install-deps.sh: make, the
# compiler, CMake, the libraries, python3 and the test tools), then runs `make TARGET...` in the source tree.
#   sh scripts/bootstrap.sh run     build relmc (Release, -O3) and run studies/default.toml
#   sh scripts/bootstrap.sh test    build everything and run the whole test suite (ctest)
# Any other Makefile target or variable works too (sh scripts/bootstrap.sh bench RELMC_ARCH=x86-64-v3).
# POSIX sh on purpose: a minimal Debian has sh and bash but no make.
set -eu
cd "$(dirname "$0")/.."
[ $# -gt 0 ] || set -- run
bash scripts/install-deps.sh
exec make "$@"
