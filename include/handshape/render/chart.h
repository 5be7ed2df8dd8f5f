#pragma once
// Labelled grids of handshape images (docs/rendering.md, "Chart"), with text
// drawn by FreeType in DejaVu Sans (Debian fonts-dejavu-core).

#include "handshape/core/result.h"
#include "handshape/render/image.h"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace handshape {

inline constexpr std::string_view kDefaultFontPath =
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
inline constexpr std::string_view kDefaultBoldFontPath =
    "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";

/// One font at one pixel size.
class TextRenderer {
 public:
  static Result<std::unique_ptr<TextRenderer>> create(std::string_view font_path, int pixel_size);
  ~TextRenderer();
  TextRenderer(const TextRenderer&) = delete;
  TextRenderer& operator=(const TextRenderer&) = delete;

  /// Width in pixels of UTF-8 `text`.
  int measure(std::string_view text);
  /// Draws UTF-8 `text` with its baseline at y, starting at x (sRGB colour,
  /// anti-aliased, clipped to the image).
  void draw(Image& image, int x, int baseline, std::string_view text, std::uint32_t rgb);
  /// `text` shortened with an ellipsis to fit `max_width` pixels.
  std::string fit(std::string_view text, int max_width);
  int pixelSize() const { return size_; }

 private:
  struct Impl;
  TextRenderer(std::unique_ptr<Impl> impl, int size);
  std::unique_ptr<Impl> impl_;
  int size_;
};

struct ChartCell {
  Image image;          ///< every cell's image has the same size
  std::string title;    ///< first label line (bold), e.g. the handshape's id
  std::string caption;  ///< second line, e.g. its description
};

struct ChartLayout {
  int columns = 0;      ///< 0: about square
  std::string heading;  ///< drawn above the grid; empty for none
  std::string font_path{kDefaultFontPath};
  std::string bold_font_path{kDefaultBoldFontPath};
};

/// Lays the cells out in a grid with their labels under each image.
Result<Image> composeChart(const std::vector<ChartCell>& cells, const ChartLayout& layout);

}  // namespace handshape
