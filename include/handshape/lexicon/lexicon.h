#pragma once
// The lexicon: a database of signs transcribed with the studio (the paper's
// application, §4-§5: signers shape a hand and store it in a lexical
// database). Two backends behind the one API (docs/studio.md, "The lexicon"):
// an SQLite file (the default, for one machine) or a PostgreSQL database (a
// team sharing one server), chosen by the location it is opened with.
//
// A sign has many revisions and nothing is ever overwritten: every save
// appends a revision, "current" is the latest, a restore appends a copy of an
// older one, and a delete appends a tombstone (restorable like any other
// revision). Triggers in the schema refuse UPDATE and DELETE on revisions, so
// the rule holds for every client of the database, not just this class.
//
// Every write runs in one transaction: it either lands whole or not at all,
// and "save on top of revision N" cannot interleave with another writer of
// the same sign. Rows are validated when read; a broken row is an error naming
// the table, the row id and the column. A Lexicon is thread-safe. With SQLite
// it holds one connection and serialises its calls; several Lexicon objects
// (threads or processes) can share a file: SQLite's WAL lets readers run
// beside the one writer, and writers wait for each other up to the busy
// timeout. With PostgreSQL it holds a bounded pool of connections, calls run
// side by side, and writers of one sign wait for each other on its row lock.

#include "handshape/formats/handshape_json.h"
#include "handshape/lexicon/accounts.h"
#include "handshape/lexicon/handshape_metric.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace handshape {

/// Why a lexicon operation failed; the server maps each to an HTTP status.
enum class LexiconErrorKind {
  BadInput,    ///< the caller's data is invalid (400)
  NotFound,    ///< no such sign or revision (404)
  Conflict,    ///< the sign changed since the revision the caller edited (409)
  Busy,        ///< another writer held the file or sign, or every pooled connection, too long (503)
  CorruptRow,  ///< a stored row fails validation (500); names table, row id, column
  Storage,     ///< the database failed: disk full, I/O, not a lexicon (500)
  /// PostgreSQL: the server cannot be reached, or the connection to it was
  /// lost mid-call (503: try again; a save retried on top of the same base
  /// revision is refused with 409 if the first one did land).
  Unavailable,
  Unauthenticated,  ///< wrong name or password, or no valid session (401)
  Forbidden,        ///< the user's role does not allow it (403)
};
std::string_view name(LexiconErrorKind kind);

struct LexiconError {
  LexiconErrorKind kind = LexiconErrorKind::Storage;
  std::string message;
};

/// A value or a LexiconError (like Result<T>, with a kind for the caller).
template <class T>
class [[nodiscard]] LexiconResult {
 public:
  LexiconResult(T value) : storage_(std::move(value)) {}             // NOLINT: implicit by design
  LexiconResult(LexiconError error) : storage_(std::move(error)) {}  // NOLINT
  bool ok() const { return storage_.index() == 0; }
  explicit operator bool() const { return ok(); }
  const T& value() const& {
    HANDSHAPE_ASSERT(ok(), "LexiconResult::value() on an error");
    return std::get<0>(storage_);
  }
  /// On a temporary: moves the value out (returned by value, so nothing dangles).
  T value() && {
    HANDSHAPE_ASSERT(ok(), "LexiconResult::value() on an error");
    return std::get<0>(std::move(storage_));
  }
  const LexiconError& failure() const {
    HANDSHAPE_ASSERT(!ok(), "LexiconResult::failure() on a value");
    return std::get<1>(storage_);
  }
  const std::string& error() const { return failure().message; }
  LexiconErrorKind kind() const { return failure().kind; }

 private:
  std::variant<T, LexiconError> storage_;
};

/// What a person transcribes for a sign.
struct SignContent {
  std::string gloss;                      ///< required, 1..kMaxGlossBytes after trimming
  std::string notes;                      ///< free text, optional
  Handshape dominant;                     ///< the dominant hand's handshape
  std::optional<Handshape> non_dominant;  ///< two-handed signs
  std::optional<Handshape> end;           ///< the dominant hand's final handshape, if it changes
  std::string transcriber;                ///< who transcribed it (free text)
  bool operator==(const SignContent& other) const;
};

