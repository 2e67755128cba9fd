cmake_minimum_required(VERSION 3.22)
project(radiant VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(embree 3.13 REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian's OpenImageIO config names /usr/include/opencv4 even when OpenCV's
# headers are not installed; radiant does not use OpenCV, so drop missing paths.
get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
set(_oiio_existing)
foreach(_dir IN LISTS _oiio_includes)
  if(EXISTS "${_dir}")
    list(APPEND _oiio_existing "${_dir}")
  endif()
endforeach()
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_existing}")
# EXR files go through OpenEXR itself; every other format through
# OpenImageIO in the module radiant_oiio, loaded only when needed.
find_package(OpenEXR 3.1 REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tinyobjloader REQUIRED)
# The command line of every sub-command (src/tools/cli.h); header-only.
find_package(CLI11 2.1 REQUIRED)
find_package(glm QUIET)

# Sanitizers and fuzzing (docs/fuzzing.md). RADIANT_SANITIZE is a list of
# -fsanitize= names ("address;undefined" or "address,undefined"); every target
# is compiled and linked with them, and a UB report stops the process.
# RADIANT_FUZZ=ON (clang only) builds one libFuzzer executable per fuzz/*.cpp.
set(RADIANT_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
option(RADIANT_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only)" OFF)
if(RADIANT_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RADIANT_FUZZ=ON needs clang (libFuzzer); the C++ compiler is "
                      "${CMAKE_CXX_COMPILER_ID}. Configure with -DCMAKE_C_COMPILER=clang "
                      "-DCMAKE_CXX_COMPILER=clang++ in a fresh build directory.")
endif()
if(RADIANT_SANITIZE)
  string(REPLACE ";" "," _radiant_sanitize "${RADIANT_SANITIZE}")
  add_compile_options(-fsanitize=${_radiant_sanitize} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_radiant_sanitize} -fno-sanitize-recover=all)
endif()

# Code generation (docs/performance.md#build-flags). RADIANT_ISA is the
# instruction-set level the compiled code assumes: "x86-64" (the default: the
# x86-64 baseline every x86-64 CPU runs, the compilers' own default, so no
# flag is passed), "x86-64-v2" (SSE4.2, POPCNT), "x86-64-v3" (AVX2, FMA, BMI2)
# or "native" (this machine; not portable). A level with FMA instructions
# gets -ffp-contract=off: an a*b+c is never fused, so the pixels do not
# depend on the level (the baseline and v2 have no FMA to fuse with).
# -ffast-math is never used. RADIANT_NO_MATH_ERRNO adds -fno-math-errno.
set(RADIANT_ISA "x86-64" CACHE STRING "Instruction-set level: x86-64, x86-64-v2, x86-64-v3 or native")
set_property(CACHE RADIANT_ISA PROPERTY STRINGS x86-64 x86-64-v2 x86-64-v3 native)
if(NOT RADIANT_ISA MATCHES "^(x86-64|x86-64-v2|x86-64-v3|native)$")
  message(FATAL_ERROR "RADIANT_ISA must be x86-64, x86-64-v2, x86-64-v3 or native (got '${RADIANT_ISA}')")
endif()
option(RADIANT_NO_MATH_ERRNO "Compile with -fno-math-errno" OFF)
option(RADIANT_FRAME_POINTERS "Keep frame pointers (for perf record -g profiles)" OFF)
if(NOT RADIANT_ISA STREQUAL "x86-64")
  if(NOT CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    message(FATAL_ERROR "RADIANT_ISA=${RADIANT_ISA} is an x86-64 level; this is ${CMAKE_SYSTEM_PROCESSOR}")
  endif()
  add_compile_options(-march=${RADIANT_ISA} -ffp-contract=off)
endif()
if(RADIANT_NO_MATH_ERRNO)
  add_compile_options(-fno-math-errno)
endif()
if(RADIANT_FRAME_POINTERS)
  add_compile_options(-fno-omit-frame-pointer)
endif()
# RADIANT_LTO=ON compiles radiant_lib and the radiant executable for
# link-time optimisation (CMake's INTERPROCEDURAL_OPTIMIZATION; GCC: -flto,
# clang: -flto=thin). Tests, benchmarks and fuzzers that link radiant_lib
# then run the link-time optimiser as well. A toolchain that cannot do it
# stops the configuration rather than building something else than asked.
option(RADIANT_LTO "Link-time optimisation of radiant_lib and the radiant executable" OFF)
if(RADIANT_LTO)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT _radiant_ipo OUTPUT _radiant_ipo_log LANGUAGES CXX)
  if(NOT _radiant_ipo)
    message(FATAL_ERROR "RADIANT_LTO=ON: ${CMAKE_CXX_COMPILER_ID} cannot link with LTO here: ${_radiant_ipo_log}")
  endif()
endif()

# One library holds all of radiant; the executable and the tests are thin.
file(GLOB_RECURSE RADIANT_LIB_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/src/core/*.cpp ${CMAKE_SOURCE_DIR}/src/accel/*.cpp
     ${CMAKE_SOURCE_DIR}/src/lights/*.cpp ${CMAKE_SOURCE_DIR}/src/bsdfs/*.cpp
     ${CMAKE_SOURCE_DIR}/src/samplers/*.cpp ${CMAKE_SOURCE_DIR}/src/integrators/*.cpp
     ${CMAKE_SOURCE_DIR}/src/io/*.cpp ${CMAKE_SOURCE_DIR}/src/scene/*.cpp
     ${CMAKE_SOURCE_DIR}/src/tools/*.cpp)
add_library(radiant_lib STATIC ${RADIANT_LIB_SOURCES})
target_link_libraries(radiant_lib PRIVATE CLI11::CLI11)
target_include_directories(radiant_lib PUBLIC ${CMAKE_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_compile_definitions(radiant_lib PUBLIC RADIANT_VERSION="${PROJECT_VERSION}"
                                              GLM_FORCE_XYZW_ONLY)
target_compile_options(radiant_lib PRIVATE -Wall -Wextra -Wno-unused-parameter)
# Embree and OpenEXR are radiant's own business (src/accel/, src/io/): the
# library's users see neither; a test or benchmark that calls one directly
# links it itself. OpenImageIO is only in the module radiant_oiio (below).
target_link_libraries(radiant_lib PUBLIC TBB::tbb nlohmann_json::nlohmann_json
                                  PRIVATE embree OpenEXR::OpenEXR tinyobjloader::tinyobjloader ${CMAKE_DL_LIBS})
if(RADIANT_FUZZ)
  # The library gets libFuzzer's coverage instrumentation; only the harnesses
  # link libFuzzer's main.
  target_compile_options(radiant_lib PRIVATE -fsanitize=fuzzer-no-link)
endif()

# radiant_oiio: every image format but EXR, through OpenImageIO, as a module
# radiant dlopen()s on first use (src/io/oiio_loader.cpp,
# docs/image_formats.md), so that starting radiant does not load
# OpenImageIO's ~250 shared libraries. Named radiant_oiio.so and put next
# to the executables; the library also knows this build path.
add_library(radiant_oiio MODULE src/oiio/oiio_module.cpp)
set_target_properties(radiant_oiio PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(radiant_oiio PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_compile_options(radiant_oiio PRIVATE -Wall -Wextra -Wno-unused-parameter)
target_link_libraries(radiant_oiio PRIVATE OpenImageIO::OpenImageIO)
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/io/oiio_loader.cpp PROPERTIES
    COMPILE_DEFINITIONS "RADIANT_OIIO_MODULE_PATH=\"$<TARGET_FILE:radiant_oiio>\"")
add_dependencies(radiant_lib radiant_oiio)

# The command line, shared by radiant and radiant-mpi.
add_library(radiant_cli OBJECT src/app/main.cpp src/app/render_command.cpp)
target_include_directories(radiant_cli PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(radiant_cli PRIVATE radiant_lib CLI11::CLI11)
add_executable(radiant src/app/radiant.cpp $<TARGET_OBJECTS:radiant_cli>)
target_include_directories(radiant PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(radiant PRIVATE radiant_lib CLI11::CLI11)
if(RADIANT_LTO)
  set_target_properties(radiant_lib radiant_cli radiant PROPERTIES INTERPROCEDURAL_OPTIMIZATION ON)
  # Whatever else links the library's LTO objects (radiant-mpi, tests,
  # benchmarks, fuzzers) links them through the link-time optimiser too:
  # clang's bitcode cannot be linked otherwise.
  target_link_options(radiant_lib INTERFACE ${CMAKE_CXX_COMPILE_OPTIONS_IPO})
endif()

# radiant-mpi: the same command line over the ranks of an MPI job
# (docs/scale_out.md). A second executable, so that a plain radiant neither
# links nor loads libmpi. Optional: without MPI the build leaves it out and
# the MPI tests skip.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  add_executable(radiant-mpi src/app/mpi_main.cpp src/app/mpi_comm.cpp src/app/mpi_job.cpp src/app/mpi_worker.cpp
                 $<TARGET_OBJECTS:radiant_cli>)
  target_include_directories(radiant-mpi PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(radiant-mpi PRIVATE radiant_lib CLI11::CLI11 MPI::MPI_CXX)
  target_compile_options(radiant-mpi PRIVATE -Wall -Wextra -Wno-unused-parameter)
else()
  message(STATUS "MPI not found (apt-get install openmpi-bin libopenmpi-dev): radiant-mpi is not built")
endif()

option(RADIANT_BUILD_TESTS "Build the test suite" ON)
if(RADIANT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB_RECURSE RADIANT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
  add_executable(radiant_tests ${RADIANT_TEST_SOURCES})
  target_include_directories(radiant_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/src)
  # tests/support/bare_embree.cpp also calls Embree itself (bare scenes
  # without RTC_SCENE_FLAG_ROBUST or with pinned kernels, for tests/accel/).
  target_link_libraries(radiant_tests PRIVATE radiant_lib OpenImageIO::OpenImageIO embree GTest::gtest GTest::gtest_main)
  target_compile_definitions(radiant_tests PRIVATE
      RADIANT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      RADIANT_BINARY="$<TARGET_FILE:radiant>")
  add_dependencies(radiant_tests radiant)
  if(MPI_CXX_FOUND)
    target_compile_definitions(radiant_tests PRIVATE RADIANT_MPI_BINARY="$<TARGET_FILE:radiant-mpi>"
                                                     RADIANT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
    add_dependencies(radiant_tests radiant-mpi)
  endif()
  # The default suite runs as a few GoogleTest shards (one process each: a
  # process start costs ~0.4 s of loading shared libraries, too much to pay
  # per test). Long statistical runs carry "Slow" in their name and run under
  # the label "slow".
  set(RADIANT_TEST_SHARDS 4)
  math(EXPR _last_shard "${RADIANT_TEST_SHARDS} - 1")
  foreach(_shard RANGE ${_last_shard})
    add_test(NAME unit_shard_${_shard} COMMAND radiant_tests --gtest_filter=-*Slow* --gtest_brief=1)
    set_tests_properties(unit_shard_${_shard} PROPERTIES LABELS "unit"
        ENVIRONMENT "GTEST_TOTAL_SHARDS=${RADIANT_TEST_SHARDS};GTEST_SHARD_INDEX=${_shard}")
  endforeach()
  # The floors of src/ point one way (tools/layers.txt, docs/layout.md).
  # RADIANT_LTO configures with this compiler and reaches exactly radiant's
  # targets (tools/check_lto.py; configures only, a few seconds).
  add_test(NAME lto_option COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/check_lto.py
           ${CMAKE_SOURCE_DIR} ${CMAKE_CXX_COMPILER})
  set_tests_properties(lto_option PROPERTIES LABELS "unit")
  add_test(NAME layering COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/check_layers.py ${CMAKE_SOURCE_DIR})
  set_tests_properties(layering PROPERTIES LABELS "unit")
  add_test(NAME slow_statistics COMMAND radiant_tests --gtest_filter=*Slow*)
  set_tests_properties(slow_statistics PROPERTIES LABELS "slow")
  # bench/ keeps its rooms: every Python driver imports bench/common.py and
  # byte-compiles (tools/check_bench.py; well under a second).
  find_program(RADIANT_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(RADIANT_PYTHON3)
    add_test(NAME bench_layout COMMAND ${RADIANT_PYTHON3} ${CMAKE_SOURCE_DIR}/tools/check_bench.py
             ${CMAKE_SOURCE_DIR}/bench)
    set_tests_properties(bench_layout PROPERTIES LABELS "unit")
  endif()
endif()

option(RADIANT_BUILD_BENCH "Build the benchmarks" ON)
if(RADIANT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  # bench/bench_main.cpp is the shared main; the benchmarks live in the rooms
  # micro/ (routines) and perf/ (ceiling and throughput), see docs/performance.md.
  file(GLOB RADIANT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp
       ${CMAKE_SOURCE_DIR}/bench/micro/*.cpp ${CMAKE_SOURCE_DIR}/bench/perf/*.cpp)
  add_executable(radiant_bench ${RADIANT_BENCH_SOURCES})
  target_include_directories(radiant_bench PRIVATE ${CMAKE_SOURCE_DIR}/src)
  # perf/ceiling_bench.cpp also calls Embree itself (the price of RTC_SCENE_FLAG_ROBUST).
  target_link_libraries(radiant_bench PRIVATE radiant_lib embree benchmark::benchmark)
  target_compile_definitions(radiant_bench PRIVATE RADIANT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

if(RADIANT_FUZZ)
  file(GLOB RADIANT_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/fuzz/*.cpp)
  foreach(_fuzz_src IN LISTS RADIANT_FUZZ_SOURCES)
    get_filename_component(_fuzz_name "${_fuzz_src}" NAME_WE)
    add_executable(${_fuzz_name} ${_fuzz_src})
    target_include_directories(${_fuzz_name} PRIVATE ${CMAKE_SOURCE_DIR}/src)
    target_compile_options(${_fuzz_name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${_fuzz_name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${_fuzz_name} PRIVATE radiant_lib)
  endforeach()
endif()
