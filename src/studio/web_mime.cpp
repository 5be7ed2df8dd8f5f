#include "handshape/studio/web_assets.h"

namespace handshape {

std::string_view mimeType(std::string_view path) {
  struct Entry {
    std::string_view extension;
    std::string_view type;
  };
  // Module scripts must be served as JavaScript, and .wasm as
  // application/wasm for WebAssembly.instantiateStreaming.
  static constexpr Entry kTypes[] = {
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".wasm", "application/wasm"},
      {".png", "image/png"},
      {".svg", "image/svg+xml"},
      {".glb", "model/gltf-binary"},
  };
  for (const Entry& e : kTypes)
    if (path.ends_with(e.extension)) return e.type;
  return "application/octet-stream";
}

}  // namespace handshape
