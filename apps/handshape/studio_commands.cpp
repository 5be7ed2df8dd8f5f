#include "studio_commands.h"

#include "handshape/formats/gltf.h"
#include "handshape/lexicon/handshape_metric.h"
#include "handshape/lexicon/lexicon.h"
#include "handshape/library/collision.h"
#include "handshape/library/contacts.h"
#include "handshape/library/handshape_library.h"
#include "handshape/mesh/hand_mesh.h"
#include "handshape/model/hand_model.h"
#include "handshape/render/hand_renderer.h"
#include "handshape/render/image.h"
#include "handshape/studio/studio_server.h"

#include "commands.h"
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sys/random.h>
#include <thread>

namespace handshape::cli {
namespace {

// 128 bits from the kernel's generator, as hex: the API token when the
// studio is reachable from other machines.
std::optional<std::string> randomToken() {
  unsigned char bytes[16];
  if (::getrandom(bytes, sizeof bytes, 0) != static_cast<ssize_t>(sizeof bytes))
    return std::nullopt;
  std::string hex;
  for (unsigned char b : bytes) {
    hex += "0123456789abcdef"[b >> 4];
    hex += "0123456789abcdef"[b & 15];
  }
  return hex;
}

volatile std::sig_atomic_t g_stop = 0;
extern "C" void onSignal(int) { g_stop = 1; }

// What the studio takes from the handshape library: its entries, its
// distance (handshapeDistance through landmarkMeanDistanceMm) and its collision
// capsules (overlaps deeper than the touch tolerance): the picker, "nearest
// library handshape", finger collisions and the seed.
StudioHooks libraryHooks() {
  StudioHooks hooks;
  const HandshapeLibrary& library = HandshapeLibrary::builtin();
  for (const LibraryEntry& e : library.entries())
    hooks.library.push_back({e.id, e.displayName(), e.description, e.handshape});
  hooks.library_metric = landmarkMeanDistanceMm;
  hooks.collisions = [](const HandshapeControls& c) {
    const double tolerance = ContactSettings{}.touch_tolerance_mm;
    nlohmann::json out = nlohmann::json::array();
    for (const Collision& o : overlaps(handCapsules(HandModel::standard(), c)))
      if (o.depth_mm > tolerance)
        out.push_back({{"a", name(o.a)}, {"b", name(o.b)}, {"depth_mm", o.depth_mm}});
    return out;
  };
  return hooks;
}

// The skinned hand of the page, one GLB per side, built on first request
// (the mesh takes about a second) and kept: the neutral handshape with the
// procedural mesh (mesh/hand_mesh.h), exactly what `handshape export` writes.
class HandGlbCache {
 public:
  Result<std::string> get(Side side) {
    std::lock_guard lock(mutex_);
    std::optional<Result<std::string>>& slot = side == Side::Left ? left_ : right_;
    if (!slot) slot = build(side);
    return *slot;
  }

 private:
  static Result<std::string> build(Side side) {
    const HandModel& model = HandModel::standard();
    Result<HandMesh> mesh = buildHandMesh(model);
    if (!mesh) return Error{mesh.error()};
    Handshape neutral;
    neutral.side = side;
    Result<GltfFile> file = gltfFromHandshape(model, neutral, &mesh.value().skin);
    if (!file) return Error{file.error()};
    return std::move(file).value().bytes;
  }
  std::mutex mutex_;
  std::optional<Result<std::string>> right_, left_;
};

// Thumbnails of the library handshapes for the picker. OpenGL contexts belong
// to one thread, and the server answers on many, so one worker thread owns the
// renderer and draws every thumbnail once, in library order, from startup; a
// request waits for its own (the first few arrive within a second).
class ThumbnailCache {
 public:
  static constexpr int kSizePx = 96;

  explicit ThumbnailCache(std::vector<LibraryShape> shapes)
      : shapes_(std::move(shapes)), worker_([this] { run(); }) {}
  ~ThumbnailCache() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    worker_.join();
  }
  ThumbnailCache(const ThumbnailCache&) = delete;
  ThumbnailCache& operator=(const ThumbnailCache&) = delete;

