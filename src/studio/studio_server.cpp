#include "handshape/studio/studio_server.h"

#include "handshape/formats/json_read.h"
#include "handshape/formats/json_text.h"
#include "handshape/formats/pose_json.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/lexicon/lexicon_exchange.h"
#include "handshape/model/hand_model.h"
#include "handshape/studio/web_assets.h"

#include "accounts.h"
#include "guarded_http.h"
#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <httplib.h>
#include <mutex>
#include <sstream>
#include <thread>

namespace handshape {
namespace {

using nlohmann::json;

// ---- responses ----------------------------------------------------------------

// "; charset=utf-8" also keeps cpp-httplib from brotli-compressing the body at
// its slowest setting (web_mime.cpp), which would cost more than it saves on
// loopback.
constexpr const char* kJsonType = "application/json; charset=utf-8";

void sendJson(httplib::Response& res, int status, const json& body) {
  res.status = status;
  // Text in a reply can come from the request (a path in a 404); invalid
  // UTF-8 there is replaced rather than thrown (that would be a 500).
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), kJsonType);
}

void sendError(httplib::Response& res, int status, const std::string& message,
               json extra = json::object()) {
  extra["error"] = message;
  sendJson(res, status, extra);
}

template <class T>
void sendFailure(httplib::Response& res, const LexiconResult<T>& r) {
  sendError(res, studio_detail::httpStatus(r.kind()), r.error(),
            {{"kind", std::string(name(r.kind()))}});
}

const char* statusText(int status) {
  switch (status) {
    case 400:
      return "bad request";
    case 401:
      return "unauthorized";
    case 403:
      return "forbidden";
    case 404:
      return "not found";
    case 405:
      return "method not allowed";
    case 413:
      return "request body too large";
    case 414:
      return "request URI too long";
    case 415:
      return "unsupported media type";
    case 431:
      return "request header fields too large";
    default:
      return "request failed";
  }
}

// ---- request parsing --------------------------------------------------------

// Thrown inside a handler for a bad request; turned into a 4xx by dispatch.
struct RequestError {
  int status;
  std::string message;
};

// The media type of the request's body, lower case, without parameters.
std::string mediaType(const httplib::Request& req) {
  std::string type = req.get_header_value("Content-Type");
  type = type.substr(0, type.find(';'));
  type.erase(type.find_last_not_of(" \t") + 1);
  std::transform(type.begin(), type.end(), type.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return type;
}

// A body must say what it is. Requiring application/json (or text/csv)
// refuses what a page on another site can send without asking first: a
// <form> post and a no-cors fetch can only send text/plain, form-encoded or
// multipart bodies.
void requireMediaType(const httplib::Request& req, std::string_view expected) {
  const std::string type = mediaType(req);
  if (type != expected)
    throw RequestError{415, "Content-Type must be " + std::string(expected) + ", got '" +
                                (type.empty() ? std::string("none") : type) + "'"};
}

json parseBody(const httplib::Request& req, std::size_t max_bytes) {
  if (req.body.size() > max_bytes)
    throw RequestError{413, "request body is " + std::to_string(req.body.size()) +
                                " bytes; this endpoint takes at most " + std::to_string(max_bytes)};
  if (req.body.empty()) throw RequestError{400, "expected a JSON body"};
  requireMediaType(req, "application/json");
  Result<json> parsed = parseJson(req.body);
  // "invalid JSON at byte 9 ..." → "malformed JSON at byte 9 ...".
  if (!parsed)
    throw RequestError{400,
                       "malformed" + parsed.error().substr(std::string_view("invalid").size())};
  return std::move(parsed).value();
}

// A request body refuses a member it does not know (json_read.h), as a 400.
void refuseUnknown(const json& obj, std::initializer_list<std::string_view> known) {
  if (const std::optional<std::string> key = firstUnknownKey(obj, known))
    throw RequestError{400, *key + ": unknown field"};
}

std::string stringField(const json& obj, const char* key, bool required) {
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) {
    if (required) throw RequestError{400, std::string(key) + ": missing"};
    return {};
  }
  if (!it->is_string())
    throw RequestError{400, std::string(key) + ": expected a string, got " + typeName(*it)};
  return it->get<std::string>();
}

std::optional<int> intField(const json& obj, const char* key) {
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return std::nullopt;
  if (!it->is_number_integer() || it->get<std::int64_t>() < 0 ||
      it->get<std::int64_t>() > 1'000'000'000)
    throw RequestError{400, std::string(key) + ": expected a non-negative integer"};
  return static_cast<int>(it->get<std::int64_t>());
}

Handshape handshapeField(const json& value, const std::string& where) {
  Result<Handshape> h = handshapeFromJson(value);
  if (!h) throw RequestError{400, where + "." + h.error()};
  return std::move(h).value();
}

std::optional<Handshape> optionalHandshape(const json& obj, const char* key) {
  const auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return std::nullopt;
  return handshapeField(*it, key);
}

SignContent signContent(const json& body) {
  if (!body.is_object()) throw RequestError{400, "expected a JSON object"};
  refuseUnknown(
      body, {"gloss", "notes", "transcriber", "dominant", "non_dominant", "end", "base_revision"});
  SignContent c;
  c.gloss = stringField(body, "gloss", true);
  c.notes = stringField(body, "notes", false);
  c.transcriber = stringField(body, "transcriber", false);
  const auto dominant = body.find("dominant");
  if (dominant == body.end() || dominant->is_null()) throw RequestError{400, "dominant: missing"};
  c.dominant = handshapeField(*dominant, "dominant");
  c.non_dominant = optionalHandshape(body, "non_dominant");
  c.end = optionalHandshape(body, "end");
  return c;
}

// With accounts, a revision's transcriber is the signed-in user; a
// transcriber the client sends is ignored (docs/studio.md, "Accounts").
std::string transcriberOf(const std::string& given) {
  const Session* session = studio_detail::currentSession();
  return session ? session->user.name : given;
}

std::int64_t pathId(const std::string& text, const char* what) {
  std::int64_t v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size() || v < 1)
    throw RequestError{404, std::string("no ") + what + " " + text};
  return v;
}

