#pragma once
// `handshape lexicon ...`: whole-lexicon commands (docs/studio.md, "A team
// lexicon").

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace handshape::cli {

struct CliContext;

struct LexiconCopySettings {
  std::string from;  ///< an existing lexicon: an SQLite file or a PostgreSQL database
  std::string to;    ///< an empty (or new) lexicon
};
/// `handshape lexicon copy FROM TO`: every sign with its whole history, ids
/// kept, checked by exporting both. Exit 0, or 1 with the reason (FROM is not
/// a lexicon, TO is not empty, a server cannot be reached); TO is unchanged
/// on failure.
int runLexiconCopy(const LexiconCopySettings& settings);

/// `handshape lexicon user ...` (docs/studio.md, "Accounts"): a lab admin
/// creates the first admin here, before anyone can sign in to the studio.
struct LexiconUserSettings {
  enum class Action { Add, Role, Password, Disable, Enable, List };
  Action action = Action::List;
  std::string db = "handshape-lexicon.sqlite";  ///< as `handshape studio --db`
  std::string name;                             ///< the user (every action but List)
  std::string role = "transcriber";             ///< Add, Role
};
/// Add creates the lexicon if it does not exist; the others need it.
/// Add and Password read the password from standard input: one line, or,
/// from a terminal, typed twice without echo. Exit 0, or 1 with the reason
/// (a taken name, a short password, the last admin, no such user).
int runLexiconUser(const LexiconUserSettings& settings);

/// `handshape lexicon find --db DB --selected-fingers im --spread yes ...`:
/// the current signs whose dominant hand's stored notation has every given
/// feature (docs/notation.md, "In the lexicon"). One line per sign (id,
/// revision, gloss, SiGML names), or with --json the revisions as the
/// studio's API gives them.
struct LexiconFindSettings {
  std::string db = "handshape-lexicon.sqlite";  ///< as `handshape studio --db`
  std::optional<std::string> base_form, thumb, finger_shape, selected_fingers, flexion,
      thumb_position;
  std::optional<std::string> spread, thumb_contact;  ///< "yes" or "no"
  int limit = 50;
  bool include_deleted = false;
  bool json = false;
};
/// Registers `find` under `handshape lexicon` (registerLexiconCommands).
CLI::App* addLexiconFind(CLI::App& lexicon_cmd, LexiconFindSettings& settings);
/// Exit 0 (also when nothing matches), or 1 with the reason (no such
/// lexicon, an unknown feature value, no feature given).
int runLexiconFind(const LexiconFindSettings& settings);

/// Registers lexicon copy, find and user on the app (cli_context.h).
void registerLexiconCommands(CLI::App& app, CliContext& context);

}  // namespace handshape::cli
