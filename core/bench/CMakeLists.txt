digihead_stage(bench STAGES eval annotate appearance pgrid movement drive common SOURCES
  peak_memory.cpp
  pipeline_benchmark.cpp
)
