#include "library_commands.h"

#include "handshape/animation/letter_movements.h"
#include "handshape/core/file_io.h"
#include "handshape/formats/json_text.h"
#include "handshape/formats/pose_json.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/library/contact_solver.h"
#include "handshape/library/handshape_library.h"
#include "handshape/library/library_entry.h"
#include "handshape/library/library_report.h"
#include "handshape/library/validity.h"
#include "handshape/model/hand_model.h"

#include "cli_context.h"
#include "cli_util.h"
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

namespace handshape::cli {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

// The built-in library is 100 KB; a library file a hundred times that is
// still read, anything larger is not a handshape library.
constexpr std::size_t kMaxLibraryFileBytes = 16 * kMiB;
constexpr std::string_view kLibraryFileKind = "a library or handshape file";

void print(const ordered_json& j, const OutputSettings& out) {
  std::cout << (out.compact ? j.dump() : formatJson(j));
  if (out.compact) std::cout << '\n';
}

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

void loadError(const std::string& file, const std::string& reason) {
  // readTextFile's errors already start with the file's name.
  const std::string prefix = displayName(file) + ": ";
  std::cerr << "Error loading " << displayName(file) << ": "
            << (reason.starts_with(prefix) ? reason.substr(prefix.size()) : reason) << '\n';
}

// The library the commands use; prints the error and returns nullopt on failure.
std::optional<HandshapeLibrary> loadLibrary(const LibrarySource& source) {
  if (source.files.empty()) return HandshapeLibrary::builtin();
  std::vector<HandshapeLibrary::Source> sources;
  for (const std::string& f : source.files) {
    Result<std::string> text = readTextFile(f, kMaxLibraryFileBytes, kLibraryFileKind);
    if (!text) {
      loadError(f, text.error());
      return std::nullopt;
    }
    sources.push_back({displayName(f), std::move(text).value()});
  }
  Result<HandshapeLibrary> lib = HandshapeLibrary::fromSources(sources);
  if (!lib) {
    // fromSources prefixes parse errors with the file; library-wide errors
    // (duplicate names) concern all of them.
    const std::string& e = lib.error();
    const bool has_label =
        std::any_of(source.files.begin(), source.files.end(),
                    [&](const auto& f) { return e.rfind(displayName(f) + ": ", 0) == 0; });
    if (has_label) {
      const std::size_t colon = e.find(": ");
      loadError(e.substr(0, colon), e.substr(colon + 2));
    } else {
      loadError(source.files.size() == 1 ? source.files.front() : "library", e);
    }
    return std::nullopt;
  }
  return std::move(lib).value();
}

bool isFileTarget(const std::string& t) {
  return t == "-" || t.find('/') != std::string::npos ||
         (t.size() > 5 && t.compare(t.size() - 5, 5, ".json") == 0);
}

std::string contactText(const CheckedContact& c) {
  std::string s = siteName(c.contact.a) + " – " + siteName(c.contact.b) + ": gap " +
                  fixed(c.measure.gap_mm, 2) + " mm";
  const ContactSettings defaults;
  s += " (allowed " + fixed(c.contact.minGap(defaults), 1) + ".." +
       fixed(c.contact.maxGap(defaults), 1) + ")";
  if (c.contact.a.surface != Surface::Any || c.contact.b.surface != Surface::Any)
    s += ", surfaces " + fixed(c.measure.angle_a_deg, 0) + "°/" + fixed(c.measure.angle_b_deg, 0) +
         "°";
  return s;
}

void printReport(const ValidityReport& r, const LibraryEntry& e) {
  auto mark = [](bool ok) { return ok ? "ok  " : "FAIL"; };
  std::cout << r.id << ": " << (r.valid() ? "valid" : "INVALID") << '\n';
  std::cout << "  " << mark(r.inRange()) << " in range";
  if (!r.inRange()) {
    std::cout << ':';
    for (const ClampedControl& c : r.clamps)
      std::cout << ' ' << name(c.control) << ' ' << c.asked << " → " << c.used;
  }
  std::cout << '\n';
  int touching = 0;
  for (const CheckedCollision& c : r.collisions) touching += c.ok() ? 1 : 0;
  std::cout << "  " << mark(r.noInterpenetration()) << " no interpenetration";
  if (touching) std::cout << " (" << touching << " touching within tolerance)";
  std::cout << '\n';
  for (const CheckedCollision& c : r.collisions)
    if (!c.ok() || !c.reason.empty())
      std::cout << "       " << name(c.collision.a) << " / " << name(c.collision.b) << ": depth "
                << fixed(c.collision.depth_mm, 2) << " mm (allowed " << fixed(c.allowed_mm, 2)
                << ")" << (c.reason.empty() ? "" : " — " + c.reason) << '\n';
  std::cout << "  " << mark(r.contactsMet()) << " contacts met";
  if (r.contacts.empty()) std::cout << " (none declared)";
  std::cout << '\n';
  for (const CheckedContact& c : r.contacts)
    std::cout << "       " << (c.measure.holds() ? "" : "NOT MET: ") << contactText(c) << '\n';
  std::cout << "  " << mark(r.distinct()) << " distinct";
  if (r.nearest)
    std::cout << " (nearest " << r.nearest->entry->id << ": "
              << fixed(r.nearest->distance.max_mm, 1) << " mm at "
              << kLandmarkNames[index(r.nearest->distance.farthest)]
              << (r.nearest->shares_handshape ? ", declared the same handshape" : "") << ")";
  std::cout << '\n';
  for (const NearEntry& n : r.too_close)
    if (!n.shares_handshape || !r.distinct_required)
      std::cout << "       within " << fixed(kDistinctMaxLandmarkMm, 1) << " mm of " << n.entry->id
                << ": " << fixed(n.distance.max_mm, 2) << " mm"
                << (r.distinct_required ? "" : " (this handshape is that entry's)") << '\n';
  if (r.slpaa.empty()) {
    std::cout << "  ok   agrees with SLPAA (no transcription)\n";
  } else {
    int agreed = 0;
    for (const FeatureComparison& f : r.slpaa) agreed += f.agrees() ? 1 : 0;
    std::cout << "  " << mark(r.agreesWithSlpaa()) << " agrees with SLPAA: " << agreed << "/"
              << r.slpaa.size() << '\n';
    for (const FeatureComparison& f : r.slpaa) {
      if (f.agrees()) continue;
      const auto it = e.slpaa_disagreements.find(f.feature);
      std::cout << "       " << f.feature << ": model " << f.model << ", SLPAA " << f.slpaa
                << (it == e.slpaa_disagreements.end() ? " — UNEXPLAINED" : " — " + it->second)
                << '\n';
    }
    for (const std::string& s : r.stale_reasons)
      std::cout << "       " << s << ": explained as a difference, but there is none\n";
  }
}

void printSolve(const std::string& id, const ContactSolveReport& r) {
  std::cerr << id << ": " << (r.solved ? "solved" : "NOT SOLVED") << " (" << r.starts << " start"
            << (r.starts == 1 ? "" : "s") << ", cost " << fixed(r.initial_cost, 3) << " → "
            << fixed(r.final_cost, 3) << ")\n";
  if (r.changes.empty()) std::cerr << "  no control changed\n";
  for (const ControlChange& c : r.changes)
    std::cerr << "  " << name(c.control) << ": " << fixed(c.from, 1) << " → " << fixed(c.to, 1)
              << '\n';
  for (const CheckedContact& c : r.contacts)
    std::cerr << "  " << (c.measure.holds() ? "holds    " : "NOT MET  ") << contactText(c) << '\n';
  for (const CheckedCollision& c : r.collisions)
    if (!c.ok())
      std::cerr << "  overlap  " << name(c.collision.a) << " / " << name(c.collision.b) << ": "
                << fixed(c.collision.depth_mm, 2) << " mm (allowed " << fixed(c.allowed_mm, 2)
                << ")\n";
}

ordered_json solveJson(const std::string& id, const ContactSolveReport& r) {
  ordered_json j;
  j["id"] = id;
  j["solved"] = r.solved;
  j["starts"] = r.starts;
  ordered_json changes = ordered_json::array();
  for (const ControlChange& c : r.changes)
    changes.push_back({{"control", name(c.control)}, {"from", c.from}, {"to", c.to}});
  j["changes"] = std::move(changes);
  ordered_json contacts = ordered_json::array();
  for (const CheckedContact& c : r.contacts)
    contacts.push_back({{"a", siteName(c.contact.a)},
                        {"b", siteName(c.contact.b)},
                        {"gap_mm", c.measure.gap_mm},
                        {"holds", c.measure.holds()}});
  j["contacts"] = std::move(contacts);
  ordered_json collisions = ordered_json::array();
  for (const CheckedCollision& c : r.collisions)
    collisions.push_back({{"a", name(c.collision.a)},
                          {"b", name(c.collision.b)},
                          {"depth_mm", c.collision.depth_mm},
                          {"ok", c.ok()}});
  j["collisions"] = std::move(collisions);
  j["message"] = r.message;
  return j;
}

// The JSON "format" of a file, if it has one.
std::string formatOf(const json& j) {
  if (j.is_object())
    if (const auto it = j.find("format"); it != j.end() && it->is_string())
      return it->get<std::string>();
  return {};
}

Result<json> parseJsonText(const std::string& text) { return parseJson(text); }

}  // namespace

