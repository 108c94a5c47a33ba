digihead_stage_tests(interop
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
# The first python3 that imports jsonschema: the one on PATH (which may be a
# pyenv or venv without it), else Debian's, where python3-jsonschema installs.
find_package(Python3 COMPONENTS Interpreter)
set(digihead_has_jsonschema FALSE)
foreach(candidate ${Python3_EXECUTABLE} /usr/bin/python3)
  if(NOT digihead_has_jsonschema AND EXISTS "${candidate}")
    execute_process(COMMAND ${candidate} -c "import jsonschema" RESULT_VARIABLE digihead_jsonschema_rc OUTPUT_QUIET ERROR_QUIET)
    if(digihead_jsonschema_rc EQUAL 0)
      set(digihead_has_jsonschema TRUE)
      set(digihead_schema_python ${candidate})
    endif()
  endif()
endforeach()
if(digihead_has_jsonschema)
  add_test(NAME interop_exports_match_schemas
           COMMAND ${digihead_schema_python} ${PROJECT_SOURCE_DIR}/tests/schemas/validate_exports.py
                   $<TARGET_FILE:digihead-cli> ${PROJECT_SOURCE_DIR}/tests/schemas ${CMAKE_CURRENT_BINARY_DIR}/schema_check)
  set_tests_properties(interop_exports_match_schemas PROPERTIES LABELS core)
else()
  message(STATUS "interop_exports_match_schemas NOT registered: needs python3 with jsonschema (Debian: python3-jsonschema)")
endif()
