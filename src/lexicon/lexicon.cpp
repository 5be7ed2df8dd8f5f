#include "handshape/lexicon/lexicon.h"

#include "handshape/model/hand_model.h"
#include "handshape/notation/notation.h"

#include "lexicon_impl.h"
#include "lexicon_store.h"
#include "migrations.h"
#include "pg_util.h"
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>

namespace handshape {

using lexicon_detail::LexiconStatus;
using lexicon_detail::setNotation;
using lexicon_detail::StoreWriter;

std::string_view name(LexiconErrorKind kind) {
  switch (kind) {
    case LexiconErrorKind::BadInput:
      return "bad input";
    case LexiconErrorKind::NotFound:
      return "not found";
    case LexiconErrorKind::Conflict:
      return "conflict";
    case LexiconErrorKind::Busy:
      return "busy";
    case LexiconErrorKind::CorruptRow:
      return "corrupt row";
    case LexiconErrorKind::Storage:
      return "storage";
    case LexiconErrorKind::Unavailable:
      return "unavailable";
    case LexiconErrorKind::Unauthenticated:
      return "unauthenticated";
    case LexiconErrorKind::Forbidden:
      return "forbidden";
  }
  return "storage";
}

bool SignContent::operator==(const SignContent& other) const {
  // Orientations compare to rounding: a direction read back from its JSON is
  // normalised again (formats/handshape_json.h).
  auto sameOrientation = [](const std::optional<HandOrientation>& a,
                            const std::optional<HandOrientation>& b) {
    if (a.has_value() != b.has_value()) return false;
    return !a || ((a->fingers - b->fingers).norm() < 1e-12 && (a->palm - b->palm).norm() < 1e-12 &&
                  a->wrist == b->wrist);
  };
  auto same = [&](const Handshape& a, const Handshape& b) {
    return a.name == b.name && a.side == b.side && a.controls == b.controls &&
           sameOrientation(a.orientation, b.orientation);
  };
  auto sameOptional = [&](const std::optional<Handshape>& a, const std::optional<Handshape>& b) {
    return a.has_value() == b.has_value() && (!a || same(*a, *b));
  };
  return gloss == other.gloss && notes == other.notes && transcriber == other.transcriber &&
         same(dominant, other.dominant) && sameOptional(non_dominant, other.non_dominant) &&
         sameOptional(end, other.end);
}

namespace {

// Appends the UTF-8 encoding of a code point.
void appendUtf8(std::string& out, char32_t c) {
  if (c < 0x80) {
    out += static_cast<char>(c);
  } else if (c < 0x800) {
    out += static_cast<char>(0xC0 | (c >> 6));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    out += static_cast<char>(0xE0 | (c >> 12));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (c >> 18));
    out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  }
}

// Decodes one UTF-8 sequence at text[i]; returns its length, 0 if invalid.
std::size_t decodeUtf8(std::string_view text, std::size_t i, char32_t* out) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(text[i + k]); };
  const unsigned char c0 = b(0);
  std::size_t len = c0 < 0x80         ? 1
                    : (c0 >> 5) == 6  ? 2
                    : (c0 >> 4) == 14 ? 3
                    : (c0 >> 3) == 30 ? 4
                                      : 0;
  if (len == 0 || i + len > text.size()) return 0;
  char32_t c = len == 1 ? c0 : len == 2 ? (c0 & 0x1F) : len == 3 ? (c0 & 0x0F) : (c0 & 0x07);
  for (std::size_t k = 1; k < len; ++k) {
    if ((b(k) & 0xC0) != 0x80) return 0;
    c = (c << 6) | (b(k) & 0x3F);
  }
  // Overlong forms, surrogates and values past U+10FFFF are invalid.
  static constexpr char32_t kMin[5] = {0, 0, 0x80, 0x800, 0x10000};
  if (c < kMin[len] || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) return 0;
  *out = c;
  return len;
}

}  // namespace

