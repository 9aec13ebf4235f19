#include "widgets/exercise_panel.h"

#include <QApplication>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSettings>
#include <QVBoxLayout>
#include <cmath>

namespace dal {

namespace {

QLabel* wrapped(const QString& text, QWidget* parent) {
  auto* l = new QLabel(text, parent);
  l->setWordWrap(true);
  l->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return l;
}

QString key(const std::string& label) {
  QString k = QString::fromStdString(label);
  k.replace('/', '_');
  return k;
}

}  // namespace

ExercisePanel::ExercisePanel(Document* doc, SimRunner* runner, QWidget* parent)
    : QWidget(parent), doc_(doc), runner_(runner) {
  layout_ = new QVBoxLayout(this);
  header_ = wrapped({}, this);
  layout_->addWidget(header_);
  auto* buttons = new QHBoxLayout;
  check_ = new QPushButton(tr("Check from t = 0"), this);
  check_->setObjectName("exerciseCheck");
  check_->setToolTip(tr("Run the scene as it stands from t = 0 to its end at once: the verdict headless "
                        "--exercise gives on the saved file"));
  reset_ = new QPushButton(tr("Reset progress"), this);
  reset_->setObjectName("exerciseResetProgress");
  reset_->setToolTip(tr("Forget which exercises of this lesson you reached"));
  buttons->addWidget(check_);
  buttons->addWidget(reset_);
  buttons->addStretch(1);
  layout_->addLayout(buttons);
  note_ = wrapped({}, this);
  note_->hide();
  layout_->addWidget(note_);
  layout_->addStretch(1);

  connect(check_, &QPushButton::clicked, this, [this] {
    QApplication::setOverrideCursor(Qt::WaitCursor);
    runner_->runToEnd();
    QApplication::restoreOverrideCursor();
    refresh();
  });
  connect(reset_, &QPushButton::clicked, this, [this] {
    QSettings().remove(settingsGroup());
    was_reached_.assign(list_.size(), false);
    refresh();
  });
  connect(doc_, &Document::changed, this, [this](Document::Changes w) {
    if (w == Document::Everything) return reload();
    // A live edit during a run: the run from then on is another scene's (SimRunner has
    // already restarted it for an edit of the arms, leaving t = 0).
    const Simulation* sim = runner_->sim();
    if (sim && sim->t() > 0) edited_at_ = sim->t();
    refresh();
  });
  connect(runner_, &SimRunner::sceneRebuilt, this, [this] {
    edited_at_ = -1;
    refresh();
  });
  connect(runner_, &SimRunner::panelsDue, this, &ExercisePanel::refresh);
  connect(runner_, &SimRunner::finishedChanged, this, &ExercisePanel::refresh);
  reload();
}

QString ExercisePanel::settingsGroup() const {
  const Scene& s = doc_->scene();
  return "exercises/" + QString::fromStdString(s.lesson.empty() ? s.name : s.lesson);
}

void ExercisePanel::reload() {
  list_.clear();
  was_reached_.clear();
  error_.clear();
  try {
    list_ = loadExercises(doc_->scene());
  } catch (const std::exception& e) {
    error_ = QString::fromStdString(e.what());
  }
  delete list_widget_;
  list_widget_ = new QWidget(this);
  auto* v = new QVBoxLayout(list_widget_);
  v->setContentsMargins(0, 0, 0, 0);
  rows_.assign(list_.size(), {});
  const Scene& s = doc_->scene();
  for (size_t i = 0; i < list_.size(); ++i) {
    const Exercise& e = list_[i];
    auto* box = new QGroupBox(QString("%1. %2").arg(i + 1).arg(QString::fromStdString(e.label)), list_widget_);
    auto* b = new QVBoxLayout(box);
    b->addWidget(wrapped(QString::fromStdString(e.task), box));
    if (!e.preset.empty() && e.preset != s.name)
      b->addWidget(wrapped(tr("<i>Posed on the preset %1.</i>").arg(QString::fromStdString(e.preset)), box));
    auto* goal = wrapped(tr("Goal: <code>%1</code>").arg(QString::fromStdString(e.goal_text).toHtmlEscaped()), box);
    goal->setTextFormat(Qt::RichText);
    b->addWidget(goal);
    if (e.score) b->addWidget(wrapped(QString::fromStdString(e.score->formula()), box));
    Row& r = rows_[i];
    r.state = wrapped({}, box);
    r.state->setObjectName(QString("exerciseState%1").arg(i + 1));
    r.detail = wrapped({}, box);
    r.best = wrapped({}, box);
    r.hint = wrapped(tr("Hint: %1").arg(QString::fromStdString(e.hint)), box);
    r.hint->hide();
    r.hint_button = new QPushButton(tr("Hint"), box);
    r.hint_button->setObjectName(QString("exerciseHint%1").arg(i + 1));
    r.hint_button->setCheckable(true);
    connect(r.hint_button, &QPushButton::toggled, r.hint, &QWidget::setVisible);
    b->addWidget(r.state);
    b->addWidget(r.detail);
    b->addWidget(r.best);
    auto* hb = new QHBoxLayout;
    hb->addWidget(r.hint_button);
    hb->addStretch(1);
    b->addLayout(hb);
    b->addWidget(r.hint);
    v->addWidget(box);
  }
  layout_->insertWidget(layout_->count() - 1, list_widget_);
  const QString lesson = QString::fromStdString(lessonPath(s));
  if (!error_.isEmpty())
    header_->setText(tr("The lesson's exercises cannot be read: %1").arg(error_));
  else if (list_.empty())
    header_->setText(lesson.isEmpty() ? tr("This scene has no lesson, so no exercises.")
                                      : tr("The lesson of this scene has no exercises."));
  else
    header_->setText(tr("%n exercise(s) of the lesson. Each is checked as the run goes and after each edit; "
                        "play the run to its end, or check it from t = 0 at once.",
                        nullptr, count()));
  check_->setEnabled(!list_.empty());
  reset_->setEnabled(!list_.empty());
  edited_at_ = -1;
  refresh();
}

bool ExercisePanel::remembered(int i) const {
  return QSettings().value(settingsGroup() + "/" + key(list_[i].label) + "/reached", false).toBool();
}

void ExercisePanel::remember(int i) {
  QSettings st;
  const QString k = settingsGroup() + "/" + key(list_[i].label);
  st.setValue(k + "/reached", true);
  if (results_[i].score) {
    const double best = st.value(k + "/best_score", -1.0).toDouble();
    if (*results_[i].score > best) st.setValue(k + "/best_score", *results_[i].score);
  }
}

QString ExercisePanel::note() const {
  if (edited_at_ < 0) return {};
  return tr("The scene was edited at t = %1 s during this run, so the verdict covers a run that changed "
            "midway (and is not remembered). Check from t = 0 to grade the scene as it stands.")
      .arg(edited_at_, 0, 'g', 4);
}

void ExercisePanel::refresh() {
  results_.resize(list_.size());
  was_reached_.resize(list_.size(), false);
  const Simulation* sim = runner_->sim();
  static const std::vector<Sample> kNone;
  const std::vector<Sample>& samples = sim ? sim->samples() : kNone;
  const Metrics metrics = sim ? sim->metrics() : Metrics{};
  const Scene& s = sim ? sim->scene() : doc_->scene();
  for (size_t i = 0; i < list_.size(); ++i) {
    results_[i] = evaluateExercise(list_[i], s, samples, metrics, runner_->finished());
    // Written once per reached run (the verdict stays reached while the finished run is shown).
    const bool reached = results_[i].state == ExerciseState::Reached;
    if (reached && edited_at_ < 0 && !(i < was_reached_.size() && was_reached_[i])) remember(static_cast<int>(i));
    if (i < was_reached_.size()) was_reached_[i] = reached;
    const Row& r = rows_[i];
    const QString color = results_[i].state == ExerciseState::Reached ? "#1a7f37"
                          : results_[i].state == ExerciseState::NotYet ? "#b35900" : "#555555";
    r.state->setText(QString("<b><span style=\"color:%1\">%2</span></b>").arg(color, stateText(static_cast<int>(i)).toHtmlEscaped()));
    r.detail->setText(detailText(static_cast<int>(i)));
    QSettings st;
    const QString k = settingsGroup() + "/" + key(list_[i].label);
    if (st.value(k + "/reached", false).toBool()) {
      const double best = st.value(k + "/best_score", -1.0).toDouble();
      r.best->setText(best >= 0 ? tr("You reached it before (best score %1 %).").arg(std::round(best))
                                : tr("You reached it before."));
      r.best->show();
    } else {
      r.best->hide();
    }
  }
  note_->setText(note());
  note_->setVisible(!note().isEmpty());
}

QString ExercisePanel::stateText(int i) const {
  QString h = QString::fromStdString(results_[i].headline());
  if (!h.isEmpty()) h[0] = h[0].toUpper();
  return h;
}

QString ExercisePanel::detailText(int i) const {
  const ExerciseResult& r = results_[i];
  if (r.state == ExerciseState::NotStarted) return tr("Press Play, or Check from t = 0.");
  QStringList out;
  for (const ClauseResult& c : r.clauses) out << QString::fromStdString(c.line());
  if (!r.score_line.empty()) out << QString::fromStdString(r.score_line);
  return out.join("\n");
}

bool ExercisePanel::hintShown(int i) const { return rows_[i].hint_button->isChecked(); }
QPushButton* ExercisePanel::hintButton(int i) const { return rows_[i].hint_button; }

}  // namespace dal
