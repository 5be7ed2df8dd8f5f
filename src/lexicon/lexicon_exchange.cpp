#include "handshape/lexicon/lexicon_exchange.h"

#include "handshape/formats/json_text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <system_error>

namespace handshape {
namespace {

using nlohmann::json;

// Shortest text that reads back as the same double.
std::string formatNumber(double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

json shapeOrNull(const std::optional<Handshape>& h) { return h ? toJson(*h) : json(nullptr); }

class ProblemList {
 public:
  explicit ProblemList(ImportProblems* out) : out_(out) {}
  void add(std::string problem) {
    if (static_cast<int>(problems_.size()) < kMaxImportProblems)
      problems_.push_back(std::move(problem));
    ++total_;
  }
  bool full() const { return static_cast<int>(problems_.size()) >= kMaxImportProblems; }
  bool empty() const { return problems_.empty(); }
  Error error() {
    ImportProblems p{problems_};
    if (total_ > static_cast<int>(problems_.size()))
      p.problems.push_back("... and " +
                           std::to_string(total_ - static_cast<int>(problems_.size())) + " more");
    Error e{p.summary()};
    if (out_) *out_ = std::move(p);
    return e;
  }

 private:
  ImportProblems* out_;
  std::vector<std::string> problems_;
  int total_ = 0;
};

// A time without milliseconds ("2026-01-01T00:00:00Z", as other programs
// write) gets ".000", so that every stored time has one form and sorts as
// text; anything else is returned as is, for isLexiconTime to judge.
std::string canonicalTime(std::string t) {
  if (t.size() == 20 && t[19] == 'Z') {
    std::string with_ms = t.substr(0, 19) + ".000Z";
    if (isLexiconTime(with_ms)) return with_ms;
  }
  return t;
}

}  // namespace

std::string ImportProblems::summary() const {
  std::string s =
      std::to_string(problems.size()) + (problems.size() == 1 ? " problem" : " problems");
  for (std::size_t i = 0; i < problems.size(); ++i) s += (i == 0 ? ": " : "; ") + problems[i];
  return s;
}

json notationToJson(const RevisionNotation& n) {
  return {{"hamnosys", n.hamnosys},
          {"sigml", n.sigml},
          {"base_form", n.base_form},
          {"thumb", n.thumb},
          {"finger_shape", n.finger_shape},
          {"selected_fingers", n.selected_fingers},
          {"flexion", n.flexion},
          {"spread", n.spread},
          {"thumb_position", n.thumb_position},
          {"thumb_contact", n.thumb_contact},
          {"handconfig", n.handconfig}};
}

json revisionToJson(const Revision& r) {
  return {{"sign", r.sign_id},
          {"revision", r.number},
          {"created_at", r.created_at},
          {"transcriber", r.content.transcriber},
          {"gloss", r.content.gloss},
          {"notes", r.content.notes},
          {"deleted", r.deleted},
          {"restored_from", r.restored_from ? json(*r.restored_from) : json(nullptr)},
          {"dominant", toJson(r.content.dominant)},
          {"non_dominant", shapeOrNull(r.content.non_dominant)},
          {"end", shapeOrNull(r.content.end)},
          // Computed from the hands; an import recomputes them (docs/file_formats.md).
          {"notation", notationToJson(r.notation)},
          {"non_dominant_notation",
           r.non_dominant_sigml
               ? json{{"hamnosys", *r.non_dominant_hamnosys}, {"sigml", *r.non_dominant_sigml}}
               : json(nullptr)}};
}

json lexiconToJson(const std::vector<SignHistory>& signs) {
  json out = {{"format", kLexiconFormat}, {"signs", json::array()}};
  for (const SignHistory& sign : signs) {
    json revisions = json::array();
    for (const Revision& r : sign.revisions) {
      json j = revisionToJson(r);
      j.erase("sign");
      revisions.push_back(std::move(j));
    }
    out["signs"].push_back({{"id", sign.sign_id}, {"revisions", std::move(revisions)}});
  }
  return out;
}

Result<std::vector<SignHistory>> parseLexiconJson(std::string_view text, ImportProblems* problems) {
  ProblemList list(problems);
  Result<json> parsed = parseJson(text);
  if (!parsed) {
    list.add(parsed.error());
    return list.error();
  }
  const json root = std::move(parsed).value();
  if (!root.is_object()) {
    list.add("expected a JSON object");
    return list.error();
  }
  const auto format = root.find("format");
  if (format == root.end() || !format->is_string() ||
      format->get<std::string>() != kLexiconFormat) {
    list.add("format: expected \"" + std::string(kLexiconFormat) + "\"");
    return list.error();
  }
  const auto signs = root.find("signs");
  if (signs == root.end() || !signs->is_array()) {
    list.add("signs: expected an array");
    return list.error();
  }
  std::vector<SignHistory> out;
  for (std::size_t i = 0; i < signs->size() && !list.full(); ++i) {
    const json& sj = (*signs)[i];
    const std::string where = "signs[" + std::to_string(i) + "]";
    if (!sj.is_object() || !sj.contains("revisions") || !sj["revisions"].is_array() ||
        sj["revisions"].empty()) {
      list.add(where + ": expected an object with a non-empty \"revisions\" array");
      continue;
    }
    SignHistory sign;
    if (sj.contains("id") && sj["id"].is_number_integer())
      sign.sign_id = sj["id"].get<std::int64_t>();
    const json& revs = sj["revisions"];
    for (std::size_t k = 0; k < revs.size(); ++k) {
      const json& rj = revs[k];
      const std::string at = where + ".revisions[" + std::to_string(k) + "]";
      if (!rj.is_object()) {
        list.add(at + ": expected an object");
        continue;
      }
      Revision r;
      bool good = true;
      auto str = [&](const char* key, std::string* target, bool required) {
        const auto it = rj.find(key);
        if (it == rj.end() || it->is_null()) {
          if (required) list.add(at + "." + key + ": missing"), good = false;
          return;
        }
        if (!it->is_string()) {
          list.add(at + "." + key + ": expected a string, got " + it->type_name());
          good = false;
          return;
        }
        *target = it->get<std::string>();
      };
      str("created_at", &r.created_at, true);
      str("transcriber", &r.content.transcriber, false);
      str("gloss", &r.content.gloss, true);
      str("notes", &r.content.notes, false);
      if (const auto it = rj.find("revision"); it == rj.end() || !it->is_number_integer()) {
        list.add(at + ".revision: expected an integer");
        good = false;
      } else {
        r.number = static_cast<int>(std::clamp<std::int64_t>(it->get<std::int64_t>(), -1, 1 << 30));
      }
      if (const auto it = rj.find("deleted"); it != rj.end()) {
        if (!it->is_boolean()) {
          list.add(at + ".deleted: expected true or false");
          good = false;
        } else {
          r.deleted = it->get<bool>();
        }
      }
      if (const auto it = rj.find("restored_from"); it != rj.end() && !it->is_null()) {
        if (!it->is_number_integer()) {
          list.add(at + ".restored_from: expected an integer or null");
          good = false;
        } else {
          r.restored_from =
              static_cast<int>(std::clamp<std::int64_t>(it->get<std::int64_t>(), -1, 1 << 30));
        }
      }
      auto shape = [&](const char* key, std::optional<Handshape>* target, bool required) {
        const auto it = rj.find(key);
        if (it == rj.end() || it->is_null()) {
          if (required) list.add(at + "." + key + ": missing"), good = false;
          return;
        }
        Result<Handshape> h = handshapeFromJson(*it);
        if (!h) {
          list.add(at + "." + key + "." + h.error());
          good = false;
          return;
        }
        *target = std::move(h).value();
      };
      std::optional<Handshape> dominant;
      shape("dominant", &dominant, true);
      shape("non_dominant", &r.content.non_dominant, false);
      shape("end", &r.content.end, false);
      if (dominant) r.content.dominant = std::move(*dominant);
      r.created_at = canonicalTime(r.created_at);
      if (rj.contains("created_at") && rj["created_at"].is_string() &&
          !isLexiconTime(r.created_at)) {
        list.add(at + ".created_at: expected an ISO 8601 UTC time like " +
                 "2026-12-13T01:06:21.324Z, got " + describeJson(json(r.created_at)));
        good = false;
      }
      // What saving would refuse (an empty gloss, notes too long), found now
      // so that it is listed with every other problem of the file. A missing
      // gloss was reported above.
      if (rj.contains("gloss"))
        if (Status c = checkSignContent(r.content); !c) {
          list.add(at + "." + c.error());
          good = false;
        }
      if (good && r.number != static_cast<int>(k) + 1) {
        list.add(at + ".revision: " + std::to_string(r.number) + ", expected " +
                 std::to_string(k + 1) + " (revisions are numbered 1, 2, ... in order)");
        good = false;
      }
      if (good && r.restored_from && (*r.restored_from < 1 || *r.restored_from >= r.number)) {
        list.add(at + ".restored_from: must name an earlier revision");
        good = false;
      }
      if (good) sign.revisions.push_back(std::move(r));
    }
    out.push_back(std::move(sign));
  }
  if (!list.empty()) return list.error();
  return out;
}

// ---- CSV --------------------------------------------------------------------

namespace {
constexpr const char* kHandPrefixes[] = {"dominant", "non_dominant", "end"};
constexpr int kFixedColumns = 8;
// hand, name, the 16 controls, orientation (the handshape/1 block as JSON,
// empty for the citation form).
constexpr int kShapeColumns = 3 + kControlCount;
constexpr const char* kNotationCsvColumns[] = {
    "notation.hamnosys",          "notation.sigml",
    "notation.base_form",         "notation.thumb",
    "notation.finger_shape",      "notation.selected_fingers",
    "notation.flexion",           "notation.spread",
    "notation.thumb_position",    "notation.thumb_contact",
    "notation.handconfig",        "non_dominant.notation.hamnosys",
    "non_dominant.notation.sigml"};
}  // namespace

const std::vector<std::string>& lexiconCsvColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c = {"sign",  "revision", "created_at", "transcriber",
                                  "gloss", "notes",    "deleted",    "restored_from"};
    for (const char* prefix : kHandPrefixes) {
      c.push_back(std::string(prefix) + ".hand");
      c.push_back(std::string(prefix) + ".name");
      for (int i = 0; i < kControlCount; ++i)
        c.push_back(std::string(prefix) + "." + std::string(name(static_cast<Control>(i))));
      c.push_back(std::string(prefix) + ".orientation");
    }
    // The dominant hand's notation: exported for reading, ignored on import
    // (recomputed from the controls; docs/file_formats.md).
    for (const char* n : kNotationCsvColumns) c.push_back(n);
    return c;
  }();
  return columns;
}

