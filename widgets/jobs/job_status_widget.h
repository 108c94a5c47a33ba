#pragma once

#include <QWidget>

class QLabel;
class QProgressBar;
class QToolButton;

namespace digihead {

class JobRunner;
struct JobResult;

/// Status-bar strip for background jobs: title, progress bar and a cancel
/// button for the most recently started job still running; hidden when idle.
class JobStatusWidget : public QWidget {
  Q_OBJECT
 public:
  explicit JobStatusWidget(JobRunner* runner, QWidget* parent = nullptr);

  int shownJob() const { return m_job; }
  QProgressBar* progressBar() const { return m_bar; }
  QToolButton* cancelButton() const { return m_cancel; }
  QLabel* titleLabel() const { return m_title; }

 private:
  void onStarted(int id, const QString& title);
  void onProgress(int id, qint64 done, qint64 total);
  void onFinished(int id, const JobResult& r);

  JobRunner* m_runner;
  QLabel* m_title;
  QProgressBar* m_bar;
  QToolButton* m_cancel;
  int m_job = 0;
};

}  // namespace digihead
