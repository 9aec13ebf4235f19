// The Equations dock (issue 26, point 4), driven by QTest input and read back from what it
// shows: its numbers are the StepReport's at the same instant, live and scrubbed (the
// scrubbed one against a headless run's report of the same step), entries that changed are
// marked, a zeroed column of W is named, and a student can read from its text alone what P_R
// is now and which column of W is zero.
#include <QRegularExpression>
#include <QScrollBar>
#include <QtTest>

#include "classroom_util.h"

using namespace dal;
using namespace dal::test;

namespace {
// The report's value of a shown block, row-major, as the dock lays it out.
std::vector<double> reportBlock(const StepReport& r, int k, const QString& key) {
  std::vector<double> v;
  auto add = [&](const auto& m) {
    for (int i = 0; i < m.rows(); ++i)
      for (int j = 0; j < m.cols(); ++j) v.push_back(m(i, j));
  };
  const LevelReport& L = r.level[k];
  if (key == "J") add(L.J);
  else if (key == "xdot_d") add(L.xdot_d.transpose());
  else if (key == "Ke") add(L.Ke.transpose());
  else if (key == "s_k") v.push_back(L.s);
  else if (key == "q_plus") add(L.q_plus.transpose());
  else if (key == "term") add(L.term.transpose());
  else if (key == "contribution") add(L.contribution.transpose());
  else if (key == "P_R") add(r.P_R);
  else if (key == "W") add(r.w.transpose());
  else if (key == "W_R")
    for (int j = 0; j < r.n; ++j) v.push_back(r.saturated[j] ? 0.0 : 1.0);
  else if (key == "q_f") add(r.q_f.transpose());
  else if (key == "dq") add(r.dq.transpose());
  else if (key == "s") v.push_back(r.s);
  return v;
}

// Every block the dock shows at level k against report r: the largest difference (1e300
// when a block's size differs or a block is not known).
double worstAgainst(EquationsPanel* eq, const StepReport& r, int k) {
  double worst = 0;
  for (const EquationsPanel::Shown& b : eq->shown()) {
    const std::vector<double> v = reportBlock(r, k, b.key);
    if (v.size() != b.values.size() || v.empty()) return 1e300;
    for (size_t i = 0; i < v.size(); ++i) worst = std::max(worst, std::abs(v[i] - b.values[i]));
  }
  return worst;
}

// The dock's printed matrix under the line that starts with `title` (plain text): its rows
// "label [ a b c ]" until a line without brackets.
std::vector<std::vector<double>> printedMatrix(const QString& text, const QString& title) {
  std::vector<std::vector<double>> m;
  const QStringList lines = text.split('\n');
  int i = 0;
  while (i < lines.size() && !lines[i].startsWith(title)) ++i;
  if (i == lines.size()) return m;
  for (++i; i < lines.size(); ++i) {
    const int a = lines[i].indexOf('['), b = lines[i].indexOf(']');
    if (a < 0 && m.empty()) continue;  // the column header
    if (a < 0 || b < a) break;
    std::vector<double> row;
    for (const QString& x : lines[i].mid(a + 1, b - a - 1).split(' ', Qt::SkipEmptyParts)) row.push_back(x.toDouble());
    m.push_back(row);
  }
  return m;
}

void stepKeys(MainWindow& w, int n) {
  for (int i = 0; i < n; ++i) QTest::keyClick(&w, Qt::Key_S);
  QTest::qWait(250);  // the panel tick
}

// Plays (Space) until simulated time t, then pauses.
bool playUntil(MainWindow& w, double t, int timeout_ms = 30000) {
  for (int i = 0; i < 4; ++i) QTest::keyClick(&w, Qt::Key_BracketRight);
  QTest::keyClick(&w, Qt::Key_Space);
  QElapsedTimer c;
  c.start();
  while (w.runner()->sim()->t() < t && c.elapsed() < timeout_ms) QTest::qWait(10);
  QTest::keyClick(&w, Qt::Key_Space);
  QTest::qWait(250);
  return w.runner()->sim()->t() >= t && !w.runner()->playing();
}
}  // namespace

