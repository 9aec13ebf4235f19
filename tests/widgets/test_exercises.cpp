// The Exercises dock (issue 26 point 2), by QTest input only: for every exercise of every
// preset's lesson, the untouched preset checked from t = 0 stays "not reached" with the
// measured value, then the exercise's solution is performed (a drag of the obstacle in the
// scene view, or typing into the Parameters dock) and the dock turns it "reached"; saved, the
// file graded by headless --exercise gives the same verdict and the same measured lines. A
// hint opens on request; a reached exercise is remembered per user until Reset progress.
#include <QDockWidget>
#include <QPushButton>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QtTest>

#include <filesystem>
#include <set>

#include "tests/common/run_app.h"
#include "core/io/scene_io.h"
#include "core/io/exercise.h"
#include "widget_test_util.h"
#include "widgets/exercise_panel.h"
#include "widgets/main_window.h"
#include "widgets/parameter_panel.h"
#include "widgets/scene_view.h"

using namespace dal;
using dal::test::openWindow;
using dal::test::typeValue;

namespace {

QString presetFile(const std::string& name) { return MainWindow::scenesDir() + "/" + QString::fromStdString(name) + ".json"; }

void click(QPushButton* b) {
  QVERIFY(b && b->isEnabled());
  b->window()->raise();
  QTest::mouseClick(b, Qt::LeftButton);
  QTest::qWait(10);
}

/// Shows the tab of the dock holding `panel`.
void raiseDockOf(MainWindow& w, QWidget* panel) {
  for (QDockWidget* d : w.findChildren<QDockWidget*>())
    if (d->widget() && d->widget()->isAncestorOf(panel)) d->raise();
  QTest::qWait(20);
}

/// Drags obstacle k in the 2D view from its centre to `to` (press, moves, release).
void dragObstacle(MainWindow& w, int k, const Vec3& to) {
  SceneView* v = w.view();
  const QPoint p0 = v->toScreen(w.document()->scene().obstacles[k].center).toPoint();
  const QPoint p1 = v->toScreen(to).toPoint();
  QVERIFY2(v->rect().contains(p0) && v->rect().contains(p1), "obstacle or its goal off the view");
  QTest::mousePress(v, Qt::LeftButton, {}, p0);
  for (int i = 1; i <= 8; ++i) QTest::mouseMove(v, p0 + (p1 - p0) * i / 8);
  QTest::mouseRelease(v, Qt::LeftButton, {}, p1);
  QTest::qWait(20);
}

/// Performs one step of a solution as a student does: an obstacle's centre by a drag, any
/// other value by typing it into the Parameters dock.
void perform(MainWindow& w, const std::string& path, const std::string& value) {
  static const QRegularExpression centre("^obstacles\\[(\\d+)\\]\\.center$");
  const auto m = centre.match(QString::fromStdString(path));
  if (m.hasMatch()) {
    const nlohmann::json c = nlohmann::json::parse(value);
    const int k = m.captured(1).toInt();
    dragObstacle(w, k, Vec3(c[0].get<double>(), c[1].get<double>(), 0));
    const Vec3 got = w.document()->scene().obstacles[k].center;
    QVERIFY2(std::abs(got.x() - c[0].get<double>()) < 3 / w.view()->pixelsPerMetre() &&
                 std::abs(got.y() - c[1].get<double>()) < 3 / w.view()->pixelsPerMetre(),
             qPrintable(QString("dragged to %1, %2").arg(got.x()).arg(got.y())));
    return;
  }
  ParameterPanel* p = w.parameters();
  raiseDockOf(w, p);
  const int row = p->rowOf(QString::fromStdString(path));
  QVERIFY2(row >= 0, path.c_str());
  typeValue(p->table(), row, QString::fromStdString(value));
  QVERIFY2(p->message().isEmpty() || !p->message().contains("refused"), qPrintable(p->message()));
}

QStringList detailLines(ExercisePanel* x, int i) { return x->detailText(i).split('\n', Qt::SkipEmptyParts); }

}  // namespace

