# Label formats of other tools (COCO, CVAT, Pascal VOC, Cityscapes, labelme,
# CamVid): export of DigiHead's region masks and import of other tools'
# labels. Uses common/ and drive/ only. libpng writes and reads the
# palette PNGs that OpenCV cannot.
find_package(PNG REQUIRED)
digihead_stage(interop STAGES drive common SOURCES
  coco_rle.cpp
  image_folder_import.cpp
  label_classes.cpp
  label_export.cpp
  label_format.cpp
  label_import.cpp
  labelme_shapes.cpp
  palette_png.cpp
  staged_output.cpp
)
target_link_libraries(digihead_interop PRIVATE PNG::PNG)
