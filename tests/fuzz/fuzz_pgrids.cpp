// libFuzzer target: grid set files (PGridSet::load), then use of what loaded.
#include "common/error.h"
#include "fuzz_support.h"
#include "pgrid/pgrid_set.h"

using namespace digihead;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = fuzz::writeInput("input.pgrids", data, size);
  try {
    const PGridSet set = PGridSet::load(path);
    // What a loaded set is used for must not crash either.
    for (int i = 0; i < set.classifier().classCount(); ++i) (void)set.effectiveCells(set.classifier().fromIndex(i), 5);
  } catch (const InputError&) {
  }
  return 0;
}
