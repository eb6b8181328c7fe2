cmake_minimum_required(VERSION 3.25)
project(pgolog VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(PGOLOG_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
if(PGOLOG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer targets (tests/fuzz, docs/fuzzing.md): clang only, everything
# instrumented for coverage and built with ASan + UBSan.
option(PGOLOG_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; use a build directory of its own)" OFF)
if(PGOLOG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PGOLOG_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Profile-guided optimisation (issue 10; bench/README.md "Session 10"):
# scripts/build.sh release builds an instrumented pgolog in build-pgo/
# (PGOLOG_PGO=generate), runs scripts/pgo-train.sh with it, then builds
# build/ with PGOLOG_PGO=use. The profile names are relative to each build
# directory (-fprofile-prefix-path), so the two directories share one
# profile. Only the code's layout and inlining change, never a result: the
# same source, ISO C++ (no contraction into FMA), no -ffast-math.
set(PGOLOG_PGO "off" CACHE STRING "profile-guided optimisation (GCC): off, generate or use")
set(PGOLOG_PGO_DIR "" CACHE PATH "the directory of the training runs' profiles (PGOLOG_PGO generate or use)")
if(NOT PGOLOG_PGO STREQUAL "off")
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    message(FATAL_ERROR "PGOLOG_PGO needs GCC")
  endif()
  if(NOT PGOLOG_PGO_DIR)
    message(FATAL_ERROR "PGOLOG_PGO=${PGOLOG_PGO} needs PGOLOG_PGO_DIR")
  endif()
  if(PGOLOG_PGO STREQUAL "generate")
    add_compile_options(-fprofile-generate=${PGOLOG_PGO_DIR} -fprofile-update=single
                        -fprofile-prefix-path=${CMAKE_BINARY_DIR})
    add_link_options(-fprofile-generate=${PGOLOG_PGO_DIR})
  elseif(PGOLOG_PGO STREQUAL "use")
    # Code no training run reached is optimised as without a profile
    # (-fprofile-partial-training); sources without one (the tests) are
    # compiled as usual; a profile older than its source is ignored.
    add_compile_options(-fprofile-use=${PGOLOG_PGO_DIR} -fprofile-partial-training
                        -fprofile-prefix-path=${CMAKE_BINARY_DIR} -Wno-missing-profile
                        -Wno-coverage-mismatch)
  else()
    message(FATAL_ERROR "PGOLOG_PGO is off, generate or use, not '${PGOLOG_PGO}'")
  endif()
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports a false -Wrestrict inside libstdc++ string code (GCC bug 105329).
  add_compile_options(-Wno-restrict)
endif()

# Start-up time (issue 10): the pgolog executable is linked statically by
# default, so that a run pays no dynamic loading and relocation of eleven
# shared libraries (about half of a short run's time; bench/README.md,
# "Start-up"). Sanitizer and fuzz builds link dynamically.
option(PGOLOG_STATIC "Link the pgolog executable statically" ON)
if(PGOLOG_SANITIZE OR PGOLOG_FUZZ)
  set(PGOLOG_STATIC OFF)
endif()
if(PGOLOG_STATIC)
  set(Boost_USE_STATIC_LIBS ON)
  add_compile_options(-ffunction-sections -fdata-sections)
endif()

find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
# Debian ships fmt as a shared library only: a static pgolog uses it header-only.
if(PGOLOG_STATIC)
  set(PGOLOG_FMT fmt::fmt-header-only)
else()
  set(PGOLOG_FMT fmt::fmt)
endif()
find_package(Threads REQUIRED)
find_package(Catch2 REQUIRED)
if(PGOLOG_STATIC)
  # The archives, with libedit's own dependencies (named for a static link).
  find_library(LIBEDIT_STATIC_LIBRARY NAMES libedit.a)
  find_library(LIBEDIT_TINFO_STATIC NAMES libtinfo.a libncurses.a)
  find_library(LIBEDIT_BSD_STATIC NAMES libbsd.a)
  find_library(LIBEDIT_MD_STATIC NAMES libmd.a)
  if(LIBEDIT_STATIC_LIBRARY AND LIBEDIT_TINFO_STATIC AND LIBEDIT_BSD_STATIC AND LIBEDIT_MD_STATIC)
    set(PGOLOG_LIBEDIT ${LIBEDIT_STATIC_LIBRARY} ${LIBEDIT_TINFO_STATIC} ${LIBEDIT_BSD_STATIC} ${LIBEDIT_MD_STATIC})
  endif()
else()
  find_library(LIBEDIT_LIBRARY NAMES edit)
  if(LIBEDIT_LIBRARY)
    set(PGOLOG_LIBEDIT ${LIBEDIT_LIBRARY})
  endif()
endif()
find_path(LIBEDIT_INCLUDE_DIR NAMES histedit.h)

# The prelude (stdlib/*.pg) is embedded in the binary as a string.
file(GLOB PGOLOG_STDLIB CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/stdlib/*.pg)
set(PRELUDE_CPP ${CMAKE_BINARY_DIR}/generated/prelude_text.cpp)
add_custom_command(
  OUTPUT ${PRELUDE_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${PRELUDE_CPP} -DSRC_DIR=${CMAKE_SOURCE_DIR}/stdlib
          -P ${CMAKE_SOURCE_DIR}/scripts/embed_stdlib.cmake
  DEPENDS ${PGOLOG_STDLIB} ${CMAKE_SOURCE_DIR}/scripts/embed_stdlib.cmake
  COMMENT "Embedding stdlib/*.pg")

# Support: sources, diagnostics, numbers (below everything else).
file(GLOB PGOLOG_SUPPORT_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/interpreter/support/*.cpp)
add_library(pgolog_support STATIC ${PGOLOG_SUPPORT_SRC})
target_include_directories(pgolog_support PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/interpreter)
target_link_libraries(pgolog_support PUBLIC Boost::boost)

# Grammar: X3 rules split across translation units (grammar/*.cpp).
file(GLOB PGOLOG_GRAMMAR_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/grammar/*.cpp)
add_library(pgolog_grammar STATIC ${PGOLOG_GRAMMAR_SRC})
target_link_libraries(pgolog_grammar PUBLIC pgolog_support)

file(GLOB_RECURSE PGOLOG_CORE_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/interpreter/*.cpp)
list(FILTER PGOLOG_CORE_SRC EXCLUDE REGEX "interpreter/(cli|support)/")
add_library(pgolog_core STATIC ${PGOLOG_CORE_SRC} ${PRELUDE_CPP})
target_include_directories(pgolog_core PUBLIC ${CMAKE_SOURCE_DIR}/interpreter ${CMAKE_SOURCE_DIR})
target_link_libraries(pgolog_core PUBLIC pgolog_grammar Boost::boost nlohmann_json::nlohmann_json ${PGOLOG_FMT} Threads::Threads)

file(GLOB PGOLOG_CLI_SRC CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/interpreter/cli/*.cpp)
add_executable(pgolog ${PGOLOG_CLI_SRC})
target_link_libraries(pgolog PRIVATE pgolog_core Boost::program_options)
if(PGOLOG_LIBEDIT AND LIBEDIT_INCLUDE_DIR)
  target_include_directories(pgolog PRIVATE ${LIBEDIT_INCLUDE_DIR})
  target_link_libraries(pgolog PRIVATE ${PGOLOG_LIBEDIT})
  target_compile_definitions(pgolog PRIVATE PGOLOG_HAVE_LIBEDIT=1)
endif()
if(PGOLOG_STATIC)
  # --gc-sections drops unreferenced sections (functions, with the flags
  # below), -z noseparate-code puts the code and the read-only data in one
  # segment: a short run touches fewer pages (bench/README.md, "Start-up").
  target_link_options(pgolog PRIVATE -static -Wl,--gc-sections -Wl,-z,noseparate-code)
endif()
target_compile_definitions(pgolog PRIVATE PGOLOG_VERSION="${PROJECT_VERSION}")

enable_testing()
add_subdirectory(tests)
if(PGOLOG_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