std::string csvField(std::string_view value) {
  if (value.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(value);
  std::string out = "\"";
  for (char c : value) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

std::string escapeCsvText(std::string_view text) {
  if (text.empty() || std::string_view("=+-@\t\r'").find(text.front()) == std::string_view::npos)
    return std::string(text);
  return "'" + std::string(text);
}

std::string unescapeCsvText(std::string_view cell) {
  if (cell.size() >= 2 && cell.front() == '\'' &&
      std::string_view("=+-@\t\r'").find(cell[1]) != std::string_view::npos)
    cell.remove_prefix(1);
  return std::string(cell);
}

std::vector<std::string> alreadyImported(const std::vector<SignHistory>& existing,
                                         const std::vector<SignHistory>& incoming) {
  auto key = [](const Revision& r) {
    return r.created_at + '\x1f' + r.content.gloss + '\x1f' + r.content.transcriber + '\x1f' +
           toJson(r.content.dominant).dump();
  };
  std::map<std::string, std::int64_t> first;
  for (const SignHistory& s : existing)
    if (!s.revisions.empty()) first.emplace(key(s.revisions.front()), s.sign_id);
  std::vector<std::string> out;
  for (const SignHistory& s : incoming) {
    if (s.revisions.empty()) continue;
    const Revision& r = s.revisions.front();
    // Compared as importAll would store it: the gloss trimmed.
    Revision stored = r;
    const auto b = r.content.gloss.find_first_not_of(" \t\r\n");
    const auto e = r.content.gloss.find_last_not_of(" \t\r\n");
    stored.content.gloss = b == std::string::npos ? "" : r.content.gloss.substr(b, e - b + 1);
    const auto it = first.find(key(stored));
    if (it == first.end()) continue;
    out.push_back("sign " + std::to_string(s.sign_id) + " of the file (gloss '" +
                  stored.content.gloss.substr(0, 40) + "', first saved " + r.created_at +
                  ") is already in the lexicon as sign " + std::to_string(it->second) +
                  " (the same file imported twice?)");
  }
  return out;
}

std::string lexiconToCsv(const std::vector<SignHistory>& signs) {
  std::string out;
  const auto& columns = lexiconCsvColumns();
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i];
  out += "\r\n";
  for (const SignHistory& sign : signs) {
    for (const Revision& r : sign.revisions) {
      std::vector<std::string> f = {std::to_string(r.sign_id),
                                    std::to_string(r.number),
                                    r.created_at,
                                    escapeCsvText(r.content.transcriber),
                                    escapeCsvText(r.content.gloss),
                                    escapeCsvText(r.content.notes),
                                    r.deleted ? "1" : "0",
                                    r.restored_from ? std::to_string(*r.restored_from) : ""};
      const std::optional<Handshape> shapes[] = {r.content.dominant, r.content.non_dominant,
                                                 r.content.end};
      for (const std::optional<Handshape>& h : shapes) {
        f.push_back(h ? std::string(name(h->side)) : "");
        f.push_back(h ? escapeCsvText(h->name) : "");
        for (int i = 0; i < kControlCount; ++i)
          f.push_back(h ? formatNumber(get(h->controls, static_cast<Control>(i))) : "");
        f.push_back(h && h->orientation ? toJson(*h->orientation).dump() : "");
      }
      const RevisionNotation& n = r.notation;
      for (const std::string& v :
           {n.hamnosys, n.sigml, n.base_form, n.thumb, n.finger_shape, n.selected_fingers,
            n.flexion, std::string(n.spread ? "1" : "0"), n.thumb_position,
            std::string(n.thumb_contact ? "1" : "0"), n.handconfig,
            r.non_dominant_hamnosys.value_or(""), r.non_dominant_sigml.value_or("")})
        f.push_back(escapeCsvText(v));
      for (std::size_t i = 0; i < f.size(); ++i) out += (i ? "," : "") + csvField(f[i]);
      out += "\r\n";
    }
  }
  return out;
}

Result<std::vector<CsvRow>> parseCsv(std::string_view text) {
  std::vector<CsvRow> rows;
  int line = 1;
  std::size_t i = 0;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") i = 3;  // a spreadsheet's byte-order mark
  while (i < text.size()) {
    CsvRow row;
    row.line = line;
    std::string field;
    for (;;) {
      if (i < text.size() && text[i] == '"') {
        const int opened = line;
        ++i;
        for (;;) {
          if (i >= text.size())
            return Error{"line " + std::to_string(opened) + ": unterminated quoted field"};
          if (text[i] == '"') {
            if (i + 1 < text.size() && text[i + 1] == '"') {
              field += '"';
              i += 2;
              continue;
            }
            ++i;
            break;
          }
          if (text[i] == '\n') ++line;
          field += text[i++];
        }
        if (i < text.size() && text[i] != ',' && text[i] != '\r' && text[i] != '\n')
          return Error{"line " + std::to_string(line) + ": text after a closing quote"};
      } else {
        while (i < text.size() && text[i] != ',' && text[i] != '\r' && text[i] != '\n') {
          if (text[i] == '"')
            return Error{"line " + std::to_string(line) + ": a quote inside an unquoted field"};
          field += text[i++];
        }
      }
      row.fields.push_back(std::move(field));
      field.clear();
      if (i < text.size() && text[i] == ',') {
        ++i;
        continue;
      }
      break;
    }
    if (i < text.size() && text[i] == '\r') ++i;
    if (i < text.size() && text[i] == '\n') ++i;
    ++line;
    const bool blank = row.fields.size() == 1 && row.fields[0].empty();
    if (!blank) rows.push_back(std::move(row));
  }
  return rows;
}

namespace {

bool parseInteger(const std::string& s, std::int64_t* out) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool parseDouble(const std::string& s, double* out) {
  if (s.empty()) return false;
  const char* begin = s.data();
  if (*begin == '+') ++begin;
  const auto r = std::from_chars(begin, s.data() + s.size(), *out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(*out);
}

std::string quoteValue(const std::string& s) {
  return "'" + (s.size() > 40 ? s.substr(0, 40) + "..." : s) + "'";
}

}  // namespace

Result<std::vector<SignHistory>> parseLexiconCsv(std::string_view text, ImportProblems* problems) {
  ProblemList list(problems);
  Result<std::vector<CsvRow>> parsed = parseCsv(text);
  if (!parsed) {
    list.add(parsed.error());
    return list.error();
  }
  const std::vector<CsvRow>& rows = parsed.value();
  if (rows.empty()) {
    list.add("line 1: missing the header row");
    return list.error();
  }
  // Columns may come in any order (a spreadsheet may move them); every one
  // must be known, and the required ones present.
  const auto& known = lexiconCsvColumns();
  std::map<std::string, std::size_t> position;
  for (std::size_t c = 0; c < rows[0].fields.size(); ++c) {
    const std::string& h = rows[0].fields[c];
    if (std::find(known.begin(), known.end(), h) == known.end())
      list.add("line 1: unknown column " + quoteValue(h));
    else if (!position.emplace(h, c).second)
      list.add("line 1: column " + quoteValue(h) + " appears twice");
  }
  for (const char* required : {"sign", "revision", "created_at", "gloss", "dominant.hand"})
    if (!position.count(required))
      list.add(std::string("line 1: missing column '") + required + "'");
  if (!list.empty()) return list.error();

  std::vector<SignHistory> out;
  std::map<std::int64_t, std::size_t> by_sign;
  for (std::size_t k = 1; k < rows.size() && !list.full(); ++k) {
    const CsvRow& row = rows[k];
    const std::string at = "line " + std::to_string(row.line);
    if (row.fields.size() != rows[0].fields.size()) {
      list.add(at + ": " + std::to_string(row.fields.size()) + " fields, the header has " +
               std::to_string(rows[0].fields.size()));
      continue;
    }
    auto cell = [&](const std::string& column) -> std::string {
      const auto it = position.find(column);
      return it == position.end() ? std::string() : row.fields[it->second];
    };
    bool good = true;
    auto problem = [&](const std::string& column, const std::string& what) {
      list.add(at + ", " + column + ": " + what);
      good = false;
    };
    Revision r;
    std::int64_t sign = 0;
    std::int64_t number = 0;
    if (!parseInteger(cell("sign"), &sign))
      problem("sign", "expected an integer, got " + quoteValue(cell("sign")));
    if (!parseInteger(cell("revision"), &number) || number < 1 || number > 1'000'000'000)
      problem("revision", "expected a revision number >= 1, got " + quoteValue(cell("revision")));
    r.number = static_cast<int>(number);
    r.created_at = canonicalTime(cell("created_at"));
    if (r.created_at.empty())
      problem("created_at", "must not be empty");
    else if (!isLexiconTime(r.created_at))
      problem("created_at", "expected an ISO 8601 UTC time like 2026-12-13T01:06:21.324Z, got " +
                                quoteValue(r.created_at));
    r.content.transcriber = unescapeCsvText(cell("transcriber"));
    r.content.gloss = unescapeCsvText(cell("gloss"));
    if (r.content.gloss.find_first_not_of(" \t\r\n") == std::string::npos)
      problem("gloss", "must not be empty");
    r.content.notes = unescapeCsvText(cell("notes"));
    const std::string deleted = cell("deleted");
    if (deleted == "1" || deleted == "true")
      r.deleted = true;
    else if (!(deleted.empty() || deleted == "0" || deleted == "false"))
      problem("deleted", "expected 0 or 1, got " + quoteValue(deleted));
    if (const std::string rf = cell("restored_from"); !rf.empty()) {
      std::int64_t v = 0;
      if (!parseInteger(rf, &v) || v < 1 || v >= number)
        problem("restored_from", "expected an earlier revision number, got " + quoteValue(rf));
      else
        r.restored_from = static_cast<int>(v);
    }
    for (int p = 0; p < 3; ++p) {
      const std::string prefix = kHandPrefixes[p];
      bool any = false;
      for (int c = 0; c < kShapeColumns; ++c)
        any = any ||
              !cell(known[static_cast<std::size_t>(kFixedColumns + p * kShapeColumns + c)]).empty();
      if (!any && p > 0) continue;
      Handshape h;
      const std::string hand = cell(prefix + ".hand");
      if (hand == "right" || hand.empty())
        h.side = Side::Right;
      else if (hand == "left")
        h.side = Side::Left;
      else
        problem(prefix + ".hand", "expected right or left, got " + quoteValue(hand));
      h.name = unescapeCsvText(cell(prefix + ".name"));
      for (int i = 0; i < kControlCount; ++i) {
        const auto control = static_cast<Control>(i);
        const std::string column = prefix + "." + std::string(name(control));
        const std::string v = cell(column);
        if (v.empty() && !position.count(column)) continue;  // column left out: neutral
        double value = 0;
        if (!parseDouble(v, &value))
          problem(column, "expected a number, got " + quoteValue(v));
        else
          set(h.controls, control, value);
      }
      if (const std::string o = cell(prefix + ".orientation"); !o.empty()) {
        Result<nlohmann::json> json = parseJson(o);
        Result<HandOrientation> orientation = json ? parseOrientationJson(json.value())
                                                   : Result<HandOrientation>(Error{json.error()});
        if (!orientation)
          problem(prefix + ".orientation", orientation.error());
        else
          h.orientation = orientation.value();
      }
      if (p == 0)
        r.content.dominant = std::move(h);
      else if (p == 1)
        r.content.non_dominant = std::move(h);
      else
        r.content.end = std::move(h);
    }
    if (good)
      if (Status c = checkSignContent(r.content); !c) {
        // "notes: longer than 20000 bytes" → "line 7, notes: longer ..."
        const std::string& e = c.error();
        const auto colon = e.find(": ");
        problem(colon == std::string::npos ? "content" : e.substr(0, colon),
                colon == std::string::npos ? e : e.substr(colon + 2));
      }
    if (!good) continue;
    auto [it, inserted] = by_sign.emplace(sign, out.size());
    if (inserted) out.push_back({sign, {}});
    SignHistory& history = out[it->second];
    if (r.number != static_cast<int>(history.revisions.size()) + 1) {
      problem("revision", "sign " + std::to_string(sign) + " revision " + std::to_string(r.number) +
                              ", expected " + std::to_string(history.revisions.size() + 1) +
                              " (each sign's revisions in order 1, 2, ...)");
      continue;
    }
    r.sign_id = sign;
    history.revisions.push_back(std::move(r));
  }
  if (!list.empty()) return list.error();
  return out;
}

LexiconResult<LexiconCopyReport> copyLexicon(const Lexicon& from, Lexicon& to) {
  LexiconResult<std::int64_t> existing = to.signCount();
  if (!existing) return existing.failure();
  if (existing.value() > 0)
    return LexiconError{LexiconErrorKind::BadInput,
                        "the target already has " + std::to_string(existing.value()) +
                            " signs; a copy goes into an empty lexicon only"};
  LexiconResult<std::vector<SignHistory>> source = from.exportAll();
  if (!source) return source.failure();
  LexiconResult<int> imported = to.importAll(source.value(), Lexicon::Ids::Keep);
  if (!imported) return imported.failure();
  // Read the copy back and compare it with what was read from the source,
  // sign by sign, through the export format (every field of every revision).
  LexiconResult<std::vector<SignHistory>> copy = to.exportAll();
  if (!copy) return copy.failure();
  const std::vector<SignHistory>& a = source.value();
  const std::vector<SignHistory>& b = copy.value();
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const bool same = i < a.size() && i < b.size() &&
                      lexiconToJson({a[i]}).dump() == lexiconToJson({b[i]}).dump();
    if (!same)
      return LexiconError{LexiconErrorKind::Storage,
                          "the copy differs from the source at sign " +
                              std::to_string(i < a.size() ? a[i].sign_id : b[i].sign_id)};
  }
  LexiconCopyReport report;
  report.signs = static_cast<int>(a.size());
  for (const SignHistory& s : a) report.revisions += static_cast<int>(s.revisions.size());
  return report;
}

}  // namespace handshape
