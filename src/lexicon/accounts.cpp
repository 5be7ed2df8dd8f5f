// Users, sessions and reviews of a lexicon (accounts.h; docs/studio.md,
// "Accounts"). The rules live here, once for both backends: every statement
// goes through LexiconStore::query, written in SQL both understand.

#include "handshape/lexicon/accounts.h"

#include "handshape/lexicon/lexicon.h"

#include "lexicon_impl.h"
#include "lexicon_store.h"
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <sodium.h>

namespace handshape {

using lexicon_detail::LexiconStatus;
using lexicon_detail::SqlParam;
using lexicon_detail::SqlRow;

std::string_view name(Role role) {
  switch (role) {
    case Role::Transcriber:
      return "transcriber";
    case Role::Reviewer:
      return "reviewer";
    case Role::Admin:
      return "admin";
  }
  return "transcriber";
}

std::optional<Role> roleFromName(std::string_view text) {
  for (Role r : {Role::Transcriber, Role::Reviewer, Role::Admin})
    if (name(r) == text) return r;
  return std::nullopt;
}

std::string_view name(Verdict verdict) {
  return verdict == Verdict::Approved ? "approved" : "changes_requested";
}

std::optional<Verdict> verdictFromName(std::string_view text) {
  for (Verdict v : {Verdict::Approved, Verdict::ChangesRequested})
    if (name(v) == text) return v;
  return std::nullopt;
}

namespace {

LexiconError badInput(std::string message) {
  return {LexiconErrorKind::BadInput, std::move(message)};
}

// One message whatever was wrong, so a failed sign-in does not tell whether
// the name exists.
LexiconError wrongCredentials() {
  return {LexiconErrorKind::Unauthenticated, "wrong user name or password"};
}

LexiconError noSession() {
  return {LexiconErrorKind::Unauthenticated, "not signed in, or the session has expired"};
}

LexiconError corrupt(const std::string& table, const std::string& what) {
  return {LexiconErrorKind::CorruptRow, "lexicon: " + table + " row: " + what};
}

// Folds a user name to lower case and checks it.
LexiconResult<std::string> userName(const std::string& raw) {
  std::string out = raw;
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) {
    return static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c);
  });
  if (out.empty()) return badInput("user name: empty");
  if (out.size() > kMaxUserNameBytes)
    return badInput("user name: longer than " + std::to_string(kMaxUserNameBytes) + " bytes");
  for (char c : out)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-'))
      return badInput("user name '" + raw.substr(0, kMaxUserNameBytes) +
                      "': only letters a-z, digits, '.', '_' and '-'");
  return out;
}

Status checkPassword(const std::string& password) {
  if (password.size() < kMinPasswordBytes)
    return Error{"password: shorter than " + std::to_string(kMinPasswordBytes) + " bytes"};
  if (password.size() > kMaxPasswordBytes)
    return Error{"password: longer than " + std::to_string(kMaxPasswordBytes) + " bytes"};
  return Ok{};
}

// At most this many Argon2id hashes or verifications at once per Lexicon;
// the others wait. Each takes memlimit bytes (64 MiB at the interactive
// cost) while it runs, so a burst of sign-ins to a studio with 32 workers
// would otherwise take 2 GiB (docs/studio.md, "Accounts").
constexpr int kMaxConcurrentHashing = 4;

class HashingSlot {
 public:
  explicit HashingSlot(lexicon_detail::HashingGate& gate) : gate_(gate) {
    std::unique_lock lock(gate_.mutex);
    gate_.done.wait(lock, [&] { return gate_.running < kMaxConcurrentHashing; });
    ++gate_.running;
  }
  HashingSlot(const HashingSlot&) = delete;
  HashingSlot& operator=(const HashingSlot&) = delete;
  ~HashingSlot() {
    {
      std::lock_guard lock(gate_.mutex);
      --gate_.running;
    }
    gate_.done.notify_one();
  }

 private:
  lexicon_detail::HashingGate& gate_;
};

LexiconResult<std::string> hashPassword(lexicon_detail::HashingGate& gate,
                                        const PasswordHashing& cost, const std::string& password) {
  const HashingSlot slot(gate);
  char out[crypto_pwhash_STRBYTES];
  if (crypto_pwhash_str_alg(out, password.data(), password.size(), cost.opslimit, cost.memlimit,
                            crypto_pwhash_ALG_ARGON2ID13) != 0)
    return LexiconError{LexiconErrorKind::Storage,
                        "cannot hash the password (out of memory for Argon2id)"};
  return std::string(out);
}

