#include "jobs/job_runner.h"

#include "jobs/thread_priority.h"

#include <QCoreApplication>
#include <QFutureWatcher>
#include <QPromise>
#include <QThread>
#include <QtConcurrent>
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>


namespace digihead {

struct JobRunner::Job {
  QString title;
  std::shared_ptr<std::stop_source> stop;
  std::shared_ptr<std::atomic<qint64>> total;
  std::unique_ptr<QFutureWatcher<QVariant>> watcher;
  Done done;
};

struct JobRunner::Lane {
  struct Request {
    Work work;
    Done done;
  };
  std::unique_ptr<QThreadPool> pool;  // one thread of the lane's own
  std::deque<Request> queued;
  std::unique_ptr<Job> running;
  bool runningDropped = false;  // superseded or cancelled: its result is not delivered
};


JobRunner::JobRunner(QObject* parent, int maxWorkers) : QObject(parent) {
  const int workers = maxWorkers > 0 ? maxWorkers : std::max(1, QThread::idealThreadCount() - 1);
  m_pool.setMaxThreadCount(workers);
}

JobRunner::~JobRunner() {
  cancelAll();
  for (auto& [id, lane] : m_lanes) cancelLane(id);
  m_pool.waitForDone();
  for (auto& [id, lane] : m_lanes) lane->pool->waitForDone();
}

std::unique_ptr<JobRunner::Job> JobRunner::launch(QThreadPool& pool, Work work, Done done, bool lowerPriority,
                                                  const std::function<void()>& onFinished) {
  auto job = std::make_unique<Job>();
  job->stop = std::make_shared<std::stop_source>();
  job->total = std::make_shared<std::atomic<qint64>>(0);
  job->done = std::move(done);
  job->watcher = std::make_unique<QFutureWatcher<QVariant>>();
  connect(job->watcher.get(), &QFutureWatcherBase::finished, this, onFinished);
  const auto stop = job->stop;
  const auto total = job->total;
  QFuture<QVariant> future =
      QtConcurrent::run(&pool, [work = std::move(work), stop, total, lowerPriority](QPromise<QVariant>& promise) {
        if (lowerPriority) lowerThisThreadsPriority();
        JobControl control;
        control.stop = stop->get_token();
        control.progress = [&promise, total](std::size_t doneUnits, std::size_t totalUnits) {
          // QFuture progress is an int: report in permille-free units clamped to int.
          const auto t = static_cast<qint64>(std::min<std::size_t>(totalUnits, INT32_MAX));
          total->store(t);
          promise.setProgressRange(0, static_cast<int>(t));
          promise.setProgressValue(static_cast<int>(std::min<std::size_t>(doneUnits, INT32_MAX)));
        };
        try {
          promise.addResult(work(control));
        } catch (const JobCancelled&) {
          stop->request_stop();
        } catch (...) {
          promise.setException(std::current_exception());
        }
      });
  job->watcher->setFuture(future);
  return job;
}

int JobRunner::start(const QString& title, Work work, Done done) {
  const int id = m_nextId++;
  std::unique_ptr<Job> job = launch(m_pool, std::move(work), std::move(done), true, [this, id] { finish(id); });
  job->title = title;
  const auto total = job->total;
  connect(job->watcher.get(), &QFutureWatcherBase::progressValueChanged, this,
          [this, id, total](int value) { emit jobProgress(id, value, total->load()); });
  m_jobs.emplace(id, std::move(job));
  emit jobStarted(id, title);
  return id;
}

JobResult JobRunner::resultOf(Job& job) {
  JobResult r;
  QFuture<QVariant> future = job.watcher->future();
  if (job.stop->stop_requested()) {
    r.outcome = JobResult::Outcome::Cancelled;
  } else {
    try {
      if (future.resultCount() > 0) r.value = future.result();
      else future.waitForFinished();  // rethrows the work's exception, if any
    } catch (const std::exception& e) {
      r.outcome = JobResult::Outcome::Failed;
      r.error = QString::fromLocal8Bit(e.what());
    } catch (...) {
      r.outcome = JobResult::Outcome::Failed;
      r.error = tr("unknown error");
    }
  }
  return r;
}

void JobRunner::finish(int id) {
  auto it = m_jobs.find(id);
  if (it == m_jobs.end()) return;
  std::unique_ptr<Job> job = std::move(it->second);
  m_jobs.erase(it);
  const JobResult r = resultOf(*job);
  if (job->done) job->done(r);
  emit jobFinished(id, r);
}

void JobRunner::cancel(int id) {
  auto it = m_jobs.find(id);
  if (it == m_jobs.end()) return;
  it->second->stop->request_stop();
  it->second->watcher->cancel();
}

void JobRunner::cancelAndWait(int id) {
  auto it = m_jobs.find(id);
  if (it == m_jobs.end()) return;
  cancel(id);
  QFuture<QVariant> future = it->second->watcher->future();
  try {
    future.waitForFinished();
  } catch (...) {  // the outcome is read by finish()
  }
  finish(id);  // the watcher's own finished() then finds nothing to do
}

void JobRunner::cancelAll() {
  for (auto& [id, job] : m_jobs) {
    job->stop->request_stop();
    job->watcher->cancel();
  }
}

void JobRunner::waitForAll() {
  while (!m_jobs.empty()) {
    m_pool.waitForDone();
    QCoreApplication::processEvents(QEventLoop::AllEvents, 50);
  }
}

QString JobRunner::title(int id) const {
  auto it = m_jobs.find(id);
  return it == m_jobs.end() ? QString() : it->second->title;
}

int JobRunner::addLane(const QString& name) {
  const int id = m_nextLane++;
  auto lane = std::make_unique<Lane>();
  lane->pool = std::make_unique<QThreadPool>();
  lane->pool->setObjectName(name);
  lane->pool->setMaxThreadCount(1);
  m_lanes.emplace(id, std::move(lane));
  return id;
}

void JobRunner::removeLane(int laneId) {
  auto it = m_lanes.find(laneId);
  if (it == m_lanes.end()) return;
  cancelLane(laneId);
  it->second->pool->waitForDone();
  m_lanes.erase(it);
}

void JobRunner::startLatest(int laneId, Work work, Done done) {
  cancelLane(laneId);
  enqueue(laneId, std::move(work), std::move(done));
}

void JobRunner::enqueue(int laneId, Work work, Done done) {
  auto it = m_lanes.find(laneId);
  if (it == m_lanes.end()) return;
  it->second->queued.push_back({std::move(work), std::move(done)});
  startNextInLane(*it->second, laneId);
}

int JobRunner::dropQueued(int laneId) {
  auto it = m_lanes.find(laneId);
  if (it == m_lanes.end()) return 0;
  const auto dropped = static_cast<int>(it->second->queued.size());
  it->second->queued.clear();
  return dropped;
}

void JobRunner::cancelLane(int laneId) {
  auto it = m_lanes.find(laneId);
  if (it == m_lanes.end()) return;
  Lane& lane = *it->second;
  lane.queued.clear();
  if (lane.running) {
    lane.runningDropped = true;
    lane.running->stop->request_stop();
  }
}

bool JobRunner::laneIdle(int laneId) const {
  auto it = m_lanes.find(laneId);
  return it == m_lanes.end() || (it->second->queued.empty() && !it->second->running);
}

void JobRunner::startNextInLane(Lane& lane, int laneId) {
  if (lane.running || lane.queued.empty()) return;
  Lane::Request next = std::move(lane.queued.front());
  lane.queued.pop_front();
  // The worker decides its own priority (the frame decoder keeps the GUI's).
  lane.running = launch(*lane.pool, std::move(next.work), std::move(next.done), false,
                        [this, laneId] { finishInLane(laneId); });
  lane.runningDropped = false;
}

void JobRunner::finishInLane(int laneId) {
  auto it = m_lanes.find(laneId);
  if (it == m_lanes.end() || !it->second->running) return;
  std::unique_ptr<Job> job = std::move(it->second->running);
  const bool dropped = it->second->runningDropped;
  it->second->runningDropped = false;
  if (!dropped && job->done) job->done(resultOf(*job));
  // `done` may have queued more, or removed the lane.
  it = m_lanes.find(laneId);
  if (it != m_lanes.end()) startNextInLane(*it->second, laneId);
}

}  // namespace digihead
