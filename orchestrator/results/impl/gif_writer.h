// A minimal animated GIF encoder for the movie when no ffmpeg is installed: a fixed 6×7×6
// colour cube, LZW kept at 9-bit codes (a clear code every 254 codes: no compression to speak
// of, but any decoder reads it), a loop forever extension. Private to mushy_results.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>

namespace mushy::results::internal {

class GifWriter {
 public:
  // delay_cs: each frame's duration in 1/100 s.
  GifWriter(const std::filesystem::path& path, int width, int height, int delay_cs);
  // A cairo ARGB32/RGB24 image of the writer's size (stride in bytes).
  void add_frame(const unsigned char* data, int stride);
  // Writes the trailer; throws when the file could not be written.
  void finish();

 private:
  std::ofstream out_;
  std::filesystem::path path_;
  int width_, height_, delay_cs_;
};

}  // namespace mushy::results::internal
