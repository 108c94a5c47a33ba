#include "synth/accel_simulator.h"

#include <algorithm>
#include <cmath>

#include "synth/synth_random.h"

namespace digihead {

AccelStream simulateAccelerometer(const std::vector<AccelTruth>& truth, const std::vector<VehicleFrame>& frames, double fps,
                                  std::uint64_t seed, const AccelSensorModel& m) {
  AccelStream out;
  out.setExtraColumns({"longitudinal"});
  if (truth.empty() || frames.empty()) return out;
  SynthRandom r(seed, 0xACC);
  const double rate = fps * m.rateRatio * (1 + r.uniform(-m.clockDrift, m.clockDrift));
  const double biasLat = r.uniform(-m.maxBias, m.maxBias), biasLong = r.uniform(-m.maxBias, m.maxBias);
  const double tEnd = frames.back().time + 0.5 / fps;
  const double dtTruth = truth.size() > 1 ? truth[1].time - truth[0].time : 1.0 / fps;
  struct Sample { double t; double lat, lon; };
  std::vector<Sample> samples;
  const double t0 = r.uniform(0, 1.0 / rate);
  for (int j = 0;; ++j) {
    const double nominal = t0 + j / rate;
    if (nominal > tEnd) break;
    double t = nominal + r.normal(0, m.jitterFrames / fps);
    if (r.chance(0.03)) t += 1.0 / fps;  // a serial-link stall delays a reading by a frame
    t = std::clamp(t, 0.0, tEnd);
    const double f = t / dtTruth;
    const std::size_t i = std::min(truth.size() - 2, static_cast<std::size_t>(f));
    const double w = std::clamp(f - static_cast<double>(i), 0.0, 1.0);
    const double lat = truth[i].lateral * (1 - w) + truth[i + 1].lateral * w;
    const double lon = truth[i].longitudinal * (1 - w) + truth[i + 1].longitudinal * w;
    const std::size_t fi = std::min(frames.size() - 1, static_cast<std::size_t>(t * fps));
    const double vib = m.vibrationBase + m.vibrationPerSpeed * frames[fi].speed;
    Sample s;
    s.t = t;
    s.lat = lat + biasLat + r.normal(0, m.noise) + r.normal(0, vib);
    s.lon = lon + biasLong + r.normal(0, m.noise) + r.normal(0, vib);
    samples.push_back(s);
  }
  std::stable_sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.t < b.t; });
  auto quant = [&](double v) { return std::round(v / m.quantum) * m.quantum; };
  for (const Sample& s : samples) {
    AccelSample a;
    a.frame = std::min(static_cast<int>(frames.size()) - 1, static_cast<int>(std::floor(s.t * fps + 1e-9)));
    a.lateral = quant(s.lat);
    a.extras = {quant(s.lon)};
    out.append(a);
  }
  return out;
}

}  // namespace digihead
