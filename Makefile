# The friendly face over CMake. `make` builds every rung into build/bin/; see README.md for the rest.
BUILD      ?= build
JOBS       ?= $(shell nproc)
CMAKE_ARGS ?=
PYTHON     ?= /usr/bin/python3
VIEW_DIR   ?= $(BUILD)/view

.PHONY: all configure deps deps-plots test view sweep bench accuracy validation stability bench-physics bench-bbox bench-skin \
        cachegrind cachegrind-all format clean help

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
##             SWEEP=large: the O(n) rungs that matter at scale (NoState, ParBin and the neighbour-list family) from
##             16,900 to 1.08e6 particles (warmed 0.1 s by SimdPar), cores calibrated next to every point, one-thread
##             points on the core that is faster just then; results/limit.*,
##             plots/limit.png, the README's limit table (about 15 minutes on 2 cores)
SWEEP             ?= default
SWEEP_SIZES_default = 0.05,0.03,0.02,0.01,0.0075,0.005
SWEEP_SIZES_full    = $(SWEEP_SIZES_default),0.0035,0.0025,0.0015,0.001,0.00065
SWEEP_SIZES       ?= $(SWEEP_SIZES_$(SWEEP))
SWEEP_REPS        ?= 5
SWEEP_OUT         ?= results/sweep
SWEEP_MAX_STEP_S  ?= 0.5
LIMIT_SIZES  ?= 0.005,0.0025,0.00125,0.000625
LIMIT_RUNGS  ?= nostate,parbin,verlet,soa,gather,simd,simdpar
LIMIT_REPS   ?= 3
LIMIT_OUT    ?= results/limit
ifeq ($(SWEEP),large)
sweep: all deps-plots
	@mkdir -p results
	$(BUILD)/bin/sph-naive --list > $(BUILD)/registry.tsv
	$(BUILD)/bin/sph_probe --core=0 > $(LIMIT_OUT)_probe.json
	$(BUILD)/bin/sph_probe --core=1 >> $(LIMIT_OUT)_probe.json || true
	SPH_CALIBRATION_OUT=$(LIMIT_OUT)_cores.json $(BUILD)/bin/sph_bench --sizes=$(LIMIT_SIZES) --rungs=$(LIMIT_RUNGS) \
	  --progress --calibrate --pin-core=fastest --warm-rung=simdpar --window=40 \
	  --benchmark_repetitions=$(LIMIT_REPS) --benchmark_report_aggregates_only=true --benchmark_min_time=0.1 \
	  --benchmark_enable_random_interleaving=true --benchmark_context=repetitions=$(LIMIT_REPS) \
	  --benchmark_out=$(LIMIT_OUT).json --benchmark_out_format=json
	$(PYTHON) bench/limit.py $(LIMIT_OUT).json --probe $(LIMIT_OUT)_probe.json --cores $(LIMIT_OUT)_cores.json \
	  --csv $(LIMIT_OUT).csv --plot plots/limit.png --readme README.md
else
sweep: all deps-plots view
	@[ -n "$(SWEEP_SIZES)" ] || { echo "SWEEP must be default, full or large (got '$(SWEEP)')"; exit 2; }
	@mkdir -p results
	$(BUILD)/bin/sph-naive --list > $(BUILD)/registry.tsv
	$(BUILD)/bin/sph_bench --sizes=$(SWEEP_SIZES) --progress --max-step-seconds=$(SWEEP_MAX_STEP_S) \
	  --calibrate --pin-core=fastest \
	  --benchmark_repetitions=$(SWEEP_REPS) --benchmark_report_aggregates_only=true --benchmark_min_time=0.2 \
	  --benchmark_enable_random_interleaving=true --benchmark_context=repetitions=$(SWEEP_REPS) \
	  --benchmark_out=$(SWEEP_OUT).json --benchmark_out_format=json
	$(PYTHON) bench/summarise.py $(SWEEP_OUT).json --csv $(SWEEP_OUT).csv --readme README.md --plots plots \
	  --registry $(BUILD)/registry.tsv
endif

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

