digihead_stage_tests(bench
  pipeline_benchmark_test.cpp
)
