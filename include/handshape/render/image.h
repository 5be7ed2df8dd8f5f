#pragma once
// An 8-bit RGBA image and PNG files (libpng).

#include "handshape/core/result.h"

#include <cstdint>
#include <string>
#include <vector>

namespace handshape {

/// Rows top to bottom, 4 bytes per pixel (R, G, B, A), sRGB.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;

  Image() = default;
  Image(int w, int h, std::uint32_t fill_rgba = 0xffffffffu);
  std::uint8_t* pixel(int x, int y) {
    return rgba.data() + 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                              static_cast<std::size_t>(x));
  }
  const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() + 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                              static_cast<std::size_t>(x));
  }
  /// Copies `src` with its top-left corner at (x, y), clipped to this image.
  void blit(const Image& src, int x, int y);
};

/// Encodes as PNG (RGBA, 8 bits).
Result<std::string> encodePng(const Image& image);
/// Decodes a PNG into RGBA.
Result<Image> decodePng(const std::string& bytes);
/// Writes a PNG atomically.
Status writePng(const Image& image, const std::string& path);

}  // namespace handshape
