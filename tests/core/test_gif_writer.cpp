// The GIF clip writer (core/io/gif_writer.h): a clip decodes (giflib DGifSlurp) with the
// frames, size and delays written and, composed frame over frame as a viewer does, gives
// back the drawn colours; a failed or abandoned write leaves no file, and its message names
// the path; AtomicFile's pieces land whole or not at all.
#include <QtTest>

#include <gif_lib.h>
#include <signal.h>
#include <sys/resource.h>

#include <QDir>
#include <QTemporaryDir>
#include <cmath>
#include <vector>

#include "core/io/atomic_file.h"
#include "core/io/gif_writer.h"
#include "core/model/types.h"

using namespace dal;

namespace {

struct Rgba {
  int w, h;
  std::vector<uint8_t> px;
  Rgba(int w_, int h_, std::array<uint8_t, 3> bg) : w(w_), h(h_), px(static_cast<size_t>(w_) * h_ * 4) {
    for (size_t i = 0; i < px.size(); i += 4) px[i] = bg[0], px[i + 1] = bg[1], px[i + 2] = bg[2], px[i + 3] = 255;
  }
  void rect(int x0, int y0, int rw, int rh, std::array<uint8_t, 3> c) {
    for (int y = y0; y < y0 + rh; ++y)
      for (int x = x0; x < x0 + rw; ++x) {
        uint8_t* p = &px[(static_cast<size_t>(y) * w + x) * 4];
        p[0] = c[0], p[1] = c[1], p[2] = c[2];
      }
  }
  std::array<uint8_t, 3> at(int x, int y) const {
    const uint8_t* p = &px[(static_cast<size_t>(y) * w + x) * 4];
    return {p[0], p[1], p[2]};
  }
};

const std::array<uint8_t, 3> kBg{250, 250, 247}, kArm{40, 90, 170}, kTarget{200, 30, 60};

/// Frame k of the test clip: a square moving right over the background, a fixed bar.
Rgba frame(int k) {
  Rgba f(160, 90, kBg);
  f.rect(10, 70, 140, 6, kTarget);
  f.rect(10 + 8 * k, 20, 24, 24, kArm);
  return f;
}

/// The decoded clip, each frame composed over the one before (disposal "do not dispose").
struct Decoded {
  int w = 0, h = 0, frames = 0, error = 0;
  std::vector<int> delays;
  std::vector<std::vector<std::array<uint8_t, 3>>> pictures;
};

Decoded decode(const QString& path) {
  Decoded d;
  GifFileType* g = DGifOpenFileName(path.toLocal8Bit().constData(), &d.error);
  if (!g) return d;
  if (DGifSlurp(g) != GIF_OK) {
    d.error = g->Error;
    DGifCloseFile(g, nullptr);
    return d;
  }
  d.w = g->SWidth, d.h = g->SHeight, d.frames = g->ImageCount;
  std::vector<std::array<uint8_t, 3>> canvas(static_cast<size_t>(d.w) * d.h, {0, 0, 0});
  for (int i = 0; i < g->ImageCount; ++i) {
    GraphicsControlBlock gcb{};
    DGifSavedExtensionToGCB(g, i, &gcb);
    d.delays.push_back(gcb.DelayTime);
    const SavedImage& im = g->SavedImages[i];
    const ColorMapObject* map = im.ImageDesc.ColorMap ? im.ImageDesc.ColorMap : g->SColorMap;
    for (int y = 0; y < im.ImageDesc.Height; ++y)
      for (int x = 0; x < im.ImageDesc.Width; ++x) {
        const int idx = im.RasterBits[y * im.ImageDesc.Width + x];
        if (idx == gcb.TransparentColor) continue;
        const GifColorType c = map->Colors[idx];
        canvas[static_cast<size_t>(y + im.ImageDesc.Top) * d.w + x + im.ImageDesc.Left] = {c.Red, c.Green, c.Blue};
      }
    d.pictures.push_back(canvas);
  }
  DGifCloseFile(g, nullptr);
  return d;
}

QStringList entries(const QString& dir) { return QDir(dir).entryList(QDir::Files | QDir::Hidden); }

}  // namespace

class TestGifWriter : public QObject {
  Q_OBJECT
 private slots:
  void delaysAddUpToTheClipsLength() {
    // 15 fps: 6 and 7 cs, 100 cs a second; 10 fps exactly 10.
    int sum = 0;
    for (int k = 0; k < 45; ++k) {
      const int d = gifDelayCs(k, 15);
      QVERIFY2(d == 6 || d == 7, qPrintable(QString::number(d)));
      sum += d;
    }
    QCOMPARE(sum, 300);
    for (int k = 0; k < 10; ++k) QCOMPARE(gifDelayCs(k, 10), 10);
    QVERIFY_THROWS_EXCEPTION(Error, gifDelayCs(0, 0));
    QVERIFY_THROWS_EXCEPTION(Error, gifDelayCs(0, std::nan("")));
  }

