#pragma once
// Parameters dock (issue 23 point 4): every value of the scene the format lets one change
// (each task's and the controller's parameters, faults, path speed and points, sim.dt, ...)
// in one table with its unit, what the reader accepts and its meaning with the equation.
// An edit goes through the scene reader, exactly as headless --set PATH=VALUE does, so the
// range check and the error text are the reader's; a refused value names the path and the
// scene stays as it was. Each accepted edit is one undo step and takes effect live (arms,
// bases and sim restart the run).
#include <QWidget>

#include "widgets/document.h"

class QLabel;
class QLineEdit;
class QTableWidget;

namespace dal {

class ParameterPanel : public QWidget {
  Q_OBJECT
 public:
  ParameterPanel(Document* doc, QWidget* parent = nullptr);
  QTableWidget* table() { return table_; }
  /// Row of `path`, or -1.
  int rowOf(const QString& path) const;
  /// Sets `path` to `value` (JSON text, or a bare word for a string) as one undo step; false
  /// with the reader's reason (naming the path) shown under the table and in *error.
  bool setValue(const QString& path, const QString& value, QString* error = nullptr);
  QString message() const;

 private:
  void rebuild();
  Document* doc_;
  QLineEdit* filter_;
  QTableWidget* table_;
  QLabel* message_;
  bool building_ = false;
};

}  // namespace dal
