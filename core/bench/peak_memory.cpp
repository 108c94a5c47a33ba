#include "bench/peak_memory.h"

#include <fstream>
#include <sstream>
#include <string>

namespace digihead {

namespace {

double statusKiB(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ":", 0) == 0) {
      std::istringstream s(line.substr(key.size() + 1));
      double kib = 0;
      s >> kib;
      return kib;
    }
  return 0;
}

}  // namespace

bool PeakMemory::reset() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

double PeakMemory::peakMiB() { return statusKiB("VmHWM") / 1024; }
double PeakMemory::currentMiB() { return statusKiB("VmRSS") / 1024; }

}  // namespace digihead
