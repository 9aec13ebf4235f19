// The Parameters dock (issue 23 point 4): every field of every task type (the task table
// walked) edited by typing into the panel, each edit one undo step that takes effect in the
// running simulation, undone back to the value before; a value the reader refuses names the
// path and changes nothing; the controller's options and sim.dt likewise.
#include <QDockWidget>
#include <QLabel>
#include <QLineEdit>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>
#include <nlohmann/json.hpp>
#include <set>

#include "core/control/task_table.h"
#include "core/io/atomic_file.h"
#include "core/io/scene_io.h"
#include "core/io/scene_source.h"
#include "widget_test_util.h"
#include "widgets/main_window.h"
#include "widgets/parameter_panel.h"

using namespace dal;
using dal::test::openWindow;
using dal::test::typeValue;

namespace {

/// The value a test types for a parameter: numbers (and lists of them) scaled by 0.99 (0
/// becomes 0.1), which keeps every ordering the reader checks (q_T inside q_L, from != to);
/// booleans flipped. Empty for indices, priorities and words, which name things rather than
/// tune them (they are edited in the word tests below).
QString nudged(const std::string& key, const nlohmann::json& v) {
  for (const char* k : {"arm", "joint", "arms", "priority", "type", "kind", "rule", "master"})
    if (key == k) return {};
  if (v.is_boolean()) return v.get<bool>() ? "false" : "true";
  auto scale = [](const nlohmann::json& x) -> nlohmann::json {
    const double d = x.get<double>();
    return d == 0 ? 0.1 : d * 0.99;
  };
  if (v.is_number()) return QString::fromStdString(scale(v).dump());
  if (v.is_array() && !v.empty() && v[0].is_number()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& x : v) out.push_back(scale(x));
    return QString::fromStdString(out.dump());
  }
  return {};
}

std::string valueAt(const Scene& s, const std::string& path) {
  for (const SceneParameter& p : sceneParameters(s))
    if (p.path == path) return p.value;
  return "<missing>";
}

}  // namespace

