# The friendly face over CMake. `make` builds every rung into build/bin/; see README.md for the rest.
BUILD      ?= build
JOBS       ?= $(shell nproc)
CMAKE_ARGS ?=
PYTHON     ?= /usr/bin/python3
VIEW_DIR   ?= $(BUILD)/view

.PHONY: all configure deps deps-plots test view bench format clean help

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

## make bench: Google Benchmark over every rung x size (BENCH_SIZES, h values) -> results/, README table, plots/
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
	$(PYTHON) bench/summarise.py $(BENCH_OUT).json --csv $(BENCH_OUT).csv --readme README.md --plots plots \
	  --registry $(BUILD)/registry.tsv

format:
	clang-format -i common/*.hpp common/*.cpp variants/*.cpp variants/*.hpp tests/*.cpp tests/*.hpp bench/*.cpp

clean:
	rm -rf $(BUILD)

help:
	@grep -E '^## ' Makefile | sed 's/^## /  /'
