# The base of every stage: errors, progress, parallel loops, fold assignment.
# It carries the core's third-party libraries and include root for all above it.
digihead_stage(common SOURCES
  cross_validation.cpp
  error.cpp
  frame_range.cpp
  image_allocator.cpp
  opencv_threads.cpp
  parallel_items.cpp
)
target_include_directories(digihead_common PUBLIC ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(digihead_common
  PUBLIC ${OpenCV_LIBS} Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads TBB::tbb)
target_compile_features(digihead_common PUBLIC cxx_std_20)
