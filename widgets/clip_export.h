#pragma once
// A clip of the recorded run as an animated GIF (issue 24, point 6). The frames are the
// scene view's own drawing (a SceneShot, widgets/picture_export.h) of the recorded samples,
// one per 1/fps of simulated time, painted on the GUI thread one frame per pass of the
// event loop (the run and the document live there); a thread of the job's own turns them
// into GIF (core/io/gif_writer.h: palette, LZW, the file), which is the slow part. At most
// a few frames wait between the two, so memory stays flat however long the clip. The
// window stays responsive throughout and is left as it was: the timeline cursor is moved
// for the painting of a frame only, with the run's signals held, and put back.
#include <QObject>
#include <QSize>
#include <QString>
#include <QTimer>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <QImage>

namespace dal {

class MainWindow;
class SceneShot;

struct ClipSpec {
  double t0 = 0, t1 = -1;   ///< simulated seconds; t1 < 0: to the last recorded sample
  double fps = 15;
  QSize size{1280, 720};    ///< device pixels
  double scale = 0;         ///< as PictureSpec::scale (<= 0: defaultPictureScale)
  bool fit = false;         ///< as PictureSpec::fit
  bool loop = true;
};

/// Indices into `t` (sample times, ascending) of the clip's frames: frame k shows the last
/// sample at or before t0 + k / fps, for t0 + k / fps <= t1 (t1 included within a
/// microsecond). Empty when the range holds no sample.
std::vector<int> clipFrameSamples(const std::vector<double>& t, double t0, double t1, double fps);

class ClipJob : public QObject {
  Q_OBJECT
 public:
  ClipJob(MainWindow* w, const ClipSpec& spec, const QString& path, QObject* parent = nullptr);
  /// Cancels and waits for the encoder thread (no file is left).
  ~ClipJob() override;

  /// Checks the range and the size, opens the clip's temporary file beside `path` and
  /// starts. False with the reason (naming the path) when it cannot: nothing is written.
  bool start(QString* error);
  /// Stops; the temporary file is removed and finished(false, "cancelled...") follows.
  void cancel();
  bool running() const { return running_; }
  int frameCount() const { return static_cast<int>(frames_.size()); }
  int framesEncoded() const { return encoded_; }
  const QString& path() const { return path_; }
  /// Once finished: the file's size.
  qint64 bytes() const { return bytes_; }

 signals:
  void progress(int encoded, int total);
  /// Once, at the end: ok with a summary, or not with the reason (cancelled, a write
  /// failure naming the path, the run changed under the clip).
  void finished(bool ok, const QString& message);

 private:
  void renderNext();
  void encode();
  void stop(const QString& why);
  void done(bool ok, const QString& message);

  MainWindow* w_;
  ClipSpec spec_;
  QString path_;
  std::vector<int> frames_;       ///< sample index of each frame
  std::unique_ptr<SceneShot> shot_;
  QTimer pump_;
  int rendered_ = 0;
  bool running_ = false;
  std::vector<QMetaObject::Connection> watch_;
  // Between the two threads.
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<QImage> queue_;
  std::atomic<bool> cancel_{false};
  std::atomic<int> encoded_{0};
  std::atomic<bool> committed_{false};  ///< the encoder put the file in place
  std::thread encoder_;
  struct Writer;
  std::unique_ptr<Writer> writer_;
  qint64 bytes_ = 0;
};

}  // namespace dal
