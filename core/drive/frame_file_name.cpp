#include "drive/frame_file_name.h"

#include <cstdio>

namespace digihead {

std::string frameFileName(int frame, std::string_view extension) {
  char number[16];
  std::snprintf(number, sizeof number, "%06d", frame);
  std::string name(number);
  name += '.';
  name += extension;
  return name;
}

}  // namespace digihead
