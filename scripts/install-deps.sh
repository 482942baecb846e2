#!/usr/bin/env bash
# Installs the Debian 12 packages relmc needs, only those missing. Run as root (make run / make test do).
set -euo pipefail
packages=(
  build-essential cmake git pkg-config clang libclang-rt-14-dev
  libeigen3-dev libsundials-dev libhdf5-dev hdf5-tools
  libgtest-dev libgmock-dev libbenchmark-dev
  libtomlplusplus-dev libcli11-dev librandom123-dev libfmt-dev
  python3 python3-h5py python3-numpy python3-matplotlib python3-pandas python3-scipy
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "relmc: installing missing Debian packages: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "relmc: not root; run as root or install these packages yourself: ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
