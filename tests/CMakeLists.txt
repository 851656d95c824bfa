find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(sph_tests
  test_check.cpp
  test_checkpoint.cpp
  test_kdtree.cpp
  test_cli.cpp
  test_compare.cpp
  test_curve.cpp
  test_evict.cpp
  test_ladder.cpp
  test_lists.cpp
  test_list_build.cpp
  test_mpi.cpp
  test_parallel.cpp
  test_physics.cpp
  test_readers.cpp
  test_scenes.cpp
  test_stability.cpp
  test_reference.cpp
  test_sphview.cpp
  test_wcsph.cpp)
target_link_libraries(sph_tests PRIVATE sph_all_rungs sph_tools sph_core GTest::gtest GTest::gtest_main)
target_compile_definitions(sph_tests PRIVATE
  SPH_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  SPH_REFERENCE_OUTPUT="${CMAKE_SOURCE_DIR}/../shared/reference/run.out")
# Every test runs in its own process under ctest, so one crash names its test. ctest -j2 runs two tests at
# once on a 2-core machine, and parallel rungs start their own threads: passive waiting keeps an
# oversubscribed OpenMP barrier from spinning away the other test's time slice.
gtest_discover_tests(sph_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=passive")

add_test(NAME BenchHarness.AFailedGateStopsTheSweepBeforeAnyTiming
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/harness_gate.sh ${CMAKE_BINARY_DIR})
set_tests_properties(BenchHarness.AFailedGateStopsTheSweepBeforeAnyTiming PROPERTIES TIMEOUT 300
                     ENVIRONMENT "OMP_WAIT_POLICY=passive")
# The MPI rung under mpirun at 1-4 ranks against its single-process twin (issue 12). (Under ASan, sph-mpi itself
# is exempt from the leak check, for Open MPI's allocations: variants/mpi_main.cpp.)
add_test(NAME MpiRanks.TheTwinsBytesAtAnyRankCountFailuresAndBadInput
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_ranks.sh ${CMAKE_BINARY_DIR})
# The two tests that start mpirun take turns (RESOURCE_LOCK): two Open MPI jobs at once on two cores only slow each
# other down, and one CI run saw a one-rank job exit without MPI_Finalize while the other ran (not reproduced).
# The rank test also runs alone (RUN_SERIAL): its ranks exchange halos a few times per step, 40,000 steps, and
# each exchange waits for the other rank to be scheduled; beside another test on two cores that wait is a time
# slice, and one CI run saw three runs that take 1.2 s alone pass their 120 s timeout.
set_tests_properties(MpiRanks.TheTwinsBytesAtAnyRankCountFailuresAndBadInput PROPERTIES TIMEOUT 900
                     ENVIRONMENT "OMP_WAIT_POLICY=passive" RESOURCE_LOCK mpirun RUN_SERIAL TRUE)
# Every rung's output bytes against tests/rung_bytes/<SIMD target>.sha256 (issue 24: what backs the pages' "no bit
# changed"). Plain build only: sanitizers change no bit, and under them the 16,900-particle runs would take minutes.
# Not RUN_SERIAL: most of its runs are one-thread, and beside it another test can use the other core (a CI run with
# it serial spent 7.7 minutes on it alone). It takes the mpirun lock for its sph-mpi runs.
if(NOT SPH_SANITIZE)
add_test(NAME RungBytes.EveryRungWritesItsRecordedFile
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/rung_bytes.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(RungBytes.EveryRungWritesItsRecordedFile PROPERTIES TIMEOUT 1200 RESOURCE_LOCK mpirun
                     ENVIRONMENT "OMP_WAIT_POLICY=passive")
endif()
add_test(NAME Docs.FrontPageTableLinksAndMarkersAgreeWithTheResults
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/front_page.sh ${CMAKE_SOURCE_DIR})
# The pipelines end to end at tiny sizes: study -> CSV and tables in a page -> plots script -> figures.
add_test(NAME BenchPipeline.JsonCsvTablesAndFigures
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_pipeline.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(BenchPipeline.JsonCsvTablesAndFigures PROPERTIES TIMEOUT 300 RESOURCE_LOCK mpirun
                     ENVIRONMENT "OMP_WAIT_POLICY=passive;PYTHONDONTWRITEBYTECODE=1")
add_test(NAME StudyPipeline.AccuracyStabilityValidationTables
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_pipeline.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(StudyPipeline.AccuracyStabilityValidationTables PROPERTIES TIMEOUT 600
                     ENVIRONMENT "OMP_WAIT_POLICY=passive;PYTHONDONTWRITEBYTECODE=1")
# Every table a study writes has its marker pair in exactly one curated page (README.md, docs/*.md).
add_test(NAME Pages.EachTableInExactlyOnePage
         COMMAND bash -c "cd \"${CMAKE_SOURCE_DIR}\" && PYTHONPATH=bench /usr/bin/python3 -m study.pages README.md docs/*.md")
set_tests_properties(Pages.EachTableInExactlyOnePage PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")

# Every marker block of README.md and docs/*.md that a study can rebuild from the committed results/ is rebuilt into a
# copy of the pages and compared byte for byte (issue 27; a hand-edited figure fails it).
add_test(NAME Pages.GeneratedBlocksAreTheResults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pages_from_results.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(Pages.GeneratedBlocksAreTheResults PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")

# Cachegrind on the plain executable, tiny: per-step numbers, the summary row and the annotate report, the table
# and the figure. Not in the sanitizer build: Valgrind cannot run AddressSanitizer binaries.
if(NOT SPH_SANITIZE)
add_test(NAME Cachegrind.OneRungTiny
         COMMAND bash -c "d=$(mktemp -d) && trap 'rm -rf \"$d\"' EXIT && cd \"$d\" && export PYTHONPATH=${CMAKE_SOURCE_DIR}/bench && /usr/bin/python3 -m study.cachegrind ${CMAKE_BINARY_DIR} nostate 0.1 2 --out results/cachegrind && grep -q '^nostate,49,0.1,' results/cachegrind/summary.csv && test -s results/cachegrind/nostate-h0.1.long.cg && test ! -e results/cachegrind/nostate-h0.1.short.cg && test -s results/cachegrind/nostate-h0.1.annotate.txt && ! /usr/bin/python3 -m study.cachegrind ${CMAKE_BINARY_DIR} no-such-rung 0.1 2 --out results/cachegrind && /usr/bin/python3 -m study.cachegrind --table results/cachegrind/summary.csv --readme run/README.md && grep -q '| `nostate` | 49 |' run/README.md && /usr/bin/python3 ${CMAKE_SOURCE_DIR}/plots/cachegrind.py results/cachegrind/summary.csv -o run/plots/cachegrind.png && test -s run/plots/cachegrind.png")
set_tests_properties(Cachegrind.OneRungTiny PROPERTIES TIMEOUT 300 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
# make sweep (default and SWEEP=large, tiny) writes under OUT and leaves the curated files alone; make plots draws
# every figure from the committed results; the movie; bad SPHView01 files refused. Plain build only: it calls make.
add_test(NAME MakeOutputs.RunPageFiguresMovieAndBadFiles
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/make_outputs.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(MakeOutputs.RunPageFiguresMovieAndBadFiles PROPERTIES TIMEOUT 600
                     ENVIRONMENT "OMP_WAIT_POLICY=passive;PYTHONDONTWRITEBYTECODE=1")
endif()
