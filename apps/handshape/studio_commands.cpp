#include "studio_commands.h"

#include "handshape/animation/fingerspelling.h"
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

#include <CLI/CLI.hpp>

#include "cli_context.h"
#include "commands.h"
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

namespace handshape::cli {
namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void onSignal(int) { g_stop = 1; }

// What the studio takes from the handshape library: its entries, its
// distance (handshapeDistance through landmarkMeanDistanceMm) and its collision
// capsules (overlaps deeper than the touch tolerance): the picker, "nearest
// library handshape", finger collisions and the seed.
StudioHooks libraryHooks() {
  StudioHooks hooks;
  const HandshapeLibrary& library = HandshapeLibrary::builtin();
  for (const LibraryEntry& e : library.entries()) {
    std::vector<std::pair<std::string, std::string>> names;
    for (const EntryName& n : e.names) names.emplace_back(name(n.inventory), n.name);
    hooks.library.push_back(
        {e.id, e.displayName(), e.description, e.handshape, e.group, std::move(names)});
  }
  hooks.library_metric = landmarkMeanDistanceMm;
  // The Spell box: the CLI's `spell` (animation/fingerspelling.h), its
  // sequence sampled at 60 frames/s; the page poses each frame itself. Each
  // frame has its 16 controls ("frames"), its orientation ("orientations":
  // fingers, palm, wrist flexion, deviation, forearm rotation, as the page's
  // hs_orient takes them; H, P, Q turn the hand, J twists the forearm) and
  // the wrist's centre in the signer's space ("positions", mm: J and Z move
  // it), as `render --sequence` samples them (docs/animation.md, "J and Z").
  hooks.spell = [&library](const SpellRequest& r) -> Result<nlohmann::json> {
    constexpr double kFps = 60;
    const HandModel& model = HandModel::standard();
    SpellSettings settings;
    settings.letters_per_second = r.letters_per_second;
    settings.side = r.side;
    Result<Fingerspelling> spelled = spell(model, library, r.text, settings);
    if (!spelled) return Error{spelled.error()};
    const HandshapeSequence& sequence = spelled.value().sequence;
    nlohmann::json letters = nlohmann::json::array();
    for (const SpelledLetter& l : spelled.value().letters)
      letters.push_back({{"character", std::string(1, l.character)},
                         {"entry", l.entry->id},
                         {"hold_start", l.hold_start},
                         {"hold_end", l.hold_end}});
    nlohmann::json frames = nlohmann::json::array();
    nlohmann::json orientations = nlohmann::json::array();
    nlohmann::json positions = nlohmann::json::array();
    for (double t : animationTimes(sequence, kFps)) {
      const HandshapeControls c = sampleControls(model, sequence, t);
      nlohmann::json row = nlohmann::json::array();
      for (int i = 0; i < kControlCount; ++i) row.push_back(get(c, static_cast<Control>(i)));
      frames.push_back(std::move(row));
      const HandOrientation o = sampleOrientation(sequence, t);
      orientations.push_back({o.fingers.x(), o.fingers.y(), o.fingers.z(), o.palm.x(), o.palm.y(),
                              o.palm.z(), o.wrist.flexion, o.wrist.deviation,
                              o.wrist.forearm_rotation});
      const Vec3 p = samplePosition(sequence, t);
      positions.push_back({p.x(), p.y(), p.z()});
    }
    return nlohmann::json{{"fps", kFps},
                          {"duration_s", sequence.keys.back().time},
                          {"letters", std::move(letters)},
                          {"frames", std::move(frames)},
                          {"orientations", std::move(orientations)},
                          {"positions", std::move(positions)}};
  };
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
  // Beyond loopback anyone on the network could reach the lexicon, and on a
  // PostgreSQL server it is shared: then everyone signs in (docs/studio.md,
  // "Accounts"), which also says who transcribed what. Accounts replace the
  // access token that an exposed studio without them would need.
  const bool exposed = !isLoopbackAddress(settings.host);
  const bool shared = lexiconBackendOf(settings.db) == LexiconBackend::Postgres;
  const bool accounts = settings.accounts || exposed || shared;
  if (accounts) {
    LexiconResult<std::vector<User>> users = lex.users();
    if (!users) {
      std::cerr << "Error reading the users of " << db_name << ": " << users.error() << '\n';
      return kExitBadInput;
    }
    const bool has_admin = std::any_of(users.value().begin(), users.value().end(),
                                       [](const User& u) { return u.role == Role::Admin; });
    if (!has_admin)
      std::cerr << "warning: " << db_name
                << " has no admin yet, so nobody can manage users from the studio; create "
                   "one: handshape lexicon user add NAME --role admin --db ...\n";
  }
  StudioSettings server_settings{.host = settings.host,
                                 .port = settings.port,
                                 .web_root = settings.web_root,
                                 .accounts = accounts};
  if (!settings.hamnosys_font.empty()) server_settings.hamnosys_font = settings.hamnosys_font;
  StudioServer server(lex, server_settings, std::move(hooks));
  if (Status s = server.start(); !s) {
    std::cerr << "Error: " << s.error() << '\n';
    return kExitBadInput;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  const char* mode = accounts ? "; sign-in required" : "";
  if (exposed) {
    std::cerr << "warning: the studio listens on " << settings.host << ":" << server.port()
              << ", reachable from other machines, over plain HTTP: anyone who can see the "
                 "traffic can read passwords and session cookies; put it behind HTTPS "
                 "(docs/studio.md, \"Security\")\n";
    std::cout << "Handshape studio: open " << server.url() << "  (listening on " << settings.host
              << ":" << server.port()
              << ", from another machine use this machine's address; lexicon " << db_name << mode
              << "; Ctrl-C stops)" << std::endl;
  } else {
    std::cout << "Handshape studio: open " << server.url() << "  (lexicon " << db_name << mode
              << "; Ctrl-C stops)" << std::endl;
  }
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  server.stop();
  std::cout << "Stopped." << std::endl;
  return kExitOk;
}

void registerStudioCommands(CLI::App& app, CliContext& context) {
  // Filled during the parse, read when the command runs (cli_context.h).
  const auto studio = std::make_shared<StudioCommandSettings>();
  CLI::App* studio_cmd = app.add_subcommand(
      "studio", "Serve the transcription studio: shape hands in the browser, save signs");
  studio_cmd
      ->add_option("--db", studio->db,
                   "the lexicon: an SQLite file (created if missing) or a PostgreSQL database "
                   "(postgresql://... or host=... dbname=...)")
      ->capture_default_str();
  studio_cmd
      ->add_option("--db-connections", studio->db_connections,
                   "PostgreSQL: the most connections this studio opens")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  studio_cmd->add_option("--port", studio->port, "port; 0 picks a free one")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  studio_cmd->add_option("--host", studio->host, "address to bind (0.0.0.0: every interface)")
      ->capture_default_str();
  studio_cmd->add_flag("!--no-seed", studio->seed,
                       "do not fill a new lexicon with the library handshapes");
  studio_cmd->add_flag("--accounts", studio->accounts,
                       "require sign-in (always on beyond loopback and on PostgreSQL)");
  studio_cmd->add_option("--web-root", studio->web_root,
                         "serve the page from this directory instead of the built-in files");
  studio_cmd->add_option("--hamnosys-font", studio->hamnosys_font,
                         "the HamNoSysUnicode.ttf the notation panel writes glyphs in (default: "
                         "texlive-fonts-extra's, when installed)");
  studio_cmd->callback(
      [&context, studio] { context.command = [studio] { return runStudio(*studio); }; });
}

}  // namespace handshape::cli