bool lexicon_detail::isValidUtf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    char32_t c;
    const std::size_t n = decodeUtf8(text, i, &c);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

namespace {

using lexicon_detail::isValidUtf8;

char32_t foldCodePoint(char32_t c) {
  if (c >= 'A' && c <= 'Z') return c + 32;
  if (c >= 0xC0 && c <= 0xDE && c != 0xD7) return c + 32;    // Latin-1 capitals (not ×)
  if (c >= 0x100 && c <= 0x137 && c % 2 == 0) return c + 1;  // Latin Extended-A pairs
  if (c >= 0x139 && c <= 0x148 && c % 2 == 1) return c + 1;
  if (c >= 0x14A && c <= 0x177 && c % 2 == 0) return c + 1;
  if (c == 0x178) return 0xFF;
  if (c >= 0x179 && c <= 0x17E && c % 2 == 1) return c + 1;
  if (c >= 0x391 && c <= 0x3AB && c != 0x3A2) return c + 32;  // Greek
  if (c >= 0x410 && c <= 0x42F) return c + 32;                // Cyrillic
  if (c >= 0x400 && c <= 0x40F) return c + 80;
  return c;
}

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(first, last - first + 1));
}

std::string systemClock() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()) % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>(ms.count()));
  return buffer;
}

LexiconError badInput(std::string message) {
  return {LexiconErrorKind::BadInput, std::move(message)};
}

Status checkText(std::string_view field, std::string_view value, std::size_t max_bytes) {
  if (value.size() > max_bytes)
    return Error{std::string(field) + ": longer than " + std::to_string(max_bytes) + " bytes"};
  if (!isValidUtf8(value)) return Error{std::string(field) + ": not valid UTF-8"};
  if (value.find('\0') != std::string_view::npos)
    return Error{std::string(field) + ": contains a NUL character"};
  return Ok{};
}

Status checkHandshape(std::string_view field, const Handshape& h) {
  if (Status s = checkText(std::string(field) + ".name", h.name, kMaxGlossBytes); !s) return s;
  for (int i = 0; i < kControlCount; ++i) {
    const auto c = static_cast<Control>(i);
    if (!std::isfinite(get(h.controls, c)))
      return Error{std::string(field) + "." + std::string(name(c)) + ": not a finite number"};
  }
  return Ok{};
}

// Checks and normalises (trims the gloss) content before it is written.
Result<SignContent> normalise(const SignContent& content) {
  SignContent c = content;
  c.gloss = trim(content.gloss);
  if (c.gloss.empty()) return Error{"gloss: must not be empty"};
  if (Status s = checkText("gloss", c.gloss, kMaxGlossBytes); !s) return Error{s.error()};
  if (Status s = checkText("notes", c.notes, kMaxNotesBytes); !s) return Error{s.error()};
  if (Status s = checkText("transcriber", c.transcriber, kMaxTranscriberBytes); !s)
    return Error{s.error()};
  if (Status s = checkHandshape("dominant", c.dominant); !s) return Error{s.error()};
  if (c.non_dominant)
    if (Status s = checkHandshape("non_dominant", *c.non_dominant); !s) return Error{s.error()};
  if (c.end)
    if (Status s = checkHandshape("end", *c.end); !s) return Error{s.error()};
  return c;
}

}  // namespace

std::string foldGloss(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    char32_t c;
    const std::size_t n = decodeUtf8(text, i, &c);
    if (n == 0) {  // not UTF-8: keep the byte as it is
      out += text[i++];
      continue;
    }
    appendUtf8(out, foldCodePoint(c));
    i += n;
  }
  return out;
}

