#pragma once

#include <QObject>
#include <QString>
#include <QThreadPool>
#include <QVariant>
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

/// Runs long core work (detect movement, build grids, sweeps…) on a private
/// thread pool that leaves the GUI thread a core of its own (at most
/// cores − 1 workers, never fewer than one). Work is any callable taking the
/// core's JobControl, so core jobs plug in unchanged: progress flows to
/// jobProgress(), cancel() trips the stop token, and `JobCancelled` thrown by
/// the work counts as a clean cancel. Results and signals arrive on the
/// thread that owns the runner (the GUI thread). The destructor cancels every
/// job and waits for the workers, so captured data must be owned by value.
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
  void cancelAll();
  /// Blocks until every job has ended and its result was delivered (tests, shutdown).
  void waitForAll();

  int runningCount() const { return static_cast<int>(m_jobs.size()); }
  int maxWorkers() const { return m_pool.maxThreadCount(); }
  QString title(int id) const;

 signals:
  void jobStarted(int id, const QString& title);
  /// done/total in the work's own units (frames, cells…); total 0 = unknown.
  void jobProgress(int id, qint64 done, qint64 total);
  void jobFinished(int id, const digihead::JobResult& result);

 private:
  struct Job;
  void finish(int id);

  QThreadPool m_pool;
  std::map<int, std::unique_ptr<Job>> m_jobs;
  int m_nextId = 1;
};

}  // namespace digihead
