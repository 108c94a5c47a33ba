// digihead_second_camera_copy SRC DST [SCALE [CROP_TOP [FIRST END]]]: the test suite's
// second-camera copy of a drive (writeSecondCameraCopy()) as a command, for
// measuring on drives kept outside the repository (docs/appearance.md,
// "Across cameras"). Defaults: scale 4/3, crop the top 48 rows, every frame
// (FIRST END: only frames FIRST … END − 1).
#include <iostream>
#include <string>

#include "test_support.h"

int main(int argc, char** argv) {
  if (argc < 3 || argc > 7 || argc == 6) {
    std::cerr << "usage: digihead_second_camera_copy SRC DST [SCALE [CROP_TOP [FIRST END]]]\n";
    return 2;
  }
  try {
    const double scale = argc > 3 ? std::stod(argv[3]) : 4.0 / 3.0;
    const int crop = argc > 4 ? std::stoi(argv[4]) : 48;
    const int first = argc > 6 ? std::stoi(argv[5]) : 0, end = argc > 6 ? std::stoi(argv[6]) : -1;
    const cv::Size size = digihead::test::writeSecondCameraCopy(argv[1], argv[2], scale, crop, first, end);
    std::cout << argv[2] << ": " << size.width << "x" << size.height << "\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