  void clipDecodesWithItsFramesSizeDelaysAndColours() {
    QTemporaryDir dir;
    const QString path = dir.filePath("clip.gif");
    const int n = 12;
    {
      GifWriter w(path.toStdString(), 160, 90);
      for (int k = 0; k < n; ++k) {
        const Rgba f = frame(k);
        w.addFrame(f.px.data(), f.w * 4, gifDelayCs(k, 15));
        // Nothing is in place before finish(): only the temporary file exists.
        QVERIFY(!QFile::exists(path));
      }
      w.finish();
      QCOMPARE(static_cast<qint64>(w.bytes()), QFileInfo(path).size());
    }
    QCOMPARE(entries(dir.path()), QStringList{"clip.gif"});
    const Decoded d = decode(path);
    QCOMPARE(d.error, 0);
    QCOMPARE(d.w, 160);
    QCOMPARE(d.h, 90);
    QCOMPARE(d.frames, n);
    for (int k = 0; k < n; ++k) QCOMPARE(d.delays[k], gifDelayCs(k, 15));
    // The flat colours come back exactly, at every pixel of every composed frame.
    for (int k = 0; k < n; ++k) {
      const Rgba f = frame(k);
      for (int y = 0; y < f.h; ++y)
        for (int x = 0; x < f.w; ++x)
          if (d.pictures[k][static_cast<size_t>(y) * f.w + x] != f.at(x, y))
            QFAIL(qPrintable(QString("frame %1 pixel %2,%3 differs").arg(k).arg(x).arg(y)));
    }
    // Only what moved is stored after the first frame: far smaller than 12 whole frames.
    QVERIFY2(QFileInfo(path).size() < 4000, qPrintable(QString::number(QFileInfo(path).size())));
  }

  void unlistedColoursMapToANearbyEntry() {
    // A gradient the first frame did not hold: each pixel within a cube step of its colour.
    QTemporaryDir dir;
    const QString path = dir.filePath("ramp.gif");
    Rgba f(64, 8, kBg);
    {
      GifWriter w(path.toStdString(), f.w, f.h);
      w.addFrame(f.px.data(), f.w * 4, 10);
      for (int x = 0; x < f.w; ++x) f.rect(x, 0, 1, 8, {uint8_t(4 * x), uint8_t(255 - 3 * x), uint8_t(100 + x)});
      w.addFrame(f.px.data(), f.w * 4, 10);
      w.finish();
    }
    const Decoded d = decode(path);
    QCOMPARE(d.frames, 2);
    for (int x = 0; x < f.w; ++x) {
      const auto got = d.pictures[1][x], want = f.at(x, 0);
      for (int c = 0; c < 3; ++c) QVERIFY2(std::abs(got[c] - want[c]) <= 32, qPrintable(QString("x %1").arg(x)));
    }
  }

  void abandonedClipLeavesNoFile() {
    QTemporaryDir dir;
    const QString path = dir.filePath("cancelled.gif");
    {
      GifWriter w(path.toStdString(), 160, 90);
      const Rgba f = frame(0);
      w.addFrame(f.px.data(), f.w * 4, 7);
      QCOMPARE(entries(dir.path()).size(), 1);  // the temporary file
    }  // a cancel: destroyed unfinished
    QVERIFY(entries(dir.path()).isEmpty());
  }

  void unwritableFolderIsNamed() {
    QTemporaryDir dir;
    const QString path = dir.filePath("missing/clip.gif");
    try {
      GifWriter w(path.toStdString(), 160, 90);
      QFAIL("no error");
    } catch (const Error& e) {
      QVERIFY2(QString(e.what()).contains(path), e.what());
      QVERIFY2(QString(e.what()).contains("No such file or directory"), e.what());
    }
    QVERIFY_THROWS_EXCEPTION(Error, GifWriter(dir.filePath("x.gif").toStdString(), 0, 90));
    QVERIFY(entries(dir.path()).isEmpty());
  }

  void fullDiskLeavesNoFileAndNamesThePath() {
    // A file size limit fails write() as a full disk does (EFBIG instead of ENOSPC), for
    // this process only and without root.
    QTemporaryDir dir;
    const QString path = dir.filePath("big.gif");
    signal(SIGXFSZ, SIG_IGN);
    rlimit old{};
    getrlimit(RLIMIT_FSIZE, &old);
    rlimit small = old;
    small.rlim_cur = 3000;
    QCOMPARE(setrlimit(RLIMIT_FSIZE, &small), 0);
    QString message;
    try {
      GifWriter w(path.toStdString(), 160, 90);
      for (int k = 0; k < 200; ++k) {
        Rgba f(160, 90, kBg);
        for (int i = 0; i < 400; ++i)  // noise: every frame grows the file
          f.rect((i * 37 + k * 11) % 150, (i * 53 + k * 7) % 80, 3, 3, {uint8_t(i), uint8_t(k), uint8_t(i ^ k)});
        w.addFrame(f.px.data(), f.w * 4, 7);
      }
      w.finish();
    } catch (const Error& e) {
      message = e.what();
    }
    setrlimit(RLIMIT_FSIZE, &old);
    QVERIFY2(message.contains(path) && message.contains("write failed"), qPrintable(message));
    QVERIFY(entries(dir.path()).isEmpty());
  }

  void atomicFileInPieces() {
    QTemporaryDir dir;
    const QString path = dir.filePath("a.txt");
    writeFileAtomic(path.toStdString(), "old\n");
    {
      AtomicFile f(path.toStdString());
      f.write("new ", 4);
      f.write("text\n", 5);
      QCOMPARE(QString::fromStdString(readFile(path.toStdString())), QString("old\n"));  // untouched until commit
    }  // not committed: discarded
    QCOMPARE(QString::fromStdString(readFile(path.toStdString())), QString("old\n"));
    QCOMPARE(entries(dir.path()), QStringList{"a.txt"});
    AtomicFile f(path.toStdString());
    f.write("new text\n", 9);
    f.commit();
    QCOMPARE(QString::fromStdString(readFile(path.toStdString())), QString("new text\n"));
    QCOMPARE(entries(dir.path()), QStringList{"a.txt"});
    QVERIFY_THROWS_EXCEPTION(Error, f.write("x", 1));  // closed by the commit
  }
};

QTEST_GUILESS_MAIN(TestGifWriter)
#include "test_gif_writer.moc"
