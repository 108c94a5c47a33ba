# digihead_widgets: the Qt side. Panes and canvases that show and edit core
# values, and the job runner that calls core off the GUI thread.
qt_add_library(digihead_widgets STATIC
  # The open drive and what is known about it (detection, auto-annotations, the assist model).
  session/drive_session.cpp session/drive_session.h
  session/mask_propagation_run.cpp session/mask_propagation_run.h
  session/review_queue.cpp session/review_queue.h
  session/appearance_assistant.cpp session/appearance_assistant.h
  # The tabs and the dock, one per kind of work.
  panes/movement_pane.cpp panes/movement_pane.h
  panes/crayon_pane.cpp panes/crayon_pane.h
  panes/grids_pane.cpp panes/grids_pane.h
  panes/evaluate_pane.cpp panes/evaluate_pane.h
  panes/accel_pane.cpp panes/accel_pane.h
  # What the panes are built from: frame views, the crayon canvas, overlays, the timeline.
  views/image_convert.cpp views/image_convert.h
  views/overlay_colors.h
  views/counted_text.h
  views/frame_view.cpp views/frame_view.h
  views/movement_frame_view.cpp views/movement_frame_view.h
  views/crayon_canvas.cpp views/crayon_canvas.h
  views/label_overlay.cpp views/label_overlay.h
  views/timeline_widget.cpp views/timeline_widget.h
  # Work off the GUI thread.
  jobs/job_runner.cpp jobs/job_runner.h
  jobs/job_status_widget.cpp jobs/job_status_widget.h
  jobs/frame_loader.cpp jobs/frame_loader.h
  jobs/suggestion_loader.cpp jobs/suggestion_loader.h
  jobs/thread_priority.cpp jobs/thread_priority.h
  # The window's actions and the user's settings; the dialogs.
  actions/workbench_actions.cpp actions/workbench_actions.h
  actions/workbench_settings.cpp actions/workbench_settings.h
  dialogs/record_dialog.cpp dialogs/record_dialog.h
  dialogs/label_interop_dialog.cpp dialogs/label_interop_dialog.h
  dialogs/shortcut_sheet.cpp dialogs/shortcut_sheet.h
  # One undo command per user action.
  commands/movement_dot_command.cpp commands/movement_dot_command.h
  commands/mask_stroke_command.cpp commands/mask_stroke_command.h
  main_window.cpp main_window.h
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
