#pragma once
// `handshape lexicon ...`: whole-lexicon commands (docs/studio.md, "A team
// lexicon").

#include <string>

namespace handshape::cli {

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

}  // namespace handshape::cli
