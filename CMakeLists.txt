cmake_minimum_required(VERSION 3.25)
project(rewardaudit VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RA_NATIVE "Compile hot numeric code with -march=native (AVX2/FMA)" ON)
option(RA_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(RA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RA_BUILD_BENCH "Build the Google Benchmark programs" ON)

# Our own code compiles warning-free with these; third-party headers are SYSTEM.
set(RA_WARNINGS -Wall -Wextra -Wpedantic)
# GCC 12 reports -Wrestrict and -Wmaybe-uninitialized inside libstdc++'s char_traits,
# nlohmann::json and the AVX-512 intrinsics headers when they are inlined into our files
# (known false positives, gone in GCC 13); they say nothing about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND RA_WARNINGS -Wno-restrict -Wno-maybe-uninitialized)
endif()

if(RA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)  # HMAC-SHA256 of webhook bodies, TLS of https webhooks (service/webhooks/)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# The shared store and queue (service/store/postgres/): libpq from libpq-dev.
pkg_check_modules(PQ REQUIRED IMPORTED_TARGET libpq)
find_package(NLopt REQUIRED)
find_package(ompl REQUIRED)

# Layering (docs/architecture.md): a target sees its own folder and the folders of the
# targets it links, nothing else. Includes are spelled from the top ("sim/track.h"), so
# each folder gets an include root of its own in the build tree, include/<target>/<folder>
# → the source folder; a target's root is PUBLIC and so reaches exactly the targets that
# link it. A wrong-way include ("sim/" including "mcts/…") finds no file and fails to
# compile; scripts/check-layering names the line.
function(ra_include_root target)
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  set(root ${PROJECT_BINARY_DIR}/include/${target})
  get_filename_component(parent ${root}/${folder} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${root}/${folder} SYMBOLIC)
  set(RA_INCLUDE_ROOT ${root} PARENT_SCOPE)
endfunction()

# Unity builds (docs/build.md): a target's sources compiled eight to a translation unit, so
# the headers they share (nlohmann/json, fmt, CLI11, Eigen, GoogleTest) are parsed and their
# inline code generated once per batch instead of once per file: six CLI commands took
# 12.8 CPU-s together against 56 CPU-s apart. Off (-DRA_UNITY=OFF) compiles each file on its
# own, the check that every file includes what it uses.
option(RA_UNITY "Compile each target's sources in batches (unity build)" ON)
if(RA_UNITY AND NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
if(CMAKE_UNITY_BUILD)
  # A class of a .cc file holding a member of that file's anonymous-namespace type is fine
  # in its own translation unit; included into a batch, GCC takes the file for a header
  # and warns (-Wsubobject-linkage), though no other translation unit can see the class.
  list(APPEND RA_WARNINGS -Wno-subobject-linkage)
endif()
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8 CACHE STRING "Sources per unity translation unit")
# ra_unity_alone(files...): files keeping helpers whose names another file of the target
# keeps too, in an anonymous namespace: compiled on their own (a unity batch is one
# translation unit, and one anonymous namespace).
function(ra_unity_alone)
  set_source_files_properties(${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endfunction()

# Precompiled headers: parsing the standard library, nlohmann/json, fmt and Eigen is more
# than half of a typical translation unit's compile time here (-ftime-report on
# experiments/ladder_study.cc: 56% parsing, 13% deferred instantiation), and nearly every
# file reaches json through config_fields.h. Each target compiles them once (docs/build.md).
option(RA_PCH "Precompile the heavy third-party headers per target" ON)
set(RA_PCH_HEADERS <algorithm> <array> <cmath> <cstdint> <expected> <functional> <map> <memory>
  <optional> <string> <string_view> <unordered_map> <utility> <vector>
  <nlohmann/json.hpp> <fmt/format.h>)
# ra_precompile(target [headers...]): the common set plus a target's own heavy headers;
# Eigen for every target that links a module above ra_common (ra_reward links Eigen, so
# they all see it).
function(ra_precompile target)
  if(NOT RA_PCH)
    return()
  endif()
  set(headers ${RA_PCH_HEADERS} ${ARGN})
  get_target_property(links ${target} LINK_LIBRARIES)
  foreach(lib IN LISTS links)
    if(lib STREQUAL "Eigen3::Eigen" OR (lib MATCHES "^ra_" AND NOT lib MATCHES "^ra_(common|dashboard)$"))
      list(APPEND headers <Eigen/Core>)
      break()
    endif()
  endforeach()
  # Targets with the same header set share one precompiled header (the first one compiles
  # it): 34 targets, 7 sets. Their compile options agree where a header is concerned (the
  # same flags and warnings; definitions that differ, such as spdlog's, name no precompiled
  # header), so GCC accepts the shared .gch (-Winvalid-pch says so when not).
  string(MD5 key "${headers}")
  get_property(host GLOBAL PROPERTY RA_PCH_HOST_${key})
  if(host)
    target_precompile_headers(${target} REUSE_FROM ${host})
  else()
    set_property(GLOBAL PROPERTY RA_PCH_HOST_${key} ${target})
    target_precompile_headers(${target} PRIVATE ${headers})
  endif()
  # Code inlined from a precompiled libstdc++ header loses its system-header status (it is
  # included "from <command-line>"), so GCC 12's known false positives in std::string's
  # memcpy (GCC PR 105651, e.g. `std::string&& + const char*`) surface as warnings in every
  # target; without RA_PCH they stay silent. Real out-of-bounds writes are ASan's to find.
  target_compile_options(${target} PRIVATE -Wno-array-bounds -Wno-stringop-overflow -Wno-stringop-overread)
endfunction()

# ra_add_library(name SOURCES... DEPS... PCH...) — one library target per folder; PCH
# names heavy headers of its own to precompile beside the common set.
function(ra_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PCH" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  ra_include_root(${name})
  target_include_directories(${name} PUBLIC ${RA_INCLUDE_ROOT})
  target_compile_options(${name} PRIVATE ${RA_WARNINGS})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  ra_precompile(${name} ${ARG_PCH})
endfunction()

# Hot numeric files (network, simulator inner loop) get -march=native when enabled; a
# header precompiled without it cannot be used with it, so they parse their headers.
function(ra_native_sources)
  if(RA_NATIVE)
    set(native_options -march=native)
    if(RA_SANITIZE)
      # At the sanitizer tree's -O1, GCC 12 reports the deliberately undefined register of
      # AVX-512's _mm512_undefined_ps (reached through Eigen's packet transpose) as
      # "used uninitialized" (GCC PR 105593, fixed in GCC 13); the Release tree keeps the
      # warning and shows none.
      list(APPEND native_options -Wno-uninitialized)
    endif()
    set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS "${native_options}"
      SKIP_PRECOMPILE_HEADERS ON)
  endif()
endfunction()

# Keep Eigen's ABI identical to the plain x86-64 build everywhere (Eigen's documented way
# to mix AVX and non-AVX code): with -march=native Eigen would otherwise align to 64 bytes
# and use a hand-made aligned malloc/free, while other translation units use std::malloc
# with 16 — and the linker keeps one copy of those inline functions for the whole program.
# AVX loads are then unaligned, which costs nothing measurable on these CPUs.
# Every target, not only the DQN's: the simulator's and the planner's native files include
# Eigen too, and targets sharing one precompiled header must agree on it.
add_compile_definitions(EIGEN_MAX_ALIGN_BYTES=16)

# Lowest layer first (docs/architecture.md).
foreach(dir common reward sim solvers mcts dqn learnability baselines analysis gate plots experiments service cli)
  add_subdirectory(${dir})
endforeach()

# Install rules and the Debian package with its systemd unit (docs/operations.md).
add_subdirectory(deploy)

if(RA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
