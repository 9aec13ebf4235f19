#pragma once
// File > Export picture...: what (the scene view, a plot, both plots, the whole window, or a
// clip of the run), at which size and scale, to which file (the format by its extension).
// Pictures are written at once; a clip runs in the background with a progress bar and a
// Cancel button in the window's status bar (ClipProgress), the window usable meanwhile.
#include <QDialog>
#include <QWidget>

#include "widgets/clip_export.h"
#include "widgets/picture_export.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGroupBox;
class QLabel;
class QLineEdit;
class QMenu;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace dal {

class MainWindow;

/// Adds File > Export picture... to `file` (the dialog on `w`).
void addPictureMenu(MainWindow* w, QMenu* file);

/// Starts a clip of `w`'s recorded run with its progress bar and Cancel in `w`'s status
/// bar; null with the reason in *error when it cannot start (nothing is written then).
/// The job deletes itself (and its progress bar) once finished; its message goes to the
/// status bar, and a failure also to a message box unless `quiet`.
ClipJob* startClip(MainWindow* w, const ClipSpec& spec, const QString& path, QString* error, bool quiet = false);

class PictureDialog : public QDialog {
  Q_OBJECT
 public:
  explicit PictureDialog(MainWindow* w);
  /// Index of the "Clip of the run (GIF)" entry in target().
  static constexpr int kClip = 5;
  QComboBox* target() { return target_; }
  QSpinBox* widthBox() { return width_; }
  QSpinBox* heightBox() { return height_; }
  QDoubleSpinBox* scaleBox() { return scale_; }
  QCheckBox* fitBox() { return fit_; }
  QDoubleSpinBox* fromBox() { return from_; }
  QDoubleSpinBox* toBox() { return to_; }
  QSpinBox* fpsBox() { return fps_; }
  QLineEdit* fileEdit() { return file_; }
  QPushButton* exportButton() { return export_; }
  /// What Export does now: false with a message box on failure (the dialog stays open).
  bool exportNow();
  PictureSpec pictureSpec() const;
  ClipSpec clipSpec() const;

 private:
  void targetChanged();
  void browse();
  MainWindow* w_;
  QComboBox *target_, *preset_;
  QSpinBox *width_, *height_, *fps_;
  QDoubleSpinBox *scale_, *from_, *to_;
  QCheckBox* fit_;
  QGroupBox* clip_;
  QLineEdit* file_;
  QLabel* note_;
  QPushButton* export_;
};

/// The running clip's row in the status bar: "Clip 12/150", a progress bar, Cancel.
class ClipProgress : public QWidget {
  Q_OBJECT
 public:
  ClipProgress(ClipJob* job, QWidget* parent);
  QProgressBar* bar() { return bar_; }
  QPushButton* cancelButton() { return cancel_; }

 private:
  QLabel* label_;
  QProgressBar* bar_;
  QPushButton* cancel_;
};

}  // namespace dal
