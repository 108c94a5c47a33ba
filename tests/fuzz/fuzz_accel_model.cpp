// libFuzzer target: accelerometer model files (AccelModel::load), then one estimate.
#include <vector>

#include "accel/accel_model.h"
#include "common/error.h"
#include "fuzz_support.h"

using namespace digihead;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = fuzz::writeInput("model.json", data, size);
  try {
    const AccelModel m = AccelModel::load(path);
    const std::vector<double> row(AccelFeatures(AccelFeatures::Options{m.options().features.wide}).count(), 0.5);
    (void)m.estimate(0, row, 640);
  } catch (const InputError&) {
  }
  return 0;
}
