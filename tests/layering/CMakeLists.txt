# The layering of core/ (docs/architecture.md): no stage includes a stage it
# does not link, no cycle, no Qt in core. The fixtures show the check fails.
set(check ${CMAKE_CURRENT_SOURCE_DIR}/check_stage_includes.cmake)
set(fixtures ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
add_test(NAME core_stage_layering
  COMMAND ${CMAKE_COMMAND} -DLAYERS=${PROJECT_BINARY_DIR}/core_stages.cmake
          "-DSOURCES=${PROJECT_SOURCE_DIR}/core;${PROJECT_SOURCE_DIR}/tests/core" -P ${check})
add_test(NAME core_stage_layering_finds_upward_include
  COMMAND ${CMAKE_COMMAND} -DLAYERS=${fixtures}/layers.cmake -DSOURCES=${fixtures}/upward/core -P ${check})
add_test(NAME core_stage_layering_finds_cycle
  COMMAND ${CMAKE_COMMAND} -DLAYERS=${fixtures}/cycle.cmake -DSOURCES=${fixtures}/cycle/core -P ${check})
add_test(NAME core_stage_layering_finds_qt
  COMMAND ${CMAKE_COMMAND} -DLAYERS=${fixtures}/layers.cmake -DSOURCES=${fixtures}/qt/core -P ${check})
set_tests_properties(core_stage_layering PROPERTIES LABELS core PASS_REGULAR_EXPRESSION "layering holds: 12 stages")
set_tests_properties(core_stage_layering_finds_upward_include PROPERTIES LABELS core
  PASS_REGULAR_EXPRESSION "drive/frames.h:2: stage drive includes movement/, which it does not link")
set_tests_properties(core_stage_layering_finds_cycle PROPERTIES LABELS core
  PASS_REGULAR_EXPRESSION "stage a links itself through: b;a \\(a cycle\\)")
set_tests_properties(core_stage_layering_finds_qt PROPERTIES LABELS core
  PASS_REGULAR_EXPRESSION "drive/frames.h:2: core includes Qt")
