#pragma once
// Animated GIF clips (giflib), written through AtomicFile: the file appears whole at
// finish() or not at all. Frames arrive as RGBA buffers (any producer: the GUI renders them
// with QPainter, a test builds them by hand); the writer is used from one thread at a time
// (the clip's encoder thread), never shared.
//
// Colours: one global palette for the whole clip, so frames never flicker between palettes
// and the file carries one colour table: the first frame's most frequent exact colours (the
// drawing's flat fills: background, grid, links, obstacles, text boxes), a ramp of grays
// (text and antialiased edges on the light background) and a 6x6x6 cube for the rest. No
// dithering: the scene is flat colours and lines, where dither noise only grows the file.
// Size: after the first frame only the rectangle that changed is stored, with the pixels
// that kept their colour made transparent, so LZW sees long runs of one index.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace dal {

class AtomicFile;

/// Delay of frame k in hundredths of a second (GIF's unit) for a clip at `fps`: rounded
/// so that frame k starts at round(100 k / fps) and the clip lasts frames / fps, not
/// frames x a rounded delay (15 fps is 7, 7, 6, 7, 7, 6... cs, never 7 throughout).
int gifDelayCs(int k, double fps);

class GifWriter {
 public:
  using Rgb = std::array<uint8_t, 3>;
  /// Opens the temporary file beside `path` (throws dal::Error naming it when the folder is
  /// missing or not writable). `loop`: the clip repeats (NETSCAPE2.0 extension) or plays once.
  GifWriter(const std::string& path, int width, int height, bool loop = true);
  /// Unless finished, removes the temporary file: no half-written clip is left behind.
  ~GifWriter();
  GifWriter(const GifWriter&) = delete;
  GifWriter& operator=(const GifWriter&) = delete;

  /// Appends a frame of width x height RGBA8888 pixels (`stride` bytes a row), shown for
  /// `delay_cs` hundredths of a second. The first frame fixes the palette. Throws
  /// dal::Error naming the path on a write failure (full disk); the file is then removed.
  void addFrame(const uint8_t* rgba, int stride, int delay_cs);
  /// Writes the trailer and puts the file in place. Throws as addFrame.
  void finish();
  int width() const { return w_; }
  int height() const { return h_; }
  int frames() const { return frames_; }
  const std::string& path() const;
  /// Bytes written so far (the file's size once finished).
  size_t bytes() const;
  /// The palette in use (256 entries once the first frame is in; index 255 transparent).
  const std::vector<Rgb>& palette() const { return palette_; }

 private:
  struct Gif;
  void buildPalette(const uint8_t* rgba, int stride);
  uint8_t indexOf(uint8_t r, uint8_t g, uint8_t b) const {
    return lut_[((r >> 3) << 10) | ((g >> 3) << 5) | (b >> 3)];
  }
  [[noreturn]] void failGif(const char* what, int code);

  int w_, h_;
  bool loop_;
  int frames_ = 0;
  std::unique_ptr<AtomicFile> file_;
  std::unique_ptr<Gif> gif_;
  std::vector<Rgb> palette_;
  std::vector<uint8_t> lut_;         ///< 15-bit colour -> nearest palette index
  std::vector<uint8_t> prev_, cur_;  ///< the frame shown so far, and the new one (indices)
  std::vector<uint8_t> row_;
};

}  // namespace dal