Result<Handshape> handshapeByName(const std::string& name, const LibrarySource& library) {
  std::optional<HandshapeLibrary> lib;
  if (!library.files.empty()) {
    lib = loadLibrary(library);
    if (!lib) return Error{"could not load the library"};
  }
  const HandshapeLibrary& l = lib ? *lib : HandshapeLibrary::builtin();
  Result<const LibraryEntry*> e = l.resolve(name);
  if (!e) return Error{e.error()};
  Handshape h = e.value()->handshape;
  h.name = e.value()->displayName();
  return h;
}

std::optional<HandshapeSequence> movementByName(std::string_view name,
                                                const LibrarySource& library) {
  std::optional<HandshapeLibrary> lib;
  if (!library.files.empty()) {
    lib = loadLibrary(library);
    if (!lib) return std::nullopt;
  }
  const HandshapeLibrary& l = lib ? *lib : HandshapeLibrary::builtin();
  Result<const LibraryEntry*> e = l.resolve(name);
  if (!e || !hasLetterMovement(e.value()->id)) return std::nullopt;
  Result<HandshapeSequence> seq = letterMovement(e.value()->id, e.value()->handshape);
  if (!seq) return std::nullopt;
  return std::move(seq).value();
}

int runList(const ListSettings& s) {
  const std::optional<HandshapeLibrary> lib = loadLibrary(s.library);
  if (!lib) return kExitBadInput;
  std::optional<Inventory> only;
  if (!s.inventory.empty()) {
    only = inventoryByName(s.inventory);
    if (!only) {
      std::cerr << "Error: unknown inventory '" << s.inventory
                << "' (expected letter, number, asl-lex, slpaa, hamnosys or common)\n";
      return kExitBadInput;
    }
  }
  ordered_json rows = ordered_json::array();
  for (const LibraryEntry& e : lib->entries()) {
    if (!s.group.empty() && e.group != s.group) continue;
    std::vector<const EntryName*> names;
    for (const EntryName& n : e.names)
      if (!only || n.inventory == *only) names.push_back(&n);
    if (only && *only != Inventory::Id && names.empty()) continue;
    if (s.json) {
      ordered_json nj = ordered_json::array();
      for (const EntryName* n : names)
        nj.push_back({{"inventory", name(n->inventory)},
                      {"name", n->name},
                      {"convention", n->bentConvention()}});
      rows.push_back({{"id", e.id}, {"group", e.group}, {"names", std::move(nj)}});
      continue;
    }
    std::string line = e.id;
    line.resize(std::max<std::size_t>(line.size() + 1, 15), ' ');
    std::string group = e.group;
    group.resize(std::max<std::size_t>(group.size() + 1, 14), ' ');
    line += group;
    for (const EntryName* n : names) line += std::string(name(n->inventory)) + ":" + n->name + "  ";
    while (!line.empty() && line.back() == ' ') line.pop_back();
    std::cout << line << '\n';
  }
  if (s.json) print(rows, s.output);
  return kExitOk;
}

