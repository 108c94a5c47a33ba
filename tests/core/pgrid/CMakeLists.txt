target_sources(digihead_core_tests PRIVATE
  cli_annotate_shards_test.cpp
  cli_pgrid_test.cpp
  drive_annotation_test.cpp
  pgrid_set_test.cpp
  probability_grid_test.cpp
  grid_comparison_test.cpp
)
