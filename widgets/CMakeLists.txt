# digihead_widgets: the Qt side. Panes and canvases that show and edit core
# values, and the job runner that calls core off the GUI thread.
qt_add_library(digihead_widgets STATIC
  image_convert.cpp image_convert.h
  overlay_colors.h
  frame_view.cpp frame_view.h
  frame_loader.cpp frame_loader.h
  suggestion_loader.cpp suggestion_loader.h
  appearance_assistant.cpp appearance_assistant.h
  workbench_settings.cpp workbench_settings.h
  workbench_actions.cpp workbench_actions.h
  thread_priority.cpp thread_priority.h
  review_queue.cpp review_queue.h
  job_runner.cpp job_runner.h
  job_status_widget.cpp job_status_widget.h
  timeline_widget.cpp timeline_widget.h
  movement_frame_view.cpp movement_frame_view.h
  movement_pane.cpp movement_pane.h
  crayon_canvas.cpp crayon_canvas.h
  crayon_pane.cpp crayon_pane.h
  accel_pane.cpp accel_pane.h
  label_overlay.cpp label_overlay.h
  evaluate_pane.cpp evaluate_pane.h
  grids_pane.cpp grids_pane.h
  record_dialog.cpp record_dialog.h
  label_interop_dialog.cpp label_interop_dialog.h
  session/drive_session.cpp session/drive_session.h
  main_window.cpp main_window.h
  commands/movement_dot_command.cpp commands/movement_dot_command.h
  commands/mask_stroke_command.cpp commands/mask_stroke_command.h
)
set(digihead_icons
  accept cancel copy digihead dot eraser fill hide open redo safe save undo unsafe)
list(TRANSFORM digihead_icons PREPEND "${PROJECT_SOURCE_DIR}/resources/icons/")
list(TRANSFORM digihead_icons APPEND ".svg")
qt_add_resources(digihead_widgets "digihead_icons"
  PREFIX "/icons"
  BASE "${PROJECT_SOURCE_DIR}/resources/icons"
  FILES ${digihead_icons})
target_include_directories(digihead_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(digihead_widgets
  PUBLIC digihead_core Qt6::Widgets Qt6::Concurrent Qt6::Charts Qt6::Svg
  PRIVATE digihead_warnings)