int queryInt(const httplib::Request& req, const char* key, int fallback, int lo, int hi) {
  if (!req.has_param(key)) return fallback;
  const std::string v = req.get_param_value(key);
  int out = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), out);
  if (r.ec != std::errc() || r.ptr != v.data() + v.size() || out < lo || out > hi)
    throw RequestError{400, std::string(key) + ": expected an integer in " + std::to_string(lo) +
                                ".." + std::to_string(hi) + ", got '" + v + "'"};
  return out;
}

bool queryBool(const httplib::Request& req, const char* key) {
  if (!req.has_param(key)) return false;
  const std::string v = req.get_param_value(key);
  if (v == "1" || v == "true") return true;
  if (v == "0" || v == "false" || v.empty()) return false;
  throw RequestError{400, std::string(key) + ": expected true or false, got '" + v + "'"};
}

std::string lowerAscii(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// The Host header without its port, lower case.
std::string hostName(const std::string& header) {
  if (header.starts_with("[")) {
    const auto close = header.find(']');
    return lowerAscii(close == std::string::npos ? header : header.substr(0, close + 1));
  }
  return lowerAscii(header.substr(0, header.find(':')));
}

// The names a request to a loopback-bound studio may be addressed to:
// exactly the loopback names and the address it is bound to. A prefix test
// ("127.") would let `127.evil.example`, a name an attacker's DNS points at
// 127.0.0.1, through: that is DNS rebinding.
std::vector<std::string> allowedHostNames(const std::string& bound) {
  std::vector<std::string> names = {"localhost", "127.0.0.1", "[::1]"};
  const std::string b = lowerAscii(bound);
  names.push_back(b.find(':') != std::string::npos && !b.starts_with("[") ? "[" + b + "]" : b);
  return names;
}

// Valid UTF-8 (no overlong forms, surrogates or code points past U+10FFFF).
bool isValidUtf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    char32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      n = 1, cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      n = 2, cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      n = 3, cp = c & 0x07;
    } else {
      return false;
    }
    if (i + n >= s.size()) return false;
    for (std::size_t k = 1; k <= n; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + k]);
      if ((cc & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (cc & 0x3F);
    }
    static constexpr char32_t kMin[] = {0, 0x80, 0x800, 0x10000};
    if (cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n + 1;
  }
  return true;
}

// Compares secrets in time independent of where they differ.
bool sameSecret(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

constexpr std::string_view kTokenCookie = "handshape_studio_token";

// The token a request carries: `Authorization: Bearer T` or the cookie.
std::string requestToken(const httplib::Request& req) {
  const std::string auth = req.get_header_value("Authorization");
  if (auth.starts_with("Bearer ")) return auth.substr(7);
  return studio_detail::cookieValue(req, kTokenCookie);
}

bool changesState(const std::string& method) {
  return method == "POST" || method == "PUT" || method == "DELETE" || method == "PATCH";
}

}  // namespace

bool isLoopbackAddress(const std::string& host) {
  const std::string h = lowerAscii(host);
  return h == "localhost" || h == "::1" || h == "[::1]" ||
         (h.starts_with("127.") && h.find_first_not_of("0123456789.") == std::string::npos);
}

// ---- seeding ------------------------------------------------------------------

LexiconResult<int> seedLexicon(Lexicon& lexicon, const std::vector<LibraryShape>& library,
                               const std::string& transcriber) {
  LexiconResult<std::int64_t> count = lexicon.signCount();
  if (!count) return count.failure();
  if (count.value() > 0 || library.empty()) return 0;
  std::vector<SignHistory> signs;
  for (const LibraryShape& entry : library) {
    Revision r;
    r.number = 1;
    r.created_at = "";  // filled below: importAll keeps times, so give it one
    r.content.gloss = entry.name.empty() ? entry.id : entry.name;
    r.content.notes = "Handshape library entry '" + entry.id + "'" +
                      (entry.description.empty() ? "" : ": " + entry.description);
    r.content.transcriber = transcriber;
    r.content.dominant = entry.shape;
    signs.push_back({0, {r}});
  }
  // One transaction for the whole seed: a failure leaves the lexicon empty.
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char stamp[64];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S.000Z", &tm);
  for (SignHistory& s : signs) s.revisions.front().created_at = stamp;
  return lexicon.importAll(signs);
}

// ---- the server ---------------------------------------------------------------

struct StudioServer::Impl {
  Lexicon& lexicon;
  StudioSettings settings;
  StudioHooks hooks;
  studio_detail::GuardedServer server;
  std::thread thread;
  int port = 0;
  std::mutex mutex;
  bool stopped = true;

  using Params = std::vector<std::string>;
  using Handler = std::function<void(const httplib::Request&, httplib::Response&, const Params&)>;
  // A path pattern: "/api/signs/{}/revisions" where {} matches one
  // non-empty path segment, handed to the handler in order. (No std::regex:
  // simpler, and GCC 12 warns falsely inside it under the sanitizers.)
  struct Route {
    std::string method;
    std::vector<std::string> segments;
    Handler handler;
  };

  static std::vector<std::string> split(std::string_view path) {
    std::vector<std::string> out;
    std::size_t start = 1;  // paths start with '/'
    while (start <= path.size()) {
      const std::size_t slash = path.find('/', start);
      const std::size_t end = slash == std::string_view::npos ? path.size() : slash;
      out.emplace_back(path.substr(start, end - start));
      start = end + 1;
    }
    return out;
  }

