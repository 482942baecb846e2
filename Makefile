# relmc: two commands on a fresh Debian 12 machine, as root.
#   make run   installs what is missing, builds (Release, -O3) and runs the default study
#   make test  the same, then runs the whole test suite
BUILD ?= build
JOBS ?= 2
STUDY ?= studies/default.toml

.PHONY: all deps configure build relmc run test bench figures clean asan

all: build

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > $(BUILD).configure.log 2>&1 || (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

# Only the relmc command (what `make run` needs; tests and benchmarks are built by `make build` / `make test`).
relmc: configure
	@cmake --build $(BUILD) -j$(JOBS) --target relmc

# The default study; the result file is rewritten on every `make run` (hence --force).
run: relmc
	@mkdir -p results
	./$(BUILD)/relmc run $(STUDY) --output results/$(notdir $(STUDY:.toml=.h5)) --force

# Benchmarks (SPEC section 7): every Google Benchmark program (bench/) with its JSON in results/bench/, the SciPy
# truth baseline, the peak RSS of a 1e6-sample study, then docs/benchmarks.md from all of them. Builds only relmc and
# the benchmark programs.
BENCH_PROGRAMS = $(basename $(notdir $(wildcard bench/bench_*.cpp)))
bench: configure
	@cmake --build $(BUILD) -j$(JOBS) --target relmc $(BENCH_PROGRAMS)
	@mkdir -p results/bench
	@for b in $(BENCH_PROGRAMS); do echo "== $$b"; \
	  ./$(BUILD)/bench/$$b --benchmark_out=results/bench/$$b.json --benchmark_out_format=json || exit 1; done
	/usr/bin/python3 bench/baselines/truth_scipy.py results/bench/truth_scipy.json --relmc $(BUILD)/relmc
	bash scripts/bench_memory.sh $(BUILD)/relmc
	/usr/bin/python3 scripts/bench_report.py --results results/bench --output docs/benchmarks.md

# Paper studies and the figures of docs/figures/.
figures: relmc
	bash scripts/make_figures.sh $(BUILD)/relmc

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

# AddressSanitizer + UndefinedBehaviorSanitizer build of the same suite.
asan: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRELMC_SANITIZE=ON -DRELMC_BUILD_BENCH=OFF
	cmake --build build-asan -j$(JOBS)
	ctest --test-dir build-asan --output-on-failure -j$(JOBS)

clean:
	rm -rf $(BUILD) build-asan $(BUILD).configure.log results
