#include "studio_commands.h"

#include "handshape/lexicon/lexicon.h"
#include "handshape/studio/studio_server.h"

#include "commands.h"
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <thread>

namespace handshape::cli {
namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void onSignal(int) { g_stop = 1; }

// The handshapes the page starts from. Until the handshape library lands on
// this branch there is none; the page always offers the neutral hand.
std::vector<LibraryShape> studioLibrary() { return {}; }

}  // namespace

int runStudio(const StudioCommandSettings& settings) {
  LexiconResult<Lexicon> lexicon = Lexicon::open({.path = settings.db});
  if (!lexicon) {
    std::cerr << "Error loading " << settings.db << ": " << lexicon.error() << '\n';
    return kExitBadInput;
  }
  Lexicon lex = std::move(lexicon).value();
  StudioHooks hooks;
  hooks.library = studioLibrary();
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
