// The lexicon under a team's load (docs/studio.md, "Load"): T transcribers,
// each a thread, for a fixed time, against one lexicon (an SQLite file or a
// PostgreSQL database) through S Lexicon objects (S studios). Each
// transcriber, in turn: saves its own sign on top of the revision it last
// saw, every fourth save instead saves a sign all of them share (a 409 when
// someone saved it in between, as in the studio), searches by gloss, by
// handshape, and reads its sign's history. Afterwards every acknowledged save
// is looked for in the lexicon: "lost" counts those that are missing.
//   lexicon_load --db LEXICON [--transcribers 50] [--seconds 10] [--studios 1]
// The lexicon should be new and empty (the tool adds its signs to it).

#include "handshape/core/statistics.h"
#include "handshape/lexicon/lexicon.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
using handshape::Lexicon;
using handshape::LexiconErrorKind;
using handshape::LexiconResult;
using handshape::Revision;
using handshape::SignContent;

struct Stats {
  std::vector<double> ms;  // latency of each successful call
  int conflicts = 0;       // 409: someone saved in between (expected on the shared sign)
  int busy = 0;            // 503
  int failed = 0;          // anything else
};

SignContent content(const std::string& gloss, double bend) {
  SignContent c;
  c.gloss = gloss;
  c.transcriber = gloss;
  c.dominant.controls.finger(handshape::Finger::Index).bend = bend;
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  std::string db;
  int transcribers = 50, seconds = 10, studios = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--db") db = argv[i + 1];
    if (key == "--transcribers") transcribers = std::atoi(argv[i + 1]);
    if (key == "--seconds") seconds = std::atoi(argv[i + 1]);
    if (key == "--studios") studios = std::atoi(argv[i + 1]);
  }
  if (db.empty() || transcribers < 1 || seconds < 1 || studios < 1) {
    std::fprintf(stderr,
                 "usage: lexicon_load --db LEXICON [--transcribers N] [--seconds S] "
                 "[--studios K]\n");
    return 2;
  }
  std::vector<Lexicon> lexicons;
  for (int s = 0; s < studios; ++s) {
    LexiconResult<Lexicon> l = Lexicon::open({.path = db});
    if (!l) {
      std::fprintf(stderr, "error: %s\n", l.error().c_str());
      return 1;
    }
    lexicons.push_back(std::move(l).value());
  }
  const std::int64_t shared = lexicons[0].createSign(content("SHARED", 0)).value().sign_id;
  // A lexicon of a realistic size to search: 500 signs besides the team's.
  for (int i = 0; i < 500; ++i)
    (void)lexicons[0].createSign(content("WORD" + std::to_string(i), i % 90));

  const char* kOps[] = {"save", "save shared", "search gloss", "search handshape", "history"};
  std::vector<std::map<std::string, Stats>> stats(static_cast<std::size_t>(transcribers));
  std::vector<int> own_saves(static_cast<std::size_t>(transcribers), 0);
  std::vector<std::int64_t> own_ids(static_cast<std::size_t>(transcribers), 0);
  std::atomic<int> shared_saves{0};
  std::atomic<bool> go{false};
  const auto deadline = [&] { return Clock::now() + std::chrono::seconds(seconds); };
  Clock::time_point end;
  std::vector<std::thread> threads;
  for (int t = 0; t < transcribers; ++t)
    threads.emplace_back([&, t] {
      const auto ti = static_cast<std::size_t>(t);
      Lexicon& l = lexicons[ti % lexicons.size()];
      const std::string me = "T" + std::to_string(t);
      LexiconResult<Revision> first = l.createSign(content(me, 0));
      if (!first) return;
      own_ids[ti] = first.value().sign_id;
      int own_base = 1, shared_base = 1;
      while (!go) std::this_thread::yield();
      for (int n = 0; Clock::now() < end; ++n) {
        const int op = n % 5;
        const auto t0 = Clock::now();
        LexiconErrorKind kind = LexiconErrorKind::Storage;
        bool ok = false;
        if (op == 0) {
          LexiconResult<Revision> r = l.reviseSign(own_ids[ti], content(me, n % 90), own_base);
          if ((ok = r.ok())) {
            own_base = r.value().number;
            ++own_saves[ti];
          } else {
            kind = r.kind();
          }
        } else if (op == 1 && n % 4 == 1) {
          LexiconResult<Revision> r =
              l.reviseSign(shared, content("SHARED " + me, n % 90), shared_base);
          if ((ok = r.ok())) {
            shared_base = r.value().number;
            ++shared_saves;
          } else {
            kind = r.kind();
            if (kind == LexiconErrorKind::Conflict) {  // reload, as the page does
              LexiconResult<Revision> now = l.current(shared);
              if (now) shared_base = now.value().number;
            }
          }
        } else if (op == 1 || op == 2) {
          LexiconResult<std::vector<Revision>> r =
              l.findByGloss({.text = "word" + std::to_string(n % 50), .limit = 20});
          ok = r.ok();
          if (!ok) kind = r.kind();
        } else if (op == 3) {
          handshape::HandshapeControls shape;
          shape.finger(handshape::Finger::Index).bend = n % 90;
          LexiconResult<std::vector<handshape::NearSign>> r = l.findByHandshape(shape, 10);
          ok = r.ok();
          if (!ok) kind = r.kind();
        } else {
          LexiconResult<std::vector<Revision>> r = l.history(own_ids[ti]);
          ok = r.ok();
          if (!ok) kind = r.kind();
        }
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        const char* name = op == 1 && n % 4 == 1 ? kOps[1]
                           : op == 1             ? kOps[2]
                                                 : kOps[op == 0 ? 0 : op];
        Stats& s = stats[ti][name];
        if (ok)
          s.ms.push_back(ms);
        else if (kind == LexiconErrorKind::Conflict)
          ++s.conflicts;
        else if (kind == LexiconErrorKind::Busy)
          ++s.busy;
        else
          ++s.failed;
      }
    });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // every transcriber's sign made
  end = deadline();
  const auto start = Clock::now();
  go = true;
  for (std::thread& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();

  std::map<std::string, Stats> total;
  for (const auto& per : stats)
    for (const auto& [name, s] : per) {
      Stats& all = total[name];
      all.ms.insert(all.ms.end(), s.ms.begin(), s.ms.end());
      all.conflicts += s.conflicts;
      all.busy += s.busy;
      all.failed += s.failed;
    }
  // Every acknowledged save must be in the lexicon.
  long lost = 0, acknowledged = shared_saves;
  for (int t = 0; t < transcribers; ++t) {
    const auto ti = static_cast<std::size_t>(t);
    acknowledged += own_saves[ti];
    LexiconResult<std::vector<Revision>> h = lexicons[0].history(own_ids[ti]);
    const long present = h ? static_cast<long>(h.value().size()) - 1 : 0;
    lost += std::max(0L, own_saves[ti] - present);
  }
  LexiconResult<std::vector<Revision>> sh = lexicons[0].history(shared);
  lost += std::max(0L, shared_saves - (sh ? static_cast<long>(sh.value().size()) - 1 : 0));

  std::printf("%s: %d transcribers, %d studio(s), %.1f s\n",
              handshape::lexiconDisplayName(db).c_str(), transcribers, studios, elapsed);
  std::printf("%-17s %9s %9s %9s %9s %9s %6s %6s\n", "operation", "calls", "per s", "p50 ms",
              "p95 ms", "p99 ms", "409", "503");
  double all_calls = 0;
  for (const char* name : kOps) {
    const Stats& s = total[name];
    all_calls += static_cast<double>(s.ms.size());
    std::printf("%-17s %9zu %9.0f %9.2f %9.2f %9.2f %6d %6d%s\n", name, s.ms.size(),
                static_cast<double>(s.ms.size()) / elapsed, handshape::percentile(s.ms, 0.5),
                handshape::percentile(s.ms, 0.95), handshape::percentile(s.ms, 0.99), s.conflicts,
                s.busy, s.failed ? (" failed " + std::to_string(s.failed)).c_str() : "");
  }
  std::printf("all: %.0f calls/s; saves acknowledged %ld, lost %ld\n", all_calls / elapsed,
              acknowledged, lost);
  return lost == 0 ? 0 : 1;
}
