digihead_stage_tests(pgrid
  class_source_test.cpp
  cli_pgrid_test.cpp
  pgrid_set_test.cpp
  probability_grid_test.cpp
  grid_comparison_test.cpp
)
