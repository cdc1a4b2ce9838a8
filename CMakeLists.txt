# lf — Leader–Follower interactive motion generation in LibTorch.
# One target per lf/ module (lf::core, lf::io, ...), each linking only what docs/design.md allows.
cmake_minimum_required(VERSION 3.18)
project(lf VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LF_BUILD_TESTS "lf: build the test suite" ON)
option(LF_BUILD_APPS "lf: build the lf CLI and benchmark apps" ON)
option(LF_WARNINGS_AS_ERRORS "lf: treat compiler warnings as errors (CI)" OFF)
set(LF_WITH_OPENCV "AUTO" CACHE STRING "lf: build lf::render with OpenCV (AUTO, ON, OFF)")
option(LF_USE_PCH "lf: precompile <torch/torch.h> once and reuse it in every target" ON)
option(LF_UNITY_BUILD "lf: compile each target's sources in batches (unity build; LibTorch's headers are parsed and their inline code generated once per batch)" ON)
set(LF_UNITY_BATCH_SIZE 16 CACHE STRING "lf: sources per unity batch (0 = one batch per target)")
set(LF_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "lf: the shared folder (goldens, real mocap) read by tests; never copied into the repo")

include(third_party/dependencies.cmake)

# Sanitizers (docs/building.md "Sanitizers and fuzzing"): LF_SANITIZE=ON builds everything with
# ASan + UBSan (scripts/sanitize.sh runs the suite); LF_FUZZ=ON (clang) adds the libFuzzer targets
# of fuzz/ and instruments the libraries for them (scripts/fuzz.sh).
option(LF_SANITIZE "lf: build with -fsanitize=address,undefined" OFF)
option(LF_FUZZ "lf: build the libFuzzer targets in fuzz/ (clang)" OFF)
if(LF_SANITIZE OR LF_FUZZ)
  # vptr checks need the typeinfo of every polymorphic libtorch class, which libtorch does not export.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()
if(LF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "lf: LF_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# ---- helpers --------------------------------------------------------------------------------
set(LF_WARNING_FLAGS -Wall -Wextra -Wno-unused-parameter)
if(LF_WARNINGS_AS_ERRORS)
  list(APPEND LF_WARNING_FLAGS -Werror)
endif()
if(LF_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # A unity batch #includes each source, so GCC sees a test fixture in an anonymous namespace
  # "in a header" and warns; every source is still its own file as far as linkage goes.
  list(APPEND LF_WARNING_FLAGS -Wno-subobject-linkage)
endif()

if(LF_USE_PCH)
  # One precompiled <torch/torch.h> shared by every lf target (REUSE_FROM), so a clean build on
  # two cores parses the LibTorch headers once instead of once per translation unit.
  add_library(lf_pch OBJECT third_party/pch.cpp)
  target_link_libraries(lf_pch PUBLIC lf_torch lf_fmt)
  target_compile_options(lf_pch PRIVATE ${LF_WARNING_FLAGS})
  target_precompile_headers(lf_pch PRIVATE <torch/torch.h> <fmt/format.h> <string> <vector>)
  set_target_properties(lf_pch PROPERTIES POSITION_INDEPENDENT_CODE OFF)
endif()

# lf_target_defaults(<target>): standard flags, include root, PCH reuse.
function(lf_target_defaults target)
  target_compile_options(${target} PRIVATE ${LF_WARNING_FLAGS})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  target_compile_definitions(${target} PRIVATE LF_VERSION="${PROJECT_VERSION}")
  if(LF_USE_PCH)
    target_precompile_headers(${target} REUSE_FROM lf_pch)
  endif()
  if(LF_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${LF_UNITY_BATCH_SIZE})
  endif()
endfunction()

# lf_add_library(<name> SOURCES ... DEPS ...): creates lf_<name> with alias lf::<name>.
function(lf_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(lf_${name} STATIC ${ARG_SOURCES})
  add_library(lf::${name} ALIAS lf_${name})
  target_link_libraries(lf_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  lf_target_defaults(lf_${name})
endfunction()

# ---- modules (dependency order; see docs/design.md) ------------------------------------------
foreach(mod core kernels dist io motion text model diffusion data guidance eval render train experiment)
  if(EXISTS ${PROJECT_SOURCE_DIR}/lf/${mod}/CMakeLists.txt)
    add_subdirectory(lf/${mod})
  endif()
endforeach()

if(LF_BUILD_APPS AND EXISTS ${PROJECT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()

if(LF_FUZZ)
  add_subdirectory(fuzz)
endif()

if(LF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