LexiconBackend lexiconBackendOf(std::string_view location) {
  if (location.starts_with("postgresql://") || location.starts_with("postgres://"))
    return LexiconBackend::Postgres;
  // libpq's key=value form: a keyword (letters and '_') then '=', spaces allowed.
  std::size_t i = location.find_first_not_of(" \t");
  if (i == std::string_view::npos) return LexiconBackend::Sqlite;
  const std::size_t word = i;
  while (i < location.size() &&
         (std::isalpha(static_cast<unsigned char>(location[i])) || location[i] == '_'))
    ++i;
  if (i == word) return LexiconBackend::Sqlite;
  i = location.find_first_not_of(" \t", i);
  return i != std::string_view::npos && location[i] == '=' ? LexiconBackend::Postgres
                                                           : LexiconBackend::Sqlite;
}

std::string lexiconDisplayName(std::string_view location) {
  if (lexiconBackendOf(location) == LexiconBackend::Sqlite) return std::string(location);
  const std::string name = lexicon_detail::pgDescribe(std::string(location));
  return name.empty() ? "a PostgreSQL connection string that does not parse" : name;
}

LexiconResult<Revision> lexicon_detail::decodeRevision(const RowView& s, const std::string& where) {
  const std::int64_t row = s.integer(0).value_or(0);
  auto corrupt = [&](const char* column, const std::string& what) {
    return LexiconError{LexiconErrorKind::CorruptRow, "lexicon " + where + ": revisions row " +
                                                          std::to_string(row) + ", column " +
                                                          column + ": " + what};
  };
  Revision r;
  const std::optional<std::int64_t> sign_id = s.integer(1);
  if (!sign_id) return corrupt("sign_id", "expected an integer");
  r.sign_id = *sign_id;
  const std::optional<std::int64_t> number = s.integer(2);
  if (!number || *number < 1 || *number > 1'000'000'000)
    return corrupt("number", "expected a revision number >= 1");
  r.number = static_cast<int>(*number);
  const char* text_columns[] = {"created_at", "transcriber", "gloss", "notes"};
  std::string* text_fields[] = {&r.created_at, &r.content.transcriber, &r.content.gloss,
                                &r.content.notes};
  for (int c = 3; c <= 6; ++c) {
    std::optional<std::string> t = s.text(c);
    if (!t) return corrupt(text_columns[c - 3], "expected text");
    if (!isValidUtf8(*t)) return corrupt(text_columns[c - 3], "not valid UTF-8");
    *text_fields[c - 3] = std::move(*t);
  }
  const std::optional<std::int64_t> deleted = s.integer(7);
  if (!deleted || (*deleted != 0 && *deleted != 1)) return corrupt("deleted", "expected 0 or 1");
  r.deleted = *deleted == 1;
  auto shape = [&](int column, std::optional<Handshape>* out) -> Status {
    if (s.isNull(column)) return Ok{};
    std::optional<std::string> t = s.text(column);
    if (!t) return Error{"expected handshape/1 JSON text"};
    Result<Handshape> h = parseHandshape(*t);
    if (!h) return Error{h.error()};
    *out = std::move(h).value();
    return Ok{};
  };
  std::optional<Handshape> dominant;
  if (s.isNull(8)) return corrupt("dominant", "missing");
  if (Status st = shape(8, &dominant); !st) return corrupt("dominant", st.error());
  r.content.dominant = std::move(*dominant);
  if (Status st = shape(9, &r.content.non_dominant); !st)
    return corrupt("non_dominant", st.error());
  if (Status st = shape(10, &r.content.end); !st) return corrupt("end_shape", st.error());
  if (!s.isNull(11)) {
    const std::optional<std::int64_t> from = s.integer(11);
    if (!from || *from < 1 || *from >= r.number)
      return corrupt("restored_from", "expected an earlier revision number");
    r.restored_from = static_cast<int>(*from);
  }
  // Migration 4's notation: text columns, and two 0/1 integers.
  std::string* notation_text[] = {&r.notation.hamnosys,       &r.notation.sigml,
                                  &r.notation.base_form,      &r.notation.thumb,
                                  &r.notation.finger_shape,   &r.notation.selected_fingers,
                                  &r.notation.flexion,        nullptr,
                                  &r.notation.thumb_position, nullptr,
                                  &r.notation.handconfig};
  bool* notation_flag[] = {nullptr, nullptr,
                           nullptr, nullptr,
                           nullptr, nullptr,
                           nullptr, &r.notation.spread,
                           nullptr, &r.notation.thumb_contact,
                           nullptr};
  for (std::size_t k = 0; k < kNotationColumns.size(); ++k) {
    const int column = 12 + static_cast<int>(k);
    if (s.isNull(column)) return corrupt(kNotationColumns[k], "missing (migration 4 computes it)");
    if (notation_flag[k]) {
      const std::optional<std::int64_t> v = s.integer(column);
      if (!v || (*v != 0 && *v != 1)) return corrupt(kNotationColumns[k], "expected 0 or 1");
      *notation_flag[k] = *v == 1;
    } else {
      std::optional<std::string> t = s.text(column);
      if (!t) return corrupt(kNotationColumns[k], "expected text");
      if (!isValidUtf8(*t)) return corrupt(kNotationColumns[k], "not valid UTF-8");
      *notation_text[k] = std::move(*t);
    }
  }
  // The non-dominant hand's text: NULL for one-handed signs.
  const char* nd_columns[] = {"notation_non_dominant_hamnosys", "notation_non_dominant_sigml"};
  std::optional<std::string>* nd_fields[] = {&r.non_dominant_hamnosys, &r.non_dominant_sigml};
  for (int k = 0; k < 2; ++k) {
    if (s.isNull(23 + k)) continue;
    std::optional<std::string> t = s.text(23 + k);
    if (!t) return corrupt(nd_columns[k], "expected text");
    if (!isValidUtf8(*t)) return corrupt(nd_columns[k], "not valid UTF-8");
    *nd_fields[k] = std::move(*t);
  }
  if (r.non_dominant_hamnosys.has_value() != r.content.non_dominant.has_value() ||
      r.non_dominant_sigml.has_value() != r.content.non_dominant.has_value())
    return corrupt("notation_non_dominant_sigml", "present exactly when non_dominant is");
  return r;
}

RevisionNotation revisionNotation(const Handshape& hand) {
  const Notation n = notate(HandModel::standard(), hand.controls);
  RevisionNotation out;
  out.hamnosys = hamNoSysText(n.hamnosys);
  for (std::string_view symbol : symbols(n.hamnosys)) {
    if (!out.sigml.empty()) out.sigml += ' ';
    out.sigml += symbol;
  }
  out.base_form = std::string(name(n.hamnosys.base));
  out.thumb = std::string(name(n.hamnosys.thumb));
  out.finger_shape = std::string(name(n.hamnosys.fingers));
  out.selected_fingers = n.asl_lex.selected_fingers;
  out.flexion = n.asl_lex.flexion;
  out.spread = n.asl_lex.spread;
  out.thumb_position = n.asl_lex.thumb_position;
  out.thumb_contact = n.asl_lex.thumb_contact;
  out.handconfig = handConfigText(n.handconfig);
  return out;
}

void lexicon_detail::setNotation(Revision& r) {
  r.notation = revisionNotation(r.content.dominant);
  r.non_dominant_hamnosys.reset();
  r.non_dominant_sigml.reset();
  if (r.content.non_dominant) {
    RevisionNotation nd = revisionNotation(*r.content.non_dominant);
    r.non_dominant_hamnosys = std::move(nd.hamnosys);
    r.non_dominant_sigml = std::move(nd.sigml);
  }
}

std::array<std::string, 11> lexicon_detail::notationValues(const RevisionNotation& n) {
  return {n.hamnosys,       n.sigml,
          n.base_form,      n.thumb,
          n.finger_shape,   n.selected_fingers,
          n.flexion,        n.spread ? "1" : "0",
          n.thumb_position, n.thumb_contact ? "1" : "0",
          n.handconfig};
}

int Lexicon::schemaVersion() { return lexicon_detail::latestSchemaVersion(); }

Lexicon::Lexicon(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Lexicon::Lexicon(Lexicon&&) noexcept = default;
Lexicon& Lexicon::operator=(Lexicon&&) noexcept = default;
Lexicon::~Lexicon() = default;

LexiconResult<Lexicon> Lexicon::open(const LexiconSettings& settings) {
  if (settings.pool_size < 1 || settings.pool_size > 100)
    return LexiconError{LexiconErrorKind::BadInput, "lexicon: pool size " +
                                                        std::to_string(settings.pool_size) +
                                                        ": expected 1..100 connections"};
  if (settings.statement_timeout_ms < 0)
    return LexiconError{LexiconErrorKind::BadInput,
                        "lexicon: statement timeout " +
                            std::to_string(settings.statement_timeout_ms) +
                            " ms: expected 0 (no limit) or more"};
  const lexicon_detail::StoreOptions options{.create = settings.create,
                                             .busy_timeout_ms = settings.busy_timeout_ms,
                                             .pool_size = settings.pool_size,
                                             .statement_timeout_ms = settings.statement_timeout_ms};
  LexiconResult<std::unique_ptr<lexicon_detail::LexiconStore>> store =
      lexiconBackendOf(settings.path) == LexiconBackend::Postgres
          ? lexicon_detail::openPostgresStore(settings.path, options)
          : lexicon_detail::openSqliteStore(settings.path, options);
  if (!store) return store.failure();
  auto impl = std::make_unique<Impl>();
  impl->store = std::move(store).value();
  impl->metric = settings.metric ? settings.metric : HandshapeMetric(landmarkMeanDistanceMm);
  impl->clock = settings.clock ? settings.clock : std::function<std::string()>(systemClock);
  if (Status s = lexicon_detail::initAccounts(settings, &impl->hashing, &impl->session_seconds); !s)
    return LexiconError{LexiconErrorKind::BadInput, "lexicon: " + s.error()};
  return Lexicon(std::move(impl));
}

namespace {

LexiconError conflict(std::int64_t sign_id, int base, int current) {
  return {LexiconErrorKind::Conflict,
          "sign " + std::to_string(sign_id) + " was saved by someone else: you edited revision " +
              std::to_string(base) + ", the current one is " + std::to_string(current)};
}

// Runs a write that produces one revision.
LexiconResult<Revision> writeRevision(
    lexicon_detail::LexiconStore& store,
    const std::function<LexiconResult<Revision>(StoreWriter&)>& work) {
  std::optional<Revision> out;
  LexiconStatus status = store.write([&](StoreWriter& w) -> LexiconStatus {
    LexiconResult<Revision> r = work(w);
    if (!r) return r.failure();
    Revision revision = std::move(r).value();
    // The one rule: the stored notation is computed here, from the controls.
    setNotation(revision);
    if (LexiconStatus s = w.insertRevision(revision)) return s;
    out = std::move(revision);
    return std::nullopt;
  });
  if (status) return *status;
  return std::move(*out);
}

}  // namespace

LexiconResult<Revision> Lexicon::createSign(const SignContent& content) {
  Result<SignContent> c = normalise(content);
  if (!c) return badInput(c.error());
  return writeRevision(*impl_->store, [&](StoreWriter& w) -> LexiconResult<Revision> {
    Revision r;
    r.created_at = impl_->clock();
    LexiconResult<std::int64_t> id = w.insertSign(r.created_at, std::nullopt);
    if (!id) return id.failure();
    r.sign_id = id.value();
    r.number = 1;
    r.content = c.value();
    return r;
  });
}

LexiconResult<Revision> Lexicon::reviseSign(std::int64_t sign_id, const SignContent& content,
                                            std::optional<int> base) {
  Result<SignContent> c = normalise(content);
  if (!c) return badInput(c.error());
  return writeRevision(*impl_->store, [&](StoreWriter& w) -> LexiconResult<Revision> {
    LexiconResult<Revision> last = w.latestForUpdate(sign_id);
    if (!last) return last;
    if (base && *base != last.value().number) return conflict(sign_id, *base, last.value().number);
    Revision r;
    r.sign_id = sign_id;
    r.number = last.value().number + 1;
    r.created_at = impl_->clock();
    r.content = c.value();
    return r;
  });
}

LexiconResult<Revision> Lexicon::deleteSign(std::int64_t sign_id, const std::string& transcriber,
                                            std::optional<int> base) {
  if (Status s = checkText("transcriber", transcriber, kMaxTranscriberBytes); !s)
    return badInput(s.error());
  return writeRevision(*impl_->store, [&](StoreWriter& w) -> LexiconResult<Revision> {
    LexiconResult<Revision> last = w.latestForUpdate(sign_id);
    if (!last) return last;
    if (base && *base != last.value().number) return conflict(sign_id, *base, last.value().number);
    if (last.value().deleted)
      return LexiconError{LexiconErrorKind::Conflict,
                          "sign " + std::to_string(sign_id) + " is already deleted"};
    Revision r = std::move(last).value();
    r.number += 1;
    r.created_at = impl_->clock();
    r.deleted = true;
    r.restored_from.reset();
    r.content.transcriber = transcriber;
    return r;
  });
}

LexiconResult<Revision> Lexicon::restoreRevision(std::int64_t sign_id, int number,
                                                 const std::string& transcriber) {
  if (Status s = checkText("transcriber", transcriber, kMaxTranscriberBytes); !s)
    return badInput(s.error());
  return writeRevision(*impl_->store, [&](StoreWriter& w) -> LexiconResult<Revision> {
    LexiconResult<Revision> last = w.latestForUpdate(sign_id);
    if (!last) return last;
    LexiconResult<Revision> old = w.revision(sign_id, number);
    if (!old) return old;
    Revision r = std::move(old).value();
    r.number = last.value().number + 1;
    r.created_at = impl_->clock();
    r.deleted = false;
    r.restored_from = number;
    r.content.transcriber = transcriber;
    return r;
  });
}

LexiconResult<Revision> Lexicon::current(std::int64_t sign_id) const {
  return impl_->store->latest(sign_id);
}

LexiconResult<Revision> Lexicon::revision(std::int64_t sign_id, int number) const {
  return impl_->store->revision(sign_id, number);
}

LexiconResult<std::vector<Revision>> Lexicon::history(std::int64_t sign_id) const {
  LexiconResult<std::vector<Revision>> rows = impl_->store->history(sign_id);
  if (rows && rows.value().empty())
    return LexiconError{LexiconErrorKind::NotFound, "no sign " + std::to_string(sign_id)};
  return rows;
}

LexiconResult<std::vector<Revision>> Lexicon::findByGloss(const GlossQuery& query) const {
  if (query.limit < 1 || query.limit > 1000) return badInput("limit: expected 1..1000");
  if (query.offset < 0) return badInput("offset: expected >= 0");
  if (Status s = checkText("gloss query", query.text, kMaxGlossBytes); !s)
    return badInput(s.error());
  return impl_->store->findByGlossKey(foldGloss(trim(query.text)), query.include_deleted,
                                      query.limit, query.offset);
}

LexiconResult<std::vector<NearSign>> Lexicon::findByHandshape(const HandshapeControls& shape,
                                                              int limit) const {
  if (limit < 1 || limit > 1000) return badInput("limit: expected 1..1000");
  for (int i = 0; i < kControlCount; ++i)
    if (!std::isfinite(get(shape, static_cast<Control>(i))))
      return badInput(std::string(name(static_cast<Control>(i))) + ": not a finite number");
  LexiconResult<std::vector<Revision>> rows = impl_->store->currentSigns();
  if (!rows) return rows.failure();
  // A linear scan: a forward-kinematics distance is about a microsecond, so
  // even 10^4 signs take milliseconds, and any metric can be plugged in.
  std::vector<NearSign> near;
  near.reserve(rows.value().size());
  for (const Revision& r : rows.value())
    near.push_back({r, impl_->metric(shape, r.content.dominant.controls)});
  const auto count = std::min<std::size_t>(near.size(), static_cast<std::size_t>(limit));
  std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(count), near.end(),
                    [](const NearSign& a, const NearSign& b) {
                      return a.distance < b.distance ||
                             (a.distance == b.distance && a.revision.sign_id < b.revision.sign_id);
                    });
  near.resize(count);
  return near;
}

namespace {

// The values each notation feature can take: a typo is an error naming
// them, not an empty result (docs/notation.md, "In the lexicon").
Status checkFeature(std::string_view field, const std::string& value,
                    const std::vector<std::string>& known) {
  if (std::find(known.begin(), known.end(), value) != known.end()) return Ok{};
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  return Error{std::string(field) + ": unknown value '" + value + "' (expected one of " + list +
               ")"};
}

std::vector<std::string> baseFormNames() {
  std::vector<std::string> out;
  for (int i = 0; i < kBaseFormCount; ++i) out.emplace_back(name(static_cast<BaseForm>(i)));
  return out;
}

}  // namespace

LexiconResult<std::vector<Revision>> Lexicon::findByNotation(const NotationQuery& q) const {
  if (q.limit < 1 || q.limit > 1000) return badInput("limit: expected 1..1000");
  if (q.offset < 0) return badInput("offset: expected >= 0");
  std::vector<lexicon_detail::NotationFilter> filters;
  auto text = [&](const char* field, const char* column, const std::optional<std::string>& value,
                  const std::vector<std::string>& known) -> Status {
    if (!value) return Ok{};
    if (!known.empty())
      if (Status s = checkFeature(field, *value, known); !s) return s;
    if (Status s = checkText(field, *value, kMaxGlossBytes); !s) return s;
    filters.push_back({column, *value});
    return Ok{};
  };
  auto flag = [&](const char* column, const std::optional<bool>& value) {
    if (value) filters.push_back({column, *value ? "1" : "0"});
  };
  std::vector<std::string> thumbs, shapes;
  for (ThumbModifier t :
       {ThumbModifier::None, ThumbModifier::Out, ThumbModifier::Across, ThumbModifier::Open})
    thumbs.emplace_back(name(t));
  for (int i = 0; i <= static_cast<int>(FingerShape::Closed); ++i)
    shapes.emplace_back(name(static_cast<FingerShape>(i)));
  // Selected fingers are any subset in ASL-LEX's letters; not listed.
  const std::vector<std::string> flexions = {"FullyOpen",   "Bent",    "Flat",   "Curved",
                                             "FullyClosed", "Stacked", "Crossed"};
  for (Status s :
       {text("base_form", "notation_base", q.base_form, baseFormNames()),
        text("thumb", "notation_thumb", q.thumb, thumbs),
        text("finger_shape", "notation_finger_shape", q.finger_shape, shapes),
        text("selected_fingers", "notation_selected", q.selected_fingers, {}),
        text("flexion", "notation_flexion", q.flexion, flexions),
        text("thumb_position", "notation_thumb_position", q.thumb_position, {"Open", "Closed"})})
    if (!s) return badInput(s.error());
  flag("notation_spread", q.spread);
  flag("notation_thumb_contact", q.thumb_contact);
  if (filters.empty()) return badInput("notation search: give at least one feature");
  return impl_->store->findByNotation(filters, q.include_deleted, q.limit, q.offset);
}

LexiconResult<std::int64_t> Lexicon::signCount() const { return impl_->store->signCount(); }

LexiconResult<std::vector<SignHistory>> Lexicon::exportAll() const {
  LexiconResult<std::vector<Revision>> rows = impl_->store->allRevisions();
  if (!rows) return rows.failure();
  std::vector<SignHistory> out;
  for (const Revision& r : rows.value()) {
    if (out.empty() || out.back().sign_id != r.sign_id) out.push_back({r.sign_id, {}});
    out.back().revisions.push_back(r);
  }
  return out;
}

LexiconResult<int> Lexicon::importAll(const std::vector<SignHistory>& signs, Ids ids) {
  // Check everything first: the transaction below should only fail on storage.
  std::vector<std::vector<Revision>> checked;
  checked.reserve(signs.size());
  for (std::size_t i = 0; i < signs.size(); ++i) {
    const std::string where = "signs[" + std::to_string(i) + "]";
    if (signs[i].revisions.empty()) return badInput(where + ": has no revisions");
    if (ids == Ids::Keep && signs[i].sign_id < 1)
      return badInput(where + ": id " + std::to_string(signs[i].sign_id) + ": expected >= 1");
    std::vector<Revision> revisions;
    for (std::size_t k = 0; k < signs[i].revisions.size(); ++k) {
      const Revision& r = signs[i].revisions[k];
      const std::string at = where + ".revisions[" + std::to_string(k) + "]";
      if (r.number != static_cast<int>(k) + 1)
        return badInput(at + ": revision " + std::to_string(r.number) + ", expected " +
                        std::to_string(k + 1) + " (revisions are numbered 1, 2, ... in order)");
      if (r.restored_from && (*r.restored_from < 1 || *r.restored_from >= r.number))
        return badInput(at + ": restored_from must name an earlier revision");
      if (!isLexiconTime(r.created_at))
        return badInput(at + ": created_at: expected an ISO 8601 UTC time like " +
                        "2026-12-13T01:06:21.324Z");
      Result<SignContent> c = normalise(r.content);
      if (!c) return badInput(at + ": " + c.error());
      Revision copy = r;
      copy.content = std::move(c).value();
      // An import's notation is recomputed, never trusted (docs/file_formats.md).
      setNotation(copy);
      revisions.push_back(std::move(copy));
    }
    checked.push_back(std::move(revisions));
  }
  LexiconStatus status = impl_->store->write([&](StoreWriter& w) -> LexiconStatus {
    for (std::size_t i = 0; i < checked.size(); ++i) {
      LexiconResult<std::int64_t> id =
          w.insertSign(checked[i].front().created_at,
                       ids == Ids::Keep ? std::optional(signs[i].sign_id) : std::nullopt);
      if (!id) return id.failure();
      for (const Revision& r : checked[i]) {
        Revision copy = r;
        copy.sign_id = id.value();
        if (LexiconStatus s = w.insertRevision(copy)) return s;
      }
    }
    return std::nullopt;
  });
  if (status) return *status;
  return static_cast<int>(checked.size());
}

bool isLexiconTime(std::string_view t) {
  // YYYY-MM-DDTHH:MM:SS.mmmZ
  if (t.size() != 24) return false;
  for (std::size_t i : {4u, 7u})
    if (t[i] != '-') return false;
  if (t[10] != 'T' || t[13] != ':' || t[16] != ':' || t[19] != '.' || t[23] != 'Z') return false;
  auto number = [&](std::size_t from, std::size_t digits, int lo, int hi) {
    int v = 0;
    for (std::size_t i = from; i < from + digits; ++i) {
      if (t[i] < '0' || t[i] > '9') return false;
      v = v * 10 + (t[i] - '0');
    }
    return v >= lo && v <= hi;
  };
  return number(0, 4, 0, 9999) && number(5, 2, 1, 12) && number(8, 2, 1, 31) &&
         number(11, 2, 0, 23) && number(14, 2, 0, 59) && number(17, 2, 0, 60) &&
         number(20, 3, 0, 999);
}

Status checkSignContent(const SignContent& content) {
  Result<SignContent> c = normalise(content);
  if (!c) return Error{c.error()};
  return Ok{};
}

}  // namespace handshape