  std::optional<std::string> get(const std::string& id) {
    std::unique_lock lock(mutex_);
    ready_.wait(lock, [&] { return done_ || pngs_.count(id) > 0; });
    const auto it = pngs_.find(id);
    return it == pngs_.end() ? std::nullopt : std::optional<std::string>(it->second);
  }

 private:
  void run() {
    Result<std::unique_ptr<HandshapeRenderer>> renderer =
        HandshapeRenderer::create(HandModel::standard());
    if (!renderer) std::cerr << "warning: no library thumbnails (" << renderer.error() << ")\n";
    for (std::size_t i = 0; renderer && i < shapes_.size(); ++i) {
      {
        std::lock_guard lock(mutex_);
        if (stop_) break;
      }
      const LibraryShape& e = shapes_[i];
      Result<HandshapeRenderer::Output> out =
          renderer.value()->render(e.shape.controls, Side::Right, kCloseUpView, kSizePx, kSizePx);
      if (!out) continue;
      Result<std::string> png = encodePng(out.value().image);
      if (!png) continue;
      std::lock_guard lock(mutex_);
      pngs_[e.id] = std::move(png).value();
      ready_.notify_all();
    }
    std::lock_guard lock(mutex_);
    done_ = true;
    ready_.notify_all();
  }

  std::vector<LibraryShape> shapes_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::map<std::string, std::string> pngs_;
  bool done_ = false, stop_ = false;
  std::thread worker_;  // last: starts after the members it uses
};

}  // namespace

int runStudio(const StudioCommandSettings& settings) {
  // A PostgreSQL connection string may hold a password: never print it.
  const std::string db_name = lexiconDisplayName(settings.db);
  StudioHooks hooks = libraryHooks();
  // "Signs with this handshape" uses the same distance as the library.
  LexiconResult<Lexicon> lexicon = Lexicon::open(
      {.path = settings.db, .pool_size = settings.db_connections, .metric = hooks.library_metric});
  if (!lexicon) {
    std::cerr << "Error loading " << db_name << ": " << lexicon.error() << '\n';
    return kExitBadInput;
  }
  Lexicon lex = std::move(lexicon).value();
  if (settings.seed) {
    LexiconResult<int> seeded = seedLexicon(lex, hooks.library);
    if (!seeded) {
      std::cerr << "Error seeding " << db_name << ": " << seeded.error() << '\n';
      return kExitBadInput;
    }
    if (seeded.value() > 0)
      std::cout << "Seeded " << db_name << " with " << seeded.value() << " library handshapes\n";
  }
  HandGlbCache hand_glb;
  hooks.hand_glb = [&hand_glb](Side side) { return hand_glb.get(side); };
  ThumbnailCache thumbnails(hooks.library);
  hooks.thumbnail = [&thumbnails](const LibraryShape& e) { return thumbnails.get(e.id); };
  // Beyond loopback anyone on the network could write to the lexicon: the
  // API then needs a token, printed in the address to open.
  const bool exposed = !isLoopbackAddress(settings.host);
  std::string token;
  if (exposed) {
    std::optional<std::string> t = randomToken();
    if (!t) {
      std::cerr << "Error: cannot make an access token (getrandom failed)\n";
      return kExitBadInput;
    }
    token = *t;
  }
  StudioServer server(lex,
                      {.host = settings.host,
                       .port = settings.port,
                       .web_root = settings.web_root,
                       .api_token = token},
                      std::move(hooks));
  if (Status s = server.start(); !s) {
    std::cerr << "Error: " << s.error() << '\n';
    return kExitBadInput;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  if (exposed) {
    std::cerr << "warning: the studio listens on " << settings.host << ":" << server.port()
              << ", reachable from other machines; the API needs the access token in the "
                 "address below (plain HTTP: anyone who can see the traffic can read it)\n";
    std::cout << "Handshape studio: open " << server.url() << "?token=" << token
              << "  (listening on " << settings.host << ":" << server.port()
              << ", from another machine use this machine's address; lexicon " << db_name
              << "; Ctrl-C stops)" << std::endl;
  } else {
    std::cout << "Handshape studio: open " << server.url() << "  (lexicon " << db_name
              << "; Ctrl-C stops)" << std::endl;
  }
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  server.stop();
  std::cout << "Stopped." << std::endl;
  return kExitOk;
}

}  // namespace handshape::cli
