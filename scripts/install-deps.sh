#!/usr/bin/env bash
# Installs the Debian 12 packages relmc needs, only those missing; a no-op when everything is there. Run as root
# (scripts/bootstrap.sh and every make target that builds call it). One group a line: add packages to the group they
# serve, or add a group. Every tool a build, test, benchmark or script runs must come from this list: a minimal Debian
# 12 (debootstrap --variant=minbase, the debian:12 image) has bash and coreutils but no make, compiler or python3.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git                        # toolchain (make, g++); git stamps the commit
  libeigen3-dev libsundials-dev libhdf5-dev libfmt-dev        # engine and kernel libraries
  libtomlplusplus-dev libcli11-dev librandom123-dev           # study files, command line, random numbers
  liberfa-dev                                                 # Earth rotation, time scales, Sun and Moon (truth forces)
  python3-mpmath                                              # independent references of the force tests (tests/py)
  libgtest-dev libgmock-dev libbenchmark-dev                  # tests and benchmarks
  hdf5-tools bc time                                          # tools the tests and make bench run
  openmpi-bin libopenmpi-dev                                  # mpirun -np N relmc run (docs/cluster.md)
  python3 python3-h5py python3-numpy python3-scipy            # /usr/bin/python3 for scripts, tests, baselines
  python3-matplotlib python3-pandas
  clang libclang-rt-14-dev                                    # libFuzzer harnesses (fuzz/, ctest label fuzz)
  clang-format                                                # make format, ctest format_check (scripts/format.sh)
  octave python3-tables                                       # the other readers the result-file tests open files with
  gnuplot-nox fonts-freefont-otf                              # Octave's headless plots (tests/octave: -dpngcairo)
  pybind11-dev python3-pybind11 python3-dev                   # the relmc Python module (python/, docs/python.md)
  python3-pytest python3-xarray                               # its tests (pytest) and relmc.open's xarray Dataset
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "relmc: installing ${#missing[@]} missing Debian packages (and their dependencies): ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "relmc: not root; run as root or install these packages yourself: ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
