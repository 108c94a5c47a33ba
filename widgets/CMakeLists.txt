# digihead_widgets: the Qt side. Panes and canvases that show and edit core
# values, and the job runner that calls core off the GUI thread.
qt_add_library(digihead_widgets STATIC
  image_convert.cpp image_convert.h
  frame_view.cpp frame_view.h
  main_window.cpp main_window.h
)
target_include_directories(digihead_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(digihead_widgets
  PUBLIC digihead_core Qt6::Widgets Qt6::Concurrent
  PRIVATE digihead_warnings)
