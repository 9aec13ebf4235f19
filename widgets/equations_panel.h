#pragma once
// Equations dock: for the level chosen, the term of the hierarchy that produces its share of
// dq, written out in the thesis's notation ((3.26), (4.15), (5.12), (5.16)-(5.17), (6.16)-
// (6.19), (3.21) per level), and beside it the numbers of the instant shown: J_k, xdot_d,
// K e, s_k, the level's term and contribution, P_R, W (5.11, 5.13), W_R and q_f (6.17) and dq.
// Every number is the controller's: the live step's report, or while scrubbing the recorded
// step's report evaluated again (SimRunner::reportAt). Entries whose shown digits changed
// since the last instant shown are bold and coloured; a zero column of W or W_R is named.
#include <QComboBox>
#include <QLabel>
#include <QTextBrowser>
#include <QWidget>
#include <map>
#include <vector>

#include "widgets/document.h"
#include "widgets/sim_runner.h"

namespace dal {

class EquationsPanel : public QWidget {
  Q_OBJECT
 public:
  EquationsPanel(Document* doc, SimRunner* runner, QWidget* parent = nullptr);
  /// The level chooser: entry k is level k + 1 of the step shown.
  QComboBox* levelBox() { return level_; }
  /// Which instant is shown (live / recorded t).
  QLabel* header() { return header_; }
  QTextBrowser* view() { return view_; }
  /// The level shown (0-based; -1 when the step has none) and to choose one.
  int level() const;
  void setLevel(int k);
  void refresh();

  /// One matrix or vector as shown: its key (J, xdot_d, Ke, s, q_plus, term, contribution,
  /// P_R, W, W_R, q_f, dq), the report's values row-major (exact, not the printed digits), and
  /// which entries are marked changed since the last instant shown.
  struct Shown {
    QString key, title;
    int rows = 0, cols = 0;
    std::vector<double> values;
    std::vector<bool> changed;
  };
  const std::vector<Shown>& shown() const { return shown_; }
  /// The shown block with this key, or null.
  const Shown* find(const QString& key) const;
  /// The report the numbers are read from (null when none) and its instant.
  const StepReport* shownReport() const { return report_; }
  double shownTime() const { return t_; }
  /// Entries marked changed in the last refresh.
  int changedEntries() const;
  /// Width that shows the widest matrix of the last refresh without a horizontal scroll.
  int preferredWidth() const;

 protected:
  void showEvent(QShowEvent* e) override;

 private:
  void fillLevels(const StepReport& r);
  QString hierarchyHtml(const StepReport& r, int sel) const;
  QString termHtml(const StepReport& r, int k) const;
  /// Appends a block: a matrix with row and column labels (rows x cols values).
  void addBlock(QString& html, const QString& key, const QString& title, int rows, int cols, const double* v,
                const QStringList& row_labels, const QStringList& col_labels);
  Document* doc_;
  SimRunner* runner_;
  QComboBox* level_;
  QLabel* header_;
  QTextBrowser* view_;
  const StepReport* report_ = nullptr;
  double t_ = -1;
  std::vector<Shown> shown_;
  int widest_ = 0;  ///< characters of the widest matrix line shown
  /// Printed entries per block key: of the instant shown (current_) and of the one before
  /// (previous_), which the marks compare against.
  std::map<QString, QStringList> current_, previous_;
  double current_t_ = -1;
  QStringList level_names_;  ///< the chooser's entries (rebuilt when the levels change)
  bool dirty_ = true;
};

}  // namespace dal
