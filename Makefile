# The friendly face over CMake. `make` builds every rung into build/bin/; see README.md for the rest.
BUILD      ?= build
JOBS       ?= $(shell nproc)
CMAKE_ARGS ?=
PYTHON     ?= /usr/bin/python3
VIEW_DIR   ?= $(BUILD)/view

.PHONY: all configure deps deps-plots test view sweep bench cachegrind cachegrind-all format clean help

all: configure
	cmake --build $(BUILD) -j $(JOBS)

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS) >/dev/null

deps:
	@bash scripts/deps.sh

deps-plots:
	@bash scripts/deps.sh --plots

## make test: build everything and run the GoogleTest suite (and the benchmark pipeline test) under ctest
test: all deps-plots
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

## make view: run the default dam break with Naive and draw it as plots/dam_break.png
view: all deps-plots
	@mkdir -p $(VIEW_DIR)
	$(BUILD)/bin/sph-naive -o $(VIEW_DIR)/run.out
	$(PYTHON) plots/view.py $(VIEW_DIR)/run.out -o plots/dam_break.png --dt 1e-4 --steps-per-frame 100 \
	  --title "Naive, default dam break (169 particles, 400 frames)"

## make sweep: validate then time every rung x size x threads; results/sweep.{json,csv}, README tables, plots/
##             SWEEP=full adds sizes down to h = 6.5e-4 (about 1e6 particles; an hour or more)
SWEEP             ?= default
SWEEP_SIZES_default = 0.05,0.03,0.02,0.01,0.0075,0.005
SWEEP_SIZES_full    = $(SWEEP_SIZES_default),0.0035,0.0025,0.0015,0.001,0.00065
SWEEP_SIZES       ?= $(SWEEP_SIZES_$(SWEEP))
SWEEP_REPS        ?= 5
SWEEP_OUT         ?= results/sweep
SWEEP_MAX_STEP_S  ?= 0.5
sweep: all deps-plots view
	@[ -n "$(SWEEP_SIZES)" ] || { echo "SWEEP must be default or full (got '$(SWEEP)')"; exit 2; }
	@mkdir -p results
	$(BUILD)/bin/sph-naive --list > $(BUILD)/registry.tsv
	$(BUILD)/bin/sph_bench --sizes=$(SWEEP_SIZES) --progress --max-step-seconds=$(SWEEP_MAX_STEP_S) \
	  --benchmark_repetitions=$(SWEEP_REPS) --benchmark_report_aggregates_only=true --benchmark_min_time=0.2 \
	  --benchmark_enable_random_interleaving=true --benchmark_context=repetitions=$(SWEEP_REPS) \
	  --benchmark_out=$(SWEEP_OUT).json --benchmark_out_format=json
	$(PYTHON) bench/summarise.py $(SWEEP_OUT).json --csv $(SWEEP_OUT).csv --readme README.md --plots plots \
	  --registry $(BUILD)/registry.tsv

## make bench: the same Google Benchmark harness at BENCH_SIZES, JSON and CSV only (results/bench_ladder.*)
BENCH_SIZES ?= 0.05,0.02,0.01,0.005
BENCH_REPS  ?= 5
BENCH_OUT   ?= results/bench_ladder
bench: all deps-plots
	@mkdir -p results
	$(BUILD)/bin/sph-naive --list > $(BUILD)/registry.tsv
	$(BUILD)/bin/sph_bench --sizes=$(BENCH_SIZES) --benchmark_repetitions=$(BENCH_REPS) \
	  --benchmark_report_aggregates_only=true --benchmark_min_time=0.2 --benchmark_enable_random_interleaving=true \
	  --benchmark_context=repetitions=$(BENCH_REPS) \
	  --benchmark_out=$(BENCH_OUT).json --benchmark_out_format=json
	$(PYTHON) bench/summarise.py $(BENCH_OUT).json --csv $(BENCH_OUT).csv --registry $(BUILD)/registry.tsv

## make cachegrind VARIANT=<rung> [H=0.01] [STEPS=10]: one rung under Cachegrind (report's Table I caches)
## make cachegrind-all: every rung, then plots/cachegrind.png
VARIANT ?= nostate
H       ?= 0.01
STEPS   ?= 10
cachegrind: all
	$(PYTHON) bench/cachegrind.py $(BUILD) $(VARIANT) $(H) $(STEPS)

cachegrind-all: all deps-plots
	rm -f results/cachegrind/summary.csv
	for r in $$($(BUILD)/bin/sph-naive --list | grep -v '^#' | cut -f1); do \
	  $(PYTHON) bench/cachegrind.py $(BUILD) $$r $(H) $(STEPS) || exit 1; done
	$(PYTHON) bench/cachegrind_plot.py results/cachegrind/summary.csv -o plots/cachegrind.png --readme README.md

format:
	clang-format -i common/*.hpp common/*.cpp variants/*.cpp variants/*.hpp tests/*.cpp tests/*.hpp bench/*.cpp

clean:
	rm -rf $(BUILD)

help:
	@grep -E '^## ' Makefile | sed 's/^## /  /'
