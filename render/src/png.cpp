// PNG input and output through cairo's image surfaces.

#include <cairo.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "gale/core/atomic_file.h"
#include "gale/render/renderer.h"

namespace gale::render {

namespace {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;

[[noreturn]] void fail(const char* function, const std::string& path, const std::string& why) {
  throw std::runtime_error(std::string("gale::render::") + function + ": '" + path + "': " + why);
}

std::string statusText(cairo_status_t status) { return cairo_status_to_string(status); }

std::size_t strideOf(cairo_surface_t* s) {
  return static_cast<std::size_t>(cairo_image_surface_get_stride(s));
}

}  // namespace

void writePng(const Image& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0) {
    fail("writePng", path,
         "empty image (" + std::to_string(image.width) + " x " + std::to_string(image.height) +
             ")");
  }
  const std::size_t w = static_cast<std::size_t>(image.width);
  const std::size_t h = static_cast<std::size_t>(image.height);
  if (image.rgb.size() != w * h * 3) {
    fail("writePng", path,
         "image holds " + std::to_string(image.rgb.size()) + " bytes, expected " +
             std::to_string(w * h * 3));
  }
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height));
  if (const cairo_status_t status = cairo_surface_status(surface.get());
      status != CAIRO_STATUS_SUCCESS) {
    fail("writePng", path, statusText(status));
  }
  cairo_surface_flush(surface.get());
  unsigned char* data = cairo_image_surface_get_data(surface.get());
  const std::size_t stride = strideOf(surface.get());
  for (std::size_t y = 0; y < h; ++y) {
    const std::uint8_t* src = image.rgb.data() + y * w * 3;
    unsigned char* row = data + y * stride;
    for (std::size_t x = 0; x < w; ++x, src += 3) {
      // CAIRO_FORMAT_RGB24: one native-endian 32-bit word per pixel, 0x00RRGGBB.
      const std::uint32_t px = (std::uint32_t{src[0]} << 16) | (std::uint32_t{src[1]} << 8) |
                               std::uint32_t{src[2]};
      std::memcpy(row + 4 * x, &px, sizeof px);
    }
  }
  cairo_surface_mark_dirty(surface.get());
  // Into a temporary beside `path`, renamed into place once complete (gale/core/atomic_file.h):
  // a failed or interrupted write never leaves a half-written PNG, nor touches an existing one.
  std::optional<AtomicFile> file;
  try {
    file.emplace(path);
  } catch (const std::runtime_error& e) {
    fail("writePng", path, e.what());
  }
  if (const cairo_status_t status =
          cairo_surface_write_to_png(surface.get(), file->tempPath().c_str());
      status != CAIRO_STATUS_SUCCESS) {
    fail("writePng", path, "cannot write: " + statusText(status));  // `file` removes the temporary
  }
  try {
    file->commit();
  } catch (const std::runtime_error& e) {
    fail("writePng", path, e.what());
  }
}

Image readPng(const std::string& path) {
  SurfacePtr surface(cairo_image_surface_create_from_png(path.c_str()));
  if (const cairo_status_t status = cairo_surface_status(surface.get());
      status != CAIRO_STATUS_SUCCESS) {
    fail("readPng", path, "cannot read: " + statusText(status));
  }
  cairo_surface_flush(surface.get());
  const cairo_format_t format = cairo_image_surface_get_format(surface.get());
  if (format != CAIRO_FORMAT_RGB24 && format != CAIRO_FORMAT_ARGB32) {
    fail("readPng", path,
         "unsupported pixel format (cairo format " + std::to_string(static_cast<int>(format)) +
             ")");
  }
  Image image;
  image.width = cairo_image_surface_get_width(surface.get());
  image.height = cairo_image_surface_get_height(surface.get());
  const std::size_t w = static_cast<std::size_t>(image.width);
  const std::size_t h = static_cast<std::size_t>(image.height);
  const std::size_t stride = strideOf(surface.get());
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  image.rgb.resize(w * h * 3);
  std::uint8_t* dst = image.rgb.data();
  for (std::size_t y = 0; y < h; ++y) {
    for (std::size_t x = 0; x < w; ++x, dst += 3) {
      std::uint32_t px = 0;
      std::memcpy(&px, data + y * stride + 4 * x, sizeof px);
      std::uint32_t c[3] = {(px >> 16) & 0xffu, (px >> 8) & 0xffu, px & 0xffu};
      if (format == CAIRO_FORMAT_ARGB32) {
        // Premultiplied alpha: recover the colour of the opaque pixel (black where alpha is 0).
        const std::uint32_t a = px >> 24;
        for (std::uint32_t& v : c) v = a == 0 ? 0 : std::min(255u, (v * 255u + a / 2) / a);
      }
      dst[0] = static_cast<std::uint8_t>(c[0]);
      dst[1] = static_cast<std::uint8_t>(c[1]);
      dst[2] = static_cast<std::uint8_t>(c[2]);
    }
  }
  return image;
}

}  // namespace gale::render
