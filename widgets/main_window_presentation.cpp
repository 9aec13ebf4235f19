#include "widgets/main_window.h"

#include <QApplication>
#include <QDockWidget>
#include <QScreen>
#include <QStatusBar>
#include <QTimer>

#include "core/io/scene_io.h"

// Presentation mode and the text scale: the window for a projector (issue 24.1) and back, every
// dock and selection restored.

namespace dal {

void MainWindow::setUiScale(double s) {
  const double before = ui_scale_;
  ui_scale_ = std::clamp(s, 0.6, 5.0);  // 5: presentation on a 2160-line screen
  // Larger text widens the docks' contents and so the docks; back at 1x they return to
  // the sizes they had there (and the window to its size, if the text grew it).
  if (before == 1 && ui_scale_ != 1) {
    normal_docks_.clear();
    for (QDockWidget* d : findChildren<QDockWidget*>())
      if (d->isVisible() && !d->isFloating()) normal_docks_.push_back({d, d->size()});
    normal_window_ = size();
  }
  // Scale 1 is the font the window started with, exactly (a point size set on a font given
  // in pixels is not the same font, and the docks came back a few pixels off).
  QFont f = base_font_;
  if (ui_scale_ != 1) f.setPointSizeF(base_font_pt_ * ui_scale_);
  QApplication::setFont(f);
  fitFrameLabel();
  view_->setFontScale(ui_scale_);
  if (view_b_) view_b_->setFontScale(ui_scale_);
  view3d_->setFontScale(ui_scale_);
  plots_->setFontScale(ui_scale_);
  if (ui_scale_ == 1 && !normal_docks_.empty()) restoreNormalDocks();
}

void MainWindow::restoreNormalDocks() {
  // After the font change has been laid out (the new minimum sizes are known).
  QTimer::singleShot(0, this, [this] {
    if (ui_scale_ != 1) return;
    if (!(windowState() & (Qt::WindowMaximized | Qt::WindowFullScreen)) && size() != normal_window_)
      resize(normal_window_);
    QList<QDockWidget*> h, v;
    QList<int> w, ht;
    for (const auto& [d, sz] : normal_docks_) {
      if (!d || !d->isVisible()) continue;
      const Qt::DockWidgetArea a = dockWidgetArea(d);
      if (a == Qt::LeftDockWidgetArea || a == Qt::RightDockWidgetArea) h << d, w << sz.width();
      else v << d, ht << sz.height();
    }
    resizeDocks(h, w, Qt::Horizontal);
    resizeDocks(v, ht, Qt::Vertical);
    normal_docks_.clear();
  });
}

double MainWindow::presentationScale() const {
  const QScreen* scr = screen();
  const double lines = scr ? scr->geometry().height() : 1080;
  // The smallest text of the window at scale 1: the plots' tick labels and legends, 7 pt.
  const double smallest_px = kSmallestTextPt * logicalDpiY() / 72.0;
  return std::max(ui_scale_, kPresentTextPx * lines / 1080 / smallest_px);
}

void MainWindow::setPresentation(bool on) {
  if (on == presenting_) return;
  presenting_ = on;
  if (present_action_) {
    const QSignalBlocker b(present_action_);
    present_action_->setChecked(on);
  }
  if (on) {
    saved_state_ = saveState();
    saved_geometry_ = saveGeometry();
    saved_rect_ = geometry();
    saved_window_state_ = windowState();
    saved_scale_ = ui_scale_;
    saved_status_visible_ = statusBar()->isVisible();
    // Hiding docks and changing the text moves tables' current cells (a hidden table that
    // is shown again picks its first row): what was picked is put back on leaving.
    saved_picks_.clear();
    for (QTableWidget* t : findChildren<QTableWidget*>()) {
      TablePick k{t, t->currentRow(), t->currentColumn(), {}};
      for (const QModelIndex& i : t->selectionModel()->selectedRows()) k.selected << i.row();
      saved_picks_.push_back(k);
    }
    saved_raised_.clear();
    saved_dock_rects_.clear();
    for (QDockWidget* d : findChildren<QDockWidget*>())
      if (d->isVisible()) {
        saved_raised_.emplace_back(d);
        if (!d->visibleRegion().isEmpty()) saved_dock_rects_.emplace_back(d, d->geometry());
      }
    saved_centre_ = view_->centre();
    saved_ppm_ = view_->pixelsPerMetre();
    const double scale = presentationScale();
    // The kept docks stay docked along the bottom, a third of the screen high: the scene
    // view above them is all scene, nothing floats over it.
    QList<QDockWidget*> kept;
    for (QDockWidget* d : findChildren<QDockWidget*>()) {
      if (!present_docks_.contains(d->objectName())) {
        d->hide();
        continue;
      }
      d->setFloating(false);
      addDockWidget(Qt::BottomDockWidgetArea, d);
      // No title bar: its small print is of no use to the room (F5 gives it back).
      if (!d->titleBarWidget()) d->setTitleBarWidget(new QWidget(d));
      d->show();
      kept << d;
    }
    statusBar()->hide();
    showFullScreen();
    setUiScale(scale);
    view_->setHudEmphasis(true);
    if (view_b_) view_b_->setHudEmphasis(true);
    view_->setKeepFitted(true);
    if (view_b_ && view_b_->isVisible()) view_b_->setKeepFitted(true);
    // Without a window manager nothing acts on the full-screen request: take the screen.
    const QRect scr = screen() ? screen()->geometry() : geometry();
    if (geometry() != scr) setGeometry(scr);
    QTimer::singleShot(0, this, [this, kept, scr] {
      if (!presenting_) return;
      if (geometry() != scr) setGeometry(scr);
      if (!kept.isEmpty()) resizeDocks({kept.front()}, {scr.height() / 3}, Qt::Vertical);

    });
  } else {
    view_->setHudEmphasis(false);
    view_->setKeepFitted(false);
    for (QDockWidget* d : findChildren<QDockWidget*>())
      if (QWidget* bar = d->titleBarWidget()) {
        d->setTitleBarWidget(nullptr);
        delete bar;
      }
    if (view_b_) view_b_->setHudEmphasis(false), view_b_->setKeepFitted(false);
    setUiScale(saved_scale_);
    statusBar()->setVisible(saved_status_visible_);
    setWindowState(saved_window_state_);
    restoreGeometry(saved_geometry_);
    restoreState(saved_state_);
    restorePicks();
    // The window server confirms the old size after leaving full screen some time after Qt
    // asks for it, and docks restored in between come back a few pixels off: check again
    // until the window and the docks are as they were (a few ticks; then it gives up).
    // Done when the window and every dock shown before are back at their pixels for a few
    // ticks in a row (a late layout pass can still move a dock after the first match).
    auto tries = std::make_shared<int>(0), steady = std::make_shared<int>(0);
    auto* settle = new QTimer(this);
    settle->setInterval(30);
    connect(settle, &QTimer::timeout, this, [this, settle, tries, steady] {
      const bool normal = !(saved_window_state_ & (Qt::WindowMaximized | Qt::WindowFullScreen));
      bool docks_back = true;
      for (const auto& [d, r] : saved_dock_rects_)
        if (d && d->geometry() != r) docks_back = false;
      if (presenting_ || ++*tries > 60) {
        settle->deleteLater();
      } else if (normal && geometry() != saved_rect_) {
        *steady = 0;
        setGeometry(saved_rect_);
      } else if (saveState() != saved_state_ || !docks_back) {
        *steady = 0;
        restoreState(saved_state_);
        restorePicks();
      } else if (++*steady >= 3) {
        restorePicks();
        if (saved_ppm_ > 0) view_->setRegion(saved_centre_, saved_ppm_);
        settle->deleteLater();
      }
    });
    settle->start();
  }
}

void MainWindow::restorePicks() {
  for (const TablePick& k : saved_picks_) {
    if (!k.table) continue;
    const QSignalBlocker b(k.table);
    k.table->setCurrentCell(k.row, k.column);
    k.table->clearSelection();
    for (int r : k.selected) k.table->selectRow(r);
    if (k.selected.isEmpty() && k.row >= 0) k.table->setCurrentCell(k.row, k.column, QItemSelectionModel::NoUpdate);
  }
  for (const QPointer<QDockWidget>& d : saved_raised_)
    if (d) d->raise();
}

}  // namespace dal
