# The friendly face over CMake. `make` builds every rung into build/bin/; see README.md for the rest.
BUILD      ?= build
JOBS       ?= $(shell nproc)
CMAKE_ARGS ?=
PYTHON     ?= /usr/bin/python3
# the studies are the modules of bench/study/: $(STUDY).limit ... runs `python3 -m study.limit ...`
STUDY       = PYTHONPATH=$(CURDIR)/bench $(PYTHON) -m study
VIEW_DIR   ?= $(BUILD)/view

## Where a measuring target writes (view, sweep, bench, accuracy, validation, stability*, soak, bench-*, cachegrind*, movie):
##   default      data (JSON, CSV, registry.tsv) in OUT=$(BUILD)/results, figures in OUT/plots/, tables in the
##                run page OUT/README.md; README.md, docs/, results/ and plots/ are left untouched
##   CURATE=1     the curated files instead: data in results/, figures in plots/, tables spliced into the page
##                of README.md and docs/*.md that holds their markers
OUT    ?= $(BUILD)/results
CURATE ?=
ifneq ($(strip $(CURATE)),)
override OUT := results
FIG   := plots
PAGES := README.md $(wildcard docs/*.md)
else
FIG   := $(OUT)/plots
PAGES := $(OUT)/README.md
endif
comma := ,
# every measuring target starts with this: the folders, and the rung registry the tables and figures read
prepare = @mkdir -p $(OUT) $(FIG) && $(BUILD)/bin/sph-naive --list > $(OUT)/registry.tsv
tables = tables in $(PAGES)

.PHONY: all configure deps deps-plots test view movie plots sweep sweep-mpi sweep-wcsph work-precision-models accuracy-wcsph headline spacing convergence bench accuracy validation validation-wcsph stability stability-seeds bench-physics \
        bench-bbox bench-kdtree bench-evict bench-skin bench-skin-wcsph bench-balance bench-curves cachegrind-curves bench-boxsize cachegrind cachegrind-all \
        soak format clean help

all: configure
	cmake --build $(BUILD) -j $(JOBS)

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS) >/dev/null

deps:
	@bash scripts/deps.sh

deps-plots:
	@bash scripts/deps.sh --plots

## make test: build everything and run the GoogleTest suite (and the pipeline tests) under ctest
test: all deps-plots
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

## make view: run the default dam break with Naive and draw it as FIG/dam_break.png (FIG: OUT/plots, or plots/)
view: all deps-plots
	@mkdir -p $(VIEW_DIR) $(FIG)
	$(BUILD)/bin/sph-naive -o $(VIEW_DIR)/run.out
	$(PYTHON) plots/view.py $(VIEW_DIR)/run.out -o $(FIG)/dam_break.png --dt 1e-4 --steps-per-frame 100 \
	  --title "Naive, default dam break (169 particles, 400 frames)"
	@echo "$@: figure $(FIG)/dam_break.png; the run in $(VIEW_DIR)/run.out"

## make movie: the same run as an animation, FIG/dam_break.gif (every MOVIE_EVERY-th frame at MOVIE_FPS)
MOVIE_EVERY ?= 5
MOVIE_FPS   ?= 16
MOVIE_DPI   ?= 64
movie: all deps-plots
	@mkdir -p $(VIEW_DIR) $(FIG)
	$(BUILD)/bin/sph-naive -o $(VIEW_DIR)/run.out
	$(PYTHON) plots/movie.py $(VIEW_DIR)/run.out -o $(FIG)/dam_break.gif --dt 1e-4 --steps-per-frame 100 \
	  --every $(MOVIE_EVERY) --fps $(MOVIE_FPS) --dpi $(MOVIE_DPI) --title "Naive, default dam break (169 particles)"
	@echo "$@: animation $(FIG)/dam_break.gif; the run in $(VIEW_DIR)/run.out"

## make plots [FROM=results TO=plots]: redraw every figure from a results folder (FROM) into TO, running nothing;
##             a figure whose input FROM lacks is skipped with a line saying so
FROM ?= results
TO   ?= plots
draw = @if [ -e $(1) ]; then echo "$(PYTHON) $(2)"; $(PYTHON) $(2) || exit 1; \
        else echo "plots: no $(1), so not drawn"; fi
plots: deps-plots
	$(call draw,$(FROM)/sweep.csv,plots/ladder.py $(FROM)/sweep.csv --to $(TO))
	$(call draw,$(FROM)/limit.csv,plots/limit.py $(FROM)/limit.csv \
	  $(if $(wildcard $(FROM)/wcsph_limit.csv),--wcsph $(FROM)/wcsph_limit.csv) -o $(TO)/limit.png)
	$(call draw,$(FROM)/accuracy.csv,plots/work_precision.py $(FROM)/accuracy.csv -o $(TO)/work_precision.png)
	$(call draw,$(FROM)/accuracy_t0.03.csv,plots/work_precision.py $(FROM)/accuracy_t0.03.csv \
	  -o $(TO)/work_precision_t0.03.png)
	$(call draw,$(FROM)/accuracy_limit_t0.03.csv,plots/work_precision.py $(FROM)/accuracy_limit_t0.03.csv \
	  -o $(TO)/work_precision_limit_t0.03.png)
	$(call draw,$(FROM)/accuracy_wcsph.csv,plots/work_precision.py $(FROM)/accuracy_wcsph.csv \
	  -o $(TO)/work_precision_wcsph.png)
	$(call draw,$(FROM)/validation_dam_mm.csv,plots/validation.py $(FROM) --to $(TO))
	$(call draw,$(FROM)/validation_simdpar/validation_dam_mm.csv,plots/validation.py $(FROM)/validation_simdpar \
	  --to $(TO)/validation_simdpar)
	$(call draw,$(FROM)/validation_rows/validation_dam_mm.csv,plots/validation.py $(FROM)/validation_rows \
	  --to $(TO)/validation_rows)
	$(call draw,$(FROM)/wcsph_still.csv,plots/wcsph.py $(FROM) --to $(TO))
	$(call draw,$(FROM)/work_precision_models.csv,plots/work_precision_models.py $(FROM)/work_precision_models.csv \
	  -o $(TO)/work_precision_models.png)
	$(call draw,$(FROM)/cachegrind/summary.csv,plots/cachegrind.py $(FROM)/cachegrind/summary.csv \
	  -o $(TO)/cachegrind.png)
	$(call draw,$(FROM)/convergence.csv,plots/convergence.py $(FROM)/convergence.csv -o $(TO)/convergence.png)
	$(call draw,$(FROM)/mpi.csv,plots/mpi.py $(FROM)/mpi.csv -o $(TO)/mpi.png)
	$(call draw,$(FROM)/boxsize.csv,plots/boxsize.py $(FROM)/boxsize.csv -o $(TO)/boxsize.png)
	$(call draw,$(FROM)/evict.csv,plots/evict.py $(FROM)/evict.csv -o $(TO)/evict.png)
	$(call draw,$(FROM)/stability_seeds.csv,plots/stability_seeds.py $(FROM)/stability_seeds.csv \
	  -o $(TO)/stability_seeds.png)
	@echo "$@: figures in $(TO)/ from $(FROM)/"

## make sweep: validate then time every rung x size x threads: OUT/sweep.{json,csv}, OUT/registry.tsv, the ladder
##             and parallel tables, FIG/fig2..fig7, scaling.png, phases.png (and make view's dam_break.png)
##             SWEEP_SIZES, SWEEP_REPS, SWEEP_RUNGS (empty: all rungs), SWEEP_MIN_TIME (s per point) narrow it
##             SWEEP=full adds sizes down to h = 6.5e-4 (about 1e6 particles; an hour or more)
##             SWEEP=large: the O(n) rungs that matter at scale (NoState, ParBin and the neighbour-list family) from
##             16,900 to 1.08e6 particles (warmed 0.1 s by SimdPar), cores calibrated next to every point, one-thread
##             points on the core that is faster just then: OUT/limit.{json,csv}, limit_probe.json, limit_cores.json,
##             the limit table, FIG/limit.png (about 15 minutes on 2 cores; LIMIT_SIZES, LIMIT_RUNGS, LIMIT_REPS)
SWEEP             ?= default
SWEEP_SIZES_default = 0.05,0.03,0.02,0.01,0.0075,0.005
SWEEP_SIZES_full    = $(SWEEP_SIZES_default),0.0035,0.0025,0.0015,0.001,0.00065
SWEEP_SIZES       ?= $(SWEEP_SIZES_$(SWEEP))
SWEEP_REPS        ?= 5
SWEEP_RUNGS       ?=
SWEEP_MIN_TIME    ?= 0.2
SWEEP_OUT         ?= $(OUT)/sweep
SWEEP_MAX_STEP_S  ?= 0.5
LIMIT_SIZES    ?= 0.005,0.0025,0.00125,0.000625
LIMIT_RUNGS    ?= nostate,parbin,verlet,soa,gather,simd,simdpar,rows
LIMIT_REPS     ?= 3
LIMIT_MIN_TIME ?= 0.1
LIMIT_OUT      ?= $(OUT)/limit
ifeq ($(SWEEP),large)
sweep: all deps-plots
	$(prepare)
	$(BUILD)/bin/sph_probe --core=0 > $(LIMIT_OUT)_probe.json
	$(BUILD)/bin/sph_probe --core=1 >> $(LIMIT_OUT)_probe.json || true
	SPH_CALIBRATION_OUT=$(LIMIT_OUT)_cores.json $(BUILD)/bin/sph_bench --sizes=$(LIMIT_SIZES) --rungs=$(LIMIT_RUNGS) \
	  --progress --calibrate --pin-core=fastest --warm-rung=simdpar --window=40 \
	  --benchmark_repetitions=$(LIMIT_REPS) --benchmark_report_aggregates_only=true \
	  --benchmark_min_time=$(LIMIT_MIN_TIME) \
	  --benchmark_enable_random_interleaving=true --benchmark_context=repetitions=$(LIMIT_REPS) \
	  --benchmark_out=$(LIMIT_OUT).json --benchmark_out_format=json
	$(STUDY).limit $(LIMIT_OUT).json --probe $(LIMIT_OUT)_probe.json --cores $(LIMIT_OUT)_cores.json \
	  --csv $(LIMIT_OUT).csv --readme $(PAGES)
	$(PYTHON) plots/limit.py $(LIMIT_OUT).csv --registry $(OUT)/registry.tsv -o $(FIG)/limit.png
	@echo "$@: the limit table in $(PAGES), figure $(FIG)/limit.png, data in $(LIMIT_OUT).* and $(LIMIT_OUT)_*.json"
else
sweep: all deps-plots view
	@[ -n "$(SWEEP_SIZES)" ] || { echo "SWEEP must be default, full or large (got '$(SWEEP)')"; exit 2; }
	$(prepare)
	$(BUILD)/bin/sph_bench --sizes=$(SWEEP_SIZES) $(if $(strip $(SWEEP_RUNGS)),--rungs=$(SWEEP_RUNGS)) --progress \
	  --max-step-seconds=$(SWEEP_MAX_STEP_S) --calibrate --pin-core=fastest \
	  --benchmark_repetitions=$(SWEEP_REPS) --benchmark_report_aggregates_only=true \
	  --benchmark_min_time=$(SWEEP_MIN_TIME) \
	  --benchmark_enable_random_interleaving=true --benchmark_context=repetitions=$(SWEEP_REPS) \
	  --benchmark_out=$(SWEEP_OUT).json --benchmark_out_format=json
	$(STUDY).summarise $(SWEEP_OUT).json --csv $(SWEEP_OUT).csv --readme $(PAGES) \
	  --registry $(OUT)/registry.tsv
	$(PYTHON) plots/ladder.py $(SWEEP_OUT).csv --registry $(OUT)/registry.tsv --to $(FIG)
	$(if $(strip $(CURATE)),$(MAKE) --no-print-directory headline)
	@echo "$@: $(tables), figures in $(FIG)/, data in $(SWEEP_OUT).{json,csv} and $(OUT)/registry.tsv"
endif

## make headline [CHECK=1]: the front page's ladder table and findings (README.md) from the one curated run,
##               results/sweep.csv (make sweep CURATE=1 runs it; CHECK=1 only checks that README.md's table agrees,
##               as the test suite does), and the models' accuracy from make validation-wcsph's CSVs
HEADLINE_RUN ?= results/sweep.csv
headline:
	$(STUDY).headline --registry results/registry.tsv --run $(HEADLINE_RUN) --readme README.md \
	  $(if $(strip $(CHECK)),--check)
	$(if $(strip $(CHECK)),,$(STUDY).findings --registry results/registry.tsv --run $(HEADLINE_RUN) --models results --readme README.md)

## make bench: the same Google Benchmark harness at BENCH_SIZES, JSON and CSV only (OUT/bench_ladder.*)
BENCH_SIZES ?= 0.05,0.02,0.01,0.005
BENCH_REPS  ?= 5
BENCH_OUT   ?= $(OUT)/bench_ladder
bench: all deps-plots
	$(prepare)
	$(BUILD)/bin/sph_bench --sizes=$(BENCH_SIZES) --benchmark_repetitions=$(BENCH_REPS) \
	  --benchmark_report_aggregates_only=true --benchmark_min_time=0.2 --benchmark_enable_random_interleaving=true \
	  --benchmark_context=repetitions=$(BENCH_REPS) \
	  --benchmark_out=$(BENCH_OUT).json --benchmark_out_format=json
	$(STUDY).summarise $(BENCH_OUT).json --csv $(BENCH_OUT).csv --registry $(OUT)/registry.tsv
	@echo "$@: data in $(BENCH_OUT).{json,csv} (no tables or figures)"

## make accuracy: speed against error (work-precision diagram) for every rung, float and double, three time
##                steps, errors at t = 0.1 s and at 0.03 s: OUT/accuracy*.csv, FIG/work_precision*.png,
##                the accuracy table (about 25 minutes on 2 cores; ACC_SIZES, ACC_RUNGS, ACC_MAX_RUN_S)
ACC_SIZES ?= 0.05,0.02,0.01
ACC_RUNGS ?= all
ACC_MAX_RUN_S ?= 20
accuracy: all deps-plots
	$(prepare)
	$(STUDY).accuracy $(BUILD) --sizes $(ACC_SIZES) --rungs $(ACC_RUNGS) --max-run-seconds $(ACC_MAX_RUN_S) \
	  --registry $(OUT)/registry.tsv --csv $(OUT)/accuracy.csv --readme $(PAGES)
	$(PYTHON) plots/work_precision.py $(OUT)/accuracy.csv --registry $(OUT)/registry.tsv -o $(FIG)/work_precision.png
	$(STUDY).accuracy $(BUILD) --sizes $(ACC_SIZES) --rungs $(ACC_RUNGS) --max-run-seconds $(ACC_MAX_RUN_S) \
	  --registry $(OUT)/registry.tsv --t-eval 0.03 --csv $(OUT)/accuracy_t0.03.csv
	$(PYTHON) plots/work_precision.py $(OUT)/accuracy_t0.03.csv --registry $(OUT)/registry.tsv \
	  -o $(FIG)/work_precision_t0.03.png
	@echo "$@: $(tables), figures $(FIG)/work_precision{,_t0.03}.png, data in $(OUT)/accuracy{,_t0.03}.csv"

## make accuracy-wcsph: the same work-precision study for the wcsph model's rungs (WCSPH float and double, WcsphSimd,
##                  WcsphPar) against its double build at c0 dt / h = 0.05: OUT/accuracy_wcsph.csv, the accuracy-wcsph
##                  table, FIG/work_precision_wcsph.png (about 6 minutes; ACC_WCSPH_SIZES)
ACC_WCSPH_SIZES ?= 0.02,0.01
accuracy-wcsph: all deps-plots
	$(prepare)
	$(STUDY).accuracy $(BUILD) --physics wcsph --sizes $(ACC_WCSPH_SIZES) --max-run-seconds $(ACC_MAX_RUN_S) \
	  --registry $(OUT)/registry.tsv --csv $(OUT)/accuracy_wcsph.csv --readme $(PAGES)
	$(PYTHON) plots/work_precision.py $(OUT)/accuracy_wcsph.csv --registry $(OUT)/registry.tsv \
	  -o $(FIG)/work_precision_wcsph.png
	@echo "$@: $(tables), figure $(FIG)/work_precision_wcsph.png, data in $(OUT)/accuracy_wcsph.csv"

## make validation: dam-mm against Martin & Moyce and Koshizuka & Oka, still against hydrostatics;
##                  OUT/validation_*.csv, FIG/validation_*.png, the validation table
validation: all deps-plots
	$(prepare)
	$(STUDY).validation $(BUILD) --results $(OUT) --readme $(PAGES)
	$(PYTHON) plots/validation.py $(OUT) --to $(FIG)
	@echo "$@: $(tables), figures $(FIG)/validation_*.png, data in $(OUT)/validation_*.csv"

## make validation-wcsph: both physics models on still water, the dam-mm front and Buchner's wall pressure at
##                  N = H/dp = 20, 40, 80 (LEVELS=...), convergence orders, wcsph's energy drift (~25 min on 2 cores);
##                  OUT/wcsph_*.csv, FIG/wcsph_*.png, the wcsph tables (docs/wcsph.md)
LEVELS ?= 20,40,80
validation-wcsph: all deps-plots
	$(prepare)
	$(STUDY).wcsph $(BUILD) --levels $(LEVELS) --results $(OUT) --readme $(PAGES)
	$(PYTHON) plots/wcsph.py $(OUT) --to $(FIG)
	@echo "$@: $(tables), figures $(FIG)/wcsph_*.png, data in $(OUT)/wcsph_*.csv"

## make spacing: the kernel-to-spacing ratio (--spacing-ratio 1.3, 1.5, 2, 3): still-water slope, dam-mm front and the
##               cost per step (SimdPar for the physics; NoState and SimdPar timed); OUT/spacing.csv, the spacing table
SPACING_RATIOS ?= 1.3,1.5,2,3
spacing: all deps-plots
	$(prepare)
	$(STUDY).spacing $(BUILD) --ratios $(SPACING_RATIOS) --csv $(OUT)/spacing.csv --readme $(PAGES)
	@echo "$@: $(tables), data in $(OUT)/spacing.csv"

## make convergence: error in observables that chaos does not drown (dam-mm front, centre of mass, energies; still
##                   water's pressure slope and profile), of ensembles against experiment and against a fine reference,
##                   over h (simd, simdpar, nostate in float and double) and dt: OUT/convergence.csv, FIG/convergence.png
##                   (work-precision over resolution), FIG/convergence_order.png, the convergence tables (about 20
##                   minutes on 2 cores; CONVERGENCE_HS, CONVERGENCE_REF_H, CONVERGENCE_MEMBERS, CONVERGENCE_T,
##                   CONVERGENCE_RUNGS, CONVERGENCE_STILL_HS, CONVERGENCE_STILL_T, CONVERGENCE_ARGS for the rest)
CONVERGENCE_HS       ?= 0.02,0.014,0.01,0.007,0.005
CONVERGENCE_REF_H    ?= 0.0025
CONVERGENCE_MEMBERS  ?= 6
CONVERGENCE_T        ?= 0.3
CONVERGENCE_RUNGS    ?= simd,simdpar,nostate,nostate-f64
CONVERGENCE_STILL_HS ?= 0.02,0.014,0.01,0.007
CONVERGENCE_STILL_T  ?= 2
CONVERGENCE_ARGS     ?=
convergence: all deps-plots
	$(prepare)
	$(STUDY).convergence $(BUILD) --hs $(CONVERGENCE_HS) --ref-h $(CONVERGENCE_REF_H) \
	  --members $(CONVERGENCE_MEMBERS) --t-end $(CONVERGENCE_T) --rungs $(CONVERGENCE_RUNGS) \
	  --still-hs $(CONVERGENCE_STILL_HS) --still-seconds $(CONVERGENCE_STILL_T) $(CONVERGENCE_ARGS) \
	  --registry $(OUT)/registry.tsv --csv $(OUT)/convergence.csv --readme $(PAGES)
	$(PYTHON) plots/convergence.py $(OUT)/convergence.csv --registry $(OUT)/registry.tsv -o $(FIG)/convergence.png
	@echo "$@: $(tables), figures $(FIG)/convergence{,_order}.png, data in $(OUT)/convergence.csv"

## make sweep-wcsph: the second physics model at the machine's limit: its reference rung (WCSPH) and its list rungs
##             (WcsphSimd, WcsphPar) on the dam in motion (warmed 0.05 s by WcsphPar) at 67,600, 270,400 and 1,081,600
##             fluid particles, cores calibrated next to every point as SWEEP=large does: OUT/wcsph_limit.{json,csv},
##             wcsph_limit_probe.json, wcsph_limit_cores.json, the wcsph-limit table, FIG/limit.png redrawn with both
##             models (about 15 minutes on 2 cores; WCSPH_LIMIT_SIZES, WCSPH_LIMIT_RUNGS, WCSPH_LIMIT_REPS)
WCSPH_LIMIT_SIZES ?= 0.0028846,0.0014423,0.00072115
WCSPH_LIMIT_RUNGS ?= wcsph,wcsphsimd,wcsphpar
WCSPH_LIMIT_REPS  ?= 3
WCSPH_LIMIT_WARM  ?= 0.05
WCSPH_LIMIT_OUT   ?= $(OUT)/wcsph_limit
sweep-wcsph: all deps-plots
	$(prepare)
	$(BUILD)/bin/sph_probe --core=0 > $(WCSPH_LIMIT_OUT)_probe.json
	$(BUILD)/bin/sph_probe --core=1 >> $(WCSPH_LIMIT_OUT)_probe.json || true
	SPH_CALIBRATION_OUT=$(WCSPH_LIMIT_OUT)_cores.json $(BUILD)/bin/sph_bench --physics=wcsph \
	  --sizes=$(WCSPH_LIMIT_SIZES) --rungs=$(WCSPH_LIMIT_RUNGS) --progress --calibrate --pin-core=fastest \
	  --warm-seconds=$(WCSPH_LIMIT_WARM) --window=40 \
	  --benchmark_repetitions=$(WCSPH_LIMIT_REPS) --benchmark_report_aggregates_only=true \
	  --benchmark_min_time=$(LIMIT_MIN_TIME) \
	  --benchmark_enable_random_interleaving=true --benchmark_context=repetitions=$(WCSPH_LIMIT_REPS) \
	  --benchmark_out=$(WCSPH_LIMIT_OUT).json --benchmark_out_format=json
	$(STUDY).wcsph_limit $(WCSPH_LIMIT_OUT).json --probe $(WCSPH_LIMIT_OUT)_probe.json \
	  --cores $(WCSPH_LIMIT_OUT)_cores.json --csv $(WCSPH_LIMIT_OUT).csv --readme $(PAGES)
	@if [ -e $(LIMIT_OUT).csv ]; then $(PYTHON) plots/limit.py $(LIMIT_OUT).csv --wcsph $(WCSPH_LIMIT_OUT).csv \
	  --registry $(OUT)/registry.tsv -o $(FIG)/limit.png; else echo "$@: no $(LIMIT_OUT).csv (make sweep SWEEP=large), so limit.png not redrawn"; fi
	@echo "$@: the wcsph-limit table in $(PAGES), data in $(WCSPH_LIMIT_OUT).* and $(WCSPH_LIMIT_OUT)_*.json"

## make work-precision-models: speed against error across the two models, from what validation-wcsph, sweep SWEEP=large
##             and sweep-wcsph measured (runs nothing): OUT/work_precision_models.csv, the models-cost table and the
##             front page's sentence, FIG/work_precision_models.png. MODELS_FROM: the folder holding those results (default OUT)
work-precision-models: deps-plots
	@mkdir -p $(OUT) $(FIG)
	$(STUDY).models_cost $(or $(MODELS_FROM),$(OUT)) --csv $(OUT)/work_precision_models.csv --readme $(PAGES)
	$(PYTHON) plots/work_precision_models.py $(OUT)/work_precision_models.csv -o $(FIG)/work_precision_models.png

## make sweep-mpi: the MPI rung (sph-mpi under mpirun, one thread per rank) at 1-4 ranks, strong scaling at each
##                 MPI_SIZES h and weak scaling from MPI_WEAK_H, beside its twin IdOrder and SimdPar on 1 and 2
##                 threads; the step split, bytes sent, and the cost model's projection to 8-256 ranks:
##                 OUT/mpi.csv, OUT/mpi_model.csv, FIG/mpi.png, the MPI tables (about 10 minutes on 2 cores;
##                 MPI_RANKS, MPI_REPS, MPI_PARTICLE_STEPS)
MPI_SIZES          ?= 0.0025,0.00125,0.000625
MPI_WEAK_H         ?= 0.0025
MPI_RANKS          ?= 1,2,3,4
MPI_REPS           ?= 3
MPI_PARTICLE_STEPS ?= 2e7
sweep-mpi: all deps-plots
	$(prepare)
	$(STUDY).mpi $(BUILD) --sizes $(MPI_SIZES) --weak-h $(MPI_WEAK_H) --ranks $(MPI_RANKS) --reps $(MPI_REPS) \
	  --particle-steps $(MPI_PARTICLE_STEPS) --csv $(OUT)/mpi.csv --readme $(PAGES)
	$(PYTHON) plots/mpi.py $(OUT)/mpi.csv -o $(FIG)/mpi.png
	@echo "$@: $(tables), figure $(FIG)/mpi.png, data in $(OUT)/mpi.csv and $(OUT)/mpi_model.csv"

## make bench-balance: the imbalance LoadBal's (particle count) and WorkBal's (work) column ranges would have at
##                     2-64 threads, from timed per-column costs: OUT/balance.csv, the balance table (BALANCE_SIZES,
##                     BALANCE_TIMES, BALANCE_THREADS)
BALANCE_SIZES   ?= 0.005,0.0025
BALANCE_TIMES   ?= 0.1,0.3
BALANCE_THREADS ?= 2,4,8,16,64
bench-balance: all
	$(prepare)
	$(STUDY).balance $(BUILD) --sizes $(BALANCE_SIZES) --times $(BALANCE_TIMES) --threads $(BALANCE_THREADS) \
	  --csv $(OUT)/balance.csv --readme $(PAGES)
	@echo "$@: $(tables), data in $(OUT)/balance.csv"

## make stability: the largest stable c0*dt/h per scene and rung; OUT/stability.csv, the stability table
stability: all deps-plots
	$(prepare)
	$(STUDY).stability $(BUILD) --registry $(OUT)/registry.tsv --csv $(OUT)/stability.csv --readme $(PAGES)
	@echo "$@: $(tables), data in $(OUT)/stability.csv"

## make stability-seeds: the stability matrix as a distribution: SEEDS_K perturbed runs per cell (--perturb
##                  SEEDS_PERTURB lattice spacings) on a fine grid, the failing fraction, the c0*dt/h where half fail
##                  and the spread; OUT/stability_seeds.csv, FIG/stability_seeds.png, the stability-seeds table
##                  (SEEDS_SCENES, SEEDS_RUNGS, SEEDS_GRID; about 17,000 runs, up to 8 minutes on 2 cores)
SEEDS_K       ?= 16
SEEDS_PERTURB ?= 1e-6
SEEDS_SCENES  ?= dam,drop,dam-mm
SEEDS_RUNGS   ?= naive,nostate,morton,hilbert,static,verlet,rows,simd
SEEDS_GRID    ?= 0.2:1.2:0.02
stability-seeds: all deps-plots
	$(prepare)
	$(STUDY).stability $(BUILD) --seeds $(SEEDS_K) --perturb $(SEEDS_PERTURB) --sizes 0.05 --scenes $(SEEDS_SCENES) \
	  --rungs $(SEEDS_RUNGS) --grid $(SEEDS_GRID) --csv $(OUT)/stability_seeds.csv --readme $(PAGES)
	$(PYTHON) plots/stability_seeds.py $(OUT)/stability_seeds.csv -o $(FIG)/stability_seeds.png
	@echo "$@: $(tables), figure $(FIG)/stability_seeds.png, data in $(OUT)/stability_seeds.csv"

## make soak: checkpoint and restart under kills: a run of about 1e6 particles, killed and restarted SOAK_KILLS times
##            (SIGKILL and SIGTERM in turn, at random steps), must end as the uninterrupted run's bytes; OUT/soak.{csv,json},
##            the soak table (SOAK_RUNG, SOAK_H, SOAK_FRAMES, SOAK_STEPS_PER_FRAME, SOAK_SEED, SOAK_ARGS; a few minutes)
SOAK_RUNG            ?= rows
SOAK_H               ?= 0.00065
SOAK_FRAMES          ?= 13
SOAK_STEPS_PER_FRAME ?= 500
SOAK_KILLS           ?= 4
SOAK_SEED            ?= 1
SOAK_ARGS            ?=
soak: all
	$(prepare)
	$(STUDY).soak $(BUILD) --rung $(SOAK_RUNG) --size $(SOAK_H) --frames $(SOAK_FRAMES) \
	  --steps-per-frame $(SOAK_STEPS_PER_FRAME) --kills $(SOAK_KILLS) --seed $(SOAK_SEED) $(SOAK_ARGS) \
	  --csv $(OUT)/soak.csv --json $(OUT)/soak.json --readme $(PAGES)
	@echo "$@: $(tables), data in $(OUT)/soak.{csv,json}"

## make bench-skin: the neighbour-list skin against time per step (Verlet and SIMD at 67,600 particles);
##                  OUT/skin_*.json, OUT/skin.csv, the skin table
SKINS ?= 0.1 0.2 0.3 0.5 0.8
bench-skin: all
	$(prepare)
	for s in $(SKINS); do $(BUILD)/bin/sph_bench --rungs=verlet,simd --sizes=0.0025 --skin=$$s --window=40 \
	  --pin-core=fastest --benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_min_time=0.2 \
	  --benchmark_enable_random_interleaving=true --benchmark_out=$(OUT)/skin_$$s.json \
	  --benchmark_out_format=json || exit 1; done
	$(STUDY).skin $(foreach s,$(SKINS),$(OUT)/skin_$(s).json) --csv $(OUT)/skin.csv --readme $(PAGES)
	@echo "$@: $(tables), data in $(OUT)/skin*.{json,csv}"

## make bench-skin-wcsph: the skin of the wcsph model's lists (R = 2h + skin h) against time per step (WcsphSimd at
##                  67,600 fluid particles, warmed 0.05 s); OUT/wcsph_skin_*.json, OUT/wcsph_skin.csv, the wcsph-skin table
WCSPH_SKINS ?= 0.15 0.3 0.5
bench-skin-wcsph: all
	$(prepare)
	for s in $(WCSPH_SKINS); do $(BUILD)/bin/sph_bench --physics=wcsph --rungs=wcsphsimd --sizes=0.0028846 --skin=$$s \
	  --window=40 --warm-seconds=0.05 --pin-core=fastest --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
	  --benchmark_min_time=0.2 --benchmark_enable_random_interleaving=true --benchmark_out=$(OUT)/wcsph_skin_$$s.json \
	  --benchmark_out_format=json || exit 1; done
	$(STUDY).skin $(foreach s,$(WCSPH_SKINS),$(OUT)/wcsph_skin_$(s).json) --name wcsph-skin --csv $(OUT)/wcsph_skin.csv \
	  --readme $(PAGES)
	@echo "$@: $(tables), data in $(OUT)/wcsph_skin*.{json,csv}"

## make bench-physics: what viscosity and walls cost when compiled in: OUT/physics_cost.{json,csv}, the physics table
bench-physics: all
	$(prepare)
	$(BUILD)/bin/sph_bench_physics --benchmark_repetitions=9 --benchmark_report_aggregates_only=true \
	  --benchmark_enable_random_interleaving=true --benchmark_min_time=0.2 \
	  --benchmark_context=repetitions=9 --benchmark_out=$(OUT)/physics_cost.json --benchmark_out_format=json
	$(STUDY).ab_tables physics $(OUT)/physics_cost.json --csv $(OUT)/physics_cost.csv --readme $(PAGES)
	@echo "$@: $(tables), data in $(OUT)/physics_cost.{json,csv}"

## make bench-bbox: BBox against NoState on a small fluid body (dam-mm) and on the dam: OUT/bbox_*.json,
##                  OUT/bbox.csv, the bbox table
bench-bbox: all
	$(prepare)
	for s in dam-mm dam; do $(BUILD)/bin/sph_bench --scene=$$s --rungs=nostate,bbox --sizes=0.01,0.005,0.0025 \
	  --benchmark_repetitions=7 --benchmark_report_aggregates_only=true --benchmark_min_time=0.2 \
	  --benchmark_enable_random_interleaving=true --benchmark_context=repetitions=7 --benchmark_context=scene=$$s \
	  --benchmark_out=$(OUT)/bbox_$$s.json --benchmark_out_format=json || exit 1; done
	$(STUDY).ab_tables bbox $(OUT)/bbox_dam-mm.json $(OUT)/bbox_dam.json --csv $(OUT)/bbox.csv \
	  --readme $(PAGES)
	@echo "$@: $(tables), data in $(OUT)/bbox*.{json,csv}"

## make cachegrind-curves: NoState, Morton and Hilbert under Cachegrind (Table I caches) at sizes past the 4 MB LL
##                   (CURVE_CG_SIZES, CURVE_CG_STEPS; deterministic, so load does not matter; ~10 minutes):
##                   OUT/curves_cachegrind/summary.csv (bench-curves puts it in the curves table)
## make bench-curves: the same three rungs timed at 67,600 .. 1.08e6 particles (CURVE_SIZES), the curves table
##                   with the Cachegrind counts beside the times: OUT/curves.{json,csv}
CURVE_RUNGS    ?= nostate,morton,hilbert,hilbertwalk
CURVE_CG_SIZES ?= 0.0025 0.00125 0.000625
CURVE_CG_STEPS ?= 2
CURVE_SIZES    ?= 0.0025,0.00125,0.000625
CURVE_REPS     ?= 5
cachegrind-curves: all
	$(prepare)
	rm -f $(OUT)/curves_cachegrind/summary.csv
	for h in $(CURVE_CG_SIZES); do for r in $(subst $(comma), ,$(CURVE_RUNGS)); do \
	  $(STUDY).cachegrind $(BUILD) $$r $$h $(CURVE_CG_STEPS) --out $(OUT)/curves_cachegrind || exit 1; done; done
	@echo "$@: data in $(OUT)/curves_cachegrind/summary.csv (make bench-curves puts it in the curves table)"

bench-curves: all
	$(prepare)
	$(BUILD)/bin/sph_bench --rungs=$(CURVE_RUNGS) --sizes=$(CURVE_SIZES) --progress --pin-core=fastest \
	  --warm-rung=simdpar --warm-seconds=0.02 --benchmark_repetitions=$(CURVE_REPS) \
	  --benchmark_report_aggregates_only=true --benchmark_min_time=0.2 --benchmark_enable_random_interleaving=true \
	  --benchmark_context=repetitions=$(CURVE_REPS) --benchmark_out=$(OUT)/curves.json --benchmark_out_format=json
	$(STUDY).curves $(OUT)/curves.json --cachegrind $(OUT)/curves_cachegrind/summary.csv \
	  --csv $(OUT)/curves.csv --readme $(PAGES)
	@echo "$@: $(tables), data in $(OUT)/curves.{json,csv}"

## make bench-boxsize: the report's box-size sweep: boxes of side s x the search radius (--box-scale; h for NoState and
##                   Hilbert, R for SIMD's list build) at BOX_SCALES, BOX_SIZES: OUT/boxsize_*.json, OUT/boxsize.csv,
##                   the boxsize table, FIG/boxsize.png (about 2 minutes on this VM)
BOX_RUNGS  ?= nostate,hilbert,simd
BOX_SIZES  ?= 0.005,0.0025
BOX_SCALES ?= 1 1.25 1.5 2 2.5 3
BOX_REPS   ?= 5
bench-boxsize: all deps-plots
	$(prepare)
	for s in $(BOX_SCALES); do $(BUILD)/bin/sph_bench --rungs=$(BOX_RUNGS) --sizes=$(BOX_SIZES) --box-scale=$$s \
	  --pin-core=fastest --warm-rung=simdpar --window=40 --benchmark_repetitions=$(BOX_REPS) --benchmark_report_aggregates_only=true \
	  --benchmark_min_time=0.2 --benchmark_enable_random_interleaving=true --benchmark_context=repetitions=$(BOX_REPS) \
	  --benchmark_out=$(OUT)/boxsize_$$s.json --benchmark_out_format=json || exit 1; done
	$(STUDY).boxsize $(foreach s,$(BOX_SCALES),$(OUT)/boxsize_$(s).json) --csv $(OUT)/boxsize.csv \
	  --readme $(PAGES)
	$(PYTHON) plots/boxsize.py $(OUT)/boxsize.csv --registry $(OUT)/registry.tsv -o $(FIG)/boxsize.png
	@echo "$@: $(tables), figure $(FIG)/boxsize.png, data in $(OUT)/boxsize*.{json,csv}"

## make bench-kdtree: KdTree (k-d tree leaves of varying size) against NoState and BBox on the dam and dam-mm at
##                    KD_SIZES, then KdTree's leaf size (KD_LEAF_SIZES) at h = KD_LEAF_H on the dam:
##                    OUT/kdtree_*.json, OUT/kdtree.csv, the kdtree table
KD_SIZES      ?= 0.01,0.005,0.0025
KD_LEAF_SIZES ?= 2 4 8 16 32
KD_LEAF_H     ?= 0.005
KD_REPS       ?= 7
KD_MIN_TIME   ?= 0.2
kd_bench = --benchmark_repetitions=$(KD_REPS) --benchmark_report_aggregates_only=true \
  --benchmark_min_time=$(KD_MIN_TIME) --benchmark_enable_random_interleaving=true \
  --benchmark_context=repetitions=$(KD_REPS) --benchmark_out_format=json
bench-kdtree: all
	$(prepare)
	for s in dam dam-mm; do $(BUILD)/bin/sph_bench --scene=$$s --rungs=nostate,bbox,kdtree --sizes=$(KD_SIZES) \
	  $(kd_bench) --benchmark_context=scene=$$s --benchmark_out=$(OUT)/kdtree_$$s.json || exit 1; done
	for L in $(KD_LEAF_SIZES); do $(BUILD)/bin/sph_bench --scene=dam --rungs=nostate,kdtree --sizes=$(KD_LEAF_H) \
	  --leaf-size=$$L $(kd_bench) --benchmark_context=scene=dam --benchmark_out=$(OUT)/kdtree_leaf_$$L.json \
	  || exit 1; done
	$(STUDY).ab_tables kdtree $(OUT)/kdtree_dam.json $(OUT)/kdtree_dam-mm.json \
	  $(foreach L,$(KD_LEAF_SIZES),$(OUT)/kdtree_leaf_$(L).json) --csv $(OUT)/kdtree.csv --readme $(PAGES)
	@echo "$@: $(tables), data in $(OUT)/kdtree*.{json,csv}"

## make bench-evict: Evict (the report's eviction queue) against NoState on the dam at EVICT_SIZES, for every re-grid
##                  period K in EVICT_EVERY and box margin M in EVICT_MARGINS (one sph_bench run each, NoState
##                  interleaved; larger K skipped once Evict is EVICT_SLOWEST x slower): OUT/evict_K*_M*.json,
##                  OUT/evict.csv, FIG/evict.png, the evict table (EVICT_REPS, EVICT_WINDOW: a multiple of every K;
##                  an estimate, not timed at full size: 15-20 minutes on 2 cores, each run warms its own dam)
EVICT_SIZES   ?= 0.005,0.0025
EVICT_EVERY   ?= 1,2,5,10,20,50
EVICT_MARGINS ?= 0.1,0.3,0.5
EVICT_REPS    ?= 5
EVICT_WINDOW  ?= 100
EVICT_SLOWEST ?= 4
EVICT_WARM_S  ?= 0.1
bench-evict: all deps-plots
	$(prepare)
	$(STUDY).evict $(BUILD) --sizes $(EVICT_SIZES) --every $(EVICT_EVERY) --margins $(EVICT_MARGINS) \
	  --reps $(EVICT_REPS) --window $(EVICT_WINDOW) --slowest $(EVICT_SLOWEST) --warm-seconds $(EVICT_WARM_S) \
	  --out $(OUT) --csv $(OUT)/evict.csv --readme $(PAGES)
	$(PYTHON) plots/evict.py $(OUT)/evict.csv -o $(FIG)/evict.png
	@echo "$@: $(tables), figure $(FIG)/evict.png, data in $(OUT)/evict*.{json,csv}"

## make cachegrind VARIANT=<rung> [H=0.01] [STEPS=10]: one rung under Cachegrind (report's Table I caches):
##                 OUT/cachegrind/<rung>-h<H>.{long.cg,annotate.txt}, a row appended to OUT/cachegrind/summary.csv
## make cachegrind-all: every rung afresh, then the cachegrind table and FIG/cachegrind.png
VARIANT ?= nostate
H       ?= 0.01
STEPS   ?= 10
cachegrind: all
	$(STUDY).cachegrind $(BUILD) $(VARIANT) $(H) $(STEPS) --out $(OUT)/cachegrind
	@echo "$@: data in $(OUT)/cachegrind/"

cachegrind-all: all deps-plots
	$(prepare)
	rm -f $(OUT)/cachegrind/summary.csv
	for r in $$(grep -v '^#' $(OUT)/registry.tsv | awk -F'\t' '$$7 != "wcsph" {print $$1}'); do \
	  $(STUDY).cachegrind $(BUILD) $$r $(H) $(STEPS) --out $(OUT)/cachegrind || exit 1; done
	$(STUDY).cachegrind --table $(OUT)/cachegrind/summary.csv --readme $(PAGES)
	$(PYTHON) plots/cachegrind.py $(OUT)/cachegrind/summary.csv --registry $(OUT)/registry.tsv -o $(FIG)/cachegrind.png
	@echo "$@: $(tables), figure $(FIG)/cachegrind.png, data in $(OUT)/cachegrind/"

format:
	clang-format -i common/*.hpp common/*.cpp variants/*.cpp variants/*.hpp tests/*.cpp tests/*.hpp bench/*.cpp tools/*.cpp

clean:
	rm -rf $(BUILD)

## make help: this list
help:
	@grep -E '^## ' Makefile | sed 's/^## /  /'
