#pragma once
// The transcription studio's HTTP server (docs/studio.md): the page, its
// WebAssembly model and three.js, and a JSON API over the lexicon.
//
// The server owns no model logic: it calls the library's public API (the
// lexicon, forward kinematics, the formats) and, through StudioHooks, the
// parts other modules provide (the handshape library, collisions, thumbnails).
// It binds to 127.0.0.1 unless told otherwise and, when bound to loopback,
// answers only requests addressed to a loopback name or the bound address
// (so a web page elsewhere cannot reach it through DNS rebinding); requests
// that change the lexicon must come from the studio's own page (Origin) with
// a JSON or CSV body (no cross-site form posts); with accounts, the API
// needs a signed-in session and writes a CSRF header, and without them
// beyond loopback, a token (docs/studio.md, "Security").

#include "handshape/controls/controls.h"
#include "handshape/core/result.h"
#include "handshape/formats/handshape_json.h"
#include "handshape/lexicon/lexicon.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace handshape {

/// A named handshape the page can start from (the handshape library's
/// entries, once it is there).
struct LibraryShape {
  std::string id;           ///< stable, [a-z0-9_]
  std::string name;         ///< what a person reads: "B", "bent V"
  std::string description;  ///< plain English, optional
  Handshape shape;
  /// The entry's group, for the picker's sections: "alphabet", "numbers",
  /// "phonological"; empty when unknown.
  std::string group{};
  /// Its names in each inventory, for the picker's hover text: {"asl-lex",
  /// "closed_b"}, {"slpaa", "B1"}, {"hamnosys", "hamflathand ..."}.
  std::vector<std::pair<std::string, std::string>> names{};
};

/// What the page's Spell box asks for (POST /api/spell, docs/studio.md,
/// "Spell"). Checked by the server before the hook sees it.
struct SpellRequest {
  std::string text;                 ///< 1..kMaxStudioSpellCharacters characters
  double letters_per_second = 4.0;  ///< (0, 20], the CLI's default (docs/animation.md)
  Side side = Side::Right;
};
/// The longest text the Spell box spells: a phrase, not a book (at 4
/// letters/s and 60 frames/s, 200 letters are 3000 frames, about 0.5 MB of
/// JSON).
inline constexpr std::size_t kMaxStudioSpellCharacters = 200;

/// What other modules plug into the studio. Every member is optional.
struct StudioHooks {
  /// The library handshapes: the picker, "nearest library handshape", seeding.
  std::vector<LibraryShape> library;
  /// Distance for the nearest library handshape; default landmarkMeanDistanceMm.
  HandshapeMetric library_metric{};
  /// Finger collisions of a right-hand pose, as a JSON array of
  /// {"a", "b", "depth_mm"}. Unset: the page says collisions are not checked.
  std::function<nlohmann::json(const HandshapeControls&)> collisions{};
  /// A PNG thumbnail of a library handshape. Unset or nullopt: no thumbnail.
  std::function<std::optional<std::string>(const LibraryShape&)> thumbnail{};
  /// The skinned hand for the page's 3D view: a GLB of the neutral handshape
  /// of `side` with the hand mesh bound to the 16 bodies (formats/gltf.h).
  /// Unset or an error: the page draws the bodies as capsules.
  std::function<Result<std::string>(Side side)> hand_glb{};
  /// Fingerspells a text for the page: {"fps", "duration_s", "letters":
  /// [{"character", "entry", "hold_start", "hold_end"}], "frames": [[16
  /// controls in Control order, degrees], ...]}. An error (an unknown
  /// character) is the request's fault: 400 with its message. Unset: 404.
  std::function<Result<nlohmann::json>(const SpellRequest&)> spell{};
};

struct StudioSettings {
  std::string host = "127.0.0.1";  ///< address to bind; 0.0.0.0 exposes the studio to the network
  int port = 8080;                 ///< 0 picks a free port
  /// Largest request body, bytes (an import of a whole lexicon). Larger: 413.
  std::size_t max_body_bytes = 32u << 20;
  /// Largest body for every other request (one sign, one pose). Larger: 413.
  std::size_t max_json_bytes = 256u << 10;
  /// Worker threads answering requests (each open connection holds one while
  /// it is served or kept alive; connections beyond wait, see below).
  std::size_t threads = 32;
  /// Serve the page from this directory instead of the files built into the
  /// binary (for working on the page without rebuilding). Empty: built in.
  std::string web_root{};
  /// The HamNoSysUnicode font (CTAN `hamnosys`, LPPL 1.3) the notation panel
  /// writes glyphs in, served as it is at /api/notation/font when the file
  /// exists; Debian's texlive-fonts-extra installs it at this path. Missing:
  /// 404, and the page shows the SiGML names alone (docs/studio.md).
  std::string hamnosys_font =
      "/usr/share/texlive/texmf-dist/fonts/truetype/public/hamnosys/HamNoSysUnicode.ttf";
  /// When not empty, every /api/ request must carry this secret, as
  /// `Authorization: Bearer TOKEN` or as the cookie the page gets when it is
  /// opened with `?token=TOKEN` (docs/studio.md, "Security"), for programs
  /// that embed the server; `handshape studio` uses accounts instead.
  std::string api_token{};
  /// Accounts mode (docs/studio.md, "Accounts"): every /api/ request but
  /// health, sign-in and /api/me needs a signed-in session, every write its
  /// CSRF header; a revision's transcriber is the signed-in user; reviewers
  /// review; admins manage users and import. `handshape studio` turns it on
  /// beyond loopback, on a PostgreSQL lexicon, or with --accounts. Off: the
  /// single-user local mode, no sign-in.
  bool accounts = false;
  /// A failed sign-in is answered only after this delay (milliseconds), which
  /// slows password guessing to a worker thread's worth per second each.
  int login_failure_delay_ms = 1000;
  /// Seconds without progress on one read or write before a connection is
  /// dropped.
  int read_timeout_seconds = 5;
  /// Seconds a whole request (line, headers, body) may take to arrive, however
  /// it trickles in; then the connection is dropped (docs/studio.md, "Slow
  /// clients"). 32 MiB (an import) in 10 s is 3.4 MB/s.
  int request_timeout_seconds = 10;
  /// While connections wait for a worker: a request still arriving after this
  /// many milliseconds is dropped, and idle keep-alive connections are closed.
  int busy_grace_ms = 1000;
  /// Connections that may wait for a worker; a connection beyond them gets
  /// 503 at once.
  std::size_t max_waiting_connections = 128;
};

/// True for an address that only this machine can reach (127.x.x.x, ::1,
/// localhost): the studio then needs no token.
bool isLoopbackAddress(const std::string& host);

/// Adds one sign per library handshape (gloss = its name, notes = its id and
/// description) when the lexicon has no signs yet. Returns how many it added.
LexiconResult<int> seedLexicon(Lexicon& lexicon, const std::vector<LibraryShape>& library,
                               const std::string& transcriber = "handshape library");

class StudioServer {
 public:
  StudioServer(Lexicon& lexicon, StudioSettings settings, StudioHooks hooks = {});
  StudioServer(const StudioServer&) = delete;
  StudioServer& operator=(const StudioServer&) = delete;
  ~StudioServer();

  /// Binds the port and starts serving on a background thread. An error
  /// names the address when the port is taken or the host is not local.
  Status start();
  /// Stops serving and joins the thread. Idempotent.
  void stop();
  /// The bound port (after start), and the address to open in a browser.
  int port() const;
  std::string url() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace handshape