int runShow(const ShowSettings& s) {
  const std::optional<HandshapeLibrary> lib = loadLibrary(s.library);
  if (!lib) return kExitBadInput;
  Result<const LibraryEntry*> e = lib->resolve(s.name);
  if (!e) {
    std::cerr << "Error: " << e.error() << '\n';
    return kExitBadInput;
  }
  const std::vector<NameMatch> all = lib->matches(s.name);
  for (const NameMatch& m : all)
    if (m.entry != e.value())
      std::cerr << "note: '" << s.name << "' is also " << name(m.inventory) << ":" << m.name
                << " (entry " << m.entry->id << "); showing " << e.value()->id << '\n';
  if (s.entry) {
    print(toJson(*e.value()), s.output);
    return kExitOk;
  }
  // J and Z: the movement that makes the letter, a handshape-sequence/1.
  if (hasLetterMovement(e.value()->id)) {
    Result<HandshapeSequence> seq = letterMovement(e.value()->id, e.value()->handshape);
    if (!seq) {
      std::cerr << "Error: " << seq.error() << '\n';
      return kExitBadInput;
    }
    print(ordered_json(toJson(seq.value())), s.output);
    return kExitOk;
  }
  Handshape h = e.value()->handshape;
  h.name = e.value()->displayName();
  print(orderedJson(h), s.output);
  return kExitOk;
}

