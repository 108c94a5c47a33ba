target_sources(digihead_core_tests PRIVATE
  cli_interop_test.cpp
  coco_rle_test.cpp
  image_folder_import_test.cpp
  label_classes_test.cpp
  label_round_trip_test.cpp
  labelme_shapes_test.cpp
  palette_png_test.cpp
)

# Every JSON file the CLI exports validates against the format's schema
# (tests/schemas/*.schema.json), checked by python3's jsonschema on a small
# generated drive. Registered only where python3 and jsonschema exist.
find_package(Python3 COMPONENTS Interpreter)
set(digihead_has_jsonschema FALSE)
if(Python3_Interpreter_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import jsonschema" RESULT_VARIABLE digihead_jsonschema_rc
                  OUTPUT_QUIET ERROR_QUIET)
  if(digihead_jsonschema_rc EQUAL 0)
    set(digihead_has_jsonschema TRUE)
  endif()
endif()
if(digihead_has_jsonschema)
  add_test(NAME interop_exports_match_schemas
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/schemas/validate_exports.py
                   $<TARGET_FILE:digihead-cli> ${PROJECT_SOURCE_DIR}/tests/schemas ${CMAKE_CURRENT_BINARY_DIR}/schema_check)
  set_tests_properties(interop_exports_match_schemas PROPERTIES LABELS core)
else()
  message(STATUS "interop_exports_match_schemas NOT registered: needs python3 with jsonschema (Debian: python3-jsonschema)")
endif()
