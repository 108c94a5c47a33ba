target_sources(digihead_core_tests PRIVATE
  cli_pgrid_test.cpp
  drive_annotation_test.cpp
  pgrid_set_test.cpp
  probability_grid_test.cpp
)
