#!/usr/bin/env bash
# The disk fills while a run writes (issue 15, finding 2): part 2 of run_disk_full.sh. Known open defect: depending on
# where the ENOSPC hits, HDF5 1.10 can crash in H5Fclose / at library termination (exit 139), or leave the last
# chunk's metadata unreadable ("addr overflow"); measured 2-4 failures in 5-6 tries at load ~2. Disabled in ctest
# (tests/CMakeLists.txt) until the writer survives it; run it by hand with: bash THIS_FILE build/relmc .
RELMC_DISK_FULL_DURING_RUN=1 exec bash "$(dirname "${BASH_SOURCE[0]}")/run_disk_full.sh" "$@"
