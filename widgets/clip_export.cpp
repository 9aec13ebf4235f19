#include "widgets/clip_export.h"

#include <QDir>
#include <QElapsedTimer>
#include <algorithm>
#include <cmath>

#include "core/io/gif_writer.h"
#include "widgets/main_window.h"
#include "widgets/picture_export.h"

namespace dal {

namespace {
constexpr size_t kQueued = 3;  ///< frames painted ahead of the encoder at most
}

std::vector<int> clipFrameSamples(const std::vector<double>& t, double t0, double t1, double fps) {
  std::vector<int> out;
  if (t.empty() || !(fps > 0) || !std::isfinite(t0) || !std::isfinite(t1) || t1 < t0) return out;
  const double first = std::max(t0, t.front());
  for (int k = 0;; ++k) {
    const double tk = first + k / fps;
    if (tk > t1 + 1e-6 || tk > t.back() + 1e-6) break;
    const auto it = std::upper_bound(t.begin(), t.end(), tk + 1e-9);
    out.push_back(static_cast<int>(it - t.begin()) - 1);
  }
  return out;
}

struct ClipJob::Writer {
  std::unique_ptr<GifWriter> gif;
};

ClipJob::ClipJob(MainWindow* w, const ClipSpec& spec, const QString& path, QObject* parent)
    : QObject(parent), w_(w), spec_(spec), path_(path), writer_(std::make_unique<Writer>()) {
  pump_.setInterval(0);
  connect(&pump_, &QTimer::timeout, this, &ClipJob::renderNext);
}

ClipJob::~ClipJob() {
  cancel_ = true;
  cv_.notify_all();
  if (encoder_.joinable()) encoder_.join();
  for (const auto& c : watch_) disconnect(c);
}

bool ClipJob::start(QString* error) {
  const QString native = QDir::toNativeSeparators(path_);
  auto refuse = [&](const QString& why) {
    if (error) *error = QStringLiteral("%1: %2").arg(native, why);
    return false;
  };
  SimRunner* r = w_->runner();
  const Simulation* sim = r->sim();
  if (!sim || sim->samples().empty()) return refuse(tr("there is no recorded run to make a clip of (run the scene first)"));
  if (w_->is3D()) return refuse(tr("clips are made of the 2D view; switch View > 3D view off"));
  if (!(spec_.fps >= 1 && spec_.fps <= 50)) return refuse(tr("the frame rate must be 1 to 50 frames a second, not %1").arg(spec_.fps));
  const double scale = spec_.scale > 0 ? spec_.scale : defaultPictureScale(spec_.size);
  if (spec_.size.width() < 16 || spec_.size.height() < 16 || spec_.size.width() > 3840 || spec_.size.height() > 2160)
    return refuse(tr("a clip is 16x16 to 3840x2160 pixels, not %1x%2").arg(spec_.size.width()).arg(spec_.size.height()));
  std::vector<double> t;
  t.reserve(sim->samples().size());
  for (const Sample& s : sim->samples()) t.push_back(s.t);
  const double t1 = spec_.t1 < 0 ? t.back() : spec_.t1;
  frames_ = clipFrameSamples(t, spec_.t0, t1, spec_.fps);
  if (frames_.empty())
    return refuse(tr("the range %1 to %2 s holds no recorded sample (the run has %3 to %4 s)")
                      .arg(spec_.t0).arg(t1).arg(t.front()).arg(t.back()));
  try {
    writer_->gif = std::make_unique<GifWriter>(path_.toStdString(), spec_.size.width(), spec_.size.height(), spec_.loop);
  } catch (const std::exception& e) {
    if (error) *error = QString::fromStdString(e.what());
    return false;
  }
  if (r->playing()) r->setPlaying(false);  // a clip of the run as recorded
  shot_ = std::make_unique<SceneShot>(*w_, QSize(std::lround(spec_.size.width() / scale), std::lround(spec_.size.height() / scale)), spec_.fit);
  spec_.scale = scale;
  // What would make the recorded frames another run's: stop rather than mix them.
  watch_.push_back(connect(r, &SimRunner::sceneRebuilt, this, [this] { stop(tr("the run was reset or rebuilt")); }));
  watch_.push_back(connect(r, &SimRunner::playingChanged, this, [this](bool on) {
    if (on) stop(tr("the run was played on (a clip is made of the recorded run: pause, then export)"));
  }));
  running_ = true;
  encoder_ = std::thread([this] { encode(); });
  pump_.start();
  return true;
}

void ClipJob::renderNext() {
  if (!running_) return;
  {
    std::lock_guard<std::mutex> lock(m_);
    if (queue_.size() >= kQueued) {
      pump_.setInterval(5);  // the encoder is behind: wait without spinning
      return;
    }
  }
  pump_.setInterval(0);
  QImage img;  // null: the end of the clip
  if (rendered_ < frameCount()) {
    // The frame is the view's drawing of the recorded sample: the timeline cursor is set
    // for this paint only, with the run's signals held, so nothing else redraws or moves.
    SimRunner* r = w_->runner();
    const int old = r->scrubIndex();
    const bool blocked = r->blockSignals(true);
    r->setScrubIndex(frames_[rendered_]);
    img = paintSceneImage(*shot_, spec_.size, spec_.scale, QImage::Format_RGBA8888);
    r->setScrubIndex(old);
    r->blockSignals(blocked);
    ++rendered_;
  } else {
    pump_.stop();
  }
  {
    std::lock_guard<std::mutex> lock(m_);
    queue_.push_back(std::move(img));
  }
  cv_.notify_all();
}

void ClipJob::encode() {
  // The encoder thread: only the writer and the queue are touched here.
  QString failure;
  try {
    for (int k = 0;; ++k) {
      QImage img;
      {
        std::unique_lock<std::mutex> lock(m_);
        cv_.wait(lock, [this] { return cancel_ || !queue_.empty(); });
        if (cancel_) break;
        img = std::move(queue_.front());
        queue_.pop_front();
      }
      if (img.isNull()) {
        writer_->gif->finish();
        committed_ = true;
        const qint64 bytes = static_cast<qint64>(writer_->gif->bytes());
        QMetaObject::invokeMethod(this, [this, bytes] {
          bytes_ = bytes;
          done(true, tr("Wrote %1: %2 frames, %3x%4, %5 KB")
                         .arg(QDir::toNativeSeparators(path_)).arg(frameCount()).arg(spec_.size.width())
                         .arg(spec_.size.height()).arg((bytes + 512) / 1024));
        }, Qt::QueuedConnection);
        return;
      }
      const QImage frame = img.format() == QImage::Format_RGBA8888 ? img : img.convertToFormat(QImage::Format_RGBA8888);
      writer_->gif->addFrame(frame.constBits(), static_cast<int>(frame.bytesPerLine()), gifDelayCs(k, spec_.fps));
      const int n = ++encoded_;
      QMetaObject::invokeMethod(this, [this, n] { if (running_) emit progress(n, frameCount()); }, Qt::QueuedConnection);
    }
  } catch (const std::exception& e) {
    failure = QString::fromStdString(e.what());
  }
  writer_->gif.reset();  // unfinished: its temporary file goes
  if (!failure.isEmpty()) QMetaObject::invokeMethod(this, [this, failure] { stop(failure); }, Qt::QueuedConnection);
}

void ClipJob::cancel() { stop(tr("cancelled")); }

void ClipJob::stop(const QString& why) {
  if (!running_) return;
  cancel_ = true;
  cv_.notify_all();
  if (encoder_.joinable()) encoder_.join();  // at most one frame's encoding away
  if (committed_) return;  // too late: the clip is in place, and its done(true) is on its way
  writer_->gif.reset();
  done(false, tr("Clip stopped: %1; nothing was written to %2").arg(why, QDir::toNativeSeparators(path_)));
}

void ClipJob::done(bool ok, const QString& message) {
  if (!running_) return;
  running_ = false;
  pump_.stop();
  if (encoder_.joinable()) encoder_.join();
  for (const auto& c : watch_) disconnect(c);
  watch_.clear();
  shot_.reset();
  {
    std::lock_guard<std::mutex> lock(m_);
    queue_.clear();
  }
  emit finished(ok, message);
}

}  // namespace dal