inline constexpr std::size_t kMaxGlossBytes = 200;
inline constexpr std::size_t kMaxNotesBytes = 20000;
inline constexpr std::size_t kMaxTranscriberBytes = 200;

/// The notation of a revision's dominant hand, as the lexicon stores it: one
/// column each, so that a search by feature is an indexed equality
/// (docs/notation.md, "In the lexicon"). Computed on every write by
/// revisionNotation, never taken from the caller.
struct RevisionNotation {
  std::string hamnosys;          ///< HamNoSys Unicode text (UTF-8, the font's code points)
  std::string sigml;             ///< the SiGML symbol names, space-separated
  std::string base_form;         ///< "fist", "finger23spread", ... (name(BaseForm))
  std::string thumb;             ///< "default", "out", "across", "open" (name(ThumbModifier))
  std::string finger_shape;      ///< the selected fingers' shape: "straight", "bent", ...
  std::string selected_fingers;  ///< ASL-LEX: "i", "im", "imrp", "t", ...
  std::string flexion;           ///< ASL-LEX: FullyOpen, Bent, Flat, Curved, ...
  bool spread = false;           ///< ASL-LEX: the selected fingers are spread
  std::string thumb_position;    ///< ASL-LEX: "Open" or "Closed"
  bool thumb_contact = false;    ///< ASL-LEX: the thumb touches a selected finger
  std::string handconfig;        ///< gestural SiGML's handconfig attributes
  bool operator==(const RevisionNotation&) const = default;
};

/// The one rule for a revision's notation: notate() (notation.h) of the
/// handshape's controls on the standard model, default settings.
RevisionNotation revisionNotation(const Handshape& hand);

/// One stored revision of a sign.
struct Revision {
  std::int64_t sign_id = 0;
  int number = 0;                    ///< 1, 2, ... within the sign
  std::string created_at;            ///< ISO 8601 UTC, e.g. "2026-12-13T00:38:42.123Z"
  bool deleted = false;              ///< a tombstone: the sign is deleted as of this revision
  std::optional<int> restored_from;  ///< the revision number this one copies
  SignContent content;
  /// The dominant hand's notation, computed when the revision was written
  /// (or by migration 4 for older ones); always revisionNotation(dominant).
  RevisionNotation notation;
  /// A two-handed sign's non-dominant hand in notation, computed the same
  /// way (revisionNotation(non_dominant)): its HamNoSys text and SiGML
  /// names only, not searchable. Empty for one-handed signs.
  std::optional<std::string> non_dominant_hamnosys;
  std::optional<std::string> non_dominant_sigml;
};

/// A sign with its whole history, oldest first (export, import).
struct SignHistory {
  std::int64_t sign_id = 0;
  std::vector<Revision> revisions;
};

struct GlossQuery {
  std::string text{};  ///< case-insensitive substring; empty lists every sign
  int limit = 50;      ///< at most this many, 1..1000
  int offset = 0;      ///< for paging
  bool include_deleted = false;
};

/// A search by notation feature: every given field must equal the stored
/// one (RevisionNotation); fields left empty match anything. At least one
/// feature must be given.
struct NotationQuery {
  std::optional<std::string> base_form{};         ///< "finger23spread"
  std::optional<std::string> thumb{};             ///< "default", "out", "across", "open"
  std::optional<std::string> finger_shape{};      ///< "straight", "bent", ...
  std::optional<std::string> selected_fingers{};  ///< "im"
  std::optional<std::string> flexion{};           ///< "FullyOpen", ...
  std::optional<bool> spread{};
  std::optional<std::string> thumb_position{};  ///< "Open", "Closed"
  std::optional<bool> thumb_contact{};
  int limit = 50;  ///< at most this many, 1..1000
  int offset = 0;  ///< for paging
  bool include_deleted = false;
};

struct NearSign {
  Revision revision;    ///< the sign's current revision
  double distance = 0;  ///< by the lexicon's metric (mm for the landmark metric)
};

