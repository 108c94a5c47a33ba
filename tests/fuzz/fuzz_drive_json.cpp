// libFuzzer target: drive.json (Drive::open) and the frame pattern it names.
#include <filesystem>

#include "common/error.h"
#include "drive/drive.h"
#include "fuzz_support.h"

using namespace digihead;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path dir = fuzz::scratchDir() / "drive";
  static const bool made = std::filesystem::create_directories(dir / "frames") || true;
  (void)made;
  fuzz::writeInput("drive/drive.json", data, size);
  try {
    const Drive d = Drive::open(dir);
    (void)d.extra().dump();
    // Opening the frames parses the pattern; keep it inside the scratch drive
    // (a fuzzed pattern must not make the fuzzer scan the whole disk).
    const std::string& p = d.framesPattern();
    if (!p.empty() && p.find("..") == std::string::npos && p.front() != '/') (void)d.openFrames();
  } catch (const InputError&) {
  }
  return 0;
}
