# Unit tests (Catch2 v2) and golden tests (whole .pg programs).
file(GLOB_RECURSE PGOLOG_UNIT_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
# The REPL's pure parts are tested too (the rest of cli/ is tested whole):
# display, clause bookkeeping, model changes, history, project(P, Options),
# the messages in the REPL's words.
set(PGOLOG_REPL_PURE_SRC display clauses model_change history project_options output)
list(TRANSFORM PGOLOG_REPL_PURE_SRC PREPEND ${CMAKE_SOURCE_DIR}/interpreter/cli/repl_)
list(TRANSFORM PGOLOG_REPL_PURE_SRC APPEND .cpp)
# And the printer of run's events (its JSON lines and when it flushes).
list(APPEND PGOLOG_REPL_PURE_SRC ${CMAKE_SOURCE_DIR}/interpreter/cli/run_output.cpp
     ${CMAKE_SOURCE_DIR}/interpreter/cli/json_number.cpp)
add_executable(unit_tests ${PGOLOG_UNIT_SRC} ${PGOLOG_REPL_PURE_SRC})
target_link_libraries(unit_tests PRIVATE pgolog_core Catch2::Catch2)
include(Catch)
# catch_discover_tests flattens list-valued properties (LABELS "fast;unit"
# would keep only "fast"), so the labels are set by a second CTest include
# that runs after the discovered tests are defined.
catch_discover_tests(unit_tests TEST_PREFIX "unit:" TEST_LIST PGOLOG_UNIT_TESTS PROPERTIES TIMEOUT 600)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/unit_labels.cmake
     "set_tests_properties(\${PGOLOG_UNIT_TESTS} PROPERTIES LABELS \"fast;unit\")\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/unit_labels.cmake)

# Golden tests: one CTest case per tests/golden/**/*.pg file.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
file(GLOB_RECURSE PGOLOG_GOLDEN CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/golden/*.pg)
foreach(g ${PGOLOG_GOLDEN})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR}/golden ${g})
  add_test(NAME "golden:${rel}"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/golden_runner.py $<TARGET_FILE:pgolog> tests/golden/${rel}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties("golden:${rel}" PROPERTIES LABELS "fast;golden" TIMEOUT 120)
endforeach()

# Script tests (REPL sessions, environments, statistics): tests/scripts/*.sh
file(GLOB PGOLOG_SCRIPT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/*.sh)
foreach(s ${PGOLOG_SCRIPT_TESTS})
  get_filename_component(name ${s} NAME_WE)
  add_test(NAME "script:${name}" COMMAND bash ${s} $<TARGET_FILE:pgolog> WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties("script:${name}" PROPERTIES LABELS "script" TIMEOUT 300)
endforeach()
