#pragma once
// The studio page's files (HTML, ES modules, three.js, the WebAssembly model),
// built into the binary at build time so the studio is one file to run
// (cmake/EmbedFiles.cmake).

#include <span>
#include <string_view>

namespace handshape {

struct WebAsset {
  std::string_view path;  ///< URL path, e.g. "/index.html", "/vendor/three.module.js"
  std::string_view data;  ///< the file's bytes
};

/// Every embedded file. Empty when the build had no page (see docs/studio.md).
std::span<const WebAsset> embeddedWebAssets();
/// The MIME type for a path's extension ("application/wasm" for .wasm, ...).
std::string_view mimeType(std::string_view path);

}  // namespace handshape