## make accuracy: speed against error (work-precision diagram) for every rung, float and double, three time
##                steps, errors at t = 0.1 s and at 0.03 s; results/accuracy*.csv, plots/work_precision*.png,
##                the README accuracy table (about 25 minutes on 2 cores)
ACC_SIZES ?= 0.05,0.02,0.01
ACC_RUNGS ?= all
ACC_MAX_RUN_S ?= 20
accuracy: all deps-plots
	@mkdir -p results
	$(BUILD)/bin/sph-naive --list > $(BUILD)/registry.tsv
	$(PYTHON) bench/accuracy.py $(BUILD) --sizes $(ACC_SIZES) --rungs $(ACC_RUNGS) --max-run-seconds $(ACC_MAX_RUN_S) \
	  --csv results/accuracy.csv --plot plots/work_precision.png --readme README.md
	$(PYTHON) bench/accuracy.py $(BUILD) --sizes $(ACC_SIZES) --rungs $(ACC_RUNGS) --max-run-seconds $(ACC_MAX_RUN_S) \
	  --t-eval 0.03 --csv results/accuracy_t0.03.csv --plot plots/work_precision_t0.03.png

## make validation: dam-mm against Martin & Moyce and Koshizuka & Oka, still against hydrostatics;
##                  results/validation_*.csv, plots/validation_*.png, README validation table
validation: all deps-plots
	@mkdir -p results
	$(PYTHON) bench/validation.py $(BUILD) --readme README.md

## make stability: the largest stable c0*dt/h per scene and rung; results/stability.csv, README table
stability: all deps-plots
	@mkdir -p results
	$(BUILD)/bin/sph-naive --list > $(BUILD)/registry.tsv
	$(PYTHON) bench/stability.py $(BUILD) --csv results/stability.csv --readme README.md

## make bench-skin: the neighbour-list skin against time per step (Verlet and SIMD at 67,600 particles);
##                  results/skin.csv, the README skin table
SKINS ?= 0.1 0.2 0.3 0.5 0.8
bench-skin: all
	@mkdir -p results
	for s in $(SKINS); do $(BUILD)/bin/sph_bench --rungs=verlet,simd --sizes=0.0025 --skin=$$s --window=40 \
	  --pin-core=fastest --benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_min_time=0.2 \
	  --benchmark_enable_random_interleaving=true --benchmark_out=results/skin_$$s.json \
	  --benchmark_out_format=json || exit 1; done
	$(PYTHON) bench/skin.py $(foreach s,$(SKINS),results/skin_$(s).json) --csv results/skin.csv --readme README.md

## make bench-physics: what viscosity and walls cost when compiled in (results/physics_cost.json)
bench-physics: all
	@mkdir -p results
	$(BUILD)/bin/sph_bench_physics --benchmark_repetitions=9 --benchmark_report_aggregates_only=true \
	  --benchmark_enable_random_interleaving=true --benchmark_min_time=0.2 \
	  --benchmark_context=repetitions=9 --benchmark_out=results/physics_cost.json --benchmark_out_format=json
	$(PYTHON) bench/ab_tables.py physics results/physics_cost.json --csv results/physics_cost.csv --readme README.md

## make bench-bbox: BBox against NoState on a small fluid body (dam-mm) and on the dam (results/bbox_*.json)
bench-bbox: all
	@mkdir -p results
	for s in dam-mm dam; do $(BUILD)/bin/sph_bench --scene=$$s --rungs=nostate,bbox --sizes=0.01,0.005,0.0025 \
	  --benchmark_repetitions=7 --benchmark_report_aggregates_only=true --benchmark_min_time=0.2 \
	  --benchmark_enable_random_interleaving=true --benchmark_context=repetitions=7 --benchmark_context=scene=$$s \
	  --benchmark_out=results/bbox_$$s.json --benchmark_out_format=json || exit 1; done
	$(PYTHON) bench/ab_tables.py bbox results/bbox_dam-mm.json results/bbox_dam.json --csv results/bbox.csv \
	  --readme README.md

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
	clang-format -i common/*.hpp common/*.cpp variants/*.cpp variants/*.hpp tests/*.cpp tests/*.hpp bench/*.cpp tools/*.cpp

clean:
	rm -rf $(BUILD)

help:
	@grep -E '^## ' Makefile | sed 's/^## /  /'
