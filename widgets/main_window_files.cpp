#include "widgets/main_window.h"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QMessageBox>
#include <QPainter>
#include <QPushButton>
#include <QSaveFile>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QSvgGenerator>
#include <functional>

#include "core/io/atomic_file.h"
#include "core/io/data_dirs.h"
#include "core/io/scene_io.h"
#include "core/io/urdf_io.h"

// The main window's files: the shipped and the user's scene folders, open, save, import a robot
// (URDF), and the exports of the scene, the window, the plots and the robot trajectory.

namespace dal {

QString MainWindow::defaultScene() {
  const QString sandbox = scenesDir() + "/sandbox.json";
  if (QFileInfo::exists(sandbox) || presetFiles().isEmpty()) return sandbox;
  return presetFiles().first();
}

void MainWindow::start(const QString& scene, bool ask) {
  openFile(scene.isEmpty() ? defaultScene() : scene);
  offerRecovery(ask);
}

QString MainWindow::scenesDir() { return QString::fromStdString(dal::scenesDir()); }

namespace {
bool inShippedScenes(const QString& dir) {
  return QDir(dir).canonicalPath() == QDir(MainWindow::scenesDir()).canonicalPath();
}
}  // namespace

QString MainWindow::userScenesDir() {
  // A preset saved back into scenes/ would be overwritten by the next install, and a student's
  // edits would mix with the shipped presets: the user's scenes get a folder of their own.
  const QString last = QSettings().value("scenes/userDir").toString();
  if (!last.isEmpty() && QDir(last).exists() && !inShippedScenes(last)) return last;
  const QString docs = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
  const QString d = (docs.isEmpty() ? QDir::homePath() : docs) + "/DualArmLab";
  QDir().mkpath(d);
  return d;
}

QString MainWindow::saveAsStartPath() const {
  const QString name = doc_->filePath().isEmpty() ? QStringLiteral("scene.json") : QFileInfo(doc_->filePath()).fileName();
  return userScenesDir() + "/" + name;
}

QStringList MainWindow::presetFiles() {
  QStringList out;
  const QDir d(scenesDir());
  for (const QString& f : d.entryList({"*.json"}, QDir::Files, QDir::Name)) out << d.filePath(f);
  return out;
}

// Asks whether to go on without the URDF visuals listed (their links drawn as cylinders).
static bool offerToSkipVisuals(QWidget* parent, const QString& what, const std::vector<std::string>& skipped) {
  QStringList items;
  for (const std::string& v : skipped) items << QString::fromStdString(v);
  QMessageBox box(QMessageBox::Question, QObject::tr("Unreadable visuals"),
                  QObject::tr("%n visual(s) of %1 cannot be read. Go on without them? Their links are drawn as "
                              "plain cylinders; the kinematics are unchanged.", nullptr, int(skipped.size())).arg(what),
                  QMessageBox::Cancel, parent);
  box.setDetailedText(items.join("\n\n"));
  QPushButton* go = box.addButton(QObject::tr("Go on without them"), QMessageBox::AcceptRole);
  box.exec();
  return box.clickedButton() == go;
}

bool MainWindow::openFile(const QString& path, QString* error) {
  try {
    runner_->setPlaying(false);
    doc_->load(path);
    addRecent(path);
    return true;
  } catch (const std::exception& e) {
    const QString msg = QString::fromStdString(e.what());
    // A URDF arm whose meshes cannot be read: offered to go on without them (not when a
    // caller collects the error instead of a user being asked).
    if (!error) {
      try {
        nlohmann::json j = parseSceneText(readFile(path.toStdString(), kMaxSceneBytes), path.toStdString());
        skipUnreadableVisuals(j);
        const LoadResult lr = parseSceneJson(j, path.toStdString());
        if (!lr.skipped_visuals.empty() && offerToSkipVisuals(this, QFileInfo(path).fileName(), lr.skipped_visuals)) {
          doc_->setScene(lr.scene, path);
          addRecent(path);
          return true;
        }
        if (!lr.skipped_visuals.empty()) return false;  // the user said no: the current scene is kept
      } catch (const std::exception&) {
        // Not only visuals: the first error is the one to show.
      }
    }
    if (error) *error = msg;
    QMessageBox::critical(this, tr("Cannot open scene"),
                          tr("Could not open %1:\n\n%2\n\nThe current scene is kept.").arg(QDir::toNativeSeparators(path), msg));
    return false;
  }
}

// File > Import robot (URDF): the core builds the whole new scene first, so a bad file
// changes nothing; the import is one undoable edit (or a new document for a new pair).
void MainWindow::importRobot() {
  // Starts where the shipped robot files are (the cwd means nothing to a student).
  const QString f = QFileDialog::getOpenFileName(this, tr("Import robot"), QString::fromStdString(robotsDir()),
                                                 tr("URDF (*.urdf)"));
  if (f.isEmpty()) return;
  try {
    const UrdfSummary sum = summarizeUrdf(f.toStdString());
    UrdfChain chain;
    if (sum.arm_tips.size() > 1) {
      QStringList tips;
      for (const auto& t : sum.arm_tips) tips << QString::fromStdString(t);
      bool ok = false;
      const QString tip = QInputDialog::getItem(this, tr("Import robot"), tr("%1 has several arms; tip link:")
                                                .arg(QString::fromStdString(sum.robot)), tips, 0, false, &ok);
      if (!ok) return;
      chain.tip = tip.toStdString();
    }
    QMessageBox box(QMessageBox::Question, tr("Import robot"),
                    tr("Use %1 as arm B of the current scene (a planar sub-chain in a planar scene), "
                       "or make a new scene of two of them?").arg(QFileInfo(f).fileName()), QMessageBox::Cancel, this);
    QPushButton* add = box.addButton(tr("Arm B of this scene"), QMessageBox::AcceptRole);
    QPushButton* pair = box.addButton(tr("New two-arm scene"), QMessageBox::AcceptRole);
    box.exec();
    if (box.clickedButton() != add && box.clickedButton() != pair) return;
    const bool new_pair = box.clickedButton() == pair;
    // A new pair replaces the document (arm B is an undoable edit of it).
    if (new_pair && !confirmDiscard()) return;
    runner_->setPlaying(false);
    Scene s;
    try {
      s = sceneWithUrdfArm(doc_->scene(), f.toStdString(), chain, new_pair);
    } catch (const UnreadableVisualError&) {
      UrdfReport report;
      s = sceneWithUrdfArm(doc_->scene(), f.toStdString(), chain, new_pair, {.skip_unreadable_visuals = true}, &report);
      if (!offerToSkipVisuals(this, QFileInfo(f).fileName(), report.skipped_visuals)) return;
    }
    if (new_pair) doc_->setScene(s, QString());
    else doc_->edit(s, Document::Everything, tr("import %1").arg(QFileInfo(f).fileName()));
  } catch (const std::exception& e) {
    QMessageBox::critical(this, tr("Cannot import robot"),
                          tr("Could not import %1:\n\n%2\n\nThe scene is unchanged.")
                              .arg(QDir::toNativeSeparators(f), QString::fromStdString(e.what())));
  }
}

bool MainWindow::saveFile(const QString& path) {
  try {
    doc_->save(path);
    addRecent(path);
    const QString dir = QFileInfo(path).absolutePath();
    if (!inShippedScenes(dir)) QSettings().setValue("scenes/userDir", dir);  // Save As starts here next time
    return true;
  } catch (const std::exception& e) {
    QMessageBox::critical(this, tr("Cannot save scene"),
                          tr("Could not save %1:\n\n%2").arg(QDir::toNativeSeparators(path), QString::fromStdString(e.what())));
    return false;
  }
}

bool MainWindow::exportScene(const QString& path) {
  if (is3D()) {
    if (path.endsWith(".svg", Qt::CaseInsensitive)) return false;  // shaded GL has no vector form
    const QImage img = view3d_->grabFramebuffer();
    return !img.isNull() && img.save(path);
  }
  // Split: both halves side by side, as on screen (each names its run in its legend).
  std::vector<SceneView*> views{view_};
  if (compareSplit()) views.push_back(view_b_);
  QSize size(0, 0);
  for (SceneView* v : views) size = QSize(size.width() + v->width(), std::max(size.height(), v->height()));
  auto paintAll = [&](QPainter& p, const std::function<void(QPainter&, SceneView*)>& one) {
    int x = 0;
    for (SceneView* v : views) {
      p.save();
      p.translate(x, 0);
      p.setClipRect(v->rect());
      one(p, v);
      p.restore();
      if (x > 0) {
        p.setPen(QPen(QColor(120, 120, 120), 1));
        p.drawLine(QPointF(x + 0.5, 0), QPointF(x + 0.5, size.height()));
      }
      x += v->width();
    }
  };
  if (path.endsWith(".svg", Qt::CaseInsensitive)) {
    QSvgGenerator gen;
    gen.setFileName(path);
    gen.setSize(size);
    gen.setViewBox(QRect(QPoint(0, 0), size));
    gen.setTitle(windowTitle());
    QPainter p(&gen);
    if (!p.isActive()) return false;
    paintAll(p, [](QPainter& q, SceneView* v) { v->paintScene(q); });
    return p.end();
  }
  const qreal dpr = view_->devicePixelRatioF();  // the frames' own resolution
  QImage img(size * dpr, QImage::Format_RGB32);
  img.setDevicePixelRatio(dpr);
  img.fill(Qt::white);
  bool ok = true;
  {
    QPainter p(&img);
    paintAll(p, [&ok](QPainter& q, SceneView* v) {
      const QImage frame = v->grabFramebuffer();
      ok = ok && !frame.isNull();
      q.drawImage(QRect(QPoint(0, 0), v->size()), frame);
    });
  }
  return ok && img.save(path);
}

QImage MainWindow::grabWindowImage() {
  // QWidget::grab paints the widgets only; the scene view is a GL window of its own, so its
  // frame is laid over the place it occupies.
  QImage img = grab().toImage();
  std::vector<GlHost*> views{is3D() ? static_cast<GlHost*>(view3d_) : static_cast<GlHost*>(view_)};
  if (!is3D() && compareSplit()) views.push_back(view_b_);
  QPainter p(&img);
  for (GlHost* v : views) {
    const QImage frame = v->grabFramebuffer();
    if (!frame.isNull()) p.drawImage(QRect(v->mapTo(this, QPoint(0, 0)), v->size()), frame);
  }
  p.end();
  return img;
}

bool MainWindow::exportPlot(int i, const QString& path) {
  PlotChart* c = plots_->chart(i);
  plots_->refresh();
  if (path.endsWith(".csv", Qt::CaseInsensitive)) {
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly)) return false;
    f.write(c->csv().toUtf8());
    return f.commit();
  }
  if (path.endsWith(".svg", Qt::CaseInsensitive)) {
    QSvgGenerator gen;
    gen.setFileName(path);
    gen.setSize(c->size());
    gen.setViewBox(QRect(QPoint(0, 0), c->size()));
    QPainter p(&gen);
    if (!p.isActive()) return false;
    c->render(&p);
    return p.end();
  }
  return c->grab().save(path);
}

ExportDialog* MainWindow::openExportDialog(bool exec) {
  runner_->setPlaying(false);
  auto* d = new ExportDialog(doc_->scene(), this);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &ExportDialog::exported, this, [this](const QString& path) {
    statusBar()->showMessage(tr("Exported %1").arg(QDir::toNativeSeparators(path)), 8000);
  });
  if (exec)
    d->exec();
  else
    d->show();
  return exec ? nullptr : d;
}

bool MainWindow::saveOrAsk(bool choose) {
  if (!choose && !doc_->filePath().isEmpty()) return saveFile(doc_->filePath());
  const QString f = QFileDialog::getSaveFileName(this, tr("Save scene"), saveAsStartPath(), tr("Scenes (*.json)"));
  return !f.isEmpty() && saveFile(f);
}

bool MainWindow::openAsked(const QString& path) { return confirmDiscard() && openFile(path); }

}  // namespace dal