std::string hex(const unsigned char* bytes, std::size_t n) {
  std::string out(n * 2 + 1, '\0');
  sodium_bin2hex(out.data(), out.size(), bytes, n);
  out.pop_back();
  return out;
}

constexpr std::size_t kTokenBytes = 32;  // 256 bits from libsodium's generator

// What the sessions table stores for a token: its BLAKE2b hash.
std::string tokenHash(const std::string& token) {
  unsigned char h[crypto_generichash_BYTES];
  crypto_generichash(h, sizeof h, reinterpret_cast<const unsigned char*>(token.data()),
                     token.size(), nullptr, 0);
  return hex(h, sizeof h);
}

// The CSRF token of a session: a keyed BLAKE2b of a constant under the
// session token, so it needs no storage and only the token's holder has it.
std::string csrfToken(const std::string& token) {
  static constexpr std::string_view kLabel = "handshape studio csrf";
  unsigned char key[crypto_generichash_KEYBYTES];
  crypto_generichash(key, sizeof key, reinterpret_cast<const unsigned char*>(token.data()),
                     token.size(), nullptr, 0);
  unsigned char h[crypto_generichash_BYTES];
  crypto_generichash(h, sizeof h, reinterpret_cast<const unsigned char*>(kLabel.data()),
                     kLabel.size(), key, sizeof key);
  return hex(h, sizeof h);
}

// Lexicon times ("2026-12-13T01:06:21.324Z") to milliseconds since 1970 and
// back, for session expiry.
std::optional<std::int64_t> timeMs(const std::string& text) {
  if (!isLexiconTime(text)) return std::nullopt;
  std::tm tm{};
  int ms = 0;
  if (std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d.%3dZ", &tm.tm_year, &tm.tm_mon,
                  &tm.tm_mday, &tm.tm_hour, &tm.tm_min, &tm.tm_sec, &ms) != 7)
    return std::nullopt;
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  return static_cast<std::int64_t>(timegm(&tm)) * 1000 + ms;
}

std::string timeText(std::int64_t ms) {
  const std::time_t t = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>(ms % 1000));
  return buffer;
}

constexpr const char* kUserColumns = "id, name, role, created_at, disabled";

LexiconResult<User> decodeUser(const SqlRow& row, std::size_t first = 0) {
  if (row.size() < first + 5) return corrupt("users", "too few columns");
  for (std::size_t c = first; c < first + 5; ++c)
    if (!row[c]) return corrupt("users", "a NULL column");
  User u;
  u.id = std::stoll(*row[first]);
  u.name = *row[first + 1];
  const std::optional<Role> role = roleFromName(*row[first + 2]);
  if (!role)
    return corrupt("users", "id " + *row[first] + ", column role: '" + *row[first + 2] + "'");
  u.role = *role;
  u.created_at = *row[first + 3];
  u.disabled = *row[first + 4] == "1";
  return u;
}

}  // namespace

Status lexicon_detail::initAccounts(const LexiconSettings& settings, PasswordHashing* hashing,
                                    std::int64_t* session_seconds) {
  if (sodium_init() < 0) return Error{"libsodium failed to initialise"};
  hashing->opslimit = settings.password_hashing.opslimit != 0 ? settings.password_hashing.opslimit
                                                              : crypto_pwhash_OPSLIMIT_INTERACTIVE;
  hashing->memlimit = settings.password_hashing.memlimit != 0 ? settings.password_hashing.memlimit
                                                              : crypto_pwhash_MEMLIMIT_INTERACTIVE;
  if (hashing->opslimit < crypto_pwhash_OPSLIMIT_MIN ||
      hashing->memlimit < crypto_pwhash_MEMLIMIT_MIN)
    return Error{"password hashing: below libsodium's minimum Argon2id cost"};
  constexpr std::int64_t kMaxSessionSeconds = 30 * 24 * 3600;
  if (settings.session_seconds < 1 || settings.session_seconds > kMaxSessionSeconds)
    return Error{"session lifetime " + std::to_string(settings.session_seconds) +
                 " s: expected 1.." + std::to_string(kMaxSessionSeconds)};
  *session_seconds = settings.session_seconds;
  return Ok{};
}

