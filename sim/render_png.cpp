// Images: PNG files written and read with libpng's simplified API, and images placed side by side (hstack).
#include "walkrun/sim/render.h"

#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace walkrun {

namespace {

std::uint8_t to_byte(float c) {
  return static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(std::isfinite(c) ? c : 0.0f, 0.0f, 1.0f)));
}

void check_image(const Image& im, const char* who) {
  if (im.width < 0 || im.height < 0 ||
      im.rgb.size() != static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) * 3u)
    throw std::invalid_argument(std::string(who) + ": expected an image with rgb.size() = width * height * 3, got " +
                                std::to_string(im.width) + " x " + std::to_string(im.height) + " with " +
                                std::to_string(im.rgb.size()) + " bytes");
}

}  // namespace

void write_png(const Image& image, const std::filesystem::path& file, bool fast) {
  check_image(image, "write_png");
  if (image.width == 0 || image.height == 0)
    throw std::invalid_argument("write_png: expected a non-empty image, got " + std::to_string(image.width) +
                                " x " + std::to_string(image.height));
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  if (fast) png.flags |= PNG_IMAGE_FLAG_FAST;
  // Row stride 0: width · 3, top row first. libpng removes a partly written file itself.
  if (!png_image_write_to_file(&png, file.c_str(), 0, image.rgb.data(), 0, nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    throw std::runtime_error("write_png: cannot write '" + file.string() + "': " + why);
  }
}

Image read_png(const std::filesystem::path& file) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, file.c_str())) {
    const std::string why = png.message;
    png_image_free(&png);
    throw std::runtime_error("read_png: cannot read '" + file.string() + "': " + why);
  }
  png.format = PNG_FORMAT_RGB;
  Image out;
  out.width = static_cast<int>(png.width);
  out.height = static_cast<int>(png.height);
  out.rgb.resize(std::size_t{png.width} * std::size_t{png.height} * 3u);  // libpng refuses sizes beyond 4 GB
  const png_color white{255, 255, 255};
  if (!png_image_finish_read(&png, &white, out.rgb.data(), 0, nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    throw std::runtime_error("read_png: cannot read '" + file.string() + "': " + why);
  }
  return out;
}

Image hstack(const std::vector<Image>& images, int gap_px, Eigen::Vector3f gap_color) {
  if (gap_px < 0) throw std::invalid_argument("hstack: expected gap_px >= 0, got " + std::to_string(gap_px));
  Image out;
  if (images.empty()) return out;
  long long width = 0;
  for (const Image& im : images) {
    check_image(im, "hstack");
    width += im.width;
    out.height = std::max(out.height, im.height);
  }
  width += static_cast<long long>(gap_px) * static_cast<long long>(images.size() - 1);
  if (width > std::numeric_limits<int>::max())
    throw std::invalid_argument("hstack: expected a total width that fits an int, got " + std::to_string(width));
  out.width = static_cast<int>(width);
  const std::array<std::uint8_t, 3> fill{to_byte(gap_color.x()), to_byte(gap_color.y()), to_byte(gap_color.z())};
  out.rgb.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 3u);
  for (std::size_t i = 0; i < out.rgb.size(); i += 3) std::copy(fill.begin(), fill.end(), out.rgb.begin() + i);
  std::size_t x0 = 0;  // first column of the current image
  const std::size_t out_row = static_cast<std::size_t>(out.width) * 3u;
  for (const Image& im : images) {
    const std::size_t row = static_cast<std::size_t>(im.width) * 3u;
    for (int y = 0; y < im.height; ++y)
      std::copy_n(im.rgb.begin() + static_cast<std::ptrdiff_t>(y * row), row,
                  out.rgb.begin() + static_cast<std::ptrdiff_t>(y * out_row + 3u * x0));
    x0 += static_cast<std::size_t>(im.width) + static_cast<std::size_t>(gap_px);
  }
  return out;
}

}  // namespace walkrun
