#pragma once
// Accounts of a team lexicon (docs/studio.md, "Accounts"): users with a role,
// their sign-in sessions, and reviewers' verdicts on revisions. The lexicon
// stores them beside the signs, in the same database, so every studio on one
// PostgreSQL server shares the same users and the same reviews.
//
// Passwords are kept only as libsodium's Argon2id strings
// (crypto_pwhash_str); a session's random token is kept only as its BLAKE2b
// hash, so someone who reads the database can neither sign in as a user nor
// take over a session. Reviews are append-only, like revisions.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace handshape {

/// What a user may do (docs/studio.md, "Accounts"): a transcriber saves
/// signs; a reviewer also reviews revisions; an admin also manages users and
/// imports.
enum class Role { Transcriber, Reviewer, Admin };
std::string_view name(Role role);
/// "transcriber", "reviewer" or "admin"; nullopt for anything else.
std::optional<Role> roleFromName(std::string_view text);
inline bool canReview(Role role) { return role == Role::Reviewer || role == Role::Admin; }

struct User {
  std::int64_t id = 0;
  std::string name;  ///< lower-case ASCII letters, digits, '.', '_', '-'
  Role role = Role::Transcriber;
  std::string created_at;  ///< ISO 8601 UTC, as revision times
  bool disabled = false;   ///< cannot sign in; kept, because reviews name it
};

inline constexpr std::size_t kMaxUserNameBytes = 64;
inline constexpr std::size_t kMinPasswordBytes = 8;
/// Argon2 takes any length; the bound keeps one sign-in from hashing megabytes.
inline constexpr std::size_t kMaxPasswordBytes = 1024;
inline constexpr std::size_t kMaxReviewCommentBytes = 20000;

/// A signed-in user. `token` (the cookie) and `csrf_token` (the header every
/// write repeats) are only known to whoever created or looked up the session;
/// the lexicon stores a hash of `token` and derives `csrf_token` from it.
struct Session {
  std::string token;
  std::string csrf_token;
  User user;
  std::string expires_at;  ///< ISO 8601 UTC
};

enum class Verdict { Approved, ChangesRequested };
std::string_view name(Verdict verdict);
/// "approved" or "changes_requested"; nullopt for anything else.
std::optional<Verdict> verdictFromName(std::string_view text);

/// A reviewer's verdict on one revision of a sign.
struct Review {
  std::int64_t sign_id = 0;
  int revision = 0;
  std::string reviewer;  ///< the reviewer's user name
  Verdict verdict = Verdict::Approved;
  std::string comment;
  std::string created_at;  ///< ISO 8601 UTC
};

/// Argon2id cost (libsodium's crypto_pwhash). Zero means libsodium's
/// "interactive" limits (OPSLIMIT_INTERACTIVE, MEMLIMIT_INTERACTIVE: about
/// 64 MiB and a tenth of a second per sign-in), the default and what a studio
/// uses; tests pass the minimum to stay fast.
struct PasswordHashing {
  std::uint64_t opslimit = 0;
  std::size_t memlimit = 0;
};

}  // namespace handshape
