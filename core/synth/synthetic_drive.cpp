#include "synth/synthetic_drive.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include "common/error.h"
#include "common/parallel_items.h"
#include "drive/annotation_store.h"
#include "drive/atomic_file.h"
#include "drive/drive.h"
#include "drive/frame_file_name.h"
#include "drive/number_format.h"
#include "synth/accel_simulator.h"
#include "synth/annotation_simulator.h"
#include "synth/camera_pose.h"
#include "synth/frame_renderer.h"
#include "synth/oncoming_traffic.h"
#include "synth/synth_random.h"
#include "synth/synth_world.h"
#include "synth/truth_movement.h"
#include "synth/vehicle_trajectory.h"

namespace digihead {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr double kLead = 600;  // route before the drive, so a reverse drive has road ahead

Route makeRoute(SynthStyle style, std::uint64_t seed, double length) {
  if (isStreetGrid(style)) return Route::city(seed, length, SynthWorld::gridFor(style), SynthWorld::roadFor(style));
  return Route::mountain(seed, length);
}

struct TruthRow {
  bool present = false;
  MovementDot dot;
};

}  // namespace

SynthReport generateSyntheticDrive(const SynthOptions& o, const fs::path& outDir, const JobControl& job, const SynthRun& run) {
  o.validate();
  const auto t0 = Clock::now();
  SynthReport rep;
  rep.frames = o.frames;
  const std::uint64_t routeSeed = o.effectiveRouteSeed();
  const CameraIntrinsics k = CameraIntrinsics::fromFov(o.size, o.fovDeg);

  // Size the route so that both directions of the same road fit: the forward
  // drive starts kLead metres in; the reverse drive starts where the forward
  // one ends. Generation is sequential, so a longer route keeps the same start.
  SynthOptions fwd = o, rev = o;
  fwd.reverse = false;
  rev.reverse = true;
  double length = kLead + o.frames / o.fps * 18 + 800, lead = kLead, qF = 0;
  Route route = makeRoute(o.style, routeSeed, length);
  for (int attempt = 0; attempt < 8; ++attempt) {
    qF = VehicleTrajectory::distanceCovered(route, o.style, fwd, lead);
    const double qR = VehicleTrajectory::distanceCovered(route, o.style, rev, lead + qF);
    const double needLead = std::max(kLead, qR - qF + kLead);
    if (needLead > lead) { lead = needLead; continue; }
    if (lead + qF + 500 <= route.length()) break;
    length = lead + qF * 1.3 + 900;
    route = makeRoute(o.style, routeSeed, length);
  }
  const double sStart = o.reverse ? lead + qF : lead;
  const double sLo = std::max(0.0, lead - 400), sHi = lead + qF + 400;
  const SynthWorld world(o.style, routeSeed, std::move(route), sLo, sHi, o.conditions);
  const VehicleTrajectory trajectory(world, o, k, sStart);
  const auto& frames = trajectory.frames();
  const OncomingTraffic traffic(world, o, frames);
  rep.distanceMetres = frames.back().travelled;

  // Turning, as a person annotating the video would judge it: the yaw over
  // the lag moves the view by at least half the centre band; a few frames
  // around each turn count too.
  const int N = o.frames, lag = o.movementLag;
  const double band = 10.0 * o.size.width / 640.0;
  std::vector<char> turning(static_cast<std::size_t>(N), 0), annotated(static_cast<std::size_t>(N), 0);
  for (int t = lag; t < N; ++t) {
    const double dyaw = std::remainder(frames[static_cast<std::size_t>(t)].camera.yaw() - frames[static_cast<std::size_t>(t - lag)].camera.yaw(), 2 * M_PI);
    if (std::abs(k.fx * std::tan(dyaw)) >= band)
      for (int u = std::max(0, t - 10); u <= std::min(N - 1, t + 10); ++u) turning[static_cast<std::size_t>(u)] = 1;
  }
  for (int t = 0; t < N; ++t) annotated[static_cast<std::size_t>(t)] = isAnnotatedFrame(t, turning[static_cast<std::size_t>(t)] != 0, lag);
  rep.planSeconds = since(t0);

  const AnnotationStore truthStore(outDir / "truth"), handStore(outDir / "annotations");
  if (run.writeFiles) {
    std::error_code ec;
    for (const fs::path& d : {outDir / "frames", truthStore.regionsDir(), handStore.regionsDir()}) {
      fs::create_directories(d, ec);
      if (ec) throw OutputError(d.string(), "cannot create folder: " + ec.message());
    }
  }

  std::vector<TruthRow> truth(static_cast<std::size_t>(N));
  std::vector<double> truthYaw(static_cast<std::size_t>(N), 0), truthKind(static_cast<std::size_t>(N), 0),
      truthDist(static_cast<std::size_t>(N), 0);
  tbb::enumerable_thread_specific<std::unique_ptr<FrameRenderer>> renderers;
  const int threads = run.threads > 0 ? run.threads : tbb::info::default_concurrency();
  rep.threads = threads;
  tbb::task_arena arena(threads);
  const auto tLoop = Clock::now();
  const std::vector<int> jpegParams = {cv::IMWRITE_JPEG_QUALITY, o.jpegQuality, cv::IMWRITE_JPEG_OPTIMIZE, 1};
  // The renders already written stay whole if a later frame fails or the job is cancelled.
  arena.execute([&] {
    forEachItemInParallel(static_cast<std::size_t>(N), job, [&](std::size_t item) {
      const int t = static_cast<int>(item);
      auto& r = renderers.local();
      if (!r) r = std::make_unique<FrameRenderer>(world, k, o.reverse);
      const VehicleFrame& f = frames[static_cast<std::size_t>(t)];
      cv::Mat bgr, labels;
      r->render(f, traffic.panelsAt(t), hashSeed(o.seed, 0xF4A3E, static_cast<std::uint64_t>(t)), bgr, labels);
      std::vector<unsigned char> jpg;
      cv::imencode(".jpg", bgr, jpg, jpegParams);
      // Ground truth movement: the static scene point on the centre ray of
      // frame t−lag, projected into frame t (a sky ray: its direction).
      if (t >= lag) {
        const TruthDot td = computeTruthDot(world, k, frames[static_cast<std::size_t>(t - lag)].camera, f.camera);
        const cv::Point2d px = td.dot;
        const bool ok = td.valid;
        const std::size_t i = static_cast<std::size_t>(t);
        truthYaw[i] = td.yawChangeDeg;
        truthKind[i] = td.hit.kind;
        truthDist[i] = td.hit.distance;
        if (ok && px.x >= -0.5 && px.x <= o.size.width - 0.5 && px.y >= -0.5 && px.y <= o.size.height - 0.5) {
          truth[i].present = true;
          truth[i].dot = MovementDot{t, px.x, px.y, {}};
        }
      }
      if (run.writeFiles) {
        const std::string name = frameFileName(t, "jpg");
        // Regenerable bulk output: no fsync per file, one flush at the end.
        const auto deferred = WriteDurability::Deferred;
        writeFileAtomically(outDir / "frames" / name, std::span<const unsigned char>(jpg.data(), jpg.size()), deferred);
        truthStore.writeMask(t, labels, 1, deferred);
        if (annotated[static_cast<std::size_t>(t)])
          handStore.writeMask(t, simulateHandRegions(labels, hashSeed(o.seed, 0xA77, static_cast<std::uint64_t>(t))), 1,
                              deferred);
      }
    });
  });
  rep.renderSeconds = since(tLoop);

  // Truth and hand movement dots.
  MovementDots truthDots, handDots;
  truthDots.setExtraColumns({"yaw_change_deg", "hit_kind", "hit_distance_m"});
  for (int t = lag; t < N; ++t) {
    const std::size_t i = static_cast<std::size_t>(t);
    if (!truth[i].present) { ++rep.truthDotsOutside; continue; }
    MovementDot d = truth[i].dot;
    d.extras = {truthYaw[i], truthKind[i], truthDist[i]};
    truthDots.set(d);
    ++rep.truthDots;
    if (annotated[i]) {
      handDots.set(simulateHandDot(truth[i].dot, o.size, hashSeed(o.seed, 0xD0D, static_cast<std::uint64_t>(t))));
      ++rep.annotatedFrames;
    }
  }
  const AccelStream accel = simulateAccelerometer(trajectory.accelTruth(), frames, o.fps, o.seed);
  rep.accelSamples = accel.samples().size();
  const PerFrameAccel per = accel.perFrame(0, N - 1);
  for (int n : per.samplesOnFrame) {
    if (n == 0) ++rep.framesWithoutAccel;
    if (n >= 2) ++rep.framesWithSeveralAccel;
  }
  if (run.writeFiles) {
    truthStore.writeMovement(truthDots);
    handStore.writeMovement(handDots);
    accel.write(outDir / "accel.csv");
    std::ostringstream v;
    v << "frame,time_s,s_m,travelled_m,x_m,y_m,heading_deg,speed_mps,accel_mps2,yaw_rate_dps,lateral_accel_mps2,"
         "camera_yaw_deg,roll_deg,pitch_deg,exposure_gain,exposure_ms,shade,turning,stopped\n";
    for (const VehicleFrame& f : frames) {
      const double deg = 180 / M_PI;
      const double vals[] = {f.time, f.s, f.travelled, f.x, f.y, f.heading * deg, f.speed, f.accel, f.yawRate * deg,
                             f.lateralAccel, f.camera.yaw() * deg, f.roll * deg, f.pitch * deg, f.exposureGain,
                             f.exposureTime * 1000, f.shade};
      v << f.frame;
      for (double x : vals) v << ',' << formatNumber(std::round(x * 1e6) / 1e6);
      v << ',' << int(turning[static_cast<std::size_t>(f.frame)]) << ',' << int(f.stopped) << '\n';
    }
    writeFileAtomically(outDir / "truth" / "vehicle.csv", v.str());
    syncOutputs(outDir);  // the frames and masks, before drive.json marks the drive complete
    Drive d = Drive::create(outDir, o.effectiveName(), o.fps);
    d.setMovementLag(lag);
    d.setFramesPattern("frames/%06d.jpg");
    nlohmann::json g;
    g["name"] = "digihead-synth";
    g["version"] = 1;
    g["options"] = o.toJson();
    g["route_start_s_m"] = sStart;
    g["distance_m"] = rep.distanceMetres;
    d.extra()["generator"] = g;
    d.extra()["intrinsics"] = {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}, {"width", o.size.width}, {"height", o.size.height},
                               {"model", "pinhole"}};
    d.extra()["truth"] = {{"movement", "truth/movement.csv"}, {"regions", "truth/regions/"}, {"vehicle", "truth/vehicle.csv"},
                          {"dots_outside_frame", rep.truthDotsOutside}};
    d.save();
  }
  rep.wallSeconds = since(t0);
  return rep;
}

}  // namespace digihead
