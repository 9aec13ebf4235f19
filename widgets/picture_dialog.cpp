#include "widgets/picture_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QStatusBar>

#include "widgets/main_window.h"

namespace dal {

void addPictureMenu(MainWindow* w, QMenu* file) {
  QAction* a = file->addAction(QObject::tr("Export &picture or clip..."), w, [w] {
    auto* d = new PictureDialog(w);
    d->setAttribute(Qt::WA_DeleteOnClose);
    d->open();
  });
  a->setObjectName("exportPicture");
  a->setToolTip(QObject::tr("The scene view, the plots or the window at a chosen size (PNG, SVG), or a clip of the run (GIF)"));
}

ClipJob* startClip(MainWindow* w, const ClipSpec& spec, const QString& path, QString* error, bool quiet) {
  if (w->findChild<ClipJob*>()) {
    if (error) *error = QObject::tr("a clip is being made already; cancel it or wait for it");
    return nullptr;
  }
  auto* job = new ClipJob(w, spec, path, w);
  if (!job->start(error)) {
    delete job;
    return nullptr;
  }
  auto* row = new ClipProgress(job, w);
  w->statusBar()->addPermanentWidget(row);
  QObject::connect(job, &ClipJob::finished, w, [w, job, row, quiet](bool ok, const QString& message) {
    w->statusBar()->showMessage(message, 15000);
    row->deleteLater();
    job->deleteLater();
    if (!ok && !quiet && !message.contains(QObject::tr("cancelled")))
      QMessageBox::warning(w, QObject::tr("Clip"), message);
  });
  return job;
}

ClipProgress::ClipProgress(ClipJob* job, QWidget* parent) : QWidget(parent) {
  setObjectName("ClipProgress");
  auto* h = new QHBoxLayout(this);
  h->setContentsMargins(0, 0, 0, 0);
  label_ = new QLabel(tr("Clip 0/%1").arg(job->frameCount()), this);
  bar_ = new QProgressBar(this);
  bar_->setRange(0, job->frameCount());
  bar_->setValue(0);
  bar_->setMaximumWidth(160);
  cancel_ = new QPushButton(tr("Cancel clip"), this);
  cancel_->setToolTip(tr("Stop making %1 (no file is left)").arg(QDir::toNativeSeparators(job->path())));
  h->addWidget(label_);
  h->addWidget(bar_);
  h->addWidget(cancel_);
  connect(cancel_, &QPushButton::clicked, job, &ClipJob::cancel);
  connect(job, &ClipJob::progress, this, [this](int done, int total) {
    bar_->setValue(done);
    label_->setText(tr("Clip %1/%2").arg(done).arg(total));
  });
}

PictureDialog::PictureDialog(MainWindow* w) : QDialog(w), w_(w) {
  setObjectName("pictureDialog");
  setWindowTitle(tr("Export picture or clip"));
  auto* form = new QFormLayout;
  target_ = new QComboBox(this);
  for (PictureTarget t : {PictureTarget::Scene, PictureTarget::Plot1, PictureTarget::Plot2, PictureTarget::Plots,
                          PictureTarget::Window})
    target_->addItem(pictureTargetName(t));
  target_->addItem(tr("Clip of the run (GIF)"));
  form->addRow(tr("&What:"), target_);

  preset_ = new QComboBox(this);
  const QList<QSize> sizes{{1280, 720}, {1920, 1080}, {2560, 1440}, {3840, 2160}};
  for (const QSize& s : sizes) preset_->addItem(QStringLiteral("%1 x %2").arg(s.width()).arg(s.height()), s);
  preset_->addItem(tr("Other"));
  width_ = new QSpinBox(this);
  height_ = new QSpinBox(this);
  for (QSpinBox* b : {width_, height_}) b->setRange(16, 8192), b->setSuffix(tr(" px"));
  width_->setValue(1920);
  height_->setValue(1080);
  preset_->setCurrentIndex(1);
  auto* size_row = new QHBoxLayout;
  size_row->addWidget(preset_);
  size_row->addWidget(width_);
  size_row->addWidget(new QLabel(QStringLiteral("x"), this));
  size_row->addWidget(height_);
  form->addRow(tr("&Size:"), size_row);
  connect(preset_, &QComboBox::activated, this, [this](int i) {
    const QSize s = preset_->itemData(i).toSize();
    if (s.isValid()) width_->setValue(s.width()), height_->setValue(s.height());
  });
  auto syncPreset = [this] {
    const int i = preset_->findData(QSize(width_->value(), height_->value()));
    preset_->setCurrentIndex(i >= 0 ? i : preset_->count() - 1);
  };
  connect(width_, &QSpinBox::valueChanged, this, syncPreset);
  connect(height_, &QSpinBox::valueChanged, this, syncPreset);

  scale_ = new QDoubleSpinBox(this);
  scale_->setRange(0, 16);
  scale_->setSingleStep(0.25);
  scale_->setSpecialValueText(tr("auto (height / 540)"));
  scale_->setValue(0);
  scale_->setToolTip(tr("Device pixels per screen pixel: text, lines and markers grow with it. Auto lays a "
                        "1920x1080 picture out as a 960x540 view at 2x, a 3840x2160 one the same at 4x."));
  form->addRow(tr("S&cale:"), scale_);
  fit_ = new QCheckBox(tr("Fit the arms, obstacles and path (else the region the view shows)"), this);
  form->addRow(QString(), fit_);

  clip_ = new QGroupBox(tr("Clip"), this);
  auto* cf = new QFormLayout(clip_);
  const Simulation* sim = w->runner()->sim();
  const double t_end = sim && !sim->samples().empty() ? sim->samples().back().t : 0;
  from_ = new QDoubleSpinBox(clip_);
  to_ = new QDoubleSpinBox(clip_);
  for (QDoubleSpinBox* b : {from_, to_}) b->setRange(0, 1e6), b->setDecimals(2), b->setSuffix(tr(" s"));
  to_->setValue(t_end);
  auto* range = new QHBoxLayout;
  range->addWidget(from_);
  range->addWidget(new QLabel(tr("to"), clip_));
  range->addWidget(to_);
  cf->addRow(tr("&Time:"), range);
  fps_ = new QSpinBox(clip_);
  fps_->setRange(1, 50);
  fps_->setValue(15);
  fps_->setSuffix(tr(" frames/s"));
  cf->addRow(tr("&Rate:"), fps_);
  form->addRow(clip_);

  file_ = new QLineEdit(this);
  auto* browse = new QPushButton(tr("&Browse..."), this);
  connect(browse, &QPushButton::clicked, this, &PictureDialog::browse);
  auto* file_row = new QHBoxLayout;
  file_row->addWidget(file_);
  file_row->addWidget(browse);
  form->addRow(tr("&File:"), file_row);
  note_ = new QLabel(this);
  note_->setWordWrap(true);
  form->addRow(note_);

  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Cancel, this);
  export_ = buttons->addButton(tr("&Export"), QDialogButtonBox::AcceptRole);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(export_, &QPushButton::clicked, this, [this] {
    if (exportNow()) accept();
  });
  auto* v = new QVBoxLayout(this);
  v->addLayout(form);
  v->addWidget(buttons);
  connect(target_, &QComboBox::currentIndexChanged, this, &PictureDialog::targetChanged);
  targetChanged();
}

