#include "notation_commands.h"

#include "handshape/core/file_io.h"
#include "handshape/formats/handshape_json.h"
#include "handshape/library/handshape_library.h"
#include "handshape/library/library_entry.h"
#include "handshape/notation/notation.h"

#include "cli_context.h"
#include "commands.h"
#include "library_commands.h"
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

namespace handshape::cli {
namespace {

using nlohmann::ordered_json;

std::string joined(const HamNoSysHandshape& h) {
  std::string out;
  for (std::string_view s : symbols(h)) out += (out.empty() ? "" : " ") + std::string(s);
  return out;
}

std::string fixed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

// The docs table: each library handshape's notation, and whether it agrees
// with the HamNoSys name the entry declares (docs/handshapes.md).
std::string markdownTable() {
  const HandModel& model = HandModel::standard();
  std::ostringstream out;
  out << "| id | HamNoSys | SiGML `hamnosys_manual` | gestural `handconfig` | ASL-LEX "
         "(selected, flexion, spread, thumb, contact) | declared HamNoSys | agrees | "
         "closest boundary |\n|---|---|---|---|---|---|---|---|\n";
  int declared = 0, agree = 0;
  for (const LibraryEntry& e : HandshapeLibrary::builtin().entries()) {
    const Notation n = notate(model, e.handshape.controls);
    const std::string mine = joined(n.hamnosys);
    const std::string theirs = e.nameIn(Inventory::HamNoSys);
    const std::string hc = handConfigText(n.handconfig);
    const AslLexFeatures& a = n.asl_lex;
    std::string boundary = "—";
    const FeatureMargin* deg = n.closest("deg");
    const FeatureMargin* mm = n.closest("mm");
    if (deg) boundary = deg->feature + " " + fixed(deg->margin) + "°";
    if (mm) boundary += ", " + mm->feature + " " + fixed(mm->margin) + " mm";
    std::string verdict = "—";
    if (!theirs.empty()) {
      ++declared;
      verdict = theirs == mine ? "yes" : "**no**";
      if (theirs == mine) ++agree;
    }
    out << "| `" << e.id << "` | " << hamNoSysText(n.hamnosys) << " | `" << mine << "` | `" << hc
        << "` | " << (a.selected_fingers.empty() ? "—" : a.selected_fingers) << ", " << a.flexion
        << ", " << (a.spread ? 1 : 0) << ", " << a.thumb_position << ", "
        << (a.thumb_contact ? 1 : 0) << " | " << (theirs.empty() ? "—" : "`" + theirs + "`")
        << " | " << verdict << " | " << boundary << " |\n";
  }
  out << "\nThe notation agrees with " << agree << " of the " << declared
      << " declared HamNoSys names.\n";
  return out.str();
}

constexpr std::string_view kBegin = "<!-- BEGIN GENERATED: notation -->";
constexpr std::string_view kEnd = "<!-- END GENERATED: notation -->";

}  // namespace

int runNotate(const NotateSettings& s) {
  const HandModel& model = HandModel::standard();
  if (s.all) {
    if (s.markdown) {
      const std::string table = markdownTable();
      if (s.update_file.empty()) {
        std::cout << table;
        return kExitOk;
      }
      Result<std::string> doc = readTextFile(s.update_file);
      if (!doc) {
        std::cerr << "Error: " << doc.error() << '\n';
        return kExitBadInput;
      }
      std::string text = std::move(doc).value();
      const std::size_t b = text.find(kBegin);
      const std::size_t e = b == std::string::npos ? b : text.find(kEnd, b);
      if (e == std::string::npos) {
        std::cerr << "Error: " << s.update_file << ": no '" << kBegin << "' ... '" << kEnd
                  << "' section\n";
        return kExitBadInput;
      }
      text.replace(b + kBegin.size(), e - b - kBegin.size(), "\n" + table);
      if (Status w = writeFileAtomic(s.update_file, text); !w) {
        std::cerr << "Error: " << w.error() << '\n';
        return kExitBadInput;
      }
      return kExitOk;
    }
    ordered_json all = ordered_json::array();
    for (const LibraryEntry& e : HandshapeLibrary::builtin().entries()) {
      const Notation n = notate(model, e.handshape.controls);
      if (s.text)
        std::cout << humanText(n, e.id);
      else
        all.push_back(toJson(n, e.id));
    }
    if (!s.text) std::cout << (s.compact ? all.dump() : all.dump(2)) << '\n';
    return kExitOk;
  }
  Handshape h;
  if (s.shape) {
    Result<Handshape> named = handshapeByName(*s.shape);
    if (!named) {
      std::cerr << "Error: " << named.error() << '\n';
      return kExitBadInput;
    }
    h = std::move(named).value();
  } else {
    Result<std::string> text = readTextFile(s.input, kMaxHandshapeFileBytes, "a handshape file");
    if (!text) {
      std::cerr << "Error: " << text.error() << '\n';
      return kExitBadInput;
    }
    Result<Handshape> parsed = parseHandshape(text.value());
    if (!parsed) {
      std::cerr << "Error: " << (s.input == "-" ? "<stdin>" : s.input) << ": " << parsed.error()
                << '\n';
      return kExitBadInput;
    }
    h = std::move(parsed).value();
  }
  const Notation n = notate(model, h.controls);
  if (s.text) {
    std::cout << humanText(n, h.name);
  } else {
    const ordered_json j = toJson(n, h.name);
    std::cout << (s.compact ? j.dump() : j.dump(2)) << '\n';
  }
  return kExitOk;
}

int runFromNotation(const FromNotationSettings& s) {
  Result<HamNoSysHandshape> parsed = parseHamNoSys(s.notation);
  if (!parsed) {
    std::cerr << "Error: " << parsed.error() << '\n';
    return kExitBadInput;
  }
  FromNotationResult r = fromNotation(HandModel::standard(), parsed.value());
  if (!r.valid()) {
    std::cerr << "Error: " << joined(parsed.value()) << " gives no valid hand:";
    if (!r.validity.inRange()) std::cerr << " a control out of range;";
    for (const CheckedCollision& c : r.validity.collisions)
      if (!c.ok())
        std::cerr << ' ' << name(c.collision.a) << " and " << name(c.collision.b) << " overlap "
                  << fixed(c.collision.depth_mm) << " mm;";
    for (const CheckedContact& c : r.validity.contacts)
      if (!c.measure.holds())
        std::cerr << ' ' << siteName(c.contact.a) << " – " << siteName(c.contact.b) << " gap "
                  << fixed(c.measure.gap_mm) << " mm;";
    std::cerr << '\n';
    return kExitBadInput;
  }
  // Exceptions can change which form a hand is written with (two opened
  // fingers make hampinch12 hampinch12open): say so rather than surprise.
  const HamNoSysHandshape written = notate(HandModel::standard(), r.handshape.controls).hamnosys;
  if (!(written == parsed.value()))
    std::cerr << "Note: the hand made is written " << joined(written) << '\n';
  if (!s.name.empty()) r.handshape.name = s.name;
  const std::string text = formatJson(orderedJson(r.handshape));
  const Status saved = writeFileAtomic(s.output, text);
  if (!saved) {
    std::cerr << "Error: " << saved.error() << '\n';
    return kExitBadInput;
  }
  return kExitOk;
}

void registerNotationCommands(CLI::App& app, CliContext& context) {
  // Filled during the parse, read when the command runs (cli_context.h).
  struct State {
    NotateSettings notate;
    FromNotationSettings from;
    std::string shape;
  };
  const auto st = std::make_shared<State>();
  CLI::App* notate_cmd = app.add_subcommand(
      "notate", "A handshape in HamNoSys, SiGML and ASL-LEX / SLPAA features, with margins");
  notate_cmd->add_option("file", st->notate.input, "handshape JSON file, or - for standard input")
      ->default_val("-");
  notate_cmd->add_option("--shape", st->shape, "notate a library handshape by name instead");
  notate_cmd->add_flag("--all", st->notate.all, "notate every library handshape");
  notate_cmd->add_flag("--text", st->notate.text, "print the short human form instead of JSON");
  notate_cmd->add_flag("--markdown", st->notate.markdown,
                       "with --all: the table of docs/notation.md");
  notate_cmd->add_flag("--compact", st->notate.compact, "print one-line JSON");
  notate_cmd->add_option("--update", st->notate.update_file,
                         "with --all --markdown: rewrite the generated table of this file");
  CLI::App* from_cmd = app.add_subcommand(
      "from-notation", "A HamNoSys or SiGML handshape to a valid handshape/1 file");
  from_cmd
      ->add_option("notation", st->from.notation,
                   "HamNoSys Unicode, SiGML <hamnosys_manual>, or symbol names "
                   "('hamfist hamthumbacrossmod')")
      ->required();
  from_cmd->add_option("-o,--output", st->from.output, "handshape/1 file to write (default: -)");
  from_cmd->add_option("--name", st->from.name, "the file's name (default: the SiGML names)");
  notate_cmd->callback([&context, st] {
    context.command = [st] {
      NotateSettings& notate = st->notate;
      if (!st->shape.empty()) notate.shape = st->shape;
      if (!notate.update_file.empty() && !notate.markdown) {
        std::cerr << "Error: --update needs --all --markdown\n";
        return kExitBadInput;
      }
      if (notate.markdown && !notate.all) {
        std::cerr << "Error: --markdown needs --all\n";
        return kExitBadInput;
      }
      return runNotate(notate);
    };
  });
  from_cmd->callback(
      [&context, st] { context.command = [st] { return runFromNotation(st->from); }; });
}

}  // namespace handshape::cli