  static bool match(const Route& r, const std::vector<std::string>& parts, Params* params) {
    if (parts.size() != r.segments.size()) return false;
    params->clear();
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (r.segments[i] == "{}") {
        if (parts[i].empty()) return false;
        params->push_back(parts[i]);
      } else if (r.segments[i] != parts[i]) {
        return false;
      }
    }
    return true;
  }
  std::vector<Route> routes;
  socket_t listen_socket = INVALID_SOCKET;

  // Debian's httplib (0.11.4) is a compiled library that listens with a
  // backlog of 5 (CPPHTTPLIB_LISTEN_BACKLOG, fixed when it was built). A
  // burst of connections beyond it overflows the kernel's accept queue: the
  // handshake's last packet is dropped, the client waits a second for a
  // retransmission, and now and then gets no answer at all (16 clients at
  // once: 15 overflows per run of StudioApi.ManyClientsAtOnce). Calling
  // listen() again on the bound socket sets the backlog anew (Linux).
  void raiseListenBacklog() const {
    if (listen_socket != INVALID_SOCKET) ::listen(listen_socket, SOMAXCONN);
  }

  // docs/studio.md, "Slow clients".
  static studio_detail::ConnectionLimits connectionLimits(const StudioSettings& s) {
    using std::chrono::milliseconds;
    using std::chrono::seconds;
    studio_detail::ConnectionLimits limits;
    limits.threads = s.threads;
    limits.max_waiting = s.max_waiting_connections;
    limits.request_timeout = seconds(s.request_timeout_seconds);
    limits.busy_grace = milliseconds(s.busy_grace_ms);
    limits.io_timeout = seconds(s.read_timeout_seconds);
    // A browser keeps up to six idle keep-alive connections, each holding a
    // worker: idle connections are released after two seconds, or at once
    // when other connections wait for a worker.
    limits.keep_alive_timeout = seconds(2);
    return limits;
  }

  Impl(Lexicon& l, StudioSettings s, StudioHooks h)
      : lexicon(l),
        settings(std::move(s)),
        hooks(std::move(h)),
        server(connectionLimits(settings)) {
    if (!hooks.library_metric) hooks.library_metric = landmarkMeanDistanceMm;
    registerRoutes();
    server.set_payload_max_length(settings.max_body_bytes);
    // httplib's default also sets SO_REUSEPORT, which would let a second
    // studio bind the same port and silently share it; keep SO_REUSEADDR only
    // (restarting right after a stop still works).
    server.set_socket_options([this](socket_t sock) {
      int yes = 1;
      setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
      listen_socket = sock;  // the last one httplib creates is the one it binds
    });
    // httplib answers some errors itself (413 on a too-large body, 400 on a
    // malformed request line); give those a JSON body like ours.
    server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
      if (res.body.empty()) sendError(res, res.status, statusText(res.status));
    });
    server.set_exception_handler(
        [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
          std::string what = "internal error";
          try {
            if (ep) std::rethrow_exception(ep);
          } catch (const std::exception& e) {
            what += std::string(": ") + e.what();
          } catch (...) {
          }
          sendError(res, 500, what);
        });
    server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      if (std::optional<std::pair<int, std::string>> refused = refusal(req)) {
        sendError(res, refused->first, refused->second);
        return httplib::Server::HandlerResponse::Handled;
      }
      return httplib::Server::HandlerResponse::Unhandled;
    });
    auto dispatcher = [this](const httplib::Request& req, httplib::Response& res) {
      dispatch(req, res);
    };
    server.Get(".*", dispatcher);
    server.Post(".*", dispatcher);
    server.Put(".*", dispatcher);
    server.Delete(".*", dispatcher);
    server.Patch(".*", dispatcher);
    server.Options(".*", dispatcher);
  }

  // Why a request is refused before any handler sees it (status, message),
  // or nullopt. docs/studio.md, "Security".
  std::optional<std::pair<int, std::string>> refusal(const httplib::Request& req) const {
    const std::string host_header = req.get_header_value("Host");
    const std::string host = hostName(host_header);
    if (isLoopbackAddress(settings.host)) {
      const std::vector<std::string> allowed = allowedHostNames(settings.host);
      if (std::find(allowed.begin(), allowed.end(), host) == allowed.end())
        return std::pair{403, std::string("this studio only answers requests addressed to "
                                          "localhost, 127.0.0.1 or [::1]")};
    }
    // httplib decodes %XX in the path and the query; what it decodes to must
    // be text, as every handler and every message assumes.
    bool text = isValidUtf8(req.path);
    for (const auto& [key, value] : req.params)
      text = text && isValidUtf8(key) && isValidUtf8(value);
    if (!text) return std::pair{400, std::string("the request's path or query is not valid UTF-8")};
    const bool api = req.path.starts_with("/api/");
    if (api && !settings.api_token.empty() && !sameSecret(requestToken(req), settings.api_token))
      return std::pair{401, std::string("this studio needs its access token: open the address "
                                        "it printed (with ?token=...), or send "
                                        "'Authorization: Bearer TOKEN'")};
    if (changesState(req.method)) {
      // A browser names the page a request comes from; only the studio's own
      // page may change the lexicon. Programs (curl, tests) send no Origin.
      if (req.has_header("Origin") &&
          lowerAscii(req.get_header_value("Origin")) != "http://" + lowerAscii(host_header))
        return std::pair{403, "cross-origin request refused: Origin " +
                                  req.get_header_value("Origin").substr(0, 100) +
                                  " is not this studio"};
      const std::string site = req.get_header_value("Sec-Fetch-Site");
      if (!site.empty() && site != "same-origin" && site != "none")
        return std::pair{403,
                         "cross-site request refused (Sec-Fetch-Site: " + site.substr(0, 40) + ")"};
    }
    return std::nullopt;
  }

  void route(const char* method, const char* pattern, Handler handler) {
    routes.push_back({method, split(pattern), std::move(handler)});
  }

  void dispatch(const httplib::Request& req, httplib::Response& res) {
    std::optional<Session> session;
    if (settings.accounts && req.path.starts_with("/api/")) {
      if (auto refused = studio_detail::accountRefusal(lexicon, req, &session))
        return sendError(res, refused->first, refused->second);
    }
    const studio_detail::ScopedSession scoped(session ? &*session : nullptr);
    try {
      std::vector<std::string> allowed;
      const std::vector<std::string> parts = split(req.path);
      Params params;
      for (const Route& r : routes) {
        if (!match(r, parts, &params)) continue;
        if (r.method != req.method && !(r.method == "GET" && req.method == "HEAD")) {
          allowed.push_back(r.method);
          continue;
        }
        r.handler(req, res, params);
        return;
      }
      if (!allowed.empty()) {
        std::string allow;
        for (const std::string& a : allowed) allow += (allow.empty() ? "" : ", ") + a;
        res.set_header("Allow", allow);
        sendError(res, 405,
                  req.method + " is not allowed on " + req.path + " (allowed: " + allow + ")");
        return;
      }
      if (req.method == "GET" || req.method == "HEAD") {
        if (serveStatic(req, res)) return;
      }
      sendError(res, 404, "no such endpoint: " + req.method + " " + req.path);
    } catch (const RequestError& e) {
      sendError(res, e.status, e.message);
    }
  }

  // ---- static files ----

  // The regular file `path` names under the web root, or nullopt. The path
  // is resolved (links, "..", the "//etc/passwd" that an absolute path joined
  // to the root would become) and must stay inside the resolved root.
  std::optional<std::filesystem::path> fileUnderWebRoot(const std::string& path) const {
    namespace fs = std::filesystem;
    if (!path.starts_with("/") || path.find('\0') != std::string::npos) return std::nullopt;
    std::error_code ec;
    const fs::path root = fs::canonical(settings.web_root, ec);
    if (ec) return std::nullopt;
    const fs::path relative = fs::path(path).relative_path();
    if (relative.empty() || relative.is_absolute()) return std::nullopt;
    const fs::path file = fs::canonical(root / relative, ec);
    if (ec || !fs::is_regular_file(file, ec)) return std::nullopt;
    const auto [r, f] = std::mismatch(root.begin(), root.end(), file.begin(), file.end());
    if (r != root.end()) return std::nullopt;
    return file;
  }
  bool serveStatic(const httplib::Request& req, httplib::Response& res) {
    if (req.path.starts_with("/api/")) return false;
    const std::string path = req.path == "/" ? "/index.html" : req.path;
    res.set_header("Cache-Control", "no-cache");
    // Opened as ?token=T: keep the token in a cookie the browser sends with
    // the page's own API calls only (SameSite=Strict), never cross-site.
    if (!settings.api_token.empty() && req.has_param("token") &&
        sameSecret(req.get_param_value("token"), settings.api_token))
      res.set_header("Set-Cookie", std::string(kTokenCookie) + "=" + settings.api_token +
                                       "; Path=/; HttpOnly; SameSite=Strict");
    if (!settings.web_root.empty()) {
      std::optional<std::filesystem::path> file = fileUnderWebRoot(path);
      if (!file) return false;
      std::ifstream in(*file, std::ios::binary);
      if (!in) return false;
      std::ostringstream content;
      content << in.rdbuf();
      res.status = 200;
      res.set_content(content.str(), std::string(mimeType(path)));
      return true;
    }
    for (const WebAsset& asset : embeddedWebAssets()) {
      if (asset.path != path) continue;
      res.status = 200;
      res.set_content(asset.data.data(), asset.data.size(), std::string(mimeType(path)).c_str());
      return true;
    }
    if (path == "/index.html") {
      res.status = 503;
      res.set_content(
          "<!doctype html><title>Handshape studio</title><p>This build has no studio page: "
          "run <code>npm ci</code> and configure with Emscripten installed (docs/studio.md). "
          "The JSON API under /api/ works.</p>",
          "text/html; charset=utf-8");
      return true;
    }
    return false;
  }

  // ---- API ----
  json libraryJson(const LibraryShape& e) const {
    json names = json::array();
    for (const auto& [inventory, name] : e.names)
      names.push_back({{"inventory", inventory}, {"name", name}});
    return {{"id", e.id},
            {"name", e.name},
            {"group", e.group},
            {"names", std::move(names)},
            {"description", e.description},
            {"handshape", toJson(e.shape)},
            {"thumbnail",
             hooks.thumbnail ? json("/api/library/" + e.id + "/thumbnail.png") : json(nullptr)}};
  }

  json nearestLibrary(const HandshapeControls& controls, int count) const {
    std::vector<std::pair<double, const LibraryShape*>> near;
    for (const LibraryShape& e : hooks.library)
      near.emplace_back(hooks.library_metric(controls, e.shape.controls), &e);
    std::sort(near.begin(), near.end(), [](const auto& a, const auto& b) {
      return a.first < b.first || (a.first == b.first && a.second->id < b.second->id);
    });
    json out = json::array();
    for (int i = 0; i < count && i < static_cast<int>(near.size()); ++i)
      out.push_back({{"id", near[static_cast<std::size_t>(i)].second->id},
                     {"name", near[static_cast<std::size_t>(i)].second->name},
                     {"distance_mm", near[static_cast<std::size_t>(i)].first}});
    return out;
  }

  void registerRoutes() {
    route("GET", "/api/health", [this](auto&, auto& res, auto&) {
      std::error_code ec;
      LexiconResult<std::int64_t> n = lexicon.signCount();
      if (!n) return sendFailure(res, n);
      sendJson(
          res, 200,
          {{"ok", true},
           {"schema_version", Lexicon::schemaVersion()},
           {"signs", n.value()},
           {"library", hooks.library.size()},
           {"collisions", static_cast<bool>(hooks.collisions)},
           {"hand_mesh", static_cast<bool>(hooks.hand_glb)},
           // Whether /api/notation/font serves the font (the page asks
           // first, so that a missing font is not a failed request).
           {"hamnosys_font", !settings.hamnosys_font.empty() &&
                                 std::filesystem::is_regular_file(settings.hamnosys_font, ec)}});
    });
    route("GET", "/api/model", [](auto&, auto& res, auto&) {
      const HandModel& model = HandModel::standard();
      json out = modelJson(model);
      out["controls"] = controlSlidersJson(model);
      sendJson(res, 200, out);
    });
    route("POST", "/api/pose", [this](const httplib::Request& req, auto& res, auto&) {
      const json body = parseBody(req, settings.max_json_bytes);
      const Handshape h = handshapeField(body, "handshape");
      const HandModel& model = HandModel::standard();
      ClampReport clamps;
      const JointAngles angles = jointAngles(model, h.controls, &clamps);
      HandPose pose;
      forwardKinematics(model, angles, pose, {.side = h.side});
      json out = poseJson(angles, pose, clamps, h.side);
      out["nearest_library"] = nearestLibrary(h.controls, 3);
      out["collisions"] = hooks.collisions ? hooks.collisions(h.controls) : json(nullptr);
      sendJson(res, 200, out);
    });
    route("POST", "/api/spell", [this](const httplib::Request& req, auto& res, auto&) {
      if (!hooks.spell) return sendError(res, 404, "this studio cannot fingerspell (no library)");
      const json body = parseBody(req, settings.max_json_bytes);
      if (!body.is_object()) throw RequestError{400, "expected a JSON object"};
      refuseUnknown(body, {"text", "letters_per_second", "hand"});
      SpellRequest spell;
      spell.text = stringField(body, "text", true);
      if (spell.text.empty()) throw RequestError{400, "text: empty"};
      if (spell.text.size() > kMaxStudioSpellCharacters)
        throw RequestError{400, "text: " + std::to_string(spell.text.size()) +
                                    " characters; the studio spells at most " +
                                    std::to_string(kMaxStudioSpellCharacters)};
      if (const auto it = body.find("letters_per_second"); it != body.end()) {
        if (!it->is_number() || !(it->get<double>() > 0 && it->get<double>() <= 20))
          throw RequestError{400, "letters_per_second: expected a number in (0, 20]"};
        spell.letters_per_second = it->get<double>();
      }
      const std::string hand = stringField(body, "hand", false);
      if (!hand.empty() && hand != "left" && hand != "right")
        throw RequestError{400, "hand: must be 'right' or 'left', not '" + hand + "'"};
      spell.side = hand == "left" ? Side::Left : Side::Right;
      Result<json> out = hooks.spell(spell);
      if (!out) return sendError(res, 400, out.error());
      sendJson(res, 200, out.value());
    });
    route("GET", "/api/library", [this](auto&, auto& res, auto&) {
      json out = json::array();
      for (const LibraryShape& e : hooks.library) out.push_back(libraryJson(e));
      sendJson(res, 200, {{"entries", out}});
    });
    route("GET", "/api/library/{}/thumbnail.png",
          [this](auto&, httplib::Response& res, const Params& p) {
            for (const LibraryShape& e : hooks.library) {
              if (e.id != p[0]) continue;
              std::optional<std::string> png = hooks.thumbnail ? hooks.thumbnail(e) : std::nullopt;
              if (!png) return sendError(res, 404, "no thumbnail for '" + p[0] + "'");
              res.set_header("Cache-Control", "max-age=3600");
              res.set_content(*png, "image/png");
              return;
            }
            sendError(res, 404, "no library handshape '" + p[0] + "'");
          });
    route("GET", "/api/hand.glb",
          [this](const httplib::Request& req, httplib::Response& res, auto&) {
            const std::string hand = req.has_param("hand") ? req.get_param_value("hand") : "right";
            if (hand != "right" && hand != "left")
              return sendError(res, 400, "hand must be 'right' or 'left', not '" + hand + "'");
            if (!hooks.hand_glb) return sendError(res, 404, "this studio has no hand mesh");
            Result<std::string> glb = hooks.hand_glb(hand == "left" ? Side::Left : Side::Right);
            if (!glb) return sendError(res, 500, "cannot build the hand mesh: " + glb.error());
            res.set_header("Cache-Control", "max-age=3600");
            res.set_content(glb.value(), "model/gltf-binary");
          });
    route("GET", "/api/notation/font", [this](auto&, auto& res, auto&) {
      std::ifstream in(settings.hamnosys_font, std::ios::binary);
      if (settings.hamnosys_font.empty() || !in)
        return sendError(res, 404, "no HamNoSys font here (texlive-fonts-extra installs it)");
      std::ostringstream content;
      content << in.rdbuf();
      res.set_header("Cache-Control", "max-age=86400");
      res.set_content(content.str(), "font/ttf");
    });
    route("GET", "/api/signs", [this](const httplib::Request& req, auto& res, auto&) {
      // A search by notation feature (docs/notation.md, "In the lexicon")
      // when any feature parameter is given, else by gloss.
      NotationQuery nq;
      bool by_notation = false;
      auto text = [&](const char* key, std::optional<std::string>* out) {
        if (!req.has_param(key)) return;
        *out = req.get_param_value(key);
        by_notation = true;
      };
      auto flag = [&](const char* key, std::optional<bool>* out) {
        if (!req.has_param(key)) return;
        *out = queryBool(req, key);
        by_notation = true;
      };
      text("base_form", &nq.base_form);
      text("thumb", &nq.thumb);
      text("finger_shape", &nq.finger_shape);
      text("selected_fingers", &nq.selected_fingers);
      text("flexion", &nq.flexion);
      text("thumb_position", &nq.thumb_position);
      flag("spread", &nq.spread);
      flag("thumb_contact", &nq.thumb_contact);
      if (by_notation && req.has_param("q"))
        return sendError(res, 400, "q: a gloss search cannot be combined with notation features");
      // Paging is the same for both searches.
      const int limit = queryInt(req, "limit", 50, 1, 1000);
      const int offset = queryInt(req, "offset", 0, 0, 1'000'000'000);
      const bool include_deleted = queryBool(req, "include_deleted");
      LexiconResult<std::vector<Revision>> r = [&] {
        if (by_notation) {
          nq.limit = limit;
          nq.offset = offset;
          nq.include_deleted = include_deleted;
          return lexicon.findByNotation(nq);
        }
        GlossQuery q;
        q.text = req.get_param_value("q");
        q.limit = limit;
        q.offset = offset;
        q.include_deleted = include_deleted;
        return lexicon.findByGloss(q);
      }();
      if (!r) return sendFailure(res, r);
      json signs = json::array();
      for (const Revision& rev : r.value()) signs.push_back(revisionToJson(rev));
      sendJson(res, 200, {{"signs", signs}});
    });
    route("POST", "/api/signs", [this](const httplib::Request& req, auto& res, auto&) {
      const json body = parseBody(req, settings.max_json_bytes);
      SignContent c = signContent(body);
      c.transcriber = transcriberOf(c.transcriber);
      LexiconResult<Revision> r = lexicon.createSign(c);
      if (!r) return sendFailure(res, r);
      res.set_header("Location", "/api/signs/" + std::to_string(r.value().sign_id));
      sendJson(res, 201, revisionToJson(r.value()));
    });
    route("GET", "/api/signs/{}", [this](auto&, auto& res, const Params& p) {
      LexiconResult<Revision> r = lexicon.current(pathId(p[0], "sign"));
      if (!r) return sendFailure(res, r);
      sendJson(res, 200, revisionToJson(r.value()));
    });
    route("PUT", "/api/signs/{}", [this](const httplib::Request& req, auto& res, const Params& p) {
      const std::int64_t id = pathId(p[0], "sign");
      const json body = parseBody(req, settings.max_json_bytes);
      SignContent c = signContent(body);
      c.transcriber = transcriberOf(c.transcriber);
      LexiconResult<Revision> r = lexicon.reviseSign(id, c, intField(body, "base_revision"));
      if (!r) return sendFailure(res, r);
      sendJson(res, 200, revisionToJson(r.value()));
    });
    route("DELETE", "/api/signs/{}",
          [this](const httplib::Request& req, auto& res, const Params& p) {
            const std::int64_t id = pathId(p[0], "sign");
            std::optional<int> base;
            if (req.has_param("base_revision"))
              base = queryInt(req, "base_revision", 0, 1, 1'000'000'000);
            LexiconResult<Revision> r =
                lexicon.deleteSign(id, transcriberOf(req.get_param_value("transcriber")), base);
            if (!r) return sendFailure(res, r);
            sendJson(res, 200, revisionToJson(r.value()));
          });
    route("GET", "/api/signs/{}/revisions", [this](auto&, auto& res, const Params& p) {
      const std::int64_t id = pathId(p[0], "sign");
      LexiconResult<std::vector<Revision>> r = lexicon.history(id);
      if (!r) return sendFailure(res, r);
      // Who did what: each revision with its reviewers' verdicts.
      LexiconResult<std::vector<Review>> reviews = lexicon.reviews(id);
      if (!reviews) return sendFailure(res, reviews);
      json out = json::array();
      for (const Revision& rev : r.value()) {
        json j = revisionToJson(rev);
        j["reviews"] = json::array();
        for (const Review& review : reviews.value())
          if (review.revision == rev.number)
            j["reviews"].push_back(studio_detail::reviewJson(review));
        out.push_back(std::move(j));
      }
      sendJson(res, 200, {{"revisions", out}});
    });
    route("GET", "/api/signs/{}/revisions/{}", [this](auto&, auto& res, const Params& p) {
      const std::int64_t id = pathId(p[0], "sign");
      LexiconResult<Revision> r = lexicon.revision(id, static_cast<int>(pathId(p[1], "revision")));
      if (!r) return sendFailure(res, r);
      sendJson(res, 200, revisionToJson(r.value()));
    });
    route("POST", "/api/signs/{}/revisions/{}/restore",
          [this](const httplib::Request& req, auto& res, const Params& p) {
            const std::int64_t id = pathId(p[0], "sign");
            const int number = static_cast<int>(pathId(p[1], "revision"));
            std::string transcriber;
            if (!req.body.empty()) {
              const json body = parseBody(req, settings.max_json_bytes);
              if (!body.is_object()) throw RequestError{400, "expected a JSON object"};
              refuseUnknown(body, {"transcriber"});
              transcriber = stringField(body, "transcriber", false);
            }
            LexiconResult<Revision> r =
                lexicon.restoreRevision(id, number, transcriberOf(transcriber));
            if (!r) return sendFailure(res, r);
            sendJson(res, 201, revisionToJson(r.value()));
          });
    route("POST", "/api/search/handshape", [this](const httplib::Request& req, auto& res, auto&) {
      const json body = parseBody(req, settings.max_json_bytes);
      if (!body.is_object()) throw RequestError{400, "expected a JSON object"};
      refuseUnknown(body, {"handshape", "limit"});
      const auto h = body.find("handshape");
      if (h == body.end()) throw RequestError{400, "handshape: missing"};
      const Handshape shape = handshapeField(*h, "handshape");
      const std::optional<int> limit = intField(body, "limit");
      LexiconResult<std::vector<NearSign>> r =
          lexicon.findByHandshape(shape.controls, limit.value_or(10));
      if (!r) return sendFailure(res, r);
      json out = json::array();
      for (const NearSign& n : r.value()) {
        json j = revisionToJson(n.revision);
        j["distance"] = n.distance;
        out.push_back(std::move(j));
      }
      sendJson(res, 200, {{"signs", out}});
    });
    route("GET", "/api/export", [this](const httplib::Request& req, auto& res, auto&) {
      const std::string format = req.has_param("format") ? req.get_param_value("format") : "json";
      if (format != "json" && format != "csv")
        throw RequestError{400, "format: expected json or csv, got '" + format + "'"};
      LexiconResult<std::vector<SignHistory>> all = lexicon.exportAll();
      if (!all) return sendFailure(res, all);
      res.status = 200;
      res.set_header("Content-Disposition", "attachment; filename=\"lexicon." + format + "\"");
      if (format == "json")
        res.set_content(lexiconToJson(all.value()).dump(1), kJsonType);
      else
        res.set_content(lexiconToCsv(all.value()), "text/csv; charset=utf-8");
    });
    route("POST", "/api/import", [this](const httplib::Request& req, auto& res, auto&) {
      // An import writes revisions under any transcriber's name: with
      // accounts, only an admin may.
      requireRole(Role::Admin, "importing");
      const std::string format = req.has_param("format") ? req.get_param_value("format") : "json";
      if (format != "json" && format != "csv")
        throw RequestError{400, "format: expected json or csv, got '" + format + "'"};
      if (req.body.empty()) throw RequestError{400, "expected the file as the request body"};
      requireMediaType(req, format == "json" ? "application/json" : "text/csv");
      ImportProblems problems;
      Result<std::vector<SignHistory>> parsed = format == "json"
                                                    ? parseLexiconJson(req.body, &problems)
                                                    : parseLexiconCsv(req.body, &problems);
      if (!parsed)
        return sendError(res, 400, "nothing was imported: " + parsed.error(),
                         {{"problems", problems.problems}});
      // Importing a file twice would silently double the lexicon; say so
      // unless asked to (allow_duplicates=true, e.g. to merge a copy back).
      if (!queryBool(req, "allow_duplicates")) {
        LexiconResult<std::vector<SignHistory>> existing = lexicon.exportAll();
        if (!existing) return sendFailure(res, existing);
        const std::vector<std::string> twice = alreadyImported(existing.value(), parsed.value());
        if (!twice.empty())
          return sendError(res, 409,
                           "nothing was imported: " + std::to_string(twice.size()) +
                               " of the file's signs are already in the lexicon "
                               "(allow_duplicates=true imports them again)",
                           {{"problems", twice}});
      }
      std::size_t revisions = 0;
      for (const SignHistory& s : parsed.value()) revisions += s.revisions.size();
      LexiconResult<int> r = lexicon.importAll(parsed.value());
      if (!r) return sendFailure(res, r);
      sendJson(res, 200, {{"imported_signs", r.value()}, {"imported_revisions", revisions}});
    });
    registerAccountRoutes();
  }

  // With accounts: refuses (403) unless the signed-in user has `role` (an
  // admin has every role). Without accounts everything is allowed.
  void requireRole(Role role, const std::string& what) const {
    if (!settings.accounts) return;
    const Session* session = studio_detail::currentSession();
    if (!session) throw RequestError{401, what + " needs a signed-in user"};
    const Role have = session->user.role;
    const bool allowed = have == Role::Admin || have == role ||
                         (role == Role::Transcriber && have == Role::Reviewer);
    if (!allowed)
      throw RequestError{403, what + " needs the role " + std::string(name(role)) + "; '" +
                                  session->user.name + "' is a " + std::string(name(have))};
  }

  void requireAccounts() const {
    if (!settings.accounts)
      throw RequestError{404,
                         "this studio has no accounts (single-user local mode; start it "
                         "with --accounts, docs/studio.md \"Accounts\")"};
  }

  // docs/studio.md, "Accounts".
  void registerAccountRoutes() {
    route("GET", "/api/me", [this](auto&, auto& res, auto&) {
      const Session* session = studio_detail::currentSession();
      if (!settings.accounts) return sendJson(res, 200, {{"accounts", false}});
      if (!session) return sendJson(res, 200, {{"accounts", true}, {"user", nullptr}});
      sendJson(res, 200, studio_detail::sessionJson(*session));
    });
    route("POST", "/api/login", [this](const httplib::Request& req, auto& res, auto&) {
      requireAccounts();
      const json body = parseBody(req, settings.max_json_bytes);
      if (!body.is_object()) throw RequestError{400, "expected a JSON object"};
      refuseUnknown(body, {"name", "password"});
      LexiconResult<User> user = lexicon.authenticate(stringField(body, "name", true),
                                                      stringField(body, "password", true));
      if (!user) {
        if (user.kind() == LexiconErrorKind::Unauthenticated)
          std::this_thread::sleep_for(std::chrono::milliseconds(settings.login_failure_delay_ms));
        return sendFailure(res, user);
      }
      LexiconResult<Session> session = lexicon.createSession(user.value().id);
      if (!session) return sendFailure(res, session);
      res.set_header("Set-Cookie", studio_detail::sessionCookie(session.value()));
      sendJson(res, 200, studio_detail::sessionJson(session.value()));
    });
    route("POST", "/api/logout", [this](auto&, auto& res, auto&) {
      requireAccounts();
      const Session* session = studio_detail::currentSession();
      if (session) {
        LexiconResult<bool> ended = lexicon.deleteSession(session->token);
        if (!ended) return sendFailure(res, ended);
      }
      res.set_header("Set-Cookie", studio_detail::clearedSessionCookie());
      sendJson(res, 200, {{"signed_out", true}});
    });
    route("POST", "/api/signs/{}/revisions/{}/review",
          [this](const httplib::Request& req, auto& res, const Params& p) {
            requireAccounts();
            const std::int64_t id = pathId(p[0], "sign");
            const int number = static_cast<int>(pathId(p[1], "revision"));
            requireRole(Role::Reviewer, "reviewing");
            const json body = parseBody(req, settings.max_json_bytes);
            if (!body.is_object()) throw RequestError{400, "expected a JSON object"};
            refuseUnknown(body, {"verdict", "comment"});
            const std::string verdict_text = stringField(body, "verdict", true);
            const std::optional<Verdict> verdict = verdictFromName(verdict_text);
            if (!verdict)
              throw RequestError{400, "verdict: expected approved or changes_requested, got '" +
                                          verdict_text + "'"};
            LexiconResult<Review> r =
                lexicon.reviewRevision(id, number, studio_detail::currentSession()->user.name,
                                       *verdict, stringField(body, "comment", false));
            if (!r) return sendFailure(res, r);
            sendJson(res, 201, studio_detail::reviewJson(r.value()));
          });
    route("GET", "/api/users", [this](auto&, auto& res, auto&) {
      requireAccounts();
      requireRole(Role::Admin, "listing users");
      LexiconResult<std::vector<User>> all = lexicon.users();
      if (!all) return sendFailure(res, all);
      json out = json::array();
      for (const User& u : all.value()) out.push_back(studio_detail::userJson(u));
      sendJson(res, 200, {{"users", out}});
    });
    route("POST", "/api/users", [this](const httplib::Request& req, auto& res, auto&) {
      requireAccounts();
      requireRole(Role::Admin, "adding users");
      const json body = parseBody(req, settings.max_json_bytes);
      if (!body.is_object()) throw RequestError{400, "expected a JSON object"};
      refuseUnknown(body, {"name", "password", "role"});
      const std::optional<Role> role = roleFromName(stringField(body, "role", true));
      if (!role) throw RequestError{400, "role: expected transcriber, reviewer or admin"};
      LexiconResult<User> u = lexicon.createUser(stringField(body, "name", true),
                                                 stringField(body, "password", true), *role);
      if (!u) return sendFailure(res, u);
      sendJson(res, 201, studio_detail::userJson(u.value()));
    });
    route("PUT", "/api/users/{}", [this](const httplib::Request& req, auto& res, const Params& p) {
      requireAccounts();
      requireRole(Role::Admin, "changing users");
      const json body = parseBody(req, settings.max_json_bytes);
      if (!body.is_object()) throw RequestError{400, "expected a JSON object"};
      refuseUnknown(body, {"role", "password", "disabled"});
      LexiconResult<User> u = lexicon.user(p[0]);
      if (!u) return sendFailure(res, u);
      if (body.contains("role")) {
        const std::optional<Role> role = roleFromName(stringField(body, "role", true));
        if (!role) throw RequestError{400, "role: expected transcriber, reviewer or admin"};
        u = lexicon.setRole(p[0], *role);
        if (!u) return sendFailure(res, u);
      }
      if (body.contains("password")) {
        u = lexicon.setPassword(p[0], stringField(body, "password", true));
        if (!u) return sendFailure(res, u);
      }
      if (const auto d = body.find("disabled"); d != body.end()) {
        if (!d->is_boolean()) throw RequestError{400, "disabled: expected true or false"};
        u = lexicon.setDisabled(p[0], d->get<bool>());
        if (!u) return sendFailure(res, u);
      }
      sendJson(res, 200, studio_detail::userJson(u.value()));
    });
  }
};

StudioServer::StudioServer(Lexicon& lexicon, StudioSettings settings, StudioHooks hooks)
    : impl_(std::make_unique<Impl>(lexicon, std::move(settings), std::move(hooks))) {}

StudioServer::~StudioServer() { stop(); }

Status StudioServer::start() {
  HANDSHAPE_ASSERT(!impl_->thread.joinable(), "StudioServer::start called twice");
  const std::string where = impl_->settings.host + ":" + std::to_string(impl_->settings.port);
  if (impl_->settings.port < 0 || impl_->settings.port > 65535)
    return Error{"port " + std::to_string(impl_->settings.port) + ": expected 0..65535"};
  if (impl_->settings.port == 0) {
    impl_->port = impl_->server.bind_to_any_port(impl_->settings.host);
    if (impl_->port <= 0) return Error{"cannot listen on " + impl_->settings.host};
  } else {
    if (!impl_->server.bind_to_port(impl_->settings.host, impl_->settings.port))
      return Error{"cannot listen on " + where + " (in use, or not an address of this machine)"};
    impl_->port = impl_->settings.port;
  }
  impl_->raiseListenBacklog();
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopped = false;
  }
  impl_->thread = std::thread([this] {
    impl_->server.listen_after_bind();
    std::lock_guard lock(impl_->mutex);
    impl_->stopped = true;
  });
  return Ok{};
}

void StudioServer::stop() {
  if (!impl_ || !impl_->thread.joinable()) return;
  // httplib's stop() only closes a socket that is already being served; wait
  // for the listening loop to start if stop() comes right after start().
  for (;;) {
    {
      std::lock_guard lock(impl_->mutex);
      if (impl_->stopped || impl_->server.is_running()) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  impl_->server.stop();
  impl_->thread.join();
}

int StudioServer::port() const { return impl_->port; }

std::string StudioServer::url() const {
  const std::string& host = impl_->settings.host;
  const std::string shown = host == "0.0.0.0" || host.empty()     ? "127.0.0.1"
                            : host.find(':') != std::string::npos ? "[" + host + "]"
                                                                  : host;
  return "http://" + shown + ":" + std::to_string(impl_->port) + "/";
}

}  // namespace handshape