class TestExercises : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

  void everyExerciseReachedByItsSolutionNotByThePreset() {
    QTemporaryDir tmp;
    std::set<std::string> lessons;
    int n = 0;
    for (const auto& f : std::filesystem::directory_iterator(MainWindow::scenesDir().toStdString())) {
      if (f.path().extension() != ".json") continue;
      const Scene s = loadScene(f.path().string()).scene;
      if (!lessons.insert(lessonPath(s)).second) continue;
      const std::vector<Exercise> list = loadExercises(s);
      for (int i = 0; i < static_cast<int>(list.size()); ++i) {
        const Exercise& e = list[i];
        const QString what = QString::fromStdString(e.preset + ": " + e.label);
        MainWindow w;
        QVERIFY(openWindow(w, presetFile(e.preset)));
        ExercisePanel* x = w.exercises();
        raiseDockOf(w, x);
        QCOMPARE(x->count(), static_cast<int>(list.size()));
        QVERIFY(x->result(i).state == ExerciseState::NotStarted);
        // A wrong attempt (the preset untouched): not reached, each clause with its value.
        click(x->checkButton());
        QVERIFY2(x->result(i).state == ExerciseState::NotYet && x->result(i).decided, qPrintable(what));
        QVERIFY2(x->stateText(i).startsWith("Not reached in this run"), qPrintable(x->stateText(i)));
        QVERIFY2(x->detailText(i).contains("not met") && x->detailText(i).contains(" = "), qPrintable(x->detailText(i)));
        for (const ClauseResult& c : x->result(i).clauses)
          if (c.state == ClauseResult::State::Failed) QVERIFY2(c.known, qPrintable(what + ": " + QString::fromStdString(c.line())));
        // The solution, by input.
        for (const auto& [path, value] : e.solution) perform(w, path, value);
        raiseDockOf(w, x);
        // The edit is checked at once (the run restarted or goes on), then from t = 0.
        click(x->checkButton());
        QVERIFY2(x->result(i).state == ExerciseState::Reached, qPrintable(what + "\n" + x->detailText(i)));
        QVERIFY2(x->stateText(i).startsWith("Reached at t = "), qPrintable(x->stateText(i)));
        QVERIFY(x->remembered(i));
        // Saved and graded headless: the same verdict, the same measured lines.
        const QString file = tmp.path() + QString("/student_%1.json").arg(++n);
        w.document()->save(file);
        const auto r = dal::testing::runApp({"--headless", file, "--exercise", QString::number(i + 1)});
        QVERIFY2(r.code == 0, qPrintable(what + "\n" + r.out + r.err));
        for (const QString& l : detailLines(x, i)) QVERIFY2(r.out.contains(l), qPrintable(l + "\nnot in\n" + r.out));
      }
    }
    QCOMPARE(lessons.size(), size_t(12));
  }

  void hintOnRequestAndProgressReset() {
    MainWindow w;
    QVERIFY(openWindow(w, presetFile("obstacle_wheelchair_no_obstacle")));
    ExercisePanel* x = w.exercises();
    raiseDockOf(w, x);
    QVERIFY(x->count() >= 2);
    QVERIFY(!x->hintShown(0));
    click(x->hintButton(0));
    QVERIFY(x->hintShown(0));
    // Reached once (by the obstacle task's check box in the Parameters dock), remembered...
    perform(w, "tasks[2].enabled", "true");
    raiseDockOf(w, x);
    click(x->checkButton());
    QVERIFY(x->result(0).state == ExerciseState::Reached);
    // ... also in a new window (per user, QSettings), until Reset progress.
    MainWindow w2;
    QVERIFY(openWindow(w2, presetFile("obstacle_wheelchair_no_obstacle")));
    QVERIFY(w2.exercises()->remembered(0));
    raiseDockOf(w2, w2.exercises());
    click(w2.exercises()->resetProgressButton());
    QVERIFY(!w2.exercises()->remembered(0));
    // A live edit in the middle of a run is said: the verdict covers a changed run.
    QVERIFY(x->note().isEmpty());
    w.runner()->reset();
    w.runner()->settle(0.2);
    perform(w, "tasks[2].gain", "3");
    QVERIFY2(x->note().contains("edited at t = 0.2"), qPrintable(x->note()));
  }
};

QTEST_MAIN(TestExercises)
#include "test_exercises.moc"
