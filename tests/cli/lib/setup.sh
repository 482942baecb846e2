# Set-up shared by the tests/cli/run_*.sh scripts, sourced with their arguments (relmc executable, source dir):
# $relmc, $src, $py (Debian's python3, which has h5py), a temporary directory $tmp removed on exit, and fail().
relmc="$1"; src="$2"
py=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
