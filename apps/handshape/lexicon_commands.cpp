#include "lexicon_commands.h"

#include "handshape/lexicon/lexicon.h"
#include "handshape/lexicon/lexicon_exchange.h"

#include "commands.h"
#include <iostream>
#include <optional>
#include <termios.h>
#include <unistd.h>

namespace handshape::cli {

int runLexiconCopy(const LexiconCopySettings& settings) {
  // Never create the source: a mistyped name must not copy an empty lexicon.
  LexiconResult<Lexicon> from = Lexicon::open({.path = settings.from, .create = false});
  if (!from) {
    std::cerr << "Error: source: " << from.error() << '\n';
    return kExitBadInput;
  }
  LexiconResult<Lexicon> to = Lexicon::open({.path = settings.to});
  if (!to) {
    std::cerr << "Error: target: " << to.error() << '\n';
    return kExitBadInput;
  }
  Lexicon target = std::move(to).value();
  LexiconResult<LexiconCopyReport> copied = copyLexicon(from.value(), target);
  if (!copied) {
    std::cerr << "Error: " << copied.error() << '\n';
    return kExitBadInput;
  }
  std::cout << "Copied " << copied.value().signs << " signs (" << copied.value().revisions
            << " revisions); the target exports the same as the source\n";
  return kExitOk;
}

namespace {

// One line of standard input without its line ending; from a terminal,
// prompted with echo off (the password never appears on screen).
std::optional<std::string> readSecretLine(const char* prompt) {
  const bool tty = ::isatty(STDIN_FILENO) != 0;
  termios saved{};
  if (tty) {
    std::cerr << prompt << std::flush;
    if (::tcgetattr(STDIN_FILENO, &saved) == 0) {
      termios quiet = saved;
      quiet.c_lflag &= ~static_cast<tcflag_t>(ECHO);
      ::tcsetattr(STDIN_FILENO, TCSAFLUSH, &quiet);
    }
  }
  std::string line;
  const bool got = static_cast<bool>(std::getline(std::cin, line));
  if (tty) {
    ::tcsetattr(STDIN_FILENO, TCSAFLUSH, &saved);
    std::cerr << '\n';
  }
  if (!got) return std::nullopt;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

std::optional<std::string> readNewPassword(const std::string& user) {
  const std::string prompt = "New password for " + user + ": ";
  std::optional<std::string> first = readSecretLine(prompt.c_str());
  if (!first) {
    std::cerr << "Error: no password on standard input\n";
    return std::nullopt;
  }
  if (::isatty(STDIN_FILENO) != 0) {
    std::optional<std::string> again = readSecretLine("Again: ");
    if (!again || *again != *first) {
      std::cerr << "Error: the passwords differ\n";
      return std::nullopt;
    }
  }
  return first;
}

void printUser(const User& u) {
  std::cout << u.name << '\t' << name(u.role) << (u.disabled ? "\tdisabled" : "") << '\n';
}

}  // namespace

int runLexiconUser(const LexiconUserSettings& settings) {
  using Action = LexiconUserSettings::Action;
  // Only `add` creates a lexicon (the first admin of a new team lexicon is
  // added before any studio runs); the others must not make an empty one
  // from a mistyped --db.
  LexiconResult<Lexicon> opened =
      Lexicon::open({.path = settings.db, .create = settings.action == Action::Add});
  if (!opened) {
    std::cerr << "Error: " << opened.error() << '\n';
    return kExitBadInput;
  }
  Lexicon lexicon = std::move(opened).value();
  const std::optional<Role> role = roleFromName(settings.role);
  if (!role) {
    std::cerr << "Error: role '" << settings.role << "': expected transcriber, reviewer or admin\n";
    return kExitBadInput;
  }
  LexiconResult<User> changed = LexiconError{LexiconErrorKind::BadInput, "no action"};
  switch (settings.action) {
    case Action::List: {
      LexiconResult<std::vector<User>> all = lexicon.users();
      if (!all) {
        std::cerr << "Error: " << all.error() << '\n';
        return kExitBadInput;
      }
      for (const User& u : all.value()) printUser(u);
      return kExitOk;
    }
    case Action::Add:
    case Action::Password: {
      std::optional<std::string> password = readNewPassword(settings.name);
      if (!password) return kExitBadInput;
      changed = settings.action == Action::Add ? lexicon.createUser(settings.name, *password, *role)
                                               : lexicon.setPassword(settings.name, *password);
      break;
    }
    case Action::Role:
      changed = lexicon.setRole(settings.name, *role);
      break;
    case Action::Disable:
    case Action::Enable:
      changed = lexicon.setDisabled(settings.name, settings.action == Action::Disable);
      break;
  }
  if (!changed) {
    std::cerr << "Error: " << changed.error() << '\n';
    return kExitBadInput;
  }
  printUser(changed.value());
  return kExitOk;
}

}  // namespace handshape::cli
