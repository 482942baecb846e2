#!/usr/bin/env bash
# scripts/move_tree.sh: turn relmc's flat kernels/ and engine/ folders into the folders of docs/architecture.md, in one step.
#
# Usage (from anywhere; the working tree must be clean):
#   bash move_tree.sh [REPO]           REPO defaults to the current directory's git work tree
#   bash move_tree.sh --check [REPO]   only report what would move and which files no line below places (exit 1
#                                      if any): run this first on main after the other branches have landed
# On main, once the other branches have landed (and the tree is clang-formatted: make format, committed):
#   git -C /work/main status --short                      # clean
#   (cd /work/main && make relmc BUILD=build-before)       # the flat tree's relmc, for the bit-identity check
#   bash move_tree.sh --check /work/main                   # every file placed? (else add its stem to the table)
#   bash move_tree.sh /work/main
#   (cd /work/main && make test BUILD=build-after RELMC_WERROR=ON)   # no warnings; include_direction,
#                                                          # format_check and the rest pass
#   (cd /work/main && scripts/compare_builds.sh build-before/relmc build-after/relmc)   # every study identical
#   git -C /work/main commit -a -m "kernels/, engine/, tests/: the folders of docs/architecture.md (move_tree.sh)"
#                                                          # git mv staged the moves, -a stages the rewrites
#
# What it does:
#  1. git mv each file of the table below:
#       kernels/include/relmc/kernels/STEM.hpp -> kernels/include/relmc/kernels/AREA/STEM.hpp
#       kernels/src/STEM.{cpp,hpp}             -> kernels/src/AREA/STEM.{cpp,hpp}
#       engine/include/relmc/engine/STEM.hpp   -> engine/include/relmc/engine/AREA/STEM.hpp
#       engine/src/STEM.{cpp,hpp}              -> engine/src/AREA/STEM.{cpp,hpp}
#       tests/test_STEM.cpp                    -> tests/LIB/AREA/test_STEM.cpp
#  2. rewrites, in every tracked text file, each moved file's path (repository form, e.g. engine/src/truth.cpp, and
#     include form, e.g. relmc/engine/truth.hpp; tests also without the .cpp, e.g. tests/test_j2_mean_rates), and, on
#     #include lines, the private headers' quoted names ("lane_ops.hpp" -> "core/lane_ops.hpp": kernels/src and
#     engine/src are private include directories of their libraries, CMakeLists.txt).
#  3. refuses (before moving anything) when a file is left directly in one of those folders, i.e. a file the table
#     does not place: add a line for it and run again.
# Idempotent: a file already in its folder is skipped and every rewrite leaves an already rewritten path alone, so
# a second run changes nothing (proven on a scratch worktree: git status is clean after the second run).
set -euo pipefail

check_only=0
if [[ "${1:-}" == "--check" ]]; then check_only=1; shift; fi
repo="$(git -C "${1:-.}" rev-parse --show-toplevel)"
cd "$repo"

# LIB AREA STEM...: every stem's header, source, private header and test go to LIB's AREA folder.
table=$(cat <<'EOF'
kernels core       types constants elements elements_simd vector_math lane_ops force_terms models sha256
kernels forces     forces force_registry force_two_body force_j2 force_third_body force_drag force_srp
kernels forces     force_gravity_field gravity_field atmosphere atmosphere_lanes drag srp drag_srp ephemerides
kernels forces     ephemeris_lanes epoch
kernels elements   lvlh roe j2_mean_elements j2_mean_elements_simd j2_mean_rates j2_linear_map
kernels metrics    drift_metrics error_metrics metrics
kernels rules      j2_rules circle_designs energy_match hou_loose_control
kernels models     registry dispatch lane_model_driver cw yamanaka_ankersen schweighart_sedwick koenig_j2
kernels models     koenig_j2_lanes koenig_j2_drag koenig_j2_drag_common koenig_j2_drag_eccentric gim_alfriend
kernels models     zhang_exact zhang_first_order lawden_periodic
engine  study      study parameter domains input_file truth_forces truth_integrator
engine  sampling   sampling
engine  truth      truth truth_calibration truth_cvode truth_drift truth_nystrom truth_output truth_initial_states nystrom_method
engine  truth      nystrom_dop853 nystrom_rkn86 nystrom_methods shadow_events hou_control truth_accuracy
engine  truth      truth_default_study truth_vs_zhang koenig_j2_drag_truth
engine  evaluate   evaluate drag_derivatives sample_status case_batch case_values trajectory_selection
engine  statistics statistics bucket_counts
engine  results    result_file result_file_format result_columns sample_columns result_statistics result_chunk
engine  results    result_checkpoint result_skeleton result_reader hdf5_file chunk_filter output_file
engine  results    shard version hdf5_journal
engine  run        runner run_callbacks result_sink result_merge study_run run_estimate progress_meter chunk_wire cpu_check
EOF
)