/// Which backend a location selects (lexiconBackendOf).
enum class LexiconBackend { Sqlite, Postgres };

/// PostgreSQL for a "postgresql://" or "postgres://" URI or a libpq
/// key=value connection string (it starts with a word and '=', e.g.
/// "host=db.lab dbname=signs"); SQLite for anything else, a file path. (A file
/// whose name starts with "word=" is reached as "./word=...".)
LexiconBackend lexiconBackendOf(std::string_view location);
/// The location for messages: a file path as it is; a PostgreSQL connection
/// string as "postgresql host=... port=... dbname=... user=...", without any
/// password.
std::string lexiconDisplayName(std::string_view location);

struct LexiconSettings {
  /// Where the lexicon is: an SQLite file (created if missing) or a
  /// PostgreSQL database (the database must exist; its tables are created).
  /// See lexiconBackendOf.
  std::string path{};
  /// Create and migrate a new lexicon. False: the location must already be a
  /// lexicon (a copy's source is never created by mistyping it).
  bool create = true;
  /// How long a writer waits for another (SQLite's busy timeout; PostgreSQL's
  /// lock_timeout), and for a free pooled connection.
  int busy_timeout_ms = 5000;
  /// PostgreSQL: a statement running longer than this is cancelled (the
  /// server's statement_timeout) and the call gets Busy, so that one stuck
  /// query cannot hold a pooled connection for ever. Every statement the
  /// lexicon runs is one row or one index scan, milliseconds even for large
  /// lexicons (docs/studio.md, "Load"); 0: no limit.
  int statement_timeout_ms = 30000;
  /// PostgreSQL: the most connections this Lexicon opens (1..100). Each
  /// studio process has its own pool; the server's max_connections bounds the
  /// sum.
  int pool_size = 8;
  /// Distance for "signs with this handshape"; default: landmarkMeanDistanceMm.
  HandshapeMetric metric{};
  /// Clock for created_at; default: the system clock (UTC). Tests inject one.
  std::function<std::string()> clock{};
  /// Argon2id cost of new password hashes (accounts.h); default interactive.
  PasswordHashing password_hashing{};
  /// How long a sign-in lasts, seconds (1..30 days): a fixed lifetime from
  /// sign-in, not extended by use.
  std::int64_t session_seconds = 12 * 3600;
};

/// Case folding for gloss search: ASCII, Latin-1, Latin Extended-A, Greek and
/// Cyrillic capitals to lower case, everything else unchanged (UTF-8 in and out).
std::string foldGloss(std::string_view text);

/// True for a revision time as the lexicon writes them: ISO 8601 UTC with
/// milliseconds, "2026-12-13T01:06:21.324Z" (months 01-12, days 01-31, hours
/// 00-23, minutes 00-59, seconds 00-60).
bool isLexiconTime(std::string_view text);
/// Ok if `content` can be saved (a gloss, lengths, UTF-8, finite controls);
/// otherwise the first problem, naming the field. What every write checks.
Status checkSignContent(const SignContent& content);

class Lexicon {
 public:
  /// The schema version this build writes (SQLite's PRAGMA user_version,
  /// PostgreSQL's lexicon_schema table: the migrations match number for number).
  static int schemaVersion();
  /// Opens (creating if needed and allowed) and migrates the lexicon to
  /// schemaVersion(). A lexicon from a newer build, a file that is not a
  /// database, a bad connection string or an unreachable server is an error.
  static LexiconResult<Lexicon> open(const LexiconSettings& settings);

  Lexicon(Lexicon&&) noexcept;
  Lexicon& operator=(Lexicon&&) noexcept;
  ~Lexicon();

  /// A new sign with its first revision.
  LexiconResult<Revision> createSign(const SignContent& content);
  /// Appends a revision. With `base`, fails with Conflict unless `base` is the
  /// sign's current revision number (someone else saved in between).
  LexiconResult<Revision> reviseSign(std::int64_t sign_id, const SignContent& content,
                                     std::optional<int> base = std::nullopt);
  /// Appends a tombstone (a copy of the current content, marked deleted).
  LexiconResult<Revision> deleteSign(std::int64_t sign_id, const std::string& transcriber,
                                     std::optional<int> base = std::nullopt);
  /// Appends a copy of revision `number` (not deleted) as the new current one.
  LexiconResult<Revision> restoreRevision(std::int64_t sign_id, int number,
                                          const std::string& transcriber);

