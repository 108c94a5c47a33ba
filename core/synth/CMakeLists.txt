digihead_stage(synth STAGES drive common SOURCES
  accel_simulator.cpp
  annotation_simulator.cpp
  frame_renderer.cpp
  mip_texture.cpp
  oncoming_traffic.cpp
  preview_montage.cpp
  route.cpp
  route_index.cpp
  scene_panel.cpp
  synth_options.cpp
  synth_world.cpp
  synthetic_drive.cpp
  texture_bank.cpp
  truth_movement.cpp
  vehicle_trajectory.cpp
)

# The renderer's per-pixel sqrt and friends never need errno; without this
# flag GCC keeps a check and a library call beside each one (+1–5 %). It
# changes no computed value.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(frame_renderer.cpp scene_panel.cpp mip_texture.cpp synth_world.cpp
    PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
endif()
