#include "core/io/gif_writer.h"

#include <gif_lib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "core/io/atomic_file.h"
#include "core/model/types.h"

namespace dal {

namespace {
constexpr int kTransparent = 255;  ///< palette index of "as the frame before"
constexpr int kKeyColours = 22;    ///< first-frame colours kept exactly (216 + 16 + 22 = 254)
constexpr int kGrays = 16;
}  // namespace

int gifDelayCs(int k, double fps) {
  if (!(fps > 0) || !std::isfinite(fps)) throw Error("clip frame rate must be a positive number, got " + std::to_string(fps));
  return static_cast<int>(std::lround(100.0 * (k + 1) / fps) - std::lround(100.0 * k / fps));
}

// giflib is C: its output callback must not throw through it, so a failed write is kept
// here and thrown once giflib has returned.
struct GifWriter::Gif {
  GifFileType* file = nullptr;
  AtomicFile* out = nullptr;
  std::string error;  ///< the first write failure
  bool discard = false;  ///< closing after a failure: swallow what giflib still writes

  static int write(GifFileType* g, const GifByteType* data, int n) {
    auto* self = static_cast<Gif*>(g->UserData);
    if (self->discard || !self->error.empty()) return self->discard ? n : 0;
    try {
      self->out->write(data, static_cast<size_t>(n));
      return n;
    } catch (const std::exception& e) {
      self->error = e.what();
      return 0;
    }
  }
  void close() {
    if (!file) return;
    discard = true;
    int err = 0;
    EGifCloseFile(file, &err);
    file = nullptr;
  }
};

GifWriter::GifWriter(const std::string& path, int width, int height, bool loop)
    : w_(width), h_(height), loop_(loop) {
  if (width <= 0 || height <= 0 || width > 65535 || height > 65535)
    throw Error(path + ": a GIF is 1 to 65535 pixels a side, not " + std::to_string(width) + "x" +
                std::to_string(height));
  file_ = std::make_unique<AtomicFile>(path);
  gif_ = std::make_unique<Gif>();
  gif_->out = file_.get();
  int err = 0;
  gif_->file = EGifOpen(gif_.get(), &Gif::write, &err);
  if (!gif_->file) failGif("cannot start the GIF", err);
  EGifSetGifVersion(gif_->file, true);  // GIF89a: delays, transparency, looping
}

GifWriter::~GifWriter() {
  if (gif_) gif_->close();
  // file_ goes next: uncommitted, it removes its temporary file.
}

const std::string& GifWriter::path() const { return file_->path(); }
size_t GifWriter::bytes() const { return file_->bytesWritten(); }

void GifWriter::failGif(const char* what, int code) {
  std::string why = gif_ && !gif_->error.empty() ? gif_->error : std::string();
  if (gif_) gif_->close();
  const std::string p = file_ ? file_->path() : std::string();
  if (file_) file_->discard();
  // A write failure names the path and the reason already (AtomicFile); giflib's own code
  // otherwise (out of memory, bad arguments).
  if (why.empty()) why = p + ": " + what + ": " + (GifErrorString(code) ? GifErrorString(code) : "giflib error");
  throw Error(why);
}

void GifWriter::buildPalette(const uint8_t* rgba, int stride) {
  // The first frame's exact colours by frequency: its flat fills come first.
  std::unordered_map<uint32_t, int> count;
  for (int y = 0; y < h_; ++y) {
    const uint8_t* p = rgba + static_cast<size_t>(y) * stride;
    for (int x = 0; x < w_; ++x, p += 4) ++count[(p[0] << 16) | (p[1] << 8) | p[2]];
  }
  std::vector<std::pair<int, uint32_t>> by_count;
  by_count.reserve(count.size());
  for (const auto& [c, n] : count) by_count.emplace_back(n, c);
  const size_t keys = std::min<size_t>(kKeyColours, by_count.size());
  std::partial_sort(by_count.begin(), by_count.begin() + keys, by_count.end(),
                    [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
  palette_.clear();
  for (size_t i = 0; i < keys; ++i) {
    const uint32_t c = by_count[i].second;
    palette_.push_back({uint8_t(c >> 16), uint8_t(c >> 8), uint8_t(c)});
  }
  for (int i = 0; i < kGrays; ++i) {
    const auto v = static_cast<uint8_t>(std::lround(255.0 * i / (kGrays - 1)));
    palette_.push_back({v, v, v});
  }
  for (int r = 0; r < 6; ++r)
    for (int g = 0; g < 6; ++g)
      for (int b = 0; b < 6; ++b) palette_.push_back({uint8_t(51 * r), uint8_t(51 * g), uint8_t(51 * b)});
  while (palette_.size() < 256) palette_.push_back({0, 0, 0});  // 255: transparent, the rest unused
  // Nearest entry for each 15-bit colour (the cell's centre), weighted as the eye weighs
  // red, green and blue; the key colours then claim their own cells, so they stay exact.
  const int usable = static_cast<int>(keys) + kGrays + 216;
  lut_.assign(1 << 15, 0);
  for (int c = 0; c < (1 << 15); ++c) {
    const int r = ((c >> 10) << 3) + 4, g = (((c >> 5) & 31) << 3) + 4, b = ((c & 31) << 3) + 4;
    int best = 0;
    long dbest = -1;
    for (int i = 0; i < usable; ++i) {
      const long dr = r - palette_[i][0], dg = g - palette_[i][1], db = b - palette_[i][2];
      const long d = 2 * dr * dr + 4 * dg * dg + 3 * db * db;
      if (dbest < 0 || d < dbest) dbest = d, best = i;
    }
    lut_[c] = static_cast<uint8_t>(best);
  }
  for (int i = static_cast<int>(keys) - 1; i >= 0; --i) {
    const Rgb& k = palette_[i];
    lut_[((k[0] >> 3) << 10) | ((k[1] >> 3) << 5) | (k[2] >> 3)] = static_cast<uint8_t>(i);
  }
}

void GifWriter::addFrame(const uint8_t* rgba, int stride, int delay_cs) {
  if (!gif_ || !gif_->file) throw Error(path() + ": frame after the clip was closed");
  const bool first = frames_ == 0;
  if (first) {
    buildPalette(rgba, stride);
    ColorMapObject* map = GifMakeMapObject(256, nullptr);
    if (!map) failGif("out of memory", E_GIF_ERR_NOT_ENOUGH_MEM);
    for (int i = 0; i < 256; ++i) map->Colors[i] = {palette_[i][0], palette_[i][1], palette_[i][2]};
    const int rc = EGifPutScreenDesc(gif_->file, w_, h_, 8, 0, map);
    GifFreeMapObject(map);
    if (rc != GIF_OK) failGif("cannot write the header", gif_->file->Error);
    if (loop_) {
      static const GifByteType app[] = {'N', 'E', 'T', 'S', 'C', 'A', 'P', 'E', '2', '.', '0'};
      static const GifByteType forever[] = {1, 0, 0};  // sub-block 1, loop count 0 = forever
      if (EGifPutExtensionLeader(gif_->file, APPLICATION_EXT_FUNC_CODE) != GIF_OK ||
          EGifPutExtensionBlock(gif_->file, sizeof app, app) != GIF_OK ||
          EGifPutExtensionBlock(gif_->file, sizeof forever, forever) != GIF_OK ||
          EGifPutExtensionTrailer(gif_->file) != GIF_OK)
        failGif("cannot write the loop extension", gif_->file->Error);
    }
    prev_.assign(static_cast<size_t>(w_) * h_, 0);
  }
  cur_.resize(static_cast<size_t>(w_) * h_);
  int x0 = w_, y0 = h_, x1 = -1, y1 = -1;  // the rectangle that changed
  for (int y = 0; y < h_; ++y) {
    const uint8_t* p = rgba + static_cast<size_t>(y) * stride;
    uint8_t* c = &cur_[static_cast<size_t>(y) * w_];
    const uint8_t* o = &prev_[static_cast<size_t>(y) * w_];
    for (int x = 0; x < w_; ++x, p += 4) {
      c[x] = indexOf(p[0], p[1], p[2]);
      if (first || c[x] != o[x]) {
        x0 = std::min(x0, x), x1 = std::max(x1, x);
        y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    }
  }
  if (x1 < 0) x0 = y0 = x1 = y1 = 0;  // nothing changed: one transparent pixel carries the delay

  GraphicsControlBlock gcb{};
  gcb.DisposalMode = DISPOSE_DO_NOT;  // each frame draws over the one before
  gcb.UserInputFlag = false;
  gcb.DelayTime = std::max(0, delay_cs);
  gcb.TransparentColor = first ? NO_TRANSPARENT_COLOR : kTransparent;
  GifByteType ext[4];
  EGifGCBToExtension(&gcb, ext);
  if (EGifPutExtension(gif_->file, GRAPHICS_EXT_FUNC_CODE, 4, ext) != GIF_OK)
    failGif("cannot write a frame", gif_->file->Error);
  const int fw = x1 - x0 + 1, fh = y1 - y0 + 1;
  if (EGifPutImageDesc(gif_->file, x0, y0, fw, fh, false, nullptr) != GIF_OK)
    failGif("cannot write a frame", gif_->file->Error);
  row_.resize(static_cast<size_t>(fw));
  for (int y = y0; y <= y1; ++y) {
    const uint8_t* c = &cur_[static_cast<size_t>(y) * w_ + x0];
    const uint8_t* o = &prev_[static_cast<size_t>(y) * w_ + x0];
    for (int x = 0; x < fw; ++x) row_[x] = (!first && c[x] == o[x]) ? kTransparent : c[x];
    if (EGifPutLine(gif_->file, row_.data(), fw) != GIF_OK) failGif("cannot write a frame", gif_->file->Error);
  }
  std::swap(prev_, cur_);
  ++frames_;
}

void GifWriter::finish() {
  if (!gif_ || !gif_->file) throw Error(path() + ": the clip was closed already");
  if (frames_ == 0) {
    gif_->close();
    file_->discard();
    throw Error(path() + ": a clip needs at least one frame");
  }
  int err = 0;
  GifFileType* g = gif_->file;
  gif_->file = nullptr;
  const int rc = EGifCloseFile(g, &err);  // writes the trailer, frees the handle either way
  if (rc != GIF_OK || !gif_->error.empty()) failGif("cannot finish the GIF", err);
  file_->commit();  // on failure AtomicFile names the path and removes its temporary file
}

}  // namespace dal