  LexiconResult<Revision> current(std::int64_t sign_id) const;
  LexiconResult<Revision> revision(std::int64_t sign_id, int number) const;
  /// Every revision, oldest first.
  LexiconResult<std::vector<Revision>> history(std::int64_t sign_id) const;
  /// Current revisions whose gloss contains the text, prefix matches first,
  /// then by gloss.
  LexiconResult<std::vector<Revision>> findByGloss(const GlossQuery& query) const;
  /// Current revisions whose dominant hand's notation has every feature the
  /// query gives, by sign id. An unknown feature value is BadInput listing
  /// the known ones.
  LexiconResult<std::vector<Revision>> findByNotation(const NotationQuery& query) const;
  /// The `limit` current (not deleted) signs whose dominant handshape is
  /// nearest to `shape` by the metric, nearest first.
  LexiconResult<std::vector<NearSign>> findByHandshape(const HandshapeControls& shape,
                                                       int limit) const;
  /// Number of signs (deleted ones included), and whether there are none.
  LexiconResult<std::int64_t> signCount() const;

  /// Every sign with every revision, by sign id.
  LexiconResult<std::vector<SignHistory>> exportAll() const;
  /// Whether an import gives the signs new ids or keeps theirs (a copy into
  /// an empty lexicon: links to /api/signs/{id} stay valid).
  enum class Ids { New, Keep };
  /// Adds every sign of `signs` (revision numbers, times, transcribers and
  /// restore links kept) in one transaction: all or nothing. With Ids::Keep an
  /// id that is taken fails the whole import.
  LexiconResult<int> importAll(const std::vector<SignHistory>& signs, Ids ids = Ids::New);

  // ---- accounts (accounts.h; docs/studio.md, "Accounts") ----
  /// A new user. The name is folded to lower case and must be 1..64 of
  /// a-z 0-9 . _ -; the password 8..1024 bytes. A taken name is a Conflict.
  LexiconResult<User> createUser(const std::string& name, const std::string& password, Role role);
  /// NotFound for an unknown name.
  LexiconResult<User> user(const std::string& name) const;
  /// Every user, by name.
  LexiconResult<std::vector<User>> users() const;
  /// Changes a role; refuses (BadInput) to demote the last enabled admin.
  LexiconResult<User> setRole(const std::string& name, Role role);
  LexiconResult<User> setPassword(const std::string& name, const std::string& password);
  /// Disables (no sign-in, sessions end) or enables a user; refuses to
  /// disable the last enabled admin.
  LexiconResult<User> setDisabled(const std::string& name, bool disabled);
  /// The user if the name and password match and the user is enabled; else
  /// Unauthenticated with one message whatever was wrong (an unknown name
  /// costs the same Argon2id verification as a wrong password).
  LexiconResult<User> authenticate(const std::string& name, const std::string& password) const;
  /// A new session for an enabled user, lasting session_seconds. Also
  /// removes expired sessions.
  LexiconResult<Session> createSession(std::int64_t user_id);
  /// The session of a token; Unauthenticated when unknown, expired, or the
  /// user is disabled. The user's role is read afresh.
  LexiconResult<Session> session(const std::string& token) const;
  /// Ends a session (signing out); an unknown token is not an error.
  LexiconResult<bool> deleteSession(const std::string& token);
  /// Appends a verdict on revision `number` of a sign by the user named
  /// `reviewer`; Forbidden unless that user is an enabled reviewer or admin.
  LexiconResult<Review> reviewRevision(std::int64_t sign_id, int number,
                                       const std::string& reviewer, Verdict verdict,
                                       const std::string& comment);
  /// Every review of the sign's revisions, by revision, then oldest first.
  LexiconResult<std::vector<Review>> reviews(std::int64_t sign_id) const;

 private:
  struct Impl;
  explicit Lexicon(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace handshape
