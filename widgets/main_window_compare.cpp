#include "widgets/main_window.h"

#include <QAction>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QSplitter>
#include <QStatusBar>
#include <QTimer>

#include "core/io/scene_io.h"
#include "widgets/sweep_dialog.h"

// Compare mode (issue 15): the Compare with menu, overrides of one's own, run A and run B side by
// side, and sweeps (issue 23) whose points open as run B.

namespace dal {

void MainWindow::setCompareSplit(bool on) {
  on = on && runner_->simB();
  if (on && !view_b_) {
    view_b_ = new SceneView(doc_, runner_, split_);
    view_b_->setShows(SceneView::Shows::RunB);
    connect(view_b_, &SceneView::status, status_label_, &QLabel::setText);
    // One region in both halves: a pan or zoom in either is done in the other.
    connect(view_, &SceneView::regionChanged, view_b_, [this] {
      if (view_b_->isVisible()) view_b_->setRegion(view_->centre(), view_->pixelsPerMetre());
    });
    connect(view_b_, &SceneView::regionChanged, view_, [this] {
      if (view_b_->isVisible()) view_->setRegion(view_b_->centre(), view_b_->pixelsPerMetre());
    });
  }
  if (view_b_) {
    view_b_->setOverlays(view_->overlays());
    view_b_->setFontScale(ui_scale_);
    view_b_->setVisible(on);
  }
  view_->setShows(on ? SceneView::Shows::RunA : SceneView::Shows::Overlay);
  if (split_action_) {
    const QSignalBlocker b(split_action_);
    split_action_->setChecked(on);
  }
  // Side by side each half may be narrower than a lone view: the window's 1280 px then keep
  // the left docks at their width (Task stack, Controller read whole, issue 24.3).
  for (SceneView* v : {view_, view_b_})
    if (v) v->setMinimumWidth(on ? 240 : 320);
  if (on) {
    const int half = std::max(1, split_->width() / 2);
    split_->setSizes({half, half});
  }
  // Each half fits the scene at its new width (after the splitter lays them out), so both
  // show the same region at the same scale.
  QTimer::singleShot(0, this, [this] {
    view_->fitScene(presenting_);
    if (view_b_ && view_b_->isVisible()) view_b_->fitScene(presenting_), view_b_->setKeepFitted(presenting_);
  });
}

bool MainWindow::compareSplit() const { return view_b_ && view_b_->isVisible(); }

void MainWindow::updateCompareMenu() {
  compare_menu_->clear();
  const Scene& s = doc_->scene();
  for (size_t i = 0; i < s.comparisons.size(); ++i) {
    const Comparison c = s.comparisons[i];
    QAction* a = compare_menu_->addAction(QString::fromStdString(c.label), this, [this, c] { compareWith(c); });
    a->setToolTip(QString::fromStdString(overridesLabel(c.set)));
    a->setObjectName(QStringLiteral("compare%1").arg(i));
    // An edit can take away what a comparison sets (a target drag leaves one waypoint):
    // such an entry is shown, disabled, with the reason.
    if (const std::string why = comparisonProblem(s, c); !why.empty()) {
      a->setEnabled(false);
      a->setToolTip(tr("Cannot run on the scene as it is now: %1").arg(QString::fromStdString(why)));
    }
  }
  if (!s.comparisons.empty()) compare_menu_->addSeparator();
  QAction* own = compare_menu_->addAction(tr("Other overrides..."), this, [this] {
    bool ok = false;
    const QString text = QInputDialog::getText(
        this, tr("Compare with"),
        tr("Run B: this scene with the values below (paths as in headless --set), separated by ';'\n"
           "e.g. controller.solver=pinv; tasks[2].enabled=false"),
        QLineEdit::Normal, {}, &ok);
    if (!ok || text.trimmed().isEmpty()) return;
    QString why;
    if (const auto c = parseOverrides(text, &why)) compareWith(*c);
    else statusBar()->showMessage(tr("Compare: %1").arg(why), 8000);
  });
  own->setObjectName("compareOther");
  QAction* off = compare_menu_->addAction(tr("Stop comparing"), runner_, &SimRunner::stopComparing);
  off->setObjectName("compareOff");
  off->setEnabled(runner_->comparison() != nullptr);
}

std::optional<Comparison> MainWindow::parseOverrides(const QString& text, QString* error) {
  Comparison c;
  for (const QString& part : text.split(';', Qt::SkipEmptyParts)) {
    const QString p = part.trimmed();
    const int eq = p.indexOf('=');
    if (eq <= 0) {
      if (error) *error = tr("'%1' is not PATH=VALUE").arg(p);
      return std::nullopt;
    }
    c.set.emplace_back(p.left(eq).trimmed().toStdString(), p.mid(eq + 1).trimmed().toStdString());
  }
  if (c.set.empty()) {
    if (error) *error = tr("no PATH=VALUE given");
    return std::nullopt;
  }
  c.label = overridesLabel(c.set);
  return c;
}

SweepDialog* MainWindow::openSweep(int suggestion) {
  if (!sweep_) {
    sweep_ = new SweepDialog(doc_, this);
    connect(sweep_, &SweepDialog::openRun, this, [this](const Comparison& c) { compareWith(c); });
    // At least 30 frames a second while a sweep runs: the window stays live, the cores go to the runs.
    connect(sweep_, &SweepDialog::sweepStarted, this, [this] {
      runner_->setTickInterval(31);  // 32 Hz: at least 30 frames a second with late ticks and the start
      runner_->setPanelInterval(SimRunner::kSweepPanelIntervalMs);
    });
    connect(sweep_, &SweepDialog::sweepFinished, this, [this] {
      runner_->setTickInterval(10);
      runner_->setPanelInterval(SimRunner::kPanelIntervalMs);
    });
  }
  if (!sweep_->running()) sweep_->refreshScene();
  sweep_->show();
  sweep_->raise();
  sweep_->activateWindow();
  if (suggestion >= 0 && !sweep_->running()) {
    sweep_->useSuggestion(suggestion);
    sweep_->start();
  }
  return sweep_;
}

bool MainWindow::compareWith(const Comparison& c) {
  if (!runner_->setComparison(c)) return false;  // the reason went to the status bar
  statusBar()->showMessage(tr("Comparing: A is the scene, %1; both restart at t = 0").arg(runner_->labelB()), 8000);
  return true;
}

}  // namespace dal