int runCheck(const CheckCommandSettings& s) {
  const std::optional<HandshapeLibrary> lib = loadLibrary(s.library);
  if (!lib) return kExitBadInput;
  const HandModel& model = HandModel::standard();
  struct Item {
    ValidityReport report;
    const LibraryEntry* entry;
  };
  std::vector<Item> items;
  // Keeps the libraries of checked library files alive for the reports.
  std::vector<std::unique_ptr<HandshapeLibrary>> file_libraries;
  std::vector<std::unique_ptr<LibraryEntry>> loose_entries;
  std::vector<std::string> targets = s.targets;
  if (s.all)
    for (const LibraryEntry& e : lib->entries()) targets.push_back("id:" + e.id);
  if (targets.empty()) {
    std::cerr << "Error: nothing to check (give names, files or --all)\n";
    return kExitBadInput;
  }
  for (const std::string& t : targets) {
    if (!isFileTarget(t)) {
      Result<const LibraryEntry*> e = lib->resolve(t);
      if (!e) {
        std::cerr << "Error: " << e.error() << '\n';
        return kExitBadInput;
      }
      items.push_back({checkEntry(model, *lib, *e.value()), e.value()});
      continue;
    }
    Result<std::string> text = readTextFile(t, kMaxLibraryFileBytes, kLibraryFileKind);
    if (!text) {
      loadError(t, text.error());
      return kExitBadInput;
    }
    Result<json> j = parseJsonText(text.value());
    if (!j) {
      loadError(t, j.error());
      return kExitBadInput;
    }
    if (formatOf(j.value()) == kLibraryFormat) {
      const HandshapeLibrary::Source source{displayName(t), text.value()};
      Result<HandshapeLibrary> file_lib = HandshapeLibrary::fromSources({&source, 1});
      if (!file_lib) {
        const std::string& err = file_lib.error();
        loadError(
            t, err.rfind(source.label + ": ", 0) == 0 ? err.substr(source.label.size() + 2) : err);
        return kExitBadInput;
      }
      file_libraries.push_back(std::make_unique<HandshapeLibrary>(std::move(file_lib).value()));
      for (const LibraryEntry& e : file_libraries.back()->entries())
        items.push_back({checkEntry(model, *file_libraries.back(), e), &e});
      continue;
    }
    Result<Handshape> h = handshapeFromJson(j.value());
    if (!h) {
      loadError(t, h.error());
      return kExitBadInput;
    }
    auto entry = std::make_unique<LibraryEntry>();
    entry->id = h.value().name.empty() ? displayName(t) : h.value().name;
    entry->handshape = h.value();
    // Check the right hand: a left hand is its mirror image (collision.h).
    entry->handshape.side = Side::Right;
    items.push_back({checkEntry(model, *lib, *entry, {}, false), entry.get()});
    loose_entries.push_back(std::move(entry));
  }
  bool all_valid = true;
  ordered_json reports = ordered_json::array();
  for (const Item& item : items) {
    all_valid = all_valid && item.report.valid();
    if (s.json)
      reports.push_back(toJson(item.report));
    else
      printReport(item.report, *item.entry);
  }
  if (s.json)
    print(items.size() == 1 ? reports[0] : reports, s.output);
  else if (items.size() > 1) {
    int valid = 0;
    for (const Item& item : items) valid += item.report.valid() ? 1 : 0;
    std::cout << valid << " of " << items.size() << " valid\n";
  }
  return all_valid ? kExitOk : kExitCheckFailed;
}