LexiconResult<User> Lexicon::createUser(const std::string& raw_name, const std::string& password,
                                        Role role) {
  LexiconResult<std::string> n = userName(raw_name);
  if (!n) return n.failure();
  if (Status s = checkPassword(password); !s) return badInput(s.error());
  LexiconResult<std::string> hash = hashPassword(impl_->hashing_gate, impl_->hashing, password);
  if (!hash) return hash.failure();
  LexiconResult<std::vector<SqlRow>> rows = impl_->store->query(
      std::string("INSERT INTO users (name, password_hash, role, created_at, disabled) "
                  "VALUES (?1, ?2, ?3, ?4, 0) RETURNING ") +
          kUserColumns,
      {n.value(), hash.value(), std::string(name(role)), impl_->clock()},
      "user '" + n.value() + "'");
  if (!rows) return rows.failure();
  if (rows.value().size() != 1) return corrupt("users", "the insert returned no row");
  return decodeUser(rows.value().front());
}

LexiconResult<User> Lexicon::user(const std::string& raw_name) const {
  LexiconResult<std::string> n = userName(raw_name);
  if (!n) return n.failure();
  LexiconResult<std::vector<SqlRow>> rows =
      impl_->store->query(std::string("SELECT ") + kUserColumns + " FROM users WHERE name = ?1",
                          {n.value()}, "reading user");
  if (!rows) return rows.failure();
  if (rows.value().empty())
    return LexiconError{LexiconErrorKind::NotFound, "no user '" + n.value() + "'"};
  return decodeUser(rows.value().front());
}

LexiconResult<std::vector<User>> Lexicon::users() const {
  LexiconResult<std::vector<SqlRow>> rows = impl_->store->query(
      std::string("SELECT ") + kUserColumns + " FROM users ORDER BY name", {}, "reading users");
  if (!rows) return rows.failure();
  std::vector<User> out;
  for (const SqlRow& row : rows.value()) {
    LexiconResult<User> u = decodeUser(row);
    if (!u) return u.failure();
    out.push_back(std::move(u).value());
  }
  return out;
}

namespace {

// Refuses a change that would leave the lexicon without an enabled admin
// (nobody could manage users from the studio any more).
LexiconStatus keepsAnAdmin(lexicon_detail::LexiconStore& store, const User& before,
                           bool stays_admin) {
  if (before.role != Role::Admin || before.disabled || stays_admin) return std::nullopt;
  LexiconResult<std::vector<SqlRow>> count = store.query(
      "SELECT COUNT(*) FROM users WHERE role = 'admin' AND disabled = 0", {}, "counting admins");
  if (!count) return count.failure();
  if (count.value().empty() || !count.value().front()[0] || *count.value().front()[0] == "1")
    return badInput("user '" + before.name +
                    "' is the only enabled admin; make another admin first");
  return std::nullopt;
}

}  // namespace

LexiconResult<User> Lexicon::setRole(const std::string& raw_name, Role role) {
  LexiconResult<User> before = user(raw_name);
  if (!before) return before;
  if (LexiconStatus s = keepsAnAdmin(*impl_->store, before.value(), role == Role::Admin)) return *s;
  LexiconResult<std::vector<SqlRow>> rows = impl_->store->query(
      "UPDATE users SET role = ?2 WHERE id = ?1",
      {std::to_string(before.value().id), std::string(name(role))}, "setting a role");
  if (!rows) return rows.failure();
  return user(before.value().name);
}

LexiconResult<User> Lexicon::setPassword(const std::string& raw_name, const std::string& password) {
  LexiconResult<User> before = user(raw_name);
  if (!before) return before;
  if (Status s = checkPassword(password); !s) return badInput(s.error());
  LexiconResult<std::string> hash = hashPassword(impl_->hashing_gate, impl_->hashing, password);
  if (!hash) return hash.failure();
  LexiconResult<std::vector<SqlRow>> rows =
      impl_->store->query("UPDATE users SET password_hash = ?2 WHERE id = ?1",
                          {std::to_string(before.value().id), hash.value()}, "setting a password");
  if (!rows) return rows.failure();
  // A new password ends every session signed in with the old one.
  LexiconResult<std::vector<SqlRow>> ended =
      impl_->store->query("DELETE FROM sessions WHERE user_id = ?1",
                          {std::to_string(before.value().id)}, "ending sessions");
  if (!ended) return ended.failure();
  return user(before.value().name);
}

