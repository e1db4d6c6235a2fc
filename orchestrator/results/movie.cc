#include "orchestrator/results/movie.h"

#include <cairo.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "orchestrator/results/impl/gif_writer.h"
#include "orchestrator/results/impl/results_file.h"
#include "orchestrator/results/impl/snapshot.h"

namespace mushy::results {
namespace {

std::string shell_quoted(const std::filesystem::path& p) {
  std::string s = "'";
  for (char c : p.string()) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return s + "'";
}

// The union of the frames' own extents: one framing for the whole movie.
std::array<internal::Range, 2> movie_extent(const std::vector<internal::FrameData>& frames) {
  std::array<internal::Range, 2> u{internal::Range{INFINITY, -INFINITY},
                                   internal::Range{INFINITY, -INFINITY}};
  for (const auto& f : frames) {
    const auto e = internal::snapshot_extent(f);
    for (size_t k = 0; k < 2; ++k) {
      u[k].lo = std::min(u[k].lo, e[k].lo);
      u[k].hi = std::max(u[k].hi, e[k].hi);
    }
  }
  return u;
}

void encode_gif(const std::vector<std::filesystem::path>& pngs, const MovieOptions& o,
                const std::filesystem::path& path) {
  internal::GifWriter gif(path, o.width, o.height,
                          std::max(1, static_cast<int>(std::lround(100.0 / o.fps))));
  for (const auto& png : pngs) {
    cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
      cairo_surface_destroy(s);
      throw std::runtime_error("cannot read " + png.string());
    }
    cairo_surface_flush(s);
    gif.add_frame(cairo_image_surface_get_data(s), cairo_image_surface_get_stride(s));
    cairo_surface_destroy(s);
  }
  gif.finish();
}

void encode_mp4(const std::filesystem::path& frames_dir, const MovieOptions& o,
                const std::filesystem::path& path) {
  std::ostringstream cmd;
  cmd << "ffmpeg -hide_banner -loglevel error -nostdin -y -framerate " << o.fps << " -i "
      << shell_quoted(frames_dir / "frame_%04d.png")
      << " -c:v libx264 -pix_fmt yuv420p -crf 20 -movflags +faststart " << shell_quoted(path);
  if (std::system(cmd.str().c_str()) != 0)
    throw std::runtime_error("ffmpeg failed to encode " + path.string() + ": " + cmd.str());
}

}  // namespace

void parse_movie_size(const std::string& text, MovieOptions& o) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') ||
      w < 200 || h < 150 || w > 7680 || h > 4320)
    throw std::invalid_argument("--size " + text +
                                ": expected WIDTHxHEIGHT in pixels, 200x150 to 7680x4320");
  o.width = w;
  o.height = h;
}

std::filesystem::path find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const auto candidate = std::filesystem::path(dir) / program;
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec)) return dir;
  }
  return {};
}

MovieResult write_movie(const std::filesystem::path& h5, const std::filesystem::path& out_dir,
                        const MovieOptions& options) {
  if (!(options.fps > 0 && options.fps <= 120))
    throw std::invalid_argument("--fps " + std::to_string(options.fps) + ": must be in (0, 120]");
  MovieOptions o = options;
  o.width += o.width % 2;  // H.264 in yuv420p needs even sizes
  o.height += o.height % 2;
  const bool ffmpeg = !find_on_path("ffmpeg").empty();
  if (o.format == "auto") o.format = ffmpeg ? "mp4" : "gif";
  if (o.format != "mp4" && o.format != "gif")
    throw std::invalid_argument("--movie-format " + o.format + ": expected mp4, gif or auto");
  if (o.format == "mp4" && !ffmpeg)
    throw std::runtime_error(
        "an MP4 needs ffmpeg on the PATH (Debian: apt-get install ffmpeg); "
        "--movie-format gif writes a GIF without it");

  const internal::ResultsFile f(h5);
  std::vector<internal::FrameData> frames;
  for (const auto& name : f.frame_names()) frames.push_back(f.frame(name));
  if (frames.empty()) throw std::runtime_error(h5.string() + " has no frames to animate");
  const auto [x, y] = movie_extent(frames);

  const auto frames_dir = out_dir / "movie_frames";
  std::filesystem::remove_all(frames_dir);
  std::filesystem::create_directories(frames_dir);
  std::vector<std::filesystem::path> pngs;
  for (const auto& frame : frames) {
    auto canvas = internal::snapshot_canvas(o.width, o.height, x, y);
    internal::render_snapshot(canvas, frame, f.crop_rectangle(frame.increment));
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04zu.png", pngs.size());
    canvas.write_png(frames_dir / name);
    pngs.push_back(frames_dir / name);
  }
  MovieResult r;
  r.frames = pngs.size();
  r.path = out_dir / (o.format == "mp4" ? "movie.mp4" : "movie.gif");
  if (o.format == "mp4") {
    encode_mp4(frames_dir, o, r.path);
    r.duration = static_cast<double>(r.frames) / o.fps;
    r.encoder = "ffmpeg (libx264)";
  } else {
    encode_gif(pngs, o, r.path);
    // GIF delays are whole centiseconds.
    r.duration = static_cast<double>(r.frames) * std::max(1L, std::lround(100.0 / o.fps)) / 100.0;
    r.encoder = "built-in GIF";
  }
  std::filesystem::remove_all(frames_dir);
  return r;
}

}  // namespace mushy::results