int runSolve(const SolveSettings& s) {
  Result<std::string> text = readTextFile(s.input, kMaxLibraryFileBytes, kLibraryFileKind);
  if (!text) {
    loadError(s.input, text.error());
    return kExitBadInput;
  }
  Result<json> j = parseJsonText(text.value());
  if (!j) {
    loadError(s.input, j.error());
    return kExitBadInput;
  }
  if (s.in_place && (s.input == "-" || !s.output_file.empty())) {
    std::cerr << "Error: --in-place needs a file input and no --output\n";
    return kExitBadInput;
  }
  ContactSolverSettings settings;
  Result<std::vector<Control>> free = parseControlList(s.free);
  if (!free) {
    std::cerr << "Error: --free: " << free.error() << '\n';
    return kExitBadInput;
  }
  settings.free_controls = free.value();
  if (s.restarts >= 0) settings.restarts = s.restarts;
  const HandModel& model = HandModel::standard();
  bool all_solved = true;
  ordered_json reports = ordered_json::array();
  auto report = [&](const std::string& id, const ContactSolveReport& r) {
    all_solved = all_solved && r.solved;
    if (s.json)
      reports.push_back(solveJson(id, r));
    else
      printSolve(id, r);
  };
  std::string out_text;
  if (formatOf(j.value()) == kLibraryFormat) {
    if (!s.contacts.empty()) {
      std::cerr << "Error: --contact is for handshape/1 files; library entries declare theirs\n";
      return kExitBadInput;
    }
    Result<LibraryFile> file = libraryFileFromJson(j.value());
    if (!file) {
      loadError(s.input, file.error());
      return kExitBadInput;
    }
    bool found = s.entry.empty() || s.reformat;
    for (LibraryEntry& e : file.value().entries) {
      if (s.reformat) break;
      if (!s.entry.empty() && e.id != s.entry) continue;
      found = true;
      // Entries without contacts are solved for their overlaps when --free says what may move.
      if (!e.same_handshape_as.empty()) continue;
      if (e.contacts.empty() && settings.free_controls.empty()) continue;
      const ContactSolveReport r = solveContacts(model, e, settings);
      report(e.id, r);
      if (r.solved) e.handshape.controls = r.controls;
    }
    if (!found) {
      std::cerr << "Error: " << displayName(s.input) << " has no entry '" << s.entry << "'\n";
      return kExitBadInput;
    }
    out_text = formatJson(toJson(file.value()));
  } else {
    Result<Handshape> h = handshapeFromJson(j.value());
    if (!h) {
      loadError(s.input, h.error());
      return kExitBadInput;
    }
    if (s.contacts.empty()) {
      std::cerr << "Error: a handshape/1 file needs --contact siteA:siteB\n";
      return kExitBadInput;
    }
    LibraryEntry e;
    e.id = h.value().name.empty() ? displayName(s.input) : h.value().name;
    e.handshape = h.value();
    for (const std::string& c : s.contacts) {
      const std::size_t colon = c.find(':');
      if (colon == std::string::npos) {
        std::cerr << "Error: --contact " << c << ": expected siteA:siteB\n";
        return kExitBadInput;
      }
      Result<Contact> contact =
          contactFromJson(json{{"a", c.substr(0, colon)}, {"b", c.substr(colon + 1)}}, "--contact");
      if (!contact) {
        std::cerr << "Error: " << contact.error() << '\n';
        return kExitBadInput;
      }
      e.contacts.push_back(contact.value());
    }
    const ContactSolveReport r = solveContacts(model, e, settings);
    report(e.id, r);
    Handshape solved = h.value();
    solved.controls = r.controls;
    out_text = formatJson(orderedJson(solved));
  }
  if (s.json) std::cerr << formatJson(reports);
  const std::string target = s.in_place ? s.input : s.output_file;
  if (target.empty()) {
    std::cout << out_text;
  } else if (Status w = writeFileAtomic(target, out_text); !w) {
    std::cerr << "Error writing " << target << ": " << w.error() << '\n';
    return kExitBadInput;
  }
  return all_solved ? kExitOk : kExitCheckFailed;
}

int runReport(const ReportSettings& s) {
  const std::optional<HandshapeLibrary> lib = loadLibrary(s.library);
  if (!lib) return kExitBadInput;
  const LibraryReport r = libraryReport(HandModel::standard(), *lib);
  if (!s.update_file.empty()) {
    Result<std::string> doc = readTextFile(s.update_file);
    if (!doc) {
      loadError(s.update_file, doc.error());
      return kExitBadInput;
    }
    Result<std::string> updated = updateGeneratedSections(doc.value(), r);
    if (!updated) {
      loadError(s.update_file, updated.error());
      return kExitBadInput;
    }
    if (Status w = writeFileAtomic(s.update_file, updated.value()); !w) {
      std::cerr << "Error writing " << s.update_file << ": " << w.error() << '\n';
      return kExitBadInput;
    }
    return kExitOk;
  }
  for (std::string_view section : reportSectionNames())
    std::cout << "<!-- BEGIN GENERATED: " << section << " -->\n"
              << reportSection(r, section) << "<!-- END GENERATED: " << section << " -->\n\n";
  return kExitOk;
}

