// mushy plot --movie without an encoder: the built-in animated GIF, read back block by block
// (and decoded by ffprobe when it is installed): one image per stored frame, the delay of the
// frame rate asked, the size asked.
#include "orchestrator/results/movie.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "tests/results/synthetic_run.h"

namespace mushy::results {
namespace {

using testing::scratch_dir;
using testing::SyntheticRun;
using testing::write_run;

struct GifInfo {
  bool valid = false;
  int width = 0, height = 0, images = 0, delay_cs = 0;  // delay summed over the images
  bool loops = false;
};

// Walks the GIF's blocks (header, global table, extensions, images, trailer).
GifInfo read_gif(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string d((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto u8 = [&](size_t i) { return static_cast<unsigned char>(d.at(i)); };
  auto u16 = [&](size_t i) { return u8(i) | u8(i + 1) << 8; };
  GifInfo g;
  if (d.size() < 13 || d.compare(0, 6, "GIF89a") != 0) return g;
  g.width = u16(6);
  g.height = u16(8);
  size_t i = 13 + ((u8(10) & 0x80) ? 3u << ((u8(10) & 7) + 1) : 0u);
  auto skip_sub_blocks = [&]() {
    while (u8(i) != 0) i += 1 + u8(i);
    ++i;
  };
  while (i < d.size()) {
    const unsigned char b = u8(i);
    if (b == 0x3b) {
      g.valid = true;
      break;
    }
    if (b == 0x21) {  // extension
      const unsigned char label = u8(i + 1);
      if (label == 0xf9) g.delay_cs += u16(i + 4);
      if (label == 0xff && d.compare(i + 3, 11, "NETSCAPE2.0") == 0) g.loops = true;
      i += 2;
      skip_sub_blocks();
    } else if (b == 0x2c) {  // image: descriptor, optional local table, LZW code size, data
      ++g.images;
      const unsigned char flags = u8(i + 9);
      i += 10 + ((flags & 0x80) ? 3u << ((flags & 7) + 1) : 0u);
      ++i;
      skip_sub_blocks();
    } else {
      return g;
    }
  }
  return g;
}

TEST(Movie, GifHasOneImagePerFrameAtTheFrameRateAndSize) {
  const auto dir = scratch_dir("movie_gif");
  SyntheticRun run;
  run.frame_increments = {2, 4, 6};  // and the packed frame
  write_run(dir / "run.h5", run);
  MovieOptions o;
  o.format = "gif";
  o.fps = 5;
  parse_movie_size("320x241", o);  // odd heights are rounded up to even
  const MovieResult m = write_movie(dir / "run.h5", dir, o);
  EXPECT_EQ(m.path, dir / "movie.gif");
  EXPECT_EQ(m.frames, 4u);
  EXPECT_DOUBLE_EQ(m.duration, 0.8);
  const GifInfo g = read_gif(m.path);
  ASSERT_TRUE(g.valid);
  EXPECT_TRUE(g.loops);
  EXPECT_EQ(g.width, 320);
  EXPECT_EQ(g.height, 242);
  EXPECT_EQ(g.images, 4);
  EXPECT_EQ(g.delay_cs, 4 * 20);
  EXPECT_FALSE(std::filesystem::exists(dir / "movie_frames")) << "the frames are removed";
  // A real decoder reads every image (the LZW stream is valid), when one is installed.
  if (std::system("command -v ffprobe > /dev/null 2>&1") == 0) {
    const std::string cmd =
        "ffprobe -v error -count_frames -show_entries stream=nb_read_frames "
        "-of default=noprint_wrappers=1:nokey=1 " +
        m.path.string();
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    char buf[64] = {0};
    ASSERT_NE(std::fgets(buf, sizeof buf, p), nullptr);
    pclose(p);
    EXPECT_EQ(std::atoi(buf), 4) << buf;
  }
}

TEST(Movie, RefusesABadSizeRateOrFormat) {
  MovieOptions o;
  EXPECT_THROW(parse_movie_size("640", o), std::invalid_argument);
  EXPECT_THROW(parse_movie_size("640x480x3", o), std::invalid_argument);
  EXPECT_THROW(parse_movie_size("10x10", o), std::invalid_argument);
  const auto dir = scratch_dir("movie_bad");
  write_run(dir / "run.h5", SyntheticRun{});
  o.fps = 0;
  EXPECT_THROW(write_movie(dir / "run.h5", dir, o), std::invalid_argument);
  o.fps = 10;
  o.format = "avi";
  EXPECT_THROW(write_movie(dir / "run.h5", dir, o), std::invalid_argument);
}

}  // namespace
}  // namespace mushy::results
