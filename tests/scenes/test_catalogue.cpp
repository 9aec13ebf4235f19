// The catalogue of quantities names every output the same way (issue 23): summary.json's
// headline keys, sweep.csv's columns, the compare table's rows and the figures' panel titles,
// each read from the built program's output and compared with core/sim/quantity.
#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QtTest>

#include "core/io/scene_io.h"
#include "core/sim/quantity.h"
#include "tests/common/run_app.h"

using namespace dal;

namespace {
const QString kScenes = QStringLiteral(DAL_SCENES_DIR);

QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

QStringList qlist(const std::vector<std::string>& v) {
  QStringList out;
  for (const std::string& s : v) out << QString::fromStdString(s);
  return out;
}

/// The visible text of an SVG (QSvgGenerator writes drawText as <text> elements; entities
/// such as &amp; decoded).
QString svgText(const QString& path) {
  QString s = QString::fromUtf8(readAll(path));
  s.replace("&amp;", "&").replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", "\"").replace("&#39;", "'");
  return s;
}
}  // namespace

class TestCatalogue : public QObject {
  Q_OBJECT
 private slots:
  void summaryKeysAreTheSummaryTable() {
    QTemporaryDir d;
    const auto r = dal::testing::runApp({"--headless", kScenes + "/obstacle_wheelchair.json", "--duration", "0.5",
                                         "--out", d.path(), "--figures", d.path(), "--quiet"});
    QVERIFY2(r.code == 0 || r.code == 1, qPrintable(r.err));
    const QJsonObject j = QJsonDocument::fromJson(readAll(d.filePath("summary.json"))).object();
    QStringList keys = j.keys();  // sorted by QJsonObject: check membership, then order in the file
    const QString text = QString::fromUtf8(readAll(d.filePath("summary.json")));
    int last = -1;
    for (const QString& k : qlist(tableMetrics(kSummaryTable))) {
      QVERIFY2(j.contains(k), qPrintable(k));
      const int at = text.indexOf("\"" + k + "\":");
      QVERIFY2(at > last, qPrintable(k + " out of the catalogue's order"));
      last = at;
      // Every headline value is the run's metric of that name (or null where it is not finite).
      const QJsonObject m = j["metrics"].toObject();
      if (m.contains(k) && !m[k].isNull()) QCOMPARE(j[k].toDouble(), m[k].toDouble());
    }
    // Every metric the run has is a form the catalogue knows.
    for (const QString& k : j["metrics"].toObject().keys())
      QVERIFY2(metricInfo(k.toStdString()).form, qPrintable(k + " is not in the catalogue"));

    // The figures' panels carry the catalogue's labels.
    const QString errors = svgText(d.filePath("errors.svg"));
    for (QuantityId id : {QuantityId::RelativeError, QuantityId::PathError})
      QVERIFY2(errors.contains(QString::fromStdString(quantity(id).label)), qPrintable(QString::fromStdString(quantity(id).label)));
    QVERIFY(svgText(d.filePath("obstacle_distance.svg")).contains(QString::fromStdString(quantity(QuantityId::MinDistance).label)));
    QVERIFY(svgText(d.filePath("relative_manipulability.svg")).contains(QString::fromStdString(quantity(QuantityId::RelManip).label)));
    QVERIFY(svgText(d.filePath("scale_factor.svg")).contains(QString::fromStdString(quantity(QuantityId::Scale).label)));
  }

  void sweepColumnsAreTheSweepTable() {
    QTemporaryDir d;
    const auto r = dal::testing::runApp({"--headless", kScenes + "/fault_tolerance_q1_50_t5.json", "--duration", "1",
                                         "--sweep", "faults[0].time=0.2,0.5", "--sweep-metric", "max_q_*", "--out",
                                         d.path(), "--figures", d.path(), "--quiet"});
    QVERIFY2(r.code == 0 || r.code == 1, qPrintable(r.err));
    const QStringList head = QString::fromUtf8(readAll(d.filePath("sweep.csv"))).split('\n').first().split(',');
    const QStringList table = qlist(tableMetrics(kSweepTable));
    QCOMPARE(head.mid(0, 3), (QStringList{"run", "faults[0].time", "passed"}));
    QCOMPARE(head.mid(3, table.size()), table);
    // Then the selection, then the sweep table's per-joint families.
    const Scene s = loadScene((kScenes + "/fault_tolerance_q1_50_t5.json").toStdString()).scene;
    QStringList rest;
    for (const std::string& f : {std::string("max_q_")} )
      for (int i = 0; i < s.dof(); ++i) rest << QString::fromStdString(f + jointLabel(s, i));
    QStringList families;  // in the metrics' own (alphabetical) order, as headless has always written them
    for (const std::string& f : tableFamilies(kSweepTable))
      for (int i = 0; i < s.dof(); ++i) families << QString::fromStdString(f + jointLabel(s, i));
    families.sort();
    QCOMPARE(head.mid(3 + table.size()), rest + families);
    // The sweep figure's panels are titled with the catalogue's description of the metric.
    const QString fig = svgText(d.filePath("sweep_max_q_X.svg"));
    const std::string m = "max_q_" + jointLabel(s, 0);
    QVERIFY2(fig.contains(QString::fromStdString(metricInfo(m).describe(m))), qPrintable(QString::fromStdString(metricInfo(m).describe(m))));
  }

  void compareRowsAreTheCompareTable() {
    const auto r = dal::testing::runApp(
        {"--headless", kScenes + "/obstacle_wheelchair.json", "--duration", "0.3", "--comparison", "1"});
    QVERIFY2(r.code == 0 || r.code == 1, qPrintable(r.err));
    const QStringList lines = r.out.split('\n');
    int header = -1;
    for (int i = 0; i < lines.size(); ++i)
      if (lines[i].startsWith("metric ")) header = i;
    QVERIFY(header >= 0);
    const Scene s = loadScene((kScenes + "/obstacle_wheelchair.json").toStdString()).scene;
    const QStringList table = qlist(tableMetrics(kCompareTable, &s));
    for (int k = 0; k < table.size(); ++k)
      QVERIFY2(lines[header + 1 + k].startsWith(table[k] + " "), qPrintable(lines[header + 1 + k] + " / " + table[k]));
  }
};

QTEST_APPLESS_MAIN(TestCatalogue)
#include "test_catalogue.moc"
