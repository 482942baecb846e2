#!/usr/bin/env bash
# The disk fills while a run writes (docs/targets.md section 4): part 2 of run_disk_full.sh. Another process takes all
# the free space as soon as the file exists; the writer's blocks reserved ahead (output_file.hpp, reserve_blocks)
# let it stop cleanly with one line, leave a verifiable file, and --resume finish it to the uninterrupted bytes.
RELMC_DISK_FULL_DURING_RUN=1 exec bash "$(dirname "${BASH_SOURCE[0]}")/run_disk_full.sh" "$@"
