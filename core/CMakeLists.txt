# digihead_core: every algorithm of the workbench. OpenCV, Eigen and small
# header libraries only — never Qt (widgets/ depends on us, not the reverse).
# Each concern's folder lists its own sources (target_sources).
add_library(digihead_core STATIC)
target_include_directories(digihead_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(digihead_core
  PUBLIC ${OpenCV_LIBS} Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads TBB::tbb
  PRIVATE digihead_warnings)
target_compile_features(digihead_core PUBLIC cxx_std_20)

add_subdirectory(common)
add_subdirectory(drive)
add_subdirectory(interop)
add_subdirectory(movement)
add_subdirectory(synth)
add_subdirectory(eval)
add_subdirectory(accel)
add_subdirectory(pgrid)
add_subdirectory(record)
add_subdirectory(bench)
add_subdirectory(appearance)
