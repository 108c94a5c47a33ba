// libFuzzer target: region masks (readRegionMask), with and without an expected size.
#include "common/error.h"
#include "drive/annotation_store.h"
#include "fuzz_support.h"

using namespace digihead;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = fuzz::writeInput("000001.png", data, size);
  try {
    (void)readRegionMask(path, cv::Size(32, 24));
  } catch (const InputError&) {
  }
  try {
    (void)readRegionMask(path);
  } catch (const InputError&) {
  }
  return 0;
}
