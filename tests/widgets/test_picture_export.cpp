// Pictures for slides (issue 24, point 6), through File > Export picture or clip...: a
// picture at 1920x1080 is that size and draws the scene where the screen does; at the
// view's own layout it is the screen's frame; a clip of a range decodes (DGifSlurp) with
// its frames, size and delays; Cancel, an unwritable folder and a full disk leave no file
// and say why, naming the path; the window keeps handling input while a clip is encoded.
#include <QtTest>

#include <gif_lib.h>
#include <signal.h>
#include <sys/resource.h>

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTemporaryDir>

#include "core/kinematics/chain.h"
#include "widget_test_util.h"
#include "widgets/picture_dialog.h"

using namespace dal;

namespace {

const QString kScene = QStringLiteral(DAL_SCENES_DIR "/obstacle_wheelchair.json");

struct Gif {
  int w = 0, h = 0, frames = 0;
  std::vector<int> delays;
};

Gif decode(const QString& path) {
  Gif g;
  int err = 0;
  GifFileType* f = DGifOpenFileName(path.toLocal8Bit().constData(), &err);
  if (!f) return g;
  if (DGifSlurp(f) == GIF_OK) {
    g.w = f->SWidth, g.h = f->SHeight, g.frames = f->ImageCount;
    for (int i = 0; i < f->ImageCount; ++i) {
      GraphicsControlBlock gcb{};
      DGifSavedExtensionToGCB(f, i, &gcb);
      g.delays.push_back(gcb.DelayTime);
    }
  }
  DGifCloseFile(f, nullptr);
  return g;
}

QStringList filesIn(const QString& dir) { return QDir(dir).entryList(QDir::Files | QDir::Hidden); }

/// Replaces a spin box's value by typing, as a user does.
void typeInto(QAbstractSpinBox* b, const QString& text) {
  b->setFocus();
  b->selectAll();
  QTest::keyClicks(b, text);
  QTest::keyClick(b, Qt::Key_Tab);
}

/// The next message box's text; it is closed. Armed before the action that opens it.
struct MessageCatcher {
  QString text;
  QTimer timer;
  MessageCatcher() {
    timer.setInterval(20);
    QObject::connect(&timer, &QTimer::timeout, [this] {
      if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
        text = box->text();
        box->accept();
        timer.stop();
      }
    });
    timer.start();
  }
};

double colourDistance(QRgb a, const QColor& b) {
  return std::abs(qRed(a) - b.red()) + std::abs(qGreen(a) - b.green()) + std::abs(qBlue(a) - b.blue());
}

}  // namespace

class TestPictureExport : public QObject {
  Q_OBJECT
  MainWindow* w_ = nullptr;
  QTemporaryDir dir_;

  /// File > Export picture or clip..., by the menu; the dialog it opens.
  PictureDialog* openDialog() {
    if (!test::clickMenuAction(*w_, "File", "exportPicture")) return nullptr;
    QTest::qWaitFor([this] { return w_->findChild<PictureDialog*>("pictureDialog") != nullptr; }, 3000);
    auto* d = w_->findChild<PictureDialog*>("pictureDialog");
    return d && QTest::qWaitForWindowExposed(d) ? d : nullptr;
  }

  /// Fills the dialog by input: target row, size, file; then clicks Export.
  void fill(PictureDialog* d, int target, const QSize& size, const QString& file) {
    d->target()->setFocus();
    while (d->target()->currentIndex() != target)
      QTest::keyClick(d->target(), d->target()->currentIndex() < target ? Qt::Key_Down : Qt::Key_Up);
    typeInto(d->widthBox(), QString::number(size.width()));
    typeInto(d->heightBox(), QString::number(size.height()));
    d->fileEdit()->setFocus();
    d->fileEdit()->selectAll();
    QTest::keyClicks(d->fileEdit(), file);
  }

