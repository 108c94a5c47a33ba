#include "session/mask_propagation_run.h"

#include <QObject>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include "drive/annotation_store.h"
#include "session/drive_session.h"

namespace digihead {

int startMaskPropagation(JobRunner& jobs, const DriveSession& session, const cv::Mat& mask, int frame, int count,
                         std::function<void(const PropagationRun&)> done) {
  const FrameSource& src = session.frames();
  // The run ends at the drive's last frame or before a missing one (no frame to annotate).
  int lastFrame = frame;
  while (lastFrame - frame < count && lastFrame < src.lastFrame() && src.has(lastFrame + 1)) ++lastFrame;
  const std::map<int, MovementEstimate>& all = session.detectedMovement();
  std::map<int, MovementEstimate> detected(all.upper_bound(frame), all.upper_bound(frame + count));
  const std::vector<int> masks = session.annotations().maskFrames();
  std::set<int> handMasks(masks.begin(), masks.end());
  const int lag = session.drive()->movementLag();
  const AnnotationStore store = session.annotations();
  // Filled by the worker, read by `done` after it ended; `written` survives a failed write.
  auto run = std::make_shared<PropagationRun>();
  run->frame = frame;
  run->driveEnd = src.lastFrame();
  return jobs.start(
      QObject::tr("Propagating the mask"),
      [mask = mask.clone(), frame, count, detected, lag, lastFrame, handMasks, store, run](const JobControl& job) {
        run->end = propagateMaskInto(
            mask, frame, count, detected, lag, lastFrame, handMasks,
            [&store, &run](const PropagatedMask& m) {
              // A mask saved since the run started is newer knowledge: stop there.
              if (std::filesystem::exists(store.maskPath(m.frame))) return false;
              store.writeMask(m.frame, m.mask);  // atomic, as Save writes
              ++run->written;
              return true;
            },
            job);
        return QVariant(run->written);
      },
      [run, done = std::move(done)](const JobResult& r) {
        run->result = r;
        done(*run);
      });
}

QString propagationMessage(const PropagationRun& run) {
  const int n = run.written, frame = run.frame;
  const QString got = n == 0 ? QObject::tr("No frame got frame %1's mask").arg(frame)
                      : n == 1 ? QObject::tr("Frame %1 got frame %2's mask").arg(frame + 1).arg(frame)
                               : QObject::tr("Frames %1–%2 got frame %3's mask").arg(frame + 1).arg(frame + n).arg(frame);
  if (run.result.outcome == JobResult::Outcome::Failed) return QObject::tr("%1; propagation failed: %2").arg(got, run.result.error);
  QString why;
  switch (run.end.stop) {
    case PropagationStop::Count: break;
    case PropagationStop::HandMask: why = QObject::tr("; stopped at frame %1, which has a hand mask (kept)").arg(run.end.stopFrame); break;
    case PropagationStop::DriveEnd:
      why = run.end.stopFrame >= run.driveEnd ? QObject::tr("; stopped at the end of the drive (frame %1)").arg(run.end.stopFrame)
                                              : QObject::tr("; stopped before frame %1, missing from the drive").arg(run.end.stopFrame + 1);
      break;
    case PropagationStop::Cancelled: why = QObject::tr("; cancelled before frame %1").arg(run.end.stopFrame); break;
  }
  if (run.result.outcome == JobResult::Outcome::Cancelled && run.end.stop != PropagationStop::Cancelled)
    why = QObject::tr("; cancelled");  // the stop came after the last frame was written
  return got + why + QStringLiteral(".");
}

}  // namespace digihead