LexiconResult<User> Lexicon::setDisabled(const std::string& raw_name, bool disabled) {
  LexiconResult<User> before = user(raw_name);
  if (!before) return before;
  if (disabled)
    if (LexiconStatus s = keepsAnAdmin(*impl_->store, before.value(), false)) return *s;
  LexiconResult<std::vector<SqlRow>> rows = impl_->store->query(
      "UPDATE users SET disabled = ?2 WHERE id = ?1",
      {std::to_string(before.value().id), disabled ? "1" : "0"}, "disabling a user");
  if (!rows) return rows.failure();
  if (disabled) {
    LexiconResult<std::vector<SqlRow>> ended =
        impl_->store->query("DELETE FROM sessions WHERE user_id = ?1",
                            {std::to_string(before.value().id)}, "ending sessions");
    if (!ended) return ended.failure();
  }
  return user(before.value().name);
}

LexiconResult<User> Lexicon::authenticate(const std::string& raw_name,
                                          const std::string& password) const {
  std::call_once(impl_->decoy_once, [this] {
    unsigned char random[16];
    randombytes_buf(random, sizeof random);
    LexiconResult<std::string> h =
        hashPassword(impl_->hashing_gate, impl_->hashing, hex(random, sizeof random));
    if (h) impl_->decoy_hash = h.value();
  });
  LexiconResult<std::string> n = userName(raw_name);
  std::optional<std::string> stored;
  LexiconResult<User> found = LexiconError{LexiconErrorKind::NotFound, ""};
  if (n && password.size() <= kMaxPasswordBytes) {
    LexiconResult<std::vector<SqlRow>> rows = impl_->store->query(
        std::string("SELECT password_hash, ") + kUserColumns + " FROM users WHERE name = ?1",
        {n.value()}, "signing in");
    if (!rows) return rows.failure();
    if (!rows.value().empty()) {
      stored = rows.value().front()[0];
      found = decodeUser(rows.value().front(), 1);
      if (!found) return found;
    }
  }
  // crypto_pwhash_str_verify compares in constant time; the decoy makes an
  // unknown name cost one verification too.
  const std::string& hash = stored ? *stored : impl_->decoy_hash;
  bool match = false;
  if (!hash.empty() && password.size() <= kMaxPasswordBytes) {
    const HashingSlot slot(impl_->hashing_gate);
    match = crypto_pwhash_str_verify(hash.c_str(), password.data(), password.size()) == 0;
  }
  if (!stored || !match || found.value().disabled) return wrongCredentials();
  return found;
}

LexiconResult<Session> Lexicon::createSession(std::int64_t user_id) {
  const std::string now = impl_->clock();
  const std::optional<std::int64_t> now_ms = timeMs(now);
  if (!now_ms) return LexiconError{LexiconErrorKind::Storage, "the clock gave '" + now + "'"};
  const std::string expires = timeText(*now_ms + impl_->session_seconds * 1000);
  LexiconResult<std::vector<SqlRow>> pruned = impl_->store->query(
      "DELETE FROM sessions WHERE expires_at <= ?1", {now}, "removing expired sessions");
  if (!pruned) return pruned.failure();
  LexiconResult<std::vector<SqlRow>> owner =
      impl_->store->query(std::string("SELECT ") + kUserColumns + " FROM users WHERE id = ?1",
                          {std::to_string(user_id)}, "signing in");
  if (!owner) return owner.failure();
  if (owner.value().empty())
    return LexiconError{LexiconErrorKind::NotFound, "no user with id " + std::to_string(user_id)};
  LexiconResult<User> u = decodeUser(owner.value().front());
  if (!u) return u.failure();
  if (u.value().disabled) return wrongCredentials();
  unsigned char random[kTokenBytes];
  randombytes_buf(random, sizeof random);
  Session s;
  s.token = hex(random, sizeof random);
  sodium_memzero(random, sizeof random);
  s.csrf_token = csrfToken(s.token);
  s.user = std::move(u).value();
  s.expires_at = expires;
  LexiconResult<std::vector<SqlRow>> inserted = impl_->store->query(
      "INSERT INTO sessions (token_hash, user_id, created_at, expires_at) VALUES (?1, ?2, ?3, ?4)",
      {tokenHash(s.token), std::to_string(user_id), now, expires}, "creating a session");
  if (!inserted) return inserted.failure();
  return s;
}

