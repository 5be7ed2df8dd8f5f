#include "handshape/studio/web_assets.h"

namespace handshape {

std::string_view mimeType(std::string_view path) {
  struct Entry {
    std::string_view extension;
    std::string_view type;
  };
  // Module scripts must be served as JavaScript, and .wasm as
  // application/wasm for WebAssembly.instantiateStreaming. cpp-httplib
  // brotli-compresses "text/*" (and exactly "application/json") at its
  // slowest quality when the browser accepts it: seconds for three.js. So
  // scripts go out as "application/javascript; charset=utf-8", a JavaScript
  // MIME type browsers accept that it leaves alone; on loopback compression
  // buys nothing.
  static constexpr Entry kTypes[] = {
      {".html", "text/html; charset=utf-8"},
      {".js", "application/javascript; charset=utf-8"},
      {".mjs", "application/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json; charset=utf-8"},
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
