target_sources(digihead_core_tests PRIVATE
  synth_annotation_test.cpp
  synth_drive_test.cpp
  synth_regions_test.cpp
  synth_truth_test.cpp
  synth_style_reproducible_test.cpp
  synth_suburb_test.cpp
  mip_texture_test.cpp
  scene_panel_test.cpp
  frame_renderer_test.cpp
  synth_test_scene.cpp
)
