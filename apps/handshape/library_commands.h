#pragma once
// The handshape library's commands (docs/cli.md, docs/handshapes.md):
//   handshape list    ids and names, filtered by inventory or group
//   handshape show    an entry's handshape JSON
//   handshape check   the validity report; non-zero exit when invalid
//   handshape solve   the contact solver
//   handshape report  the generated tables of docs/handshapes.md
// and the library lookup behind `handshape pose --shape NAME`.
// Exit codes: 0 ok, 1 bad input (commands.h), 3 a check or solve failed.

#include "handshape/core/result.h"
#include "handshape/formats/handshape_json.h"
#include "handshape/formats/handshape_sequence.h"

#include <CLI/CLI.hpp>

#include "commands.h"
#include <optional>
#include <string>
#include <vector>

namespace handshape::cli {

struct CliContext;

/// A handshape was checked and is invalid, or a solve did not meet its contacts.
inline constexpr int kExitCheckFailed = 3;

/// Which library the commands use: the built-in one, or these files instead.
struct LibrarySource {
  std::vector<std::string> files;  ///< "handshape-library/1" files; empty = built-in
};

struct ListSettings {
  LibrarySource library;
  std::string inventory;  ///< only entries with a name in it (asl-lex, slpaa, ...); empty = all
  std::string group;      ///< only this group (alphabet, numbers, phonological); empty = all
  bool json = false;
  OutputSettings output;
};
int runList(const ListSettings& settings);

struct ShowSettings {
  LibrarySource library;
  std::string name;
  bool entry = false;  ///< print the whole library entry instead of its handshape
  OutputSettings output;
};
int runShow(const ShowSettings& settings);

struct CheckCommandSettings {
  LibrarySource library;
  /// Names, or files (a target ending in .json, containing '/', or "-" is a
  /// file): a handshape/1 file is checked against the library without the
  /// distinctness rule; a library file's entries are checked against each other.
  std::vector<std::string> targets;
  bool all = false;  ///< check every entry of the library
  bool json = false;
  OutputSettings output;
};
int runCheck(const CheckCommandSettings& settings);

struct SolveSettings {
  std::string input = "-";  ///< a library file or a handshape/1 file
  std::string entry;        ///< library file: solve only this entry (id); empty = all
  /// handshape/1 input: the contacts, each "siteA:siteB" (e.g. thumb.tip:middle.tip).
  std::vector<std::string> contacts;
  /// Controls the solver may change ("thumb.bend", or a digit: "thumb");
  /// empty = the digits the contacts name.
  std::vector<std::string> free;
  int restarts = -1;        ///< -1 = the solver's default
  std::string output_file;  ///< write the solved file here (atomic); empty = stdout
  bool in_place = false;    ///< overwrite the input file (atomic)
  bool json = false;        ///< print the solve report as JSON on stderr
  bool reformat = false;    ///< library file: only rewrite it in canonical form, solve nothing
  OutputSettings output;
};
int runSolve(const SolveSettings& settings);

struct ReportSettings {
  LibrarySource library;
  /// Rewrite the generated sections of this Markdown file (atomic) instead of
  /// printing them, e.g. docs/handshapes.md.
  std::string update_file;
};
int runReport(const ReportSettings& settings);

/// The handshape a name resolves to (for `pose --shape`); errors are
/// "unknown handshape 'xyz'; did you mean: ..." or a library file's.
Result<Handshape> handshapeByName(const std::string& name, const LibrarySource& library = {});

/// The movement a name's letter is made by (J, Z: animation/
/// letter_movements.h), as a right-hand sequence; nullopt when the name
/// resolves to no entry or to one without a movement.
std::optional<HandshapeSequence> movementByName(std::string_view name,
                                                const LibrarySource& library = {});

/// Registers list, show, check, solve and report on the app (cli_context.h).
void registerLibraryCommands(CLI::App& app, CliContext& context);

}  // namespace handshape::cli