class TestParameters : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

  // Every task type of the task table, every one of its fields: typed, applied live, undone.
  void everyTaskFieldEditsAndUndoes() {
    // scene_good.json has most task types; the rest are added so the walk covers the table.
    nlohmann::json j = nlohmann::json::parse(readFile(std::string(DAL_TEST_DATA_DIR) + "/scene_good.json"));
    std::set<std::string> have;
    for (const auto& t : j["tasks"]) have.insert(t["type"].get<std::string>());
    for (const TaskKind& k : taskKinds()) {
      const std::string w(k.word);
      if (have.count(w)) continue;
      nlohmann::json t = {{"type", w}, {"priority", 4}, {"gain", 0.3}};
      if (k.type == TaskType::Orientation) t["target"] = nlohmann::json::array({0.3});
      j["tasks"].push_back(t);
      have.insert(w);
    }
    QTemporaryDir tmp;
    const QString file = tmp.filePath("all_tasks.json");
    writeFileAtomic(file.toStdString(), j.dump(2));
    MainWindow w;
    QVERIFY(openWindow(w, file));
    ParameterPanel* p = w.parameters();
    QVERIFY(p);
    for (QDockWidget* d : w.findChildren<QDockWidget*>())
      if (d->objectName() == "Parameters") {
        d->show();
        d->raise();
      }
    QTest::qWait(50);
    QTableWidget* t = p->table();
    QUndoStack* undo = w.document()->undoStack();

    std::set<std::string> edited_types;
    int edits = 0;
    const Scene original = w.document()->scene();
    for (size_t ti = 0; ti < original.tasks.size(); ++ti) {
      const std::string pre = "tasks[" + std::to_string(ti) + "]";
      const nlohmann::json tj = nlohmann::json::parse(sceneToJson(original))["tasks"][ti];
      for (const SceneParameter& par : sceneParameters(original)) {
        if (par.path.rfind(pre + ".", 0) != 0) continue;
        const std::string key = par.path.substr(par.path.rfind('.') + 1);
        const QString typed = nudged(key.substr(0, key.find('[')), nlohmann::json::parse(par.value));
        if (typed.isEmpty()) continue;
        const int row = p->rowOf(QString::fromStdString(par.path));
        QVERIFY2(row >= 0, par.path.c_str());
        QVERIFY2(!t->item(row, 3)->text().isEmpty() || key.find('[') != std::string::npos || key == "target" ||
                     key == "q_opt" || key == "start_time" || key == "from" || key == "to",
                 ("no accepted range shown for " + par.path).c_str());
        const int before = undo->index();  // undone steps stay on the stack as redo
        const std::string was = valueAt(w.document()->scene(), par.path);
        typeValue(t, row, typed);
        QVERIFY2(undo->index() == before + 1 && undo->count() == before + 1,
                 qPrintable(QString::fromStdString(par.path) + ": " + p->message()));
        const std::string now = valueAt(w.document()->scene(), par.path);
        QVERIFY2(now != was, par.path.c_str());
        QCOMPARE(QString::fromStdString(now), QString::fromStdString(nlohmann::json::parse(typed.toStdString()).dump()));
        // Live: the running simulation has the edit.
        QCOMPARE(QString::fromStdString(valueAt(w.runner()->sim()->scene(), par.path)), QString::fromStdString(now));
        undo->undo();
        QCOMPARE(QString::fromStdString(valueAt(w.document()->scene(), par.path)), QString::fromStdString(was));
        QCOMPARE(t->item(row, 1)->text(), QString::fromStdString(was));
        edited_types.insert(tj["type"].get<std::string>());
        ++edits;
      }
    }
    QVERIFY2(w.document()->scene() == original, "undo did not give the scene back");
    for (const TaskKind& k : taskKinds()) QVERIFY2(edited_types.count(std::string(k.word)), k.word.data());
    qInfo("%d task fields edited and undone over %zu task types", edits, edited_types.size());
    QVERIFY(edits >= 20);
  }

  // Values the reader refuses: the path named, nothing changed, no undo step.
  void refusedValuesNameThePath() {
    MainWindow w;
    QVERIFY(openWindow(w, MainWindow::scenesDir() + "/obstacle_wheelchair.json"));
    ParameterPanel* p = w.parameters();
    const Scene before = w.document()->scene();
    const int steps = w.document()->undoStack()->count();
    int row = -1;
    for (int r = 0; r < p->table()->rowCount(); ++r)
      if (p->table()->item(r, 0)->text().endsWith(".threshold") && row < 0) row = r;
    QVERIFY(row >= 0);
    const QString path = p->table()->item(row, 0)->text();
    const QString shown = p->table()->item(row, 1)->text();
    typeValue(p->table(), row, "-0.1");
    QVERIFY2(p->message().contains(path) && p->message().startsWith("Refused"), qPrintable(p->message()));
    QCOMPARE(p->table()->item(row, 1)->text(), shown);
    QVERIFY(w.document()->scene() == before);
    QCOMPARE(w.document()->undoStack()->count(), steps);
    QString why;
    QVERIFY(!p->setValue("controller.solver", "fastest", &why));
    QVERIFY2(why.contains("controller.solver"), qPrintable(why));
    QVERIFY(!p->setValue("tasks[99].gain", "1", &why));
    QVERIFY2(why.contains("tasks[99]"), qPrintable(why));
    QVERIFY(!p->setValue("sim.dt", "nan", &why));
    QVERIFY(w.document()->scene() == before);
  }

  // The controller's options and the step: words and numbers, each one undo step.
  void controllerAndStep() {
    MainWindow w;
    QVERIFY(openWindow(w, MainWindow::scenesDir() + "/sns_example.json"));
    ParameterPanel* p = w.parameters();
    QUndoStack* undo = w.document()->undoStack();
    const int r = p->rowOf("controller.solver");
    QVERIFY(r >= 0);
    typeValue(p->table(), r, "dls");
    QVERIFY(w.document()->scene().controller.solver == Solver::DLS);
    QVERIFY(w.runner()->sim()->scene().controller.solver == Solver::DLS);
    const int d = p->rowOf("sim.dt");
    QVERIFY(d >= 0);
    QVERIFY(p->table()->item(d, 2)->text() == "s");
    typeValue(p->table(), d, "0.002");
    QCOMPARE(w.document()->scene().dt, 0.002);
    QCOMPARE(w.runner()->sim()->scene().dt, 0.002);  // the run restarted with it
    undo->undo();
    undo->undo();
    QCOMPARE(w.document()->scene().dt, 0.001);
    QVERIFY(w.document()->scene().controller.solver != Solver::DLS);
  }
};

QTEST_MAIN(TestParameters)
#include "test_parameters.moc"
