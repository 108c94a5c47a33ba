// libFuzzer target: the CSV loaders (CsvTable, accel.csv, movement.csv).
#include <string>

#include "common/error.h"
#include "drive/accel_stream.h"
#include "drive/annotation_store.h"
#include "drive/csv_table.h"
#include "fuzz_support.h"

using namespace digihead;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const CsvTable t = CsvTable::parse(text, "fuzz.csv");
    for (std::size_t r = 0; r < t.rowCount(); ++r)
      for (int c = 0; c < static_cast<int>(t.header().size()); ++c) {
        try {
          (void)t.number(r, c);
        } catch (const InputError&) {
        }
        try {
          (void)t.integer(r, c);
        } catch (const InputError&) {
        }
      }
  } catch (const InputError&) {
  }
  const auto path = fuzz::writeInput("input.csv", data, size);
  try {
    const AccelStream s = AccelStream::read(path);
    if (!s.samples().empty()) (void)s.perFrame(s.samples().front().frame, s.samples().front().frame + 50);
  } catch (const InputError&) {
  }
  try {
    (void)MovementDots::read(path, cv::Size(640, 480));
  } catch (const InputError&) {
  }
  return 0;
}
