// Images and PNG files through libpng's simplified API (libpng 1.6).

#include "handshape/render/image.h"

#include "handshape/core/file_io.h"

#include <algorithm>
#include <cstring>
#include <png.h>

namespace handshape {

Image::Image(int w, int h, std::uint32_t fill_rgba) : width(w), height(h) {
  rgba.resize(4 * static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  const std::uint8_t px[4] = {
      static_cast<std::uint8_t>(fill_rgba >> 24), static_cast<std::uint8_t>(fill_rgba >> 16),
      static_cast<std::uint8_t>(fill_rgba >> 8), static_cast<std::uint8_t>(fill_rgba)};
  for (std::size_t i = 0; i < rgba.size(); i += 4) std::memcpy(&rgba[i], px, 4);
}

void Image::blit(const Image& src, int x, int y) {
  for (int row = 0; row < src.height; ++row) {
    const int ty = y + row;
    if (ty < 0 || ty >= height) continue;
    const int x0 = std::max(0, x), x1 = std::min(width, x + src.width);
    if (x1 <= x0) continue;
    std::memcpy(pixel(x0, ty), src.pixel(x0 - x, row), 4 * static_cast<std::size_t>(x1 - x0));
  }
}

Result<std::string> encodePng(const Image& image) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, image.rgba.data(), 0, nullptr))
    return Error{std::string("PNG encoding failed: ") + png.message};
  std::string bytes(size, '\0');
  if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, image.rgba.data(), 0, nullptr))
    return Error{std::string("PNG encoding failed: ") + png.message};
  bytes.resize(size);
  return bytes;
}

Result<Image> decodePng(const std::string& bytes) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size()))
    return Error{std::string("not a readable PNG: ") + png.message};
  png.format = PNG_FORMAT_RGBA;
  Image image(static_cast<int>(png.width), static_cast<int>(png.height), 0);
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr)) {
    png_image_free(&png);
    return Error{std::string("PNG decoding failed: ") + png.message};
  }
  return image;
}

Status writePng(const Image& image, const std::string& path) {
  Result<std::string> bytes = encodePng(image);
  if (!bytes) return Error{bytes.error()};
  return writeFileAtomic(path, bytes.value());
}

}  // namespace handshape
