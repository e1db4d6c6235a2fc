#include "orchestrator/results/impl/gif_writer.h"

#include <stdexcept>
#include <vector>

namespace mushy::results::internal {
namespace {

constexpr int kLevels[3] = {6, 7, 6};  // red, green, blue: 252 colours

void put16(std::ofstream& out, int v) {
  out.put(static_cast<char>(v & 0xff));
  out.put(static_cast<char>((v >> 8) & 0xff));
}

// LSB-first bit packing into 255-byte sub-blocks.
class CodeStream {
 public:
  explicit CodeStream(std::ofstream& out) : out_(out) {}
  void put(uint32_t code, int bits) {
    acc_ |= code << used_;
    used_ += bits;
    while (used_ >= 8) {
      byte(static_cast<unsigned char>(acc_ & 0xff));
      acc_ >>= 8;
      used_ -= 8;
    }
  }
  void finish() {
    if (used_ > 0) byte(static_cast<unsigned char>(acc_ & 0xff));
    flush();
    out_.put(0);  // block terminator
  }

 private:
  void byte(unsigned char b) {
    block_.push_back(b);
    if (block_.size() == 255) flush();
  }
  void flush() {
    if (block_.empty()) return;
    out_.put(static_cast<char>(block_.size()));
    out_.write(reinterpret_cast<const char*>(block_.data()),
               static_cast<std::streamsize>(block_.size()));
    block_.clear();
  }
  std::ofstream& out_;
  std::vector<unsigned char> block_;
  uint32_t acc_ = 0;
  int used_ = 0;
};

int level(unsigned char v, int levels) {
  return (v * (levels - 1) + 127) / 255;
}

}  // namespace

GifWriter::GifWriter(const std::filesystem::path& path, int width, int height, int delay_cs)
    : out_(path, std::ios::binary),
      path_(path),
      width_(width),
      height_(height),
      delay_cs_(delay_cs) {
  if (!out_) throw std::runtime_error("cannot write " + path.string());
  out_.write("GIF89a", 6);
  put16(out_, width);
  put16(out_, height);
  out_.put(static_cast<char>(0xf7));  // global colour table of 256 entries, 8 bits per primary
  out_.put(0);                        // background colour index
  out_.put(0);                        // no aspect ratio
  for (int i = 0; i < 256; ++i) {
    const int r = i / (kLevels[1] * kLevels[2]), g = (i / kLevels[2]) % kLevels[1],
              b = i % kLevels[2];
    const bool used = i < kLevels[0] * kLevels[1] * kLevels[2];
    out_.put(static_cast<char>(used ? 255 * r / (kLevels[0] - 1) : 0));
    out_.put(static_cast<char>(used ? 255 * g / (kLevels[1] - 1) : 0));
    out_.put(static_cast<char>(used ? 255 * b / (kLevels[2] - 1) : 0));
  }
  // NETSCAPE2.0: loop forever.
  const unsigned char loop[] = {0x21, 0xff, 0x0b, 'N', 'E',  'T',  'S',  'C',  'A', 'P',
                                'E',  '2',  '.',  '0', 0x03, 0x01, 0x00, 0x00, 0x00};
  out_.write(reinterpret_cast<const char*>(loop), sizeof loop);
}

void GifWriter::add_frame(const unsigned char* data, int stride) {
  const unsigned char gce[] = {0x21, 0xf9, 0x04, 0x00};  // graphic control, no transparency
  out_.write(reinterpret_cast<const char*>(gce), sizeof gce);
  put16(out_, delay_cs_);
  out_.put(0);
  out_.put(0);
  out_.put(0x2c);  // image descriptor at (0, 0), full size, no local table
  put16(out_, 0);
  put16(out_, 0);
  put16(out_, width_);
  put16(out_, height_);
  out_.put(0);
  out_.put(8);  // LZW minimum code size
  constexpr uint32_t kClear = 256, kEnd = 257;
  CodeStream codes(out_);
  // A clear code every 254 codes keeps the decoder's table below 512 entries: codes stay 9 bits.
  int since_clear = 254;
  for (int y = 0; y < height_; ++y) {
    const unsigned char* row = data + static_cast<std::ptrdiff_t>(y) * stride;
    for (int x = 0; x < width_; ++x) {
      if (since_clear == 254) {
        codes.put(kClear, 9);
        since_clear = 0;
      }
      const unsigned char* p = row + 4 * x;  // cairo: B, G, R, A in memory (little-endian)
      const int index =
          (level(p[2], kLevels[0]) * kLevels[1] + level(p[1], kLevels[1])) * kLevels[2] +
          level(p[0], kLevels[2]);
      codes.put(static_cast<uint32_t>(index), 9);
      ++since_clear;
    }
  }
  codes.put(kEnd, 9);
  codes.finish();
}

void GifWriter::finish() {
  out_.put(0x3b);
  out_.close();
  if (!out_) throw std::runtime_error("cannot write " + path_.string());
}

}  // namespace mushy::results::internal
