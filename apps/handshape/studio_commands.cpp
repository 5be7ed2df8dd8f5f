#include "studio_commands.h"

#include "handshape/lexicon/lexicon.h"
#include "handshape/studio/studio_server.h"

#include "commands.h"

#include "handshape/library/collision.h"
#include "handshape/library/contacts.h"
#include "handshape/library/distance.h"
#include "handshape/library/handshape_library.h"
#include "handshape/model/hand_model.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <thread>

namespace handshape::cli {
namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void onSignal(int) { g_stop = 1; }

// What the studio takes from the handshape library: its entries, its
// distance (the mean landmark distance, palms aligned) and its collision
// capsules (overlaps deeper than the touch tolerance): the picker, "nearest
// library handshape", finger collisions and the seed.
StudioHooks libraryHooks() {
  StudioHooks hooks;
  const HandshapeLibrary& library = HandshapeLibrary::builtin();
  for (const LibraryEntry& e : library.entries())
    hooks.library.push_back({e.id, e.displayName(), e.description, e.handshape});
  hooks.library_metric = [](const HandshapeControls& a, const HandshapeControls& b) {
    return handshapeDistance(HandModel::standard(), a, b).mean_mm;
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

}  // namespace

int runStudio(const StudioCommandSettings& settings) {
  StudioHooks hooks = libraryHooks();
  // "Signs with this handshape" uses the same distance as the library.
  LexiconResult<Lexicon> lexicon =
      Lexicon::open({.path = settings.db, .metric = hooks.library_metric});
  if (!lexicon) {
    std::cerr << "Error loading " << settings.db << ": " << lexicon.error() << '\n';
    return kExitBadInput;
  }
  Lexicon lex = std::move(lexicon).value();
  if (settings.seed) {
    LexiconResult<int> seeded = seedLexicon(lex, hooks.library);
    if (!seeded) {
      std::cerr << "Error seeding " << settings.db << ": " << seeded.error() << '\n';
      return kExitBadInput;
    }
    if (seeded.value() > 0)
      std::cout << "Seeded " << settings.db << " with " << seeded.value()
                << " library handshapes\n";
  }
  StudioServer server(lex,
                      {.host = settings.host, .port = settings.port, .web_root = settings.web_root},
                      std::move(hooks));
  if (Status s = server.start(); !s) {
    std::cerr << "Error: " << s.error() << '\n';
    return kExitBadInput;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::cout << "Handshape studio: open " << server.url() << "  (lexicon " << settings.db
            << "; Ctrl-C stops)" << std::endl;
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  server.stop();
  std::cout << "Stopped." << std::endl;
  return kExitOk;
}

}  // namespace handshape::cli
