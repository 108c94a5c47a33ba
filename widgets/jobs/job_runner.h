#pragma once

#include <QObject>
#include <QString>
#include <QThreadPool>
#include <QVariant>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <stop_token>

#include "common/progress.h"

template <typename T>
class QFutureWatcher;

namespace digihead {

/// How a job ended.
struct JobResult {
  enum class Outcome { Finished, Cancelled, Failed };
  Outcome outcome = Outcome::Finished;
  QVariant value;  ///< what the work returned (Finished only)
  QString error;   ///< the exception's message (Failed only)
};

/// The one way widgets run work off the GUI thread.
///
/// Jobs: long core work (detect movement, build grids, sweeps…) on a private
/// thread pool that leaves the GUI thread a core of its own (at most
/// cores − 1 workers, never fewer than one). Work is any callable taking the
/// core's JobControl, so core jobs plug in unchanged: progress flows to
/// jobProgress(), cancel() trips the stop token, and `JobCancelled` thrown by
/// the work counts as a clean cancel.
///
/// Lanes: interactive work (decoding the shown frame, its point vectors,
/// thumbnails…) that the user is waiting for, where only the latest request
/// matters. A lane runs its requests one at a time, in order, on a worker of
/// its own — never behind the batch jobs, and the work may lower that
/// thread's priority for good. Lane requests are hidden: no signals, not in
/// runningCount(), not cancelled by cancelAll(). A request that is dropped
/// (superseded, or the lane cancelled) never has its `done` called, so a
/// stale result is never delivered.
///
/// Results and signals arrive on the thread that owns the runner (the GUI
/// thread). The destructor cancels every job and lane and waits for the
/// workers, so captured data must be owned by value.
class JobRunner : public QObject {
  Q_OBJECT
 public:
  using Work = std::function<QVariant(const JobControl&)>;
  using Done = std::function<void(const JobResult&)>;

  /// @param maxWorkers worker threads; ≤ 0 picks max(1, idealThreadCount − 1)
  explicit JobRunner(QObject* parent = nullptr, int maxWorkers = 0);
  ~JobRunner() override;

  /// Starts `work` in the pool; `done` (optional) runs on the owner's thread
  /// when it ends, before jobFinished(). Returns the job's id.
  int start(const QString& title, Work work, Done done = {});
  void cancel(int id);
  /// Cancels job `id`, blocks until its work has ended (no events handled
  /// meanwhile) and delivers its result at once: for work bound to something
  /// about to go, such as the open drive. The work must heed its stop token.
  void cancelAndWait(int id);
  void cancelAll();
  /// Blocks until every job (not lane request) has ended and its result was
  /// delivered (tests, shutdown).
  void waitForAll();

  int runningCount() const { return static_cast<int>(m_jobs.size()); }
  int maxWorkers() const { return m_pool.maxThreadCount(); }
  QString title(int id) const;

  /// A new lane; returns its id (names the worker thread, for debuggers).
  int addLane(const QString& name);
  /// Cancels the lane, waits for its running request (whose work may use the
  /// caller) and forgets it. Owners call it before they go.
  void removeLane(int lane);
  /// Latest request wins: cancels the lane (queued requests dropped, the
  /// running one's stop token tripped and its result dropped), then queues
  /// `work`. `done` runs on the owner's thread unless the request is dropped.
  void startLatest(int lane, Work work, Done done = {});
  /// Queues `work` behind the lane's other requests.
  void enqueue(int lane, Work work, Done done = {});
  /// Drops the lane's queued requests but lets the running one finish and
  /// deliver (its result is still wanted); returns how many were dropped.
  int dropQueued(int lane);
  /// Drops the queued requests and the running one's result (its stop token tripped).
  void cancelLane(int lane);
  /// Nothing queued, running or waiting to be delivered in the lane.
  bool laneIdle(int lane) const;

 signals:
  void jobStarted(int id, const QString& title);
  /// done/total in the work's own units (frames, cells…); total 0 = unknown.
  void jobProgress(int id, qint64 done, qint64 total);
  void jobFinished(int id, const digihead::JobResult& result);

 private:
  struct Job;
  struct Lane;
  std::unique_ptr<Job> launch(QThreadPool& pool, Work work, Done done, bool lowerPriority,
                              const std::function<void()>& onFinished);
  void finish(int id);
  void finishInLane(int lane);
  void startNextInLane(Lane& lane, int laneId);
  static JobResult resultOf(Job& job);

  QThreadPool m_pool;
  std::map<int, std::unique_ptr<Job>> m_jobs;
  std::map<int, std::unique_ptr<Lane>> m_lanes;
  int m_nextId = 1;
  int m_nextLane = 1;
};

}  // namespace digihead