  ClipJob* job() { return w_->findChild<ClipJob*>(); }

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    w_ = new MainWindow;
    QVERIFY(test::openWindow(*w_, kScene));
    // A recorded run to the scene's end (6 s), played at 20x.
    w_->runner()->setSpeed(20);
    QTest::keyClick(w_, Qt::Key_Space);
    QTRY_VERIFY_WITH_TIMEOUT(w_->runner()->finished(), 60000);
    QTest::qWait(100);
  }
  void cleanupTestCase() { delete w_; }

  void sceneAt1920x1080DrawsWhereTheScreenDoes() {
    PictureDialog* d = openDialog();
    QVERIFY(d);
    const QString file = dir_.filePath("scene.png");
    fill(d, 0, {1920, 1080}, file);
    QCOMPARE(d->scaleBox()->value(), 0.0);  // auto: 1080 / 540 = 2
    QTest::mouseClick(d->exportButton(), Qt::LeftButton);
    QTRY_VERIFY(!w_->findChild<PictureDialog*>("pictureDialog") || !d->isVisible());
    QImage img(file);
    QCOMPARE(img.size(), QSize(1920, 1080));
    // Every link of both arms where the view's region puts it, at scale 2 in a 960x540
    // layout: the on-screen region (centre, pixels per metre) widened to the picture.
    SceneView* v = w_->view();
    const double k = std::min(960.0 / v->width(), 540.0 / v->height()), ppm = v->pixelsPerMetre() * k;
    auto toPicture = [&](const Vec3& p) {
      return QPointF(2 * (480 + (p.x() - v->centre().x()) * ppm), 2 * (270 - (p.y() - v->centre().y()) * ppm));
    };
    const Simulation* sim = w_->runner()->sim();
    const QColor arm[2] = {QColor(40, 90, 170), QColor(190, 90, 30)};
    int checked = 0, found = 0;
    for (int a = 0; a < 2; ++a) {
      const ChainData& ch = sim->controller().chain(a);
      for (int j = 0; j < ch.n; ++j) {
        const QPointF m = toPicture(0.5 * (ch.frames[j].translation() + ch.frames[j + 1].translation()));
        if (!QRectF(img.rect()).contains(m)) continue;
        const QRgb px = img.pixel(m.toPoint());
        ++checked;
        if (colourDistance(px, arm[a]) < 60) ++found;
        else qInfo("arm %d link %d at %.0f,%.0f: %s", a, j, m.x(), m.y(), qPrintable(QColor(px).name()));
      }
    }
    // A label's box may cover one midpoint (here w_B's, over B's last link); no more.
    QCOMPARE(checked, 6);
    QVERIFY2(found >= 5, qPrintable(QString::number(found)));
    // The background where nothing is drawn (the read-out is top left, the scale bar bottom right).
    QVERIFY(colourDistance(img.pixel(1900, 300), QColor(250, 250, 247)) < 30);
  }

  void pictureAtTheViewsLayoutIsTheScreensFrame() {
    // The view's own layout at 2x, scaled back down: the frame on screen (GL and raster
    // antialias differently, so a small mean difference per channel).
    SceneView* v = w_->view();
    const QImage screen = v->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
    QVERIFY(!screen.isNull());
    PictureSpec spec;
    spec.size = v->size() * 2;
    spec.scale = 2;
    QString why;
    QImage big = renderPicture(*w_, spec, &why);
    QVERIFY2(!big.isNull(), qPrintable(why));
    big.setDevicePixelRatio(1);
    const QImage small = big.scaled(screen.size(), Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
    auto meanDiff = [&](const QImage& a) {
      double sum = 0;
      for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
          const QRgb p = a.pixel(x, y), q = screen.pixel(x, y);
          sum += std::abs(qRed(p) - qRed(q)) + std::abs(qGreen(p) - qGreen(q)) + std::abs(qBlue(p) - qBlue(q));
        }
      return sum / (3.0 * a.width() * a.height());
    };
    const double same = meanDiff(small);
    QVERIFY2(same < 3.0, qPrintable(QString::number(same)));
    // And it tells states apart: the run's first recorded instant differs by far more.
    w_->runner()->setScrubIndex(0);
    QImage other = renderPicture(*w_, spec);
    w_->runner()->setScrubIndex(-1);
    other.setDevicePixelRatio(1);
    const double differ = meanDiff(other.scaled(screen.size(), Qt::IgnoreAspectRatio, Qt::SmoothTransformation));
    QVERIFY2(differ > 2 * same + 0.5, qPrintable(QString("%1 vs %2").arg(differ).arg(same)));
  }

  void plotsAndSvg() {
    QString why;
    PictureSpec spec;
    spec.target = PictureTarget::Plots;
    spec.size = {1920, 1080};
    QVERIFY2((why = savePicture(*w_, spec, dir_.filePath("plots.png"))).isEmpty(), qPrintable(why));
    const QImage plots(dir_.filePath("plots.png"));
    QCOMPARE(plots.size(), QSize(1920, 1080));
    QVERIFY(test::distinctColours(plots) > 20);  // traces, axes, text: not a blank chart
    spec.target = PictureTarget::Scene;
    QVERIFY2((why = savePicture(*w_, spec, dir_.filePath("scene.svg"))).isEmpty(), qPrintable(why));
    QFile svg(dir_.filePath("scene.svg"));
    QVERIFY(svg.open(QIODevice::ReadOnly));
    const QByteArray text = svg.readAll();
    QVERIFY(text.contains("<svg") && text.contains("viewBox=\"0 0 960 540\""));
    spec.target = PictureTarget::Window;
    why = savePicture(*w_, spec, dir_.filePath("window.svg"));
    QVERIFY2(why.contains("window.svg") && why.contains("SVG"), qPrintable(why));
    QVERIFY(!QFile::exists(dir_.filePath("window.svg")));
  }

  void windowAtAChosenSize() {
    const QSize before = w_->size();
    PictureSpec spec;
    spec.target = PictureTarget::Window;
    spec.size = {1920, 1080};
    spec.scale = 1.5;  // laid out at 1280x720
    QString why;
    const QImage img = renderPicture(*w_, spec, &why);
    QVERIFY2(!img.isNull(), qPrintable(why));
    QCOMPARE(img.size(), QSize(1920, 1080));
    QVERIFY(test::distinctColours(img) > 50);
    QTRY_COMPARE(w_->size(), before);  // put back
  }

  void clipDecodesWithItsFramesSizeAndDelays() {
    PictureDialog* d = openDialog();
    QVERIFY(d);
    const QString file = dir_.filePath("clip.gif");
    fill(d, PictureDialog::kClip, {320, 180}, file);
    typeInto(d->fromBox(), "1");
    typeInto(d->toBox(), "2");
    typeInto(d->fpsBox(), "10");
    QTest::mouseClick(d->exportButton(), Qt::LeftButton);
    QTRY_VERIFY(job());
    auto* row = w_->findChild<ClipProgress*>("ClipProgress");
    QVERIFY(row && row->isVisible());
    QCOMPARE(row->bar()->maximum(), 11);  // 1.0, 1.1, ... 2.0 s
    QTRY_VERIFY_WITH_TIMEOUT(!job(), 30000);
    const Gif g = decode(file);
    QCOMPARE(g.w, 320);
    QCOMPARE(g.h, 180);
    QCOMPARE(g.frames, 11);
    QCOMPARE(g.delays, std::vector<int>(11, 10));
    QVERIFY(filesIn(dir_.path()).filter(".tmp-").isEmpty());
  }

  void cancelLeavesNoFileAndTheWindowStaysResponsive() {
    QTemporaryDir dir;
    const QString file = dir.filePath("long.gif");
    ClipSpec spec;
    spec.size = {1280, 720};
    spec.fps = 50;  // 301 frames of 0..6 s: seconds of encoding
    QString why;
    QVERIFY2(startClip(w_, spec, file, &why), qPrintable(why));
    // The GUI thread turns while the encoder works: a timer ticks, typed text arrives.
    int ticks = 0;
    QTimer tick;
    connect(&tick, &QTimer::timeout, [&] { ++ticks; });
    tick.start(10);
    QTRY_VERIFY_WITH_TIMEOUT(job() && job()->framesEncoded() >= 5, 30000);
    const int ticks_at_5 = ticks;
    auto* edit = new QLineEdit(w_);
    edit->show();
    edit->setFocus();
    QTest::keyClicks(edit, "typed during the clip");
    QTRY_VERIFY_WITH_TIMEOUT(!job() || job()->framesEncoded() >= 15, 30000);
    QVERIFY(job());  // still encoding
    QVERIFY2(ticks - ticks_at_5 >= 5, qPrintable(QString::number(ticks - ticks_at_5)));
    QCOMPARE(edit->text(), QString("typed during the clip"));
    delete edit;
    QVERIFY(filesIn(dir.path()).size() == 1);  // the temporary file, not yet the clip
    auto* row = w_->findChild<ClipProgress*>("ClipProgress");
    QVERIFY(row);
    QTest::mouseClick(row->cancelButton(), Qt::LeftButton);
    QTRY_VERIFY(!job());
    QVERIFY(filesIn(dir.path()).isEmpty());
    QTRY_VERIFY(!w_->findChild<ClipProgress*>("ClipProgress"));
  }

  void unwritableFolderIsNamedAndNothingWritten() {
    PictureDialog* d = openDialog();
    QVERIFY(d);
    const QString file = dir_.filePath("missing/clip.gif");
    fill(d, PictureDialog::kClip, {320, 180}, file);
    MessageCatcher box;
    QTest::mouseClick(d->exportButton(), Qt::LeftButton);
    QTRY_VERIFY(!box.text.isEmpty());
    QVERIFY2(box.text.contains(file) && box.text.contains("No such file or directory"), qPrintable(box.text));
    QVERIFY(!job());
    QVERIFY(d->isVisible());  // the dialog stays for another name
    // The same for a picture.
    fill(d, 0, {1920, 1080}, dir_.filePath("missing/scene.png"));
    MessageCatcher box2;
    QTest::mouseClick(d->exportButton(), Qt::LeftButton);
    QTRY_VERIFY(!box2.text.isEmpty());
    QVERIFY2(box2.text.contains(dir_.filePath("missing/scene.png")), qPrintable(box2.text));
    d->reject();
    QVERIFY(!QFileInfo::exists(dir_.filePath("missing")));
  }

  void fullDiskStopsTheClipNamingThePath() {
    // A file size limit fails write() as a full disk does, for this process only.
    QTemporaryDir dir;
    const QString file = dir.filePath("full.gif");
    signal(SIGXFSZ, SIG_IGN);
    rlimit old{};
    getrlimit(RLIMIT_FSIZE, &old);
    rlimit small = old;
    small.rlim_cur = 100 * 1024;
    QCOMPARE(setrlimit(RLIMIT_FSIZE, &small), 0);
    ClipSpec spec;
    spec.size = {1280, 720};
    spec.fps = 30;
    QString why;
    ClipJob* j = startClip(w_, spec, file, &why);
    QVERIFY2(j, qPrintable(why));
    MessageCatcher box;
    QTRY_VERIFY_WITH_TIMEOUT(!job(), 60000);
    setrlimit(RLIMIT_FSIZE, &old);
    QTRY_VERIFY(!box.text.isEmpty());
    QVERIFY2(box.text.contains(file) && box.text.contains("write failed"), qPrintable(box.text));
    QVERIFY(filesIn(dir.path()).isEmpty());
  }
};

QTEST_MAIN(TestPictureExport)
#include "test_picture_export.moc"
