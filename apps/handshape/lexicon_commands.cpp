#include "lexicon_commands.h"

#include "handshape/lexicon/lexicon.h"
#include "handshape/lexicon/lexicon_exchange.h"

#include <CLI/CLI.hpp>

#include "cli_context.h"
#include "commands.h"
#include <iostream>
#include <memory>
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

CLI::App* addLexiconFind(CLI::App& lexicon_cmd, LexiconFindSettings& s) {
  CLI::App* cmd = lexicon_cmd.add_subcommand(
      "find", "Find the current signs by notation feature of the dominant hand");
  cmd->add_option("--db", s.db, "the lexicon: an SQLite file or a PostgreSQL URI")
      ->capture_default_str();
  cmd->add_option("--base-form", s.base_form,
                  "HamNoSys base form: fist, flathand, finger23spread, ...");
  cmd->add_option("--thumb", s.thumb, "HamNoSys thumb: default, out, across, open");
  cmd->add_option("--finger-shape", s.finger_shape,
                  "the selected fingers' shape: straight, bent, round, hooked, ...");
  cmd->add_option("--selected-fingers", s.selected_fingers,
                  "ASL-LEX selected fingers: i, im, imrp, t, ...");
  cmd->add_option("--flexion", s.flexion,
                  "ASL-LEX flexion: FullyOpen, Bent, Flat, Curved, FullyClosed, Stacked, Crossed");
  cmd->add_option("--spread", s.spread, "ASL-LEX spread: yes or no")
      ->check(CLI::IsMember({"yes", "no"}));
  cmd->add_option("--thumb-position", s.thumb_position, "ASL-LEX thumb position: Open or Closed");
  cmd->add_option("--thumb-contact", s.thumb_contact, "ASL-LEX thumb contact: yes or no")
      ->check(CLI::IsMember({"yes", "no"}));
  cmd->add_option("--limit", s.limit, "at most this many signs (1..1000)")->capture_default_str();
  cmd->add_flag("--include-deleted", s.include_deleted,
                "also signs whose current revision is a deletion");
  cmd->add_flag("--json", s.json, "print the revisions as JSON");
  return cmd;
}

int runLexiconFind(const LexiconFindSettings& s) {
  LexiconResult<Lexicon> opened = Lexicon::open({.path = s.db, .create = false});
  if (!opened) {
    std::cerr << "Error: " << opened.error() << '\n';
    return kExitBadInput;
  }
  NotationQuery q;
  q.base_form = s.base_form;
  q.thumb = s.thumb;
  q.finger_shape = s.finger_shape;
  q.selected_fingers = s.selected_fingers;
  q.flexion = s.flexion;
  q.thumb_position = s.thumb_position;
  if (s.spread) q.spread = *s.spread == "yes";
  if (s.thumb_contact) q.thumb_contact = *s.thumb_contact == "yes";
  q.limit = s.limit;
  q.include_deleted = s.include_deleted;
  LexiconResult<std::vector<Revision>> found = opened.value().findByNotation(q);
  if (!found) {
    std::cerr << "Error: " << found.error() << '\n';
    return kExitBadInput;
  }
  if (s.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const Revision& r : found.value()) out.push_back(revisionToJson(r));
    std::cout << out.dump(2) << '\n';
    return kExitOk;
  }
  for (const Revision& r : found.value())
    std::cout << r.sign_id << '\t' << r.number << '\t' << r.content.gloss << '\t'
              << r.notation.sigml << '\n';
  return kExitOk;
}

void registerLexiconCommands(CLI::App& app, CliContext& context) {
  // Filled during the parse, read when the command runs (cli_context.h).
  struct State {
    LexiconCopySettings copy;
    LexiconFindSettings find;
    LexiconUserSettings user;
  };
  const auto st = std::make_shared<State>();
  CLI::App* lexicon_cmd = app.add_subcommand("lexicon", "Whole-lexicon operations");
  lexicon_cmd->require_subcommand(1);
  CLI::App* copy_cmd = lexicon_cmd->add_subcommand(
      "copy", "Copy a lexicon with every revision into an empty one (SQLite or PostgreSQL)");
  copy_cmd->add_option("FROM", st->copy.from, "source: a lexicon file or a PostgreSQL URI")
      ->required();
  copy_cmd->add_option("TO", st->copy.to, "target, empty or new: a file or a PostgreSQL URI")
      ->required();
  copy_cmd->callback(
      [&context, st] { context.command = [st] { return runLexiconCopy(st->copy); }; });
  CLI::App* find_cmd = addLexiconFind(*lexicon_cmd, st->find);
  find_cmd->callback(
      [&context, st] { context.command = [st] { return runLexiconFind(st->find); }; });
  // `handshape lexicon user ...`: accounts (docs/studio.md, "Accounts").
  CLI::App* user_cmd =
      lexicon_cmd->add_subcommand("user", "Manage the accounts of a lexicon (studio sign-in)");
  user_cmd->require_subcommand(1);
  using UserAction = LexiconUserSettings::Action;
  LexiconUserSettings& user = st->user;
  auto user_action = [&](const char* name, const char* help, UserAction action, bool named,
                         bool with_role) {
    CLI::App* cmd = user_cmd->add_subcommand(name, help);
    cmd->add_option("--db", user.db, "the lexicon: an SQLite file or a PostgreSQL URI")
        ->capture_default_str();
    if (named) cmd->add_option("NAME", user.name, "the user name")->required();
    if (with_role && action == UserAction::Add)
      cmd->add_option("--role", user.role, "transcriber, reviewer or admin")
          ->check(CLI::IsMember({"transcriber", "reviewer", "admin"}))
          ->capture_default_str();
    if (with_role && action == UserAction::Role)
      cmd->add_option("ROLE", user.role, "transcriber, reviewer or admin")
          ->check(CLI::IsMember({"transcriber", "reviewer", "admin"}))
          ->required();
    cmd->callback([&context, st, action] {
      st->user.action = action;
      context.command = [st] { return runLexiconUser(st->user); };
    });
    return cmd;
  };
  user_action("add", "Add a user; the password is read from standard input", UserAction::Add, true,
              true);
  user_action("role", "Change a user's role", UserAction::Role, true, true);
  user_action("password", "Set a user's password (read from standard input)", UserAction::Password,
              true, false);
  user_action("disable", "Disable a user (no sign-in; its sessions end)", UserAction::Disable, true,
              false);
  user_action("enable", "Enable a disabled user", UserAction::Enable, true, false);
  user_action("list", "List the users with their roles", UserAction::List, false, false);
}

}  // namespace handshape::cli
