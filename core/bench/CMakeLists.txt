digihead_stage(bench STAGES appearance eval pgrid movement drive common SOURCES
  peak_memory.cpp
  pipeline_benchmark.cpp
)
