target_sources(digihead_core PRIVATE
  error.cpp
  image_allocator.cpp
  opencv_threads.cpp
  parallel_items.cpp
)
