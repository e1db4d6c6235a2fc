// `mushy plot --movie`: the grain snapshots of every stored frame as one animation, all frames
// on one extent (the union of the frames') and one size. MP4 (H.264) through Debian's ffmpeg
// when it is on the PATH, else an animated GIF written here (no encoder needed).
#pragma once

#include <filesystem>
#include <string>

namespace mushy::results {

struct MovieOptions {
  double fps = 10;                 // frames per second
  int width = 1280, height = 720;  // px; rounded up to even numbers for H.264
  std::string format = "auto";     // "mp4", "gif", or "auto" (mp4 when ffmpeg is found)
};

struct MovieResult {
  std::filesystem::path path;  // out_dir/movie.mp4 or movie.gif
  size_t frames = 0;
  double duration = 0;  // s
  std::string encoder;  // "ffmpeg (libx264)" or "built-in GIF"
};

// Parses "1280x720" into options.width, options.height; throws std::invalid_argument.
void parse_movie_size(const std::string& text, MovieOptions& options);

// The directory of an executable on the PATH ("" when none).
std::filesystem::path find_on_path(const std::string& program);

MovieResult write_movie(const std::filesystem::path& h5, const std::filesystem::path& out_dir,
                        const MovieOptions& options);

}  // namespace mushy::results
