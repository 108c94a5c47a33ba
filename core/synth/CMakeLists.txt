target_sources(digihead_core PRIVATE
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
