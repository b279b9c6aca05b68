// The simulation's PNG snapshots (sim.json `snapshots`): read with libpng, downsampled for the HTML (box filter,
// integer factors) and inlined there as base64; the PDF names them in the snapshot table.
#include <png.h>

#include <cmath>
#include <fmt/core.h>
#include <fstream>
#include <sstream>

#include "figures.h"

namespace walkrun::report {

namespace fs = std::filesystem;

namespace {

std::string kilobytes(std::size_t n) { return fmt::format("{:.0f} kB", static_cast<double>(n) / 1024.0); }

/// The PNG of an 8-bit RGB image, or "" when libpng fails.
std::string encode_rgb(const std::vector<unsigned char>& px, int w, int h) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = static_cast<png_uint_32>(w);
  img.height = static_cast<png_uint_32>(h);
  img.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  if (png_image_write_get_memory_size(img, size, 0, px.data(), 0, nullptr) == 0) return {};
  std::string out(size, '\0');
  if (png_image_write_to_memory(&img, out.data(), &size, 0, px.data(), 0, nullptr) == 0) return {};
  out.resize(size);
  return out;
}

/// Mean of each f × f block (the last partial blocks dropped).
std::vector<unsigned char> box_downsample(const std::vector<unsigned char>& px, int w, int h, int f, int& ow, int& oh) {
  ow = std::max(1, w / f), oh = std::max(1, h / f);
  std::vector<unsigned char> out(static_cast<std::size_t>(ow) * static_cast<std::size_t>(oh) * 3);
  for (int y = 0; y < oh; ++y)
    for (int x = 0; x < ow; ++x)
      for (int c = 0; c < 3; ++c) {
        unsigned sum = 0, n = 0;
        for (int dy = 0; dy < f && y * f + dy < h; ++dy)
          for (int dx = 0; dx < f && x * f + dx < w; ++dx, ++n)
            sum += px[(static_cast<std::size_t>(y * f + dy) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x * f + dx)) * 3 +
                      static_cast<std::size_t>(c)];
        out[(static_cast<std::size_t>(y) * static_cast<std::size_t>(ow) + static_cast<std::size_t>(x)) * 3 +
            static_cast<std::size_t>(c)] = static_cast<unsigned char>((sum + n / 2) / std::max(n, 1u));
      }
  return out;
}

Snapshot load_one(const fs::path& dir, const std::string& name, int max_width, std::size_t max_bytes) {
  Snapshot s;
  s.file = name;
  const fs::path p = fs::path(name).is_absolute() ? fs::path(name) : dir / name;
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    s.status = "skipped: not in the directory";
    return s;
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string bytes = buf.str();
  s.file_bytes = bytes.size();
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_memory(&img, bytes.data(), bytes.size()) == 0) {
    s.status = std::string("skipped: not a readable PNG (") + img.message + ")";
    png_image_free(&img);
    return s;
  }
  s.width = static_cast<int>(img.width), s.height = static_cast<int>(img.height);
  if (s.width <= max_width && bytes.size() <= max_bytes) {
    png_image_free(&img);
    s.png = bytes;
    s.shown_width = s.width, s.shown_height = s.height;
    s.status = "embedded";
    return s;
  }
  if (static_cast<double>(img.width) * img.height > 50e6) {
    png_image_free(&img);
    s.status = fmt::format("skipped: {} × {} px is too large to downsample", s.width, s.height);
    return s;
  }
  img.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> px(PNG_IMAGE_SIZE(img));
  const png_color white{255, 255, 255};
  if (png_image_finish_read(&img, &white, px.data(), 0, nullptr) == 0) {
    s.status = std::string("skipped: not a readable PNG (") + img.message + ")";
    png_image_free(&img);
    return s;
  }
  int f = std::max(1, (s.width + max_width - 1) / max_width);
  while (s.width / f >= 160) {
    int ow = s.width, oh = s.height;
    std::string png;
    if (f == 1) {
      png = encode_rgb(px, ow, oh);
    } else {
      const std::vector<unsigned char> small = box_downsample(px, s.width, s.height, f, ow, oh);
      png = encode_rgb(small, ow, oh);
    }
    if (png.empty()) {
      s.status = "skipped: libpng could not re-encode it";
      return s;
    }
    if (png.size() <= max_bytes) {
      s.png = png;
      s.shown_width = ow, s.shown_height = oh;
      s.status = fmt::format("embedded, downsampled to {} × {} px ({})", ow, oh, kilobytes(png.size()));
      return s;
    }
    f *= 2;
  }
  s.status = fmt::format("skipped: more than {} even at 160 px wide", kilobytes(max_bytes));
  return s;
}

}  // namespace

std::vector<Snapshot> load_snapshots(const ReportData& d, int max_width, std::size_t max_bytes) {
  std::vector<Snapshot> out;
  if (!d.sim) return out;
  for (const std::string& name : d.sim->snapshots) out.push_back(load_one(d.dir, name, max_width, max_bytes));
  return out;
}

Table snapshot_table(const std::vector<Snapshot>& snaps, bool html) {
  Table t{"sim-snapshots", "Simulation", "Snapshots",
          "The PNG files sim.json lists (relative to the directory). report.html shows them inline, downsampled when "
          "large; the PDF only names them (PLplot has no way to place a PNG file).",
          {"file", "pixels", "file size", "in report.html"}, {}, {}};
  for (const Snapshot& s : snaps) {
    t.rows.push_back({s.file, s.width > 0 ? fmt::format("{} × {}", s.width, s.height) : "–",
                      s.file_bytes > 0 ? kilobytes(s.file_bytes) : "–", html ? s.status : "– (no HTML written)"});
    t.status.push_back(0);
  }
  return t;
}

std::string base64(const std::string& bytes) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += abc[v >> 18 & 63], out += abc[v >> 12 & 63], out += abc[v >> 6 & 63], out += abc[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += abc[v >> 18 & 63], out += abc[v >> 12 & 63];
    out += i + 1 < bytes.size() ? abc[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

}  // namespace walkrun::report
