#include "reachlab/widgets/reanalysis_panel.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QEventLoop>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QProgressDialog>
#include <QPushButton>
#include <QThread>
#include <QTimer>
#include <QVBoxLayout>

#include "reachlab/sessions/session_report.h"
#include "session_report_view.h"

namespace reachlab::widgets {

ReanalysisPanel::ReanalysisPanel(QWidget* parent) : QWidget(parent) {
  auto* root = new QHBoxLayout(this);
  auto* settings_panel = new QWidget;
  settings_panel->setFixedWidth(360);
  auto* side = new QVBoxLayout(settings_panel);
  side->setContentsMargins(0, 0, 0, 0);
  root->addWidget(settings_panel);
  m_session = new QLabel("No session.");
  m_session->setWordWrap(true);
  side->addWidget(m_session);
  auto* box = new QGroupBox("Reanalysis");
  auto* form = new QFormLayout(box);
  m_name = new QLineEdit("reanalysis_1");
  m_name->setToolTip("Letters, digits, '-', '_', '.'");
  form->addRow("Analysis name", m_name);
  m_analytic = new QCheckBox("Analytic IK track");
  m_analytic->setChecked(true);
  form->addRow(m_analytic);
  m_trunk_weight = new QDoubleSpinBox;
  m_trunk_weight->setRange(0.0, 1.0);
  m_trunk_weight->setSingleStep(0.05);
  form->addRow("Analytic trunk/hand weight", m_trunk_weight);
  m_pik_steps = new QLineEdit("1, 5, 10, 20");
  m_pik_steps->setToolTip("One numeric (PIK) track per step count, comma-separated");
  form->addRow("PIK step counts", m_pik_steps);
  m_tolerance = new QDoubleSpinBox;
  m_tolerance->setRange(0.01, 50.0);
  m_tolerance->setDecimals(2);
  m_tolerance->setSuffix(" mm");
  form->addRow("PIK tolerance", m_tolerance);
  m_vision = new QCheckBox("Rerun vision on the stored stereo frames");
  m_vision->setEnabled(false);
  m_vision->setToolTip(
      "Vision + IK (+ collision and reach with the recorded scene) on the recorded images, with the "
      "recorded pipeline settings; the analytic track and the PIK track of the live step count come "
      "from the rerun pipeline, other step counts solve its new goals. Needs a session recorded with "
      "images.");
  form->addRow(m_vision);
  m_overwrite = new QCheckBox("Replace an analysis of the same name");
  form->addRow(m_overwrite);
  m_run = new QPushButton("Run reanalysis…");
  form->addRow(m_run);
  side->addWidget(box);
  m_message = new QLabel;
  m_message->setWordWrap(true);
  side->addWidget(m_message);
  side->addStretch(1);
  m_report = new SessionReportView;
  root->addWidget(m_report, 1);

  m_dialog = new QProgressDialog("Reanalysing…", "Cancel", 0, 1000, this);
  m_dialog->setWindowTitle("Reanalysis");
  m_dialog->setWindowModality(Qt::WindowModal);
  m_dialog->setMinimumDuration(0);
  m_dialog->setAutoClose(false);
  m_dialog->setAutoReset(false);
  m_dialog->reset();
  m_dialog->hide();
  m_poll = new QTimer(this);
  m_poll->setInterval(50);
  connect(m_poll, &QTimer::timeout, this, [this] {
    if (!m_shared) return;
    // QProgressDialog::cancel() (a script, Escape) sets wasCanceled without the signal.
    if (m_dialog->wasCanceled()) cancel();
    m_dialog->setValue(static_cast<int>(m_shared->fraction.load() * 1000.0));
  });
  connect(m_dialog, &QProgressDialog::canceled, this, [this] { cancel(); });
  connect(m_run, &QPushButton::clicked, this, [this] { start(); });
  // By field, not aggregate: ReanalysisOptions grows (vision, settings, scene).
  sessions::ReanalysisOptions defaults;
  defaults.name = "reanalysis_1";
  defaults.analytic = true;
  defaults.pik_steps = {1, 5, 10, 20};
  setOptions(defaults);
  m_run->setEnabled(false);
}

ReanalysisPanel::~ReanalysisPanel() {
  if (m_worker) {
    m_shared->cancel = true;
    m_worker->wait();
  }
}

bool ReanalysisPanel::setSession(const QString& path) {
  if (running()) return false;
  try {
    m_reader = std::make_shared<const sessions::SessionReader>(path.toStdString());
  } catch (const std::exception& e) {
    m_reader.reset();
    m_path.clear();
    m_run->setEnabled(false);
    showMessage(QString("Cannot reanalyse: %1").arg(e.what()), true);
    return false;
  }
  m_path = path;
  // Rerun as recorded (settings, scene), as `reachlab-cli reanalyze` does; the form's values
  // replace the fields it shows.
  const sessions::ReanalysisOptions form = options();
  sessions::ReanalysisOptions recorded;
  QString settings_note;
  try {
    recorded = sessions::recordedReanalysisOptions(*m_reader);
  } catch (const std::exception& e) {
    settings_note = QString("<br><b>recorded settings unreadable, defaults used:</b> %1")
                        .arg(QString::fromStdString(e.what()).toHtmlEscaped());
  }
  // What to run and where to store it stay as chosen; the settings are the recorded ones.
  recorded.name = form.name;
  recorded.analytic = form.analytic;
  recorded.pik_steps = form.pik_steps;
  recorded.overwrite = form.overwrite;
  recorded.vision = form.vision;
  const bool has_images = m_reader->imageStorage() != sessions::ImageStorage::None;
  setOptions(recorded);
  m_vision->setEnabled(has_images);
  if (!has_images) m_vision->setChecked(false);
  m_vision->setText(has_images ? "Rerun vision on the stored stereo frames"
                               : "Rerun vision (no stereo frames stored)");
  m_settings_note = settings_note;
  showSessionSummary();
  m_run->setEnabled(true);
  try {
    m_report->setReport(sessions::buildReport(*m_reader));
  } catch (const std::exception& e) {
    showMessage(QString("No report: %1").arg(e.what()), true);
    return true;
  }
  showMessage("", false);
  return true;
}

sessions::ReanalysisOptions ReanalysisPanel::options() const {
  sessions::ReanalysisOptions o = m_base;
  o.pik_steps.clear();
  o.name = m_name->text().trimmed().toStdString();
  o.analytic = m_analytic->isChecked();
  o.analytic_settings.trunk_hand_weight = m_trunk_weight->value();
  for (const QString& part : m_pik_steps->text().split(',', Qt::SkipEmptyParts)) {
    bool ok = false;
    const int n = part.trimmed().toInt(&ok);
    // Left as 0 when not a number, so the reanalysis's own check names the bad entry.
    o.pik_steps.push_back(ok ? n : 0);
  }
  o.pik_settings.tolerance = m_tolerance->value() / 1000.0;
  o.overwrite = m_overwrite->isChecked();
  o.vision = m_vision->isEnabled() && m_vision->isChecked();
  return o;
}

void ReanalysisPanel::setOptions(const sessions::ReanalysisOptions& o) {
  m_base = o;
  m_vision->setChecked(o.vision);
  m_name->setText(QString::fromStdString(o.name));
  m_analytic->setChecked(o.analytic);
  m_trunk_weight->setValue(o.analytic_settings.trunk_hand_weight);
  QStringList steps;
  for (int n : o.pik_steps) steps << QString::number(n);
  m_pik_steps->setText(steps.join(", "));
  m_tolerance->setValue(o.pik_settings.tolerance * 1000.0);
  m_overwrite->setChecked(o.overwrite);
}

bool ReanalysisPanel::start() {
  if (running()) return false;
  if (!m_reader) {
    showMessage("Open a session first.", true);
    return false;
  }
  const sessions::ReanalysisOptions opts = options();
  if (!opts.analytic && opts.pik_steps.empty()) {
    showMessage("Nothing to run: tick the analytic track or give PIK step counts.", true);
    return false;
  }
  for (const auto& existing : m_reader->analysisNames())
    if (existing == opts.name && !opts.overwrite) {
      showMessage(QString("An analysis named '%1' exists already: rename it or tick Replace.")
                      .arg(QString::fromStdString(opts.name)),
                  true);
      return false;
    }
  m_shared = std::make_shared<Shared>();
  m_shared->reader = m_reader;
  m_shared->options = opts;
  auto shared = m_shared;
  // Phase 1, solving every frame for several tracks (seconds to minutes): on a worker thread;
  // the dialog polls the progress and Cancel sets the flag the callback returns.
  m_worker = QThread::create([shared] {
    try {
      const auto progress = [shared](double fraction) {
        shared->fraction = fraction;
        return !shared->cancel.load();
      };
      shared->result = shared->options.vision
                           ? sessions::computeVisionReanalysis(*shared->reader, shared->options, progress)
                           : sessions::computeIkReanalysis(*shared->reader, shared->options, progress);
    } catch (const std::exception& e) {
      shared->error = e.what();
    }
  });
  connect(m_worker, &QThread::finished, this, [this] { computed(); });
  m_dialog->setLabelText(
      QString("%1 %2 frames: %3%4 …")
          .arg(opts.vision ? "Rerunning vision + IK on" : "Reanalysing")
          .arg(m_reader->frameCount())
          .arg(opts.analytic ? "analytic" : "")
          .arg(opts.pik_steps.empty()
                   ? QString()
                   : QString(opts.analytic ? ", PIK %1 steps" : "PIK %1 steps").arg(m_pik_steps->text())));
  m_dialog->setValue(0);
  m_dialog->show();
  m_run->setEnabled(false);
  showMessage("Running…", false);
  m_poll->start();
  m_worker->start();
  return true;
}

void ReanalysisPanel::cancel() {
  if (m_shared) m_shared->cancel = true;
}

void ReanalysisPanel::waitUntilFinished() {
  while (running()) {
    QEventLoop loop;
    QTimer::singleShot(20, &loop, &QEventLoop::quit);
    loop.exec();
  }
}

void ReanalysisPanel::computed() {
  m_worker->deleteLater();
  m_worker = nullptr;
  Shared& s = *m_shared;
  // A cancel that arrives after the last progress call (the button, or the dialog's cancel()
  // slot the poll has not seen yet) still leaves the file untouched.
  if (m_dialog->wasCanceled()) cancel();
  if (!s.error.empty() || s.result.cancelled || s.cancel.load()) {
    done();
    return;
  }
  // Phase 2: every reader of the file in this program closed, then the write (also off the
  // GUI thread: a long session's analysis is megabytes).
  s.reader.reset();
  m_reader.reset();
  s.released = true;
  emit releaseSession(m_path);
  m_dialog->setLabelText("Writing the analysis into the session file…");
  auto shared = m_shared;
  const std::string path = m_path.toStdString();
  m_worker = QThread::create([shared, path] {
    try {
      sessions::writeAnalysis(path, shared->result.analysis, shared->options.overwrite,
                              shared->options.vision ? &shared->result.frame_results : nullptr);
      shared->written = true;
    } catch (const std::exception& e) {
      shared->error = e.what();
    }
  });
  connect(m_worker, &QThread::finished, this, [this] {
    m_worker->deleteLater();
    m_worker = nullptr;
    done();
  });
  m_worker->start();
}

void ReanalysisPanel::done() {
  m_poll->stop();
  m_dialog->reset();
  m_dialog->hide();
  m_run->setEnabled(true);
  const Shared& s = *m_shared;
  const QString name = QString::fromStdString(s.options.name);
  if (!m_reader) {
    try {
      m_reader = std::make_shared<const sessions::SessionReader>(m_path.toStdString());
    } catch (const std::exception& e) {
      showMessage(QString("The session cannot be reopened: %1").arg(e.what()), true);
      emit finished(false);
      return;
    }
  }
  if (!s.error.empty()) {
    showMessage(
        QString("Reanalysis failed, the session is unchanged: %1").arg(QString::fromStdString(s.error)),
        true);
    if (s.released) emit analysisWritten(m_path, QString());  // reopen what was released
    emit finished(false);
    return;
  }
  if (!s.written) {
    showMessage("Reanalysis cancelled: nothing was written, the session file is unchanged.", false);
    emit finished(false);
    return;
  }
  showSessionSummary();  // the analysis count changed
  // The reopened file: the comparison shows what is stored, not what was computed.
  try {
    m_report->setReport(sessions::buildReport(*m_reader, name.toStdString()));
  } catch (const std::exception& e) {
    showMessage(QString("Analysis '%1' written, but the report failed: %2").arg(name, e.what()), true);
    emit analysisWritten(m_path, name);
    emit finished(true);
    return;
  }
  showMessage(QString("Analysis '%1' stored: %2 frames, %3 track(s), %4 took %5 s. Compared below with the "
                      "recorded postures.")
                  .arg(name)
                  .arg(s.result.frames)
                  .arg(s.result.analysis.tracks.size())
                  .arg(s.options.vision ? (s.options.scene ? "vision + IK + collision/reach" : "vision + IK")
                                        : "the solvers")
                  .arg(s.result.solve_seconds, 0, 'f', 2),
              false);
  emit analysisWritten(m_path, name);
  emit finished(true);
}

void ReanalysisPanel::showSessionSummary() {
  if (!m_reader) return;
  const bool has_images = m_reader->imageStorage() != sessions::ImageStorage::None;
  m_session->setText(
      QString("<b>%1</b><br>%2 frames, %3 stored analyses · stereo frames: %4%5%6")
          .arg(QFileInfo(m_path).fileName().toHtmlEscaped())
          .arg(m_reader->frameCount())
          .arg(m_reader->analysisNames().size())
          .arg(has_images ? QString::fromStdString(sessions::imageStorageName(m_reader->imageStorage()))
                          : QString("none (goals only)"))
          .arg(m_reader->metadata().skeleton ? "" : " · <b>no skeleton: cannot reanalyse</b>")
          .arg(m_settings_note));
}

QString ReanalysisPanel::sessionText() const {
  return m_session->text();
}

QString ReanalysisPanel::messageText() const {
  return m_message->text();
}

void ReanalysisPanel::showMessage(const QString& text, bool error) {
  m_message->setText(text);
  m_message->setStyleSheet(error ? "color: #ff7070; font-weight: bold;" : "color: #8fe0a0;");
}

}  // namespace reachlab::widgets
