#pragma once
// The library data files embedded at build time (cmake/EmbedTextFiles.cmake
// writes the definition from data/handshapes/*.json).

#include <cstddef>
#include <span>

namespace handshape::detail {

struct EmbeddedText {
  const char* label;  ///< the file's path relative to the source tree
  const char* text;
  std::size_t size;
};

std::span<const EmbeddedText> builtinLibraryTexts();

}  // namespace handshape::detail
