// Chart composition and FreeType text (see chart.h).

#include "handshape/render/chart.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>

namespace handshape {
namespace {

// Decodes one UTF-8 code point at text[i], advancing i; invalid bytes give
// U+FFFD.
char32_t nextCodePoint(std::string_view text, std::size_t& i) {
  const auto b = static_cast<unsigned char>(text[i++]);
  if (b < 0x80) return b;
  int extra = 0;
  char32_t cp = 0;
  if ((b & 0xE0) == 0xC0) {
    extra = 1;
    cp = b & 0x1F;
  } else if ((b & 0xF0) == 0xE0) {
    extra = 2;
    cp = b & 0x0F;
  } else if ((b & 0xF8) == 0xF0) {
    extra = 3;
    cp = b & 0x07;
  } else {
    return 0xFFFD;
  }
  for (int k = 0; k < extra; ++k) {
    if (i >= text.size() || (static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) return 0xFFFD;
    cp = (cp << 6) | (static_cast<unsigned char>(text[i++]) & 0x3F);
  }
  return cp;
}

}  // namespace

struct TextRenderer::Impl {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  ~Impl() {
    if (face != nullptr) FT_Done_Face(face);
    if (library != nullptr) FT_Done_FreeType(library);
  }
};

TextRenderer::TextRenderer(std::unique_ptr<Impl> impl, int size)
    : impl_(std::move(impl)), size_(size) {}
TextRenderer::~TextRenderer() = default;

Result<std::unique_ptr<TextRenderer>> TextRenderer::create(std::string_view font_path,
                                                           int pixel_size) {
  auto impl = std::make_unique<Impl>();
  if (FT_Init_FreeType(&impl->library) != 0) return Error{"FreeType failed to initialise"};
  const std::string path(font_path);
  if (FT_New_Face(impl->library, path.c_str(), 0, &impl->face) != 0)
    return Error{"cannot load font " + path + " (Debian package fonts-dejavu-core)"};
  if (FT_Set_Pixel_Sizes(impl->face, 0, static_cast<FT_UInt>(pixel_size)) != 0)
    return Error{"font " + path + " has no size " + std::to_string(pixel_size)};
  return std::unique_ptr<TextRenderer>(new TextRenderer(std::move(impl), pixel_size));
}

int TextRenderer::measure(std::string_view text) {
  long width = 0;
  for (std::size_t i = 0; i < text.size();) {
    const char32_t cp = nextCodePoint(text, i);
    if (FT_Load_Char(impl_->face, cp, FT_LOAD_DEFAULT) != 0) continue;
    width += impl_->face->glyph->advance.x >> 6;
  }
  return static_cast<int>(width);
}

void TextRenderer::draw(Image& image, int x, int baseline, std::string_view text,
                        std::uint32_t rgb) {
  const float colour[3] = {static_cast<float>((rgb >> 16) & 0xFF),
                           static_cast<float>((rgb >> 8) & 0xFF), static_cast<float>(rgb & 0xFF)};
  long pen = x;
  for (std::size_t i = 0; i < text.size();) {
    const char32_t cp = nextCodePoint(text, i);
    if (FT_Load_Char(impl_->face, cp, FT_LOAD_RENDER) != 0) continue;
    const FT_GlyphSlot g = impl_->face->glyph;
    const FT_Bitmap& bm = g->bitmap;
    for (unsigned row = 0; row < bm.rows; ++row)
      for (unsigned col = 0; col < bm.width; ++col) {
        const long px = pen + g->bitmap_left + static_cast<long>(col);
        const long py = baseline - g->bitmap_top + static_cast<long>(row);
        if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
        const float a =
            static_cast<float>(bm.buffer[static_cast<long>(row) * bm.pitch + col]) / 255.0f;
        std::uint8_t* p = image.pixel(static_cast<int>(px), static_cast<int>(py));
        for (int c = 0; c < 3; ++c)
          p[c] = static_cast<std::uint8_t>(
              std::lround(static_cast<float>(p[c]) * (1 - a) + colour[c] * a));
      }
    pen += g->advance.x >> 6;
  }
}

std::string TextRenderer::fit(std::string_view text, int max_width) {
  if (measure(text) <= max_width) return std::string(text);
  const std::string ellipsis = "\xE2\x80\xA6";  // U+2026
  // Cut at code-point boundaries until text + ellipsis fits.
  std::vector<std::size_t> cuts;
  for (std::size_t i = 0; i < text.size();) {
    nextCodePoint(text, i);
    cuts.push_back(i);
  }
  for (auto it = cuts.rbegin(); it != cuts.rend(); ++it) {
    std::string candidate = std::string(text.substr(0, *it)) + ellipsis;
    if (measure(candidate) <= max_width) return candidate;
  }
  return ellipsis;
}

Result<Image> composeChart(const std::vector<ChartCell>& cells, const ChartLayout& layout) {
  if (cells.empty()) return Error{"the chart has no handshapes"};
  const int cw = cells.front().image.width, ch = cells.front().image.height;
  for (const ChartCell& c : cells)
    if (c.image.width != cw || c.image.height != ch) return Error{"chart cells differ in size"};
  const int n = static_cast<int>(cells.size());
  const int columns =
      layout.columns > 0
          ? layout.columns
          : std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)))));
  const int rows = (n + columns - 1) / columns;
  const int title_px = std::max(11, cw / 14), caption_px = std::max(9, cw / 20);
  Result<std::unique_ptr<TextRenderer>> bold =
      TextRenderer::create(layout.bold_font_path, title_px);
  if (!bold) return Error{bold.error()};
  Result<std::unique_ptr<TextRenderer>> regular =
      TextRenderer::create(layout.font_path, caption_px);
  if (!regular) return Error{regular.error()};
  const int gap = std::max(4, cw / 32);
  const int label_h = title_px + caption_px + 3 * gap / 2 + 4;
  const int heading_px = std::max(14, cw / 9);
  const int heading_h = layout.heading.empty() ? 0 : heading_px + 2 * gap;
  const int width = columns * cw + (columns + 1) * gap;
  const int height = heading_h + rows * (ch + label_h) + (rows + 1) * gap;
  Image chart(width, height, 0xFFFFFFFFu);
  if (!layout.heading.empty()) {
    Result<std::unique_ptr<TextRenderer>> head =
        TextRenderer::create(layout.bold_font_path, heading_px);
    if (!head) return Error{head.error()};
    head.value()->draw(chart, gap, gap + heading_px,
                       head.value()->fit(layout.heading, width - 2 * gap), 0x202020u);
  }
  for (int i = 0; i < n; ++i) {
    const ChartCell& c = cells[static_cast<std::size_t>(i)];
    const int x = gap + (i % columns) * (cw + gap);
    const int y = heading_h + gap + (i / columns) * (ch + label_h + gap);
    chart.blit(c.image, x, y);
    bold.value()->draw(chart, x + 2, y + ch + gap / 2 + title_px,
                       bold.value()->fit(c.title, cw - 4), 0x202020u);
    regular.value()->draw(chart, x + 2, y + ch + gap + title_px + caption_px + 2,
                          regular.value()->fit(c.caption, cw - 4), 0x505050u);
  }
  return chart;
}

}  // namespace handshape