LexiconResult<Session> Lexicon::session(const std::string& token) const {
  if (token.size() != kTokenBytes * 2) return noSession();
  LexiconResult<std::vector<SqlRow>> rows = impl_->store->query(
      "SELECT s.expires_at, u.id, u.name, u.role, u.created_at, u.disabled "
      "FROM sessions s JOIN users u ON u.id = s.user_id WHERE s.token_hash = ?1",
      {tokenHash(token)}, "reading a session");
  if (!rows) return rows.failure();
  if (rows.value().empty() || !rows.value().front()[0]) return noSession();
  const std::string& expires = *rows.value().front()[0];
  // Lexicon times compare as text in time order (fixed width, UTC).
  if (expires <= impl_->clock()) return noSession();
  LexiconResult<User> u = decodeUser(rows.value().front(), 1);
  if (!u) return u.failure();
  if (u.value().disabled) return noSession();
  return Session{token, csrfToken(token), std::move(u).value(), expires};
}

LexiconResult<bool> Lexicon::deleteSession(const std::string& token) {
  LexiconResult<std::vector<SqlRow>> rows = impl_->store->query(
      "DELETE FROM sessions WHERE token_hash = ?1", {tokenHash(token)}, "signing out");
  if (!rows) return rows.failure();
  return true;
}

LexiconResult<Review> Lexicon::reviewRevision(std::int64_t sign_id, int number,
                                              const std::string& reviewer, Verdict verdict,
                                              const std::string& comment) {
  if (comment.size() > kMaxReviewCommentBytes)
    return badInput("comment: longer than " + std::to_string(kMaxReviewCommentBytes) + " bytes");
  if (!lexicon_detail::isValidUtf8(comment) || comment.find('\0') != std::string::npos)
    return badInput("comment: not valid UTF-8 text");
  if (verdict == Verdict::ChangesRequested && comment.empty())
    return badInput("comment: asking for changes needs a comment saying which");
  LexiconResult<User> who = user(reviewer);
  if (!who) return who.failure();
  if (who.value().disabled || !canReview(who.value().role))
    return LexiconError{LexiconErrorKind::Forbidden,
                        "user '" + who.value().name + "' (" + std::string(name(who.value().role)) +
                            ") cannot review; reviewers and admins can"};
  LexiconResult<Revision> target = revision(sign_id, number);
  if (!target) return target.failure();
  Review r{sign_id, number, who.value().name, verdict, comment, impl_->clock()};
  LexiconResult<std::vector<SqlRow>> inserted = impl_->store->query(
      "INSERT INTO reviews (sign_id, revision, reviewer_id, verdict, comment, created_at) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
      {std::to_string(sign_id), std::to_string(number), std::to_string(who.value().id),
       std::string(name(verdict)), comment, r.created_at},
      "writing a review");
  if (!inserted) return inserted.failure();
  return r;
}

LexiconResult<std::vector<Review>> Lexicon::reviews(std::int64_t sign_id) const {
  LexiconResult<std::vector<SqlRow>> rows = impl_->store->query(
      "SELECT r.revision, u.name, r.verdict, r.comment, r.created_at FROM reviews r "
      "JOIN users u ON u.id = r.reviewer_id WHERE r.sign_id = ?1 ORDER BY r.revision, r.id",
      {std::to_string(sign_id)}, "reading reviews");
  if (!rows) return rows.failure();
  std::vector<Review> out;
  for (const SqlRow& row : rows.value()) {
    if (row.size() != 5 || !row[0] || !row[1] || !row[2] || !row[3] || !row[4])
      return corrupt("reviews", "a NULL column");
    const std::optional<Verdict> v = verdictFromName(*row[2]);
    if (!v) return corrupt("reviews", "column verdict: '" + *row[2] + "'");
    out.push_back({sign_id, std::stoi(*row[0]), *row[1], *v, *row[3], *row[4]});
  }
  return out;
}

}  // namespace handshape