void registerLibraryCommands(CLI::App& app, CliContext& context) {
  // The settings outlive this function: CLI11 writes the flags into them
  // during the parse, and the command runs after it (cli_context.h).
  struct State {
    LibrarySource library;
    ListSettings list;
    ShowSettings show;
    CheckCommandSettings check;
    SolveSettings solve;
    ReportSettings report;
  };
  const auto st = std::make_shared<State>();
  auto add_library = [&](CLI::App* cmd) {
    cmd->add_option("--library", st->library.files,
                    "use these handshape-library/1 files instead of the built-in library");
  };
  CLI::App* list_cmd = app.add_subcommand("list", "List the library's handshapes: ids and names");
  list_cmd->add_option(
      "--inventory", st->list.inventory,
      "only names of one inventory: letter, number, asl-lex, slpaa, hamnosys, common");
  list_cmd->add_option("--group", st->list.group,
                       "only one group: alphabet, numbers, phonological");
  list_cmd->add_flag("--json", st->list.json, "print JSON");
  list_cmd->add_flag("--compact", st->list.output.compact, "print one-line JSON");
  add_library(list_cmd);

  CLI::App* show_cmd = app.add_subcommand("show", "Print a library handshape's handshape JSON");
  show_cmd->add_option("name", st->show.name, "a name in any inventory (d, D, asl-lex:d)")
      ->required();
  show_cmd->add_flag("--entry", st->show.entry, "print the whole library entry");
  show_cmd->add_flag("--compact", st->show.output.compact, "print one-line JSON");
  add_library(show_cmd);

  CLI::App* check_cmd = app.add_subcommand(
      "check", "Validity report of handshapes (names or files); exit 3 when one is invalid");
  check_cmd->add_option("targets", st->check.targets, "names, or files (*.json, paths, -)");
  check_cmd->add_flag("--all", st->check.all, "check every entry of the library");
  check_cmd->add_flag("--json", st->check.json, "print the reports as JSON");
  check_cmd->add_flag("--compact", st->check.output.compact, "print one-line JSON");
  add_library(check_cmd);

  CLI::App* solve_cmd = app.add_subcommand(
      "solve", "Adjust controls until the declared contacts hold; exit 3 when they cannot");
  solve_cmd
      ->add_option("file", st->solve.input, "a library file or a handshape/1 file, - for stdin")
      ->default_val("-");
  solve_cmd->add_option("--entry", st->solve.entry, "library file: only this entry id");
  solve_cmd->add_option("--contact", st->solve.contacts, "handshape/1 file: a contact siteA:siteB");
  solve_cmd->add_option("--free", st->solve.free, "controls or digits the solver may change");
  // Each restart is a full solve; the bound keeps a typo from running for hours.
  solve_cmd
      ->add_option("--restarts", st->solve.restarts,
                   "extra starts when the first solve fails (0-1000)")
      ->check(CLI::Range(0, 1000));
  solve_cmd->add_option("--output", st->solve.output_file, "write the solved file here");
  solve_cmd->add_flag("--in-place", st->solve.in_place, "overwrite the input file");
  solve_cmd->add_flag("--json", st->solve.json, "print the solve report as JSON on stderr");
  solve_cmd->add_flag("--reformat", st->solve.reformat,
                      "library file: rewrite it in canonical form without solving");

  CLI::App* report_cmd = app.add_subcommand(
      "report", "Print the generated tables of docs/handshapes.md (inventory, coverage, SLPAA)");
  report_cmd->add_option("--update", st->report.update_file,
                         "rewrite these sections of a Markdown file instead of printing");
  add_library(report_cmd);

  // --library is shared by list, show, check and report.
  auto set = [&context, st](CLI::App* cmd, auto run_it) {
    cmd->callback([&context, st, run_it] {
      context.command = [st, run_it] {
        st->list.library = st->show.library = st->check.library = st->report.library = st->library;
        return run_it(*st);
      };
    });
  };
  set(list_cmd, [](State& s) { return runList(s.list); });
  set(show_cmd, [](State& s) { return runShow(s.show); });
  set(check_cmd, [](State& s) { return runCheck(s.check); });
  set(solve_cmd, [](State& s) { return runSolve(s.solve); });
  set(report_cmd, [](State& s) { return runReport(s.report); });
}

}  // namespace handshape::cli