class TestEquations : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QCoreApplication::setOrganizationName("DualArmLabTest"); }

  // Live: after each step, at every level, every number shown is the simulation's report's.
  void liveNumbersAreTheReport() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("joint_limits_case_II")));
    EquationsPanel* eq = w.equations();
    raiseDockOf(w, eq);
    QVERIFY(eq->isVisible());
    stepKeys(w, 3);
    const StepReport& r = w.runner()->sim()->report();
    QCOMPARE(eq->shownReport(), &r);
    QCOMPARE(eq->level(), 0);
    QCOMPARE(eq->levelBox()->count(), r.levels);
    QVERIFY(eq->header()->text().contains("live, last step t = 0.004"));
    for (int k = 0; k < r.levels; ++k) {
      eq->levelBox()->setFocus();
      if (k > 0) QTest::keyClick(eq->levelBox(), Qt::Key_Down);
      QCOMPARE(eq->level(), k);
      QVERIFY(eq->find("dq") && eq->find("P_R") && eq->find("contribution") && eq->find("s_k"));
      QCOMPARE(worstAgainst(eq, r, k), 0.0);  // the report's doubles themselves
    }
    // The task levels show J_k, xdot_d and K e; level 1 is J_R (4.9), level 2 [J_A 0] (5.2).
    eq->setLevel(0);
    QVERIFY(eq->find("J") && eq->find("Ke") && eq->find("xdot_d"));
    QVERIFY(eq->view()->toPlainText().contains("J_R = J_1 (3 x 6)"));
    eq->setLevel(1);
    QVERIFY(eq->view()->toPlainText().contains("[J_A 0] = J_2 (2 x 6)"));
    // The hierarchy written out is (5.12) for this scene, and level 3's term is H W (q_T - q).
    eq->setLevel(2);
    const QString text = eq->view()->toPlainText();
    QVERIFY2(text.contains("dq = J_R^+ (xdot_R + K_R e_R) + P_R ([J_A 0]^+ (xdot_A + K e) + P_AB H W (q_T - q))"),
             qPrintable(text.left(400)));
    QVERIFY(text.contains("(5.12)"));
    QVERIFY(text.contains("q^+_3 = H W (q_T - q)"));
    QVERIFY(!eq->find("J"));  // a joint-space level has no task rows
  }

  // Scrubbed: the dock shows the recorded step under the cursor; its numbers are a headless
  // run's report of the same step (dq to 1e-12), and the sample's own dq.
  void scrubbedNumbersAreTheRecordedStep() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("fault_tolerance_fast_q1_80_t5")));
    EquationsPanel* eq = w.equations();
    raiseDockOf(w, eq);
    QVERIFY(playUntil(w, 4.0));  // past 3.34 s: SNS saturates joints
    for (double frac : {0.9, 0.3}) {
      scrubTo(w, frac);
      QTest::qWait(150);
      const int i = w.runner()->scrubIndex();
      QVERIFY(i > 0);
      const Sample& x = w.runner()->sim()->samples()[i];
      QVERIFY(eq->shownReport());
      QCOMPARE(eq->shownTime(), x.t);
      QVERIFY(eq->header()->text().contains(QString("recorded step t = %1 s").arg(x.t, 0, 'f', 3)));
      Simulation h(w.document()->scene());
      for (int k = 0; k <= i; ++k) h.step();
      const StepReport& r = h.report();
      QCOMPARE(r.t, x.t);
      for (int k = 0; k < r.levels; ++k) {
        eq->setLevel(k);
        const double d = worstAgainst(eq, r, k);
        QVERIFY2(d <= 1e-12, qPrintable(QString("level %1 at t = %2: %3").arg(k + 1).arg(x.t).arg(d)));
      }
      const EquationsPanel::Shown* dq = eq->find("dq");
      for (int j = 0; j < x.dq.size(); ++j) QVERIFY(std::abs(dq->values[j] - x.dq(j)) <= 1e-12);
      // Past 3.34 s a joint is saturated: its column of W_R is zero and named, with q_f.
      if (x.t > 3.4) {
        bool any = false;
        for (int j = 0; j < r.n; ++j)
          if (r.saturated[j]) {
            any = true;
            QVERIFY(eq->view()->toPlainText().contains(
                QString("column %1 of W_R is zero: joint %2 saturated").arg(j + 1).arg(jointName(w.document()->scene(), j))));
          }
        QVERIFY(any);
        QVERIFY(eq->view()->toPlainText().contains("dq = q_f + (J_R W_R)^+ (s_1 (xdot_R + K_R e_R) - J_R q_f)"));
      }
    }
  }

  // Marks: an entry is marked when its shown digits changed since the last instant shown;
  // the marks are the bold coloured entries of the text.
  void changedEntriesAreMarked() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("joint_limits_case_II")));
    EquationsPanel* eq = w.equations();
    raiseDockOf(w, eq);
    stepKeys(w, 1);
    QCOMPARE(eq->changedEntries(), 0);  // nothing shown before
    std::map<QString, std::vector<double>> before;
    for (const auto& b : eq->shown()) before[b.key] = b.values;
    stepKeys(w, 1);
    int changed = 0, unchanged = 0;
    for (const auto& b : eq->shown()) {
      const auto& v0 = before[b.key];
      QCOMPARE(v0.size(), b.values.size());
      for (size_t e = 0; e < b.values.size(); ++e) {
        const double d = std::abs(b.values[e] - v0[e]);
        if (b.changed[e]) QVERIFY2(d > 0, qPrintable(b.key));            // a mark means a change
        if (d > 1e-4 && std::abs(v0[e]) > 1e-3) QVERIFY2(b.changed[e], qPrintable(b.key));  // a visible change is marked
        changed += b.changed[e];
        unchanged += !b.changed[e];
      }
    }
    QVERIFY(changed > 0 && unchanged > 0);
    QCOMPARE(eq->changedEntries(), changed);
    QCOMPARE(eq->view()->toHtml().count("#b0301c"), changed);
    // The same instant again (another level chosen and back) keeps comparing with the step before.
    eq->setLevel(1);
    eq->setLevel(0);
    QCOMPARE(eq->changedEntries(), changed);
  }

  // A joint-limit scene with joints that are not critical: each zero column of W is named,
  // only those; and the student's questions answered from the dock's text alone.
  void zeroColumnOfWAndTheStudentsQuestions() {
    MainWindow w;
    // When a watched joint has entered its zone (headless), the other joints' w are zero.
    double t_crit = -1;
    {
      Simulation h(loadScene(preset("joint_limits_case_I").toStdString()).scene);
      for (int i = 0; i < 60000 && t_crit < 0; ++i) {
        h.step();
        if (h.report().w.maxCoeff() > 0.05) t_crit = h.report().t;
      }
    }
    QVERIFY2(t_crit > 0, "a joint becomes critical");
    qInfo("a joint is critical from t = %.3f s", t_crit);
    QVERIFY(openWindow(w, preset("joint_limits_case_I")));
    EquationsPanel* eq = w.equations();
    raiseDockOf(w, eq);
    QVERIFY(playUntil(w, t_crit));
    const StepReport& r = w.runner()->sim()->report();
    const Scene& s = w.document()->scene();
    const QString text = eq->view()->toPlainText();
    int zero = 0;
    for (int j = 0; j < r.n; ++j) {
      const QString line = QString("column %1 of W is zero: joint %2 not critical").arg(j + 1).arg(jointName(s, j));
      QCOMPARE(text.contains(line), r.w(j) == 0);
      zero += r.w(j) == 0;
    }
    QVERIFY2(zero > 0 && zero < r.n, qPrintable(QString("%1 zero columns of %2").arg(zero).arg(r.n)));
    // The student: "what is P_R now?" - the printed matrix, to its four decimals.
    const auto P = printedMatrix(text, "P_R, projector after level 1");
    QCOMPARE(static_cast<int>(P.size()), r.n);
    for (int i = 0; i < r.n; ++i) {
      QCOMPARE(static_cast<int>(P[i].size()), r.n);
      for (int j = 0; j < r.n; ++j)
        QVERIFY2(std::abs(P[i][j] - r.P_R(i, j)) < 5.1e-5,  // 4 decimals, or 2 digits below 1e-3
                 qPrintable(QString("P_R(%1,%2): printed %3, report %4").arg(i).arg(j).arg(P[i][j]).arg(r.P_R(i, j))));
    }
    // "Which column of W is zero?" - the named columns, read back as numbers.
    static const QRegularExpression named("column (\\d+) of W is zero: joint (\\w+) not critical");
    auto it = named.globalMatch(text);
    int read = 0;
    while (it.hasNext()) {
      const auto m = it.next();
      const int c = m.captured(1).toInt();
      QCOMPARE(r.w(c - 1), 0.0);
      QCOMPARE(m.captured(2), jointName(s, c - 1));
      ++read;
    }
    QCOMPARE(read, zero);
    // The printed W row agrees: its zero entries print as 0.
    const auto W = printedMatrix(text, "W = diag(w)");
    QCOMPARE(W.size(), size_t(1));
    for (int j = 0; j < r.n; ++j) QCOMPARE(W[0][j] == 0, r.w(j) == 0);
    // At 1280x800 the dock is wide enough for its widest matrix (P_R, six joints): no row cut.
    QCOMPARE(eq->view()->horizontalScrollBar()->maximum(), 0);
    const QString shot = qEnvironmentVariable("DAL_EQUATIONS_SHOT");
    if (!shot.isEmpty()) {
      QVERIFY(w.grabWindowImage().save(shot));
      eq->view()->scrollToAnchor("P_R");  // each block is an anchor named by its key
      QTest::qWait(50);
      QVERIFY(w.grabWindowImage().save(QString(shot).replace(".png", "_P_R.png")));
    }
  }

  // One arm, one task, SNS: the term is (3.21), dq = q_f + (J_A W_R)^+ (s_1 x - J_A q_f), and
  // at the first step of the worked example A1 and A3 are saturated (3.24).
  void oneTaskSnsIsTheEquation321() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("sns_example")));
    EquationsPanel* eq = w.equations();
    raiseDockOf(w, eq);
    stepKeys(w, 1);
    const QString text = eq->view()->toPlainText();
    QVERIFY2(text.contains("Hierarchy (3.21)"), qPrintable(text.left(300)));
    QVERIFY(text.contains("dq = q_f + (J_A W_R)^+ (s_1 (xdot_A + K e) - J_A q_f)"));
    QVERIFY(text.contains("column 1 of W_R is zero: joint A1 saturated"));
    QVERIFY(text.contains("column 3 of W_R is zero: joint A3 saturated"));
    QCOMPARE(worstAgainst(eq, w.runner()->sim()->report(), 0), 0.0);
  }

  // The null-space table's chosen row is the level the equations write out.
  void nullSpaceRowChoosesTheLevel() {
    MainWindow w;
    QVERIFY(openWindow(w, preset("joint_limits_case_II")));
    stepKeys(w, 1);
    raiseDockOf(w, w.nullSpace());
    QTableWidget* t = w.nullSpace()->levelTable();
    QVERIFY(t->rowCount() >= 2);
    QTest::mouseClick(t->viewport(), Qt::LeftButton, {}, t->visualItemRect(t->item(1, 0)).center());
    QCOMPARE(w.equations()->levelBox()->currentIndex(), 1);
  }
};

QTEST_MAIN(TestEquations)
#include "test_equations.moc"
