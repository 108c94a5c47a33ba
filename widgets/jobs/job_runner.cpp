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


JobRunner::JobRunner(QObject* parent, int maxWorkers) : QObject(parent) {
  const int workers = maxWorkers > 0 ? maxWorkers : std::max(1, QThread::idealThreadCount() - 1);
  m_pool.setMaxThreadCount(workers);
}

JobRunner::~JobRunner() {
  cancelAll();
  m_pool.waitForDone();
}

int JobRunner::start(const QString& title, Work work, Done done) {
  const int id = m_nextId++;
  auto job = std::make_unique<Job>();
  job->title = title;
  job->stop = std::make_shared<std::stop_source>();
  job->total = std::make_shared<std::atomic<qint64>>(0);
  job->done = std::move(done);
  job->watcher = std::make_unique<QFutureWatcher<QVariant>>();
  auto* watcher = job->watcher.get();
  const auto total = job->total;
  connect(watcher, &QFutureWatcherBase::progressValueChanged, this,
          [this, id, total](int value) { emit jobProgress(id, value, total->load()); });
  connect(watcher, &QFutureWatcherBase::finished, this, [this, id] { finish(id); });

  const auto stop = job->stop;
  QFuture<QVariant> future = QtConcurrent::run(&m_pool, [work = std::move(work), stop, total](QPromise<QVariant>& promise) {
    lowerThisThreadsPriority();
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
  watcher->setFuture(future);
  m_jobs.emplace(id, std::move(job));
  emit jobStarted(id, title);
  return id;
}

void JobRunner::finish(int id) {
  auto it = m_jobs.find(id);
  if (it == m_jobs.end()) return;
  std::unique_ptr<Job> job = std::move(it->second);
  m_jobs.erase(it);
  JobResult r;
  QFuture<QVariant> future = job->watcher->future();
  if (job->stop->stop_requested()) {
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
  if (job->done) job->done(r);
  emit jobFinished(id, r);
}

void JobRunner::cancel(int id) {
  auto it = m_jobs.find(id);
  if (it == m_jobs.end()) return;
  it->second->stop->request_stop();
  it->second->watcher->cancel();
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

}  // namespace digihead
