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
find_package(OpenSSL REQUIRED)  # libcrypto: HMAC-SHA256 of webhook bodies (service/webhooks/webhook_signature.cc)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(NLopt REQUIRED)
find_package(ompl REQUIRED)

# ra_add_library(name SOURCES... DEPS...) — one library target per folder.
function(ra_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${RA_WARNINGS})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
endfunction()

# Hot numeric files (network, simulator inner loop) get -march=native when enabled.
function(ra_native_sources)
  if(RA_NATIVE)
    set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS "-march=native")
  endif()
endfunction()

foreach(dir common reward sim solvers mcts dqn baselines gate plots service cli)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(RA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RA_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
