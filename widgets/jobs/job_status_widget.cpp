#include "jobs/job_status_widget.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QToolButton>

#include "jobs/job_runner.h"

namespace digihead {

JobStatusWidget::JobStatusWidget(JobRunner* runner, QWidget* parent) : QWidget(parent), m_runner(runner) {
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  m_title = new QLabel(this);
  m_bar = new QProgressBar(this);
  m_bar->setMaximumWidth(220);
  m_bar->setTextVisible(true);
  m_cancel = new QToolButton(this);
  m_cancel->setObjectName("jobCancelButton");
  m_cancel->setText(tr("Cancel"));
  m_cancel->setIcon(QIcon(":/icons/cancel.svg"));
  m_cancel->setToolTip(tr("Cancel the running job"));
  m_cancel->setFocusPolicy(Qt::NoFocus);
  layout->addWidget(m_title);
  layout->addWidget(m_bar);
  layout->addWidget(m_cancel);
  setVisible(false);
  connect(runner, &JobRunner::jobStarted, this, &JobStatusWidget::onStarted);
  connect(runner, &JobRunner::jobProgress, this, &JobStatusWidget::onProgress);
  connect(runner, &JobRunner::jobFinished, this, &JobStatusWidget::onFinished);
  connect(m_cancel, &QToolButton::clicked, this, [this] {
    if (m_job) m_runner->cancel(m_job);
  });
}

void JobStatusWidget::onStarted(int id, const QString& title) {
  m_job = id;
  m_title->setText(title);
  m_bar->setRange(0, 0);  // busy until the first progress report
  setVisible(true);
}

void JobStatusWidget::onProgress(int id, qint64 done, qint64 total) {
  if (id != m_job) return;
  if (total > 0) {
    m_bar->setRange(0, static_cast<int>(total));
    m_bar->setValue(static_cast<int>(done));
  }
}

void JobStatusWidget::onFinished(int id, const JobResult&) {
  if (id != m_job) return;
  m_job = 0;
  if (m_runner->runningCount() == 0) setVisible(false);
}

}  // namespace digihead