void PictureDialog::targetChanged() {
  const bool clip = target_->currentIndex() == kClip;
  clip_->setVisible(clip);
  const bool scene_like = clip || target_->currentIndex() == 0;
  fit_->setVisible(scene_like);
  const QString dir = QFileInfo(file_->text()).path();
  const QString base = clip ? QStringLiteral("clip.gif") : target_->currentIndex() == 0 ? QStringLiteral("scene.png")
                                                        : target_->currentIndex() == 4 ? QStringLiteral("window.png")
                                                                                        : QStringLiteral("plots.png");
  file_->setText(file_->text().isEmpty() ? QDir(QDir::homePath()).filePath(base) : QDir(dir).filePath(base));
  note_->setText(clip ? tr("The recorded run, frame by frame, drawn as the scene view draws it; made in the "
                           "background (progress and Cancel in the status bar).")
                      : target_->currentIndex() == 4 ? tr("PNG or JPEG.") : tr("PNG, JPEG, or SVG (vector)."));
}

void PictureDialog::browse() {
  const bool clip = target_->currentIndex() == kClip;
  const QString filter = clip ? tr("GIF (*.gif)")
                              : target_->currentIndex() == 4 ? tr("PNG (*.png);;JPEG (*.jpg)")
                                                             : tr("PNG (*.png);;SVG (*.svg);;JPEG (*.jpg)");
  const QString f = QFileDialog::getSaveFileName(this, windowTitle(), file_->text(), filter);
  if (!f.isEmpty()) file_->setText(f);
}

PictureSpec PictureDialog::pictureSpec() const {
  PictureSpec s;
  s.target = static_cast<PictureTarget>(std::min(target_->currentIndex(), 4));
  s.size = QSize(width_->value(), height_->value());
  s.scale = scale_->value();
  s.fit = fit_->isChecked();
  return s;
}

ClipSpec PictureDialog::clipSpec() const {
  ClipSpec c;
  c.t0 = from_->value();
  c.t1 = to_->value();
  c.fps = fps_->value();
  c.size = QSize(width_->value(), height_->value());
  c.scale = scale_->value();
  c.fit = fit_->isChecked();
  return c;
}

bool PictureDialog::exportNow() {
  const QString path = file_->text().trimmed();
  QString why;
  if (path.isEmpty()) {
    why = tr("Choose a file to write.");
  } else if (target_->currentIndex() == kClip) {
    if (!path.endsWith(".gif", Qt::CaseInsensitive)) why = tr("%1: a clip is written as GIF; choose a .gif file").arg(path);
    else if (startClip(w_, clipSpec(), path, &why)) return true;
  } else {
    why = savePicture(*w_, pictureSpec(), path);
    if (why.isEmpty()) {
      w_->statusBar()->showMessage(tr("Exported %1").arg(QDir::toNativeSeparators(path)), 8000);
      return true;
    }
  }
  QMessageBox::warning(this, windowTitle(), why);
  return false;
}

}  // namespace dal
