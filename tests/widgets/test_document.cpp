// Document + undo stack without a window (Tiled's tests drive the document alone): a drag
// merges into one undo step, undo/redo restore exact scenes, save/reload round-trips, a
// malformed file leaves the scene untouched.
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include "core/io/scene_io.h"
#include "widgets/document.h"

using namespace dal;

class TestDocument : public QObject {
  Q_OBJECT
  const QString scene_ = DAL_TEST_DATA_DIR "/gui/gui_dual.json";

 private slots:
  void dragIsOneUndoStep() {
    Document d;
    d.load(scene_);
    const Scene before = d.scene();
    QSignalSpy spy(&d, &Document::changed);
    d.beginDrag();
    for (int i = 0; i < 10; ++i) d.setTarget(Vec3(0.3 + 0.01 * i, 1.0, 0));
    d.endDrag();
    QCOMPARE(d.undoStack()->count(), 1);
    QCOMPARE(spy.count(), 10);
    QCOMPARE(spy.last().at(0).value<Document::Changes>(), Document::Changes(Document::Target));
    const Path& p = d.scene().tasks[d.absoluteTask()].path;
    QVERIFY((p.points.at(0) - Vec3(0.39, 1.0, 0)).norm() < 1e-12);
    QVERIFY(d.isModified());
    d.undoStack()->undo();
    QVERIFY(d.scene() == before);
    QVERIFY(!d.isModified());
    d.undoStack()->redo();
    QVERIFY((d.scene().tasks[d.absoluteTask()].path.points.at(0) - Vec3(0.39, 1.0, 0)).norm() < 1e-12);
  }

  void separateDragsAreSeparateSteps() {
    Document d;
    d.load(scene_);
    d.beginDrag();
    d.moveObstacle(0, Vec3(1, 1, 0));
    d.moveObstacle(0, Vec3(1.1, 1, 0));
    d.endDrag();
    d.beginDrag();
    d.moveBase(1, Vec3(1.3, 0, 0));
    d.endDrag();
    d.addObstacle(Obstacle{});
    d.removeObstacle(1);
    QCOMPARE(d.undoStack()->count(), 4);
    d.undoStack()->undo();
    d.undoStack()->undo();
    QCOMPARE(d.scene().obstacles.size(), size_t(1));
    QVERIFY((d.scene().arms[1].base.translation() - Vec3(1.3, 0, 0)).norm() < 1e-12);
    d.undoStack()->undo();
    QVERIFY((d.scene().arms[1].base.translation() - Vec3(1.2, 0, 0)).norm() < 1e-12);
    QVERIFY((d.scene().obstacles[0].center - Vec3(1.1, 1, 0)).norm() < 1e-12);
  }

  void saveReloadEquals() {
    Document d;
    d.load(scene_);
    d.setTarget(Vec3(0.45, 1.05, 0));
    d.moveObstacle(0, Vec3(0.8, 0.5, 0));
    QTemporaryDir tmp;
    const QString out = tmp.filePath("saved.json");
    d.save(out);
    QVERIFY(!d.isModified());
    QCOMPARE(d.filePath(), out);
    const Scene back = loadScene(out.toStdString()).scene;
    QVERIFY(back == d.scene());
  }

  void malformedFileKeepsScene() {
    Document d;
    d.load(scene_);
    const Scene before = d.scene();
    QTemporaryDir tmp;
    const QString bad = tmp.filePath("bad.json");
    QFile f(bad);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("{\"schema\": \"dualarm-lab/scene/1\", \"arms\": [ }");
    f.close();
    bool threw = false;
    try {
      d.load(bad);
    } catch (const Error& e) {
      threw = true;
      QVERIFY2(QString(e.what()).contains("bad.json"), e.what());
    }
    QVERIFY(threw);
    QVERIFY(d.scene() == before);
    QCOMPARE(d.filePath(), scene_);
  }
};

QTEST_MAIN(TestDocument)
#include "test_document.moc"
