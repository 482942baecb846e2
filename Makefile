# relmc: two commands on a fresh Debian 12 machine, as root (README "Two commands"): scripts/bootstrap.sh installs
# make and the rest, then runs these targets.
#   make run   installs what is missing, builds relmc (Release, -O3) and its Python module, installs the module
#              (as root) and runs the default study
#   make test  the same, then builds and runs the whole test suite
# Variables: BUILD (build directory), JOBS, STUDY, RELMC_ARCH (-march value: native, x86-64-v3, ...),
# RELMC_WERROR (ON: warnings are errors, as in CI), UPDATE_DOCS (1: make bench rewrites docs/benchmarks.md).
SHELL := /bin/bash
.SHELLFLAGS := -o pipefail -c
# No "Entering directory" lines from the make that cmake --build runs.
MAKEFLAGS += --no-print-directory
BUILD ?= build
JOBS ?= 2
STUDY ?= studies/default.toml
RELMC_ARCH ?= native
RELMC_WERROR ?= OFF
UPDATE_DOCS ?= 0
CMAKE_ARGS ?=

.PHONY: all deps configure build relmc python run test bench figures clean asan format format-check

all: build

deps:
	@bash scripts/install-deps.sh

# CMake's full output goes to $(BUILD).configure.log; its "relmc:" progress lines are shown (all of it on failure).
configure: deps
	@echo "relmc: configuring $(BUILD)/ (RELMC_ARCH=$(RELMC_ARCH), log in $(BUILD).configure.log)"
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DRELMC_ARCH=$(RELMC_ARCH) -DRELMC_WERROR=$(RELMC_WERROR) \
	  $(CMAKE_ARGS) 2>&1 | tee $(BUILD).configure.log | sed -n 's/^-- relmc: /relmc: /p' \
	  || { echo "relmc: configure failed; CMake's output:"; cat $(BUILD).configure.log; exit 1; }

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

# Only the relmc command (what `make run` needs; tests and benchmarks are built by `make build` / `make test`).
relmc: configure
	@cmake --build $(BUILD) -j$(JOBS) --target relmc

# The Python module (docs/python.md), built and, as root (scripts/bootstrap.sh is), installed for the system python3
# (cmake --install, component python: /usr/local/lib/python3.11/dist-packages); otherwise used from $(BUILD)/python.
python: configure
	@cmake --build $(BUILD) -j$(JOBS) --target relmc_python
	@if [ "$$(id -u)" -eq 0 ]; then cmake --install $(BUILD) --component python | sed -n 's/^-- Installing: /relmc: installed /p'; \
	  else echo "relmc: not root, the module is not installed: PYTHONPATH=$(BUILD)/python python3 -c 'import relmc'"; fi

# The default study; the result file is rewritten on every `make run` (hence --force).
run: relmc python
	@mkdir -p results
	./$(BUILD)/relmc run $(STUDY) --output results/$(notdir $(STUDY:.toml=.h5)) --force

# Benchmarks (docs/targets.md section 3): every Google Benchmark program (bench/) with its JSON in results/bench/, the SciPy
# truth baseline, the peak RSS of a 1e6-sample study, then the report results/bench/benchmarks.md from all of them
# (docs/benchmarks.md, the tracked copy, only with UPDATE_DOCS=1). Builds only relmc and the benchmark programs.
BENCH_PROGRAMS = $(basename $(notdir $(wildcard bench/bench_*.cpp)))
BENCH_REPORT = $(if $(filter 1,$(UPDATE_DOCS)),docs/benchmarks.md,results/bench/benchmarks.md)
bench: configure
	@cmake --build $(BUILD) -j$(JOBS) --target relmc $(BENCH_PROGRAMS)
	@mkdir -p results/bench
	@for b in $(BENCH_PROGRAMS); do echo "== $$b"; \
	  ./$(BUILD)/bench/$$b --benchmark_out=results/bench/$$b.json --benchmark_out_format=json || exit 1; done
	/usr/bin/python3 bench/baselines/truth_scipy.py results/bench/truth_scipy.json --relmc $(BUILD)/relmc
	bash scripts/bench_memory.sh $(BUILD)/relmc
	/usr/bin/python3 scripts/bench_report.py --results results/bench --output $(BENCH_REPORT)
	@echo "relmc: benchmark report in $(BENCH_REPORT)"

# Paper studies and the figures of docs/figures/.
figures: relmc
	bash scripts/make_figures.sh $(BUILD)/relmc

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

# AddressSanitizer + UndefinedBehaviorSanitizer build of the same suite (the MPI tests run with LeakSanitizer
# suppressions for Open MPI's own allocations, tests/lsan_openmpi.supp, set by tests/CMakeLists.txt).
asan: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRELMC_SANITIZE=ON -DRELMC_BUILD_BENCH=OFF \
	  -DRELMC_ARCH=$(RELMC_ARCH) $(CMAKE_ARGS)
	cmake --build build-asan -j$(JOBS)
	ctest --test-dir build-asan --output-on-failure -j$(JOBS)

# clang-format with .clang-format over every tracked C++ file (scripts/format.sh): format rewrites, format-check
# lists what differs and fails (ctest format_check runs the same check in `make test`).
format:
	@bash scripts/format.sh
format-check:
	@bash scripts/format.sh --check

# Build outputs only: results/ (study files, benchmark JSON) is the user's and stays.
clean:
	rm -rf $(BUILD) build-asan $(BUILD).configure.log
