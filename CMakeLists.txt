cmake_minimum_required(VERSION 3.20)
project(sph_study LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Floating point: bit-exactness with the starter's output (docs/physics.md, the arithmetic a bit-exact port keeps)
# needs IEEE float and double arithmetic exactly as written. -ffp-contract=off forbids fusing a*b+c into an FMA
# (GCC fuses by default whenever the target has FMA); -fno-fast-math keeps reassociation and reciprocal tricks off.
# We do not use -march=native: it would enable FMA and AVX code paths that differ between machines. x86-64 GCC
# evaluates float in SSE registers, so there is no excess precision to worry about.
# -O2 -g: optimised, with line tables so that cg_annotate can attribute cache misses to source lines.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -g")
set(SPH_FP_FLAGS -ffp-contract=off -fno-fast-math)
add_compile_options(${SPH_FP_FLAGS} -Wall -Wextra -Wpedantic -Wshadow)

option(SPH_WERROR "Treat warnings as errors" OFF)
option(SPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SPH_BUILD_TESTS "Build the GoogleTest suite" ON)
if(SPH_WERROR)
  add_compile_options(-Werror)
endif()
if(SPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(OpenMP REQUIRED)
# Google Highway (Debian libhwy-dev, installed by scripts/deps.sh): the SIMD rungs' kernels, compiled for
# every x86-64 target and dispatched at run time (variants/lists/simd_kernels.cpp).
find_package(HWY REQUIRED)
# Open MPI (Debian openmpi-bin and libopenmpi-dev, installed by scripts/deps.sh): sph-mpi, the MPI rung's
# executable (variants/mpi_main.cpp). Without it the MPI rung still builds and runs, on one rank.
find_package(MPI COMPONENTS CXX)
if(NOT MPI_CXX_FOUND)
  message(WARNING "MPI not found: sph-mpi will run on one rank only (install openmpi-bin libopenmpi-dev)")
endif()

# ---- the shared core (docs/architecture.md: common/ is the core every rung and tool stands on) ------------
add_library(sph_core STATIC
  common/checkpoint.cpp
  common/driver.cpp
  common/memory.cpp
  common/observables.cpp
  common/params.cpp
  common/reference.cpp
  common/registry.cpp
  common/scene.cpp
  common/sidecar.cpp
  common/sphview.cpp
  common/validate.cpp
  common/wcsph.cpp)
target_include_directories(sph_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(sph_core PUBLIC OpenMP::OpenMP_CXX)

# ---- the rung families' compiled code ----------------------------------------------------------------
# The list family's Highway kernels, compiled for every x86-64 target and dispatched at run time
# (variants/lists/simd_kernels.cpp). Every rung links this library; only the list family calls into it.
add_library(sph_families STATIC variants/lists/simd_kernels.cpp variants/lists/wcsph_kernels.cpp)
target_link_libraries(sph_families PUBLIC sph_core hwy::hwy)

# ---- the registry of rungs ---------------------------------------------------------------------------
# sph_rung() (called from variants/registry.cmake) builds the rung's object library and executables and
# records it for the generated catalogue and factory table.
set(SPH_CATALOGUE_ENTRIES "")
set(SPH_FACTORY_DECLS "")
set(SPH_FACTORY_ENTRIES "")
set(SPH_RUNG_IDENTS "")
function(sph_rung ident report kind parent section precisions gate summary)
  if(NOT kind MATCHES "^(serial|parallel)$")
    message(FATAL_ERROR "sph_rung(${ident}): kind must be serial or parallel, got '${kind}'")
  endif()
  if(NOT gate MATCHES "^(naive|f64|wcsph)$")
    message(FATAL_ERROR "sph_rung(${ident}): gate must be naive, f64 or wcsph, got '${gate}'")
  endif()
  if(NOT EXISTS ${CMAKE_SOURCE_DIR}/variants/${ident}.cpp)
    message(FATAL_ERROR "sph_rung(${ident}): variants/${ident}.cpp does not exist")
  endif()
  add_library(rung_${ident} OBJECT variants/${ident}.cpp)
  target_link_libraries(rung_${ident} PUBLIC sph_families sph_core)

  # A rung with its own main (variants/<ident>_main.cpp: the MPI rung, started by mpirun) is built with it when
  # MPI was found; otherwise, and for every other rung, common/main.cpp runs it in one process.
  if(EXISTS ${CMAKE_SOURCE_DIR}/variants/${ident}_main.cpp AND MPI_CXX_FOUND)
    add_executable(sph-${ident} variants/${ident}_main.cpp)
    target_link_libraries(sph-${ident} PRIVATE rung_${ident} sph_core MPI::MPI_CXX)
  else()
    add_executable(sph-${ident} common/main.cpp)
    target_link_libraries(sph-${ident} PRIVATE rung_${ident} sph_core)
    target_compile_definitions(sph-${ident} PRIVATE SPH_RUNG_IDENT=${ident} SPH_RUNG_REAL=float SPH_RUNG_SUFFIX=_f32)
  endif()
  set(has_double false)
  set(f64_factory nullptr)
  string(FIND "${precisions}" "double" double_at)
  if(NOT double_at EQUAL -1)
    set(has_double true)
    set(f64_factory &sph_rung_${ident}_f64)
    add_executable(sph-${ident}-f64 common/main.cpp)
    target_link_libraries(sph-${ident}-f64 PRIVATE rung_${ident} sph_core)
    target_compile_definitions(sph-${ident}-f64 PRIVATE SPH_RUNG_IDENT=${ident} SPH_RUNG_REAL=double SPH_RUNG_SUFFIX=_f64)
    string(APPEND SPH_FACTORY_DECLS
      "std::unique_ptr<sph::Simulation<double>> sph_rung_${ident}_f64(const sph::RungConfig&);\n")
  endif()
  if(parent STREQUAL "-")
    set(parent "")
  endif()
  string(REPLACE "\\" "\\\\" summary "${summary}")
  string(REPLACE "\"" "\\\"" summary "${summary}")
  string(APPEND SPH_CATALOGUE_ENTRIES
    "    {\"${ident}\", \"${report}\", RungKind::${kind}, \"${parent}\", \"${section}\", ${has_double}, Gate::${gate}, \"${summary}\"},\n")
  string(APPEND SPH_FACTORY_DECLS
    "std::unique_ptr<sph::Simulation<float>> sph_rung_${ident}_f32(const sph::RungConfig&);\n")
  list(LENGTH SPH_RUNG_IDENTS index)
  string(APPEND SPH_FACTORY_ENTRIES
    "    {&rung_catalogue()[${index}], &sph_rung_${ident}_f32, ${f64_factory}},\n")
  list(APPEND SPH_RUNG_IDENTS ${ident})
  foreach(var SPH_CATALOGUE_ENTRIES SPH_FACTORY_DECLS SPH_FACTORY_ENTRIES SPH_RUNG_IDENTS)
    set(${var} "${${var}}" PARENT_SCOPE)
  endforeach()
endfunction()

include(variants/registry.cmake)

set(SPH_GENERATED ${CMAKE_BINARY_DIR}/generated)
file(CONFIGURE OUTPUT ${SPH_GENERATED}/catalogue.cpp CONTENT [=[
// Generated by CMakeLists.txt from variants/registry.cmake. Do not edit.
#include "common/registry.hpp"
namespace sph {
const std::vector<RungInfo>& rung_catalogue() {
  static const std::vector<RungInfo> catalogue = {
@SPH_CATALOGUE_ENTRIES@  };
  return catalogue;
}
}  // namespace sph
]=] @ONLY)
file(CONFIGURE OUTPUT ${SPH_GENERATED}/factories.cpp CONTENT [=[
// Generated by CMakeLists.txt from variants/registry.cmake. Do not edit.
#include "common/registry.hpp"
@SPH_FACTORY_DECLS@
namespace sph {
const std::vector<RungEntry>& all_rungs() {
  static const std::vector<RungEntry> rungs = {
@SPH_FACTORY_ENTRIES@  };
  return rungs;
}
const RungEntry& find_rung_entry(const std::string& ident) {
  const RungInfo& info = find_rung(ident);
  for (const RungEntry& entry : all_rungs())
    if (entry.info == &info) return entry;
  throw std::logic_error("rung " + ident + " is catalogued but has no factory");
}
std::vector<RungEntry> rungs_of(Model model) {
  std::vector<RungEntry> out;
  for (const RungEntry& entry : all_rungs())
    if (gate_model(entry.info->gate) == model) out.push_back(entry);
  return out;
}
}  // namespace sph
]=] @ONLY)
target_sources(sph_core PRIVATE ${SPH_GENERATED}/catalogue.cpp)

# Every rung with its factory: for binaries that run the whole ladder (tests, benchmark).
add_library(sph_all_rungs STATIC ${SPH_GENERATED}/factories.cpp)
foreach(ident IN LISTS SPH_RUNG_IDENTS)
  target_link_libraries(sph_all_rungs PUBLIC rung_${ident})
endforeach()
target_link_libraries(sph_all_rungs PUBLIC sph_core)

# ---- tools -------------------------------------------------------------------------------------------
# sph-compare: the frame-by-frame distance between two runs of one scene (tools/lib/compare.hpp).
# sph-reference(-f64): Naive's bits at O(n), the accuracy reference (tools/reference_main.cpp).
add_executable(sph-reference tools/reference_main.cpp)
target_link_libraries(sph-reference PRIVATE sph_core)
target_compile_definitions(sph-reference PRIVATE SPH_REFERENCE_REAL=float)
add_executable(sph-reference-f64 tools/reference_main.cpp)
target_link_libraries(sph-reference-f64 PRIVATE sph_core)
target_compile_definitions(sph-reference-f64 PRIVATE SPH_REFERENCE_REAL=double)
# The tools' library (tools/lib/): the frame-by-frame comparison of two runs, shared by sph-compare and the tests.
add_library(sph_tools STATIC tools/lib/compare.cpp tools/lib/run_parameters.cpp)
target_link_libraries(sph_tools PUBLIC sph_core)
add_executable(sph-compare tools/compare.cpp)
target_link_libraries(sph-compare PRIVATE sph_tools sph_core)
# sph-convert: a run as VTK XML PolyData frames and a .pvd collection, for ParaView (tools/convert.cpp).
add_executable(sph-convert tools/convert.cpp)
target_link_libraries(sph-convert PRIVATE sph_tools sph_core)

# ---- benchmark ---------------------------------------------------------------------------------------
find_package(benchmark REQUIRED)
add_executable(sph_bench bench/bench_ladder.cpp)
target_link_libraries(sph_bench PRIVATE sph_all_rungs sph_core benchmark::benchmark)
add_executable(sph_probe bench/probe.cpp)
target_include_directories(sph_probe PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(sph_probe PRIVATE hwy::hwy)
# sph_balance: the imbalance LoadBal's and WorkBal's column ranges would have at 2-64 threads (bench/balance.cpp).
add_executable(sph_balance bench/balance.cpp)
target_link_libraries(sph_balance PRIVATE sph_all_rungs sph_core)
add_executable(sph_bench_physics bench/bench_physics.cpp)
target_link_libraries(sph_bench_physics PRIVATE sph_all_rungs sph_core benchmark::benchmark)
string(JOIN " " SPH_FP_FLAGS_TEXT ${SPH_FP_FLAGS})
string(TOUPPER "${CMAKE_BUILD_TYPE}" SPH_BUILD_TYPE_UPPER)
set(SPH_BUILD_FLAGS_TEXT "${CMAKE_BUILD_TYPE}: ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${SPH_BUILD_TYPE_UPPER}} ${SPH_FP_FLAGS_TEXT}")
file(CONFIGURE OUTPUT ${SPH_GENERATED}/build_info.hpp CONTENT [=[
// Generated by CMakeLists.txt. Do not edit.
#pragma once
#define SPH_BUILD_FLAGS "@SPH_BUILD_FLAGS_TEXT@"
]=] @ONLY)
target_include_directories(sph_core PRIVATE ${SPH_GENERATED})  # build_info.hpp: a checkpoint names its build
# commit.hpp: the commit a run's sidecar names (common/sidecar.cpp), regenerated at every build, rewritten only when it
# changes.
add_custom_target(sph_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_SOURCE_DIR} -DOUT=${SPH_GENERATED}/commit.hpp -P
          ${CMAKE_SOURCE_DIR}/cmake/commit.cmake
  BYPRODUCTS ${SPH_GENERATED}/commit.hpp
  COMMENT "The commit for the run's sidecar")
add_dependencies(sph_core sph_commit)
target_include_directories(sph_bench PRIVATE ${SPH_GENERATED})
target_include_directories(sph_bench_physics PRIVATE ${SPH_GENERATED})

# ---- tests --------------------------------------------------------------------------------------------
if(SPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