declare -A dest=() # old path -> new path
declare -A private=() # "name.hpp" -> "area/name.hpp" (quoted private includes)
while read -r lib area stems; do
    [[ -z "$lib" ]] && continue
    for s in $stems; do
        for from in "$lib/include/relmc/$lib/$s.hpp" "$lib/src/$s.cpp" "$lib/src/$s.hpp" "tests/test_$s.cpp"; do
            case "$from" in
                "$lib/include/relmc/$lib/"*) to="$lib/include/relmc/$lib/$area/$s.hpp" ;;
                "$lib/src/"*) to="$lib/src/$area/${from##*/}" ;;
                tests/*) to="tests/$lib/$area/test_$s.cpp" ;;
            esac
            [[ -e "$from" || -e "$to" ]] || continue
            dest["$from"]="$to"
            [[ "$from" == "$lib/src/$s.hpp" ]] && private["\"$s.hpp\""]="\"$area/$s.hpp\""
        done
    done
done <<<"$table"

# Files left directly in a flat folder that no line places.
unplaced=()
while IFS= read -r f; do
    [[ -n "${dest[$f]:-}" ]] || unplaced+=("$f")
done < <(git ls-files -- 'kernels/include/relmc/kernels/*.hpp' 'kernels/src/*.?pp' 'engine/include/relmc/engine/*.hpp' \
             'engine/src/*.?pp' 'tests/test_*.cpp' | awk -F/ '
    ($1 == "tests" && NF == 2) || ($2 == "src" && NF == 3) || ($2 == "include" && NF == 5)')
if (( ${#unplaced[@]} )); then
    echo "move_tree.sh: no line of the table places these files (add each stem to its LIB AREA line):" >&2
    printf '  %s\n' "${unplaced[@]}" >&2
    exit 1
fi
if [[ -n "$(git status --porcelain --untracked-files=no)" ]]; then
    echo "move_tree.sh: $repo has uncommitted changes; commit or stash them first" >&2
    exit 1
fi

moves=0
for from in $(printf '%s\n' "${!dest[@]}" | sort); do
    to="${dest[$from]}"
    if [[ -e "$from" ]]; then
        (( check_only )) && { echo "would move $from -> $to"; moves=$((moves + 1)); continue; }
        mkdir -p "$(dirname "$to")"
        git mv "$from" "$to"
        moves=$((moves + 1))
    fi
done
(( check_only )) && { echo "move_tree.sh --check: $moves files would move, none unplaced"; exit 0; }

# One Perl pass over every tracked text file: the paths (longest first, so no key rewrites part of a longer one;
# the look-arounds keep e.g. engine/src/truth.cpp from matching inside another name), then the quoted private
# includes on #include lines.
map="$(mktemp)"
trap 'rm -f "$map"' EXIT
for from in "${!dest[@]}"; do
    to="${dest[$from]}"
    printf '%s\t%s\n' "$from" "$to"
    case "$from" in
        */include/relmc/*) printf '%s\t%s\n' "${from#*/include/}" "${to#*/include/}" ;;
        tests/*) printf '%s\t%s\n' "${from%.cpp}" "${to%.cpp}" ;;
    esac
done >"$map"
for q in "${!private[@]}"; do printf 'INCLUDE\t%s\t%s\n' "$q" "${private[$q]}"; done >>"$map"

mapfile -d '' texts < <(git ls-files -z | xargs -0 grep -lIZ -e . -- || true)
perl -i -e '
    BEGIN {
        open my $m, "<", shift @ARGV or die; my (%p, %q);
        while (<$m>) { chomp; my @f = split /\t/; if ($f[0] eq "INCLUDE") { $q{$f[1]} = $f[2] } else { $p{$f[0]} = $f[1] } }
        our %P = %p; our %Q = %q;
        my $alt = join "|", map { quotemeta } sort { length $b <=> length $a } keys %p;
        our $re = qr{(?<![\w.-])($alt)(?![\w])};
        my $qalt = join "|", map { quotemeta } keys %q;
        our $qre = qr{^(\s*#\s*include\s+)($qalt)};
    }
    our (%P, %Q, $re, $qre);
    while (<>) { s/$re/$P{$1}/g; s/$qre/$1$Q{$2}/; print; }' "$map" "${texts[@]}"

# Paths written with a placeholder (docs/adding-a-model.md's checklist: a new model's or force's files).
perl -pi -e 's{(?<![\w/-])kernels/include/relmc/kernels/<name>\.hpp}{kernels/include/relmc/kernels/models/<name>.hpp}g;
              s{(?<![\w/-])kernels/src/<name>\.cpp}{kernels/src/models/<name>.cpp}g;
              s{(?<![\w/-])tests/test_<name>\.cpp}{tests/kernels/models/test_<name>.cpp}g;
              s{(?<![\w/-])kernels/src/force_<name>\.hpp}{kernels/src/forces/force_<name>.hpp}g' docs/adding-a-model.md
[[ -f docs/performance-bounds.md ]] && perl -pi -e 's{kernels/src/\*\.cpp\.o}{kernels/src/*/*.cpp.o}g' docs/performance-bounds.md

# The rewritten include lines sort differently and some comment lines grew past 120 columns: clang-format (the
# repository's .clang-format, the tree's format-check test) the C++ files this run changed, and only those.
if command -v clang-format >/dev/null && [[ -f .clang-format ]]; then
    git diff --name-only -z HEAD -- '*.cpp' '*.hpp' | xargs -0 -r clang-format -i --style=file
fi

echo "move_tree.sh: moved $moves files; paths and includes rewritten. Next: configure, build (no warnings), ctest,"
echo "  scripts/compare_builds.sh BEFORE/relmc AFTER/relmc (a build of the commit before the move), git commit."
