#include "widgets/main_window.h"

#include <QCloseEvent>
#include <QDir>
#include <QLocale>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QStatusBar>

#include "core/io/scene_io.h"

// Nothing lost: the question before an unsaved scene is replaced, the autosave and the recovery
// offered at start.

namespace dal {

bool MainWindow::confirmDiscard() {
  if (!doc_->isModified() || !isVisible()) return true;
  QMessageBox box(QMessageBox::Warning, tr("Unsaved changes"), tr("The scene has unsaved edits."),
                  QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, this);
  box.setInformativeText(tr("Save them before going on?"));
  // Return saves, Escape cancels: no single key throws the edits away.
  box.setDefaultButton(QMessageBox::Save);
  box.setEscapeButton(QMessageBox::Cancel);
  switch (box.exec()) {
    case QMessageBox::Save: return saveOrAsk(false);
    case QMessageBox::Discard: return true;
    default: return false;
  }
}

void MainWindow::closeEvent(QCloseEvent* e) {
  if (!confirmDiscard()) {
    e->ignore();
    return;
  }
  QSettings().setValue("window/geometry", saveGeometry());
  autosave_->remove();  // a deliberate close: nothing to recover
  e->accept();
}

bool MainWindow::autosaveNow() {
  if (!doc_->isModified()) return false;
  std::string text;
  try {
    text = sceneToJson(doc_->scene());
  } catch (const std::exception&) {
    return false;  // an edit the writer refuses is not worth a dialog every 3 s
  }
  return autosave_->write(text);
}

int MainWindow::offerRecovery(bool ask) {
  int recovered = 0;
  for (Autosave::Orphan& o : Autosave::claimOrphans()) {
    LoadResult r;
    try {
      r = loadScene(o.path.toStdString());
    } catch (const std::exception& e) {
      // Kept, not deleted: the file may still be read by hand.
      QMessageBox::warning(this, tr("Recover scene"),
                           tr("The autosave %1 cannot be read: %2").arg(QDir::toNativeSeparators(o.path), e.what()));
      continue;
    }
    if (ask) {
      QMessageBox box(QMessageBox::Question, tr("Recover scene"),
                      tr("DualArmLab did not close cleanly: the scene \"%1\" has unsaved edits "
                         "(autosaved %2). Recover them?")
                          .arg(QString::fromStdString(r.scene.name), QLocale().toString(o.saved, QLocale::ShortFormat)),
                      QMessageBox::NoButton, this);
      QPushButton* take = box.addButton(tr("Recover"), QMessageBox::AcceptRole);
      QPushButton* drop = box.addButton(tr("Discard"), QMessageBox::DestructiveRole);
      QPushButton* later = box.addButton(tr("Keep for later"), QMessageBox::RejectRole);
      box.setDefaultButton(take);
      box.setEscapeButton(later);
      box.exec();
      if (box.clickedButton() == drop) o.discard();
      if (box.clickedButton() != take) continue;  // "later": the lock goes, the file stays
    }
    // This window takes the first one when it holds nothing unsaved; others get their own.
    MainWindow* w = this;
    if (doc_->isModified()) {
      w = new MainWindow;
      w->setAttribute(Qt::WA_DeleteOnClose);
      w->resize(size());
      w->show();
    }
    w->doc_->setScene(r.scene, QString());
    // Left unsaved on purpose (the user chooses where it goes): closing asks, autosave goes on.
    w->doc_->edit(r.scene, Document::Everything, tr("recover unsaved scene"));
    // The window's own autosave holds the edits before the orphan goes.
    if (!w->autosaveNow()) continue;
    o.discard();
    w->statusBar()->showMessage(tr("Recovered the unsaved scene; save it to keep it"), 8000);
    ++recovered;
  }
  return recovered;
}

}  // namespace dal
