// The "handshape-library/1" format (docs/file_formats.md).

#include "handshape/library/library_entry.h"

#include "handshape/formats/json_read.h"

#include "../formats/json_text.h"
#include <array>
#include <cmath>
#include <initializer_list>

namespace handshape {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr std::array<std::string_view, kInventoryCount> kInventoryNames = {
    "id", "letter", "number", "asl-lex", "slpaa", "hamnosys", "common"};

Status requireString(const json& obj, const char* key, const std::string& where, std::string* out) {
  if (!obj.contains(key)) return Error{where + "." + key + ": missing"};
  HANDSHAPE_TRY(readString(obj, key, where, out));
  if (out->empty()) return Error{where + "." + key + ": must not be empty"};
  return Ok{};
}

Result<ContactSite> siteFromJson(const json& v, const std::string& where) {
  if (v.is_string()) {
    Result<ContactSite> s = parseContactSite(v.get<std::string>());
    if (!s) return Error{where + ": " + s.error()};
    return s;
  }
  if (!v.is_object())
    return Error{where + ": expected a site name or {\"site\", \"along\"}, got " + typeName(v)};
  HANDSHAPE_TRY(rejectUnknown(v, where, {"site", "along"}));
  std::string text;
  HANDSHAPE_TRY(requireString(v, "site", where, &text));
  Result<ContactSite> s = parseContactSite(text);
  if (!s) return Error{where + ".site: " + s.error()};
  ContactSite site = s.value();
  if (const auto it = v.find("along"); it != v.end()) {
    if (!it->is_array() || it->size() != 2)
      return Error{where + ".along: expected [from, to] along the segment, 0..1"};
    Result<double> from = readFiniteNumber((*it)[0], where + ".along[0]");
    if (!from) return Error{from.error()};
    Result<double> to = readFiniteNumber((*it)[1], where + ".along[1]");
    if (!to) return Error{to.error()};
    if (!(0 <= from.value() && from.value() <= to.value() && to.value() <= 1))
      return Error{where + ".along: expected 0 <= from <= to <= 1"};
    site.from = from.value();
    site.to = to.value();
  }
  return site;
}

ordered_json siteToJson(const ContactSite& site) {
  const ContactSite d = defaultSite(site.part, site.surface);
  if (site.from == d.from && site.to == d.to) return siteName(site);
  return ordered_json{{"site", siteName(site)}, {"along", {site.from, site.to}}};
}

std::optional<Part> partByName(std::string_view text) {
  for (int i = 0; i < kPartCount; ++i)
    if (name(static_cast<Part>(i)) == text) return static_cast<Part>(i);
  return std::nullopt;
}

bool validId(std::string_view id) {
  if (id.empty()) return false;
  for (char c : id)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

// formatJson: one line when it fits, else one member per line.
void formatInto(const ordered_json& v, int indent, std::string& out) {
  constexpr int kWidth = 100;
  const std::string flat = v.dump();
  if (!v.is_structured() || v.empty() || static_cast<int>(flat.size()) + indent <= kWidth - 2) {
    // nlohmann's compact dump has no spaces; add them after ':' and ',' for
    // readability, leaving string contents alone.
    if (!v.is_structured()) {
      out += flat;
      return;
    }
    std::string spaced;
    bool in_string = false, escaped = false;
    for (char c : flat) {
      spaced += c;
      if (in_string) {
        if (escaped)
          escaped = false;
        else if (c == '\\')
          escaped = true;
        else if (c == '"')
          in_string = false;
      } else if (c == '"') {
        in_string = true;
      } else if (c == ':' || c == ',') {
        spaced += ' ';
      }
    }
    out += spaced;
    return;
  }
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  const bool object = v.is_object();
  out += object ? "{\n" : "[\n";
  bool first = true;
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (!first) out += ",\n";
    first = false;
    out += pad;
    if (object) out += ordered_json(it.key()).dump() + ": ";
    formatInto(*it, indent + 2, out);
  }
  out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + (object ? "}" : "]");
}

}  // namespace

std::string_view name(Inventory i) { return kInventoryNames[static_cast<std::size_t>(i)]; }

std::optional<Inventory> inventoryByName(std::string_view text) {
  for (std::size_t i = 0; i < kInventoryNames.size(); ++i)
    if (kInventoryNames[i] == text) return static_cast<Inventory>(i);
  return std::nullopt;
}

std::string_view bentConvention(Inventory i) {
  switch (i) {
    case Inventory::Id:
    case Inventory::AslLex:
      return "asl-lex";
    case Inventory::Slpaa:
      return "slpaa";
    case Inventory::HamNoSys:
      return "hamnosys";
    case Inventory::Letter:
    case Inventory::Number:
    case Inventory::Common:
      return "none";
  }
  return "none";
}

std::string_view EntryName::bentConvention() const {
  return inventory == Inventory::Common ? std::string_view(convention)
                                        : handshape::bentConvention(inventory);
}

std::string LibraryEntry::nameIn(Inventory inventory) const {
  for (const EntryName& n : names)
    if (n.inventory == inventory) return n.name;
  return {};
}

std::string LibraryEntry::displayName() const {
  for (Inventory i : {Inventory::Letter, Inventory::Number, Inventory::AslLex}) {
    const std::string n = nameIn(i);
    if (!n.empty()) return n;
  }
  return id;
}

Result<Contact> contactFromJson(const json& v, const std::string& where) {
  if (!v.is_object()) return Error{where + ": expected an object, got " + typeName(v)};
  HANDSHAPE_TRY(rejectUnknown(v, where, {"a", "b", "gap_mm", "note"}));
  Contact c;
  for (const char* key : {"a", "b"}) {
    const auto it = v.find(key);
    if (it == v.end()) return Error{where + "." + key + ": missing"};
    Result<ContactSite> s = siteFromJson(*it, where + "." + key);
    if (!s) return Error{s.error()};
    (key[0] == 'a' ? c.a : c.b) = s.value();
  }
  if (c.a.part == c.b.part) return Error{where + ": a and b are on the same part"};
  if (const auto it = v.find("gap_mm"); it != v.end()) {
    if (!it->is_array() || it->size() != 2)
      return Error{where + ".gap_mm: expected [min, max] in mm"};
    Result<double> lo = readFiniteNumber((*it)[0], where + ".gap_mm[0]");
    if (!lo) return Error{lo.error()};
    Result<double> hi = readFiniteNumber((*it)[1], where + ".gap_mm[1]");
    if (!hi) return Error{hi.error()};
    if (lo.value() > hi.value()) return Error{where + ".gap_mm: min is above max"};
    c.min_gap_mm = lo.value();
    c.max_gap_mm = hi.value();
  }
  HANDSHAPE_TRY(readString(v, "note", where, &c.note));
  if (c.min_gap_mm && c.note.empty())
    return Error{where + ".note: a contact with its own gap_mm must say why"};
  return c;
}

ordered_json toJson(const Contact& c) {
  ordered_json j;
  j["a"] = siteToJson(c.a);
  j["b"] = siteToJson(c.b);
  if (c.min_gap_mm && c.max_gap_mm) j["gap_mm"] = {*c.min_gap_mm, *c.max_gap_mm};
  if (!c.note.empty()) j["note"] = c.note;
  return j;
}

static ordered_json orderedOrientation(const HandOrientation& orientation);

Result<LibraryEntry> entryFromJson(const json& v, const std::string& group) {
  if (!v.is_object()) return Error{"entry: expected an object, got " + typeName(v)};
  std::string where = "entry";
  if (const auto it = v.find("id"); it != v.end() && it->is_string())
    where = "entry '" + it->get<std::string>() + "'";
  HANDSHAPE_TRY(
      rejectUnknown(v, where,
                    {"id", "names", "description", "movement", "orientation", "hand_orientation",
                     "same_handshape_as", "contacts", "allowed_overlaps", "slpaa",
                     "slpaa_disagreements", "solver_controls", "notes", "handshape"}));
  LibraryEntry e;
  e.group = group;
  HANDSHAPE_TRY(requireString(v, "id", where, &e.id));
  if (!validId(e.id)) return Error{where + ".id: use lower-case letters, digits and _ only"};
  HANDSHAPE_TRY(requireString(v, "description", where, &e.description));
  HANDSHAPE_TRY(readString(v, "movement", where, &e.movement));
  HANDSHAPE_TRY(readString(v, "orientation", where, &e.orientation));
  HANDSHAPE_TRY(readString(v, "same_handshape_as", where, &e.same_handshape_as));
  HANDSHAPE_TRY(readString(v, "notes", where, &e.notes));

  // Names.
  const auto names = v.find("names");
  if (names == v.end() || !names->is_array() || names->empty())
    return Error{where + ".names: expected a non-empty array"};
  for (std::size_t i = 0; i < names->size(); ++i) {
    const json& n = (*names)[i];
    const std::string nw = where + ".names[" + std::to_string(i) + "]";
    if (!n.is_object()) return Error{nw + ": expected an object, got " + typeName(n)};
    HANDSHAPE_TRY(rejectUnknown(n, nw, {"inventory", "name", "convention"}));
    EntryName en;
    std::string inventory;
    HANDSHAPE_TRY(requireString(n, "inventory", nw, &inventory));
    const std::optional<Inventory> inv = inventoryByName(inventory);
    if (!inv || *inv == Inventory::Id)
      return Error{nw + ".inventory: unknown \"" + inventory +
                   "\" (expected letter, number, asl-lex, slpaa, hamnosys or common)"};
    en.inventory = *inv;
    HANDSHAPE_TRY(requireString(n, "name", nw, &en.name));
    HANDSHAPE_TRY(readString(n, "convention", nw, &en.convention));
    if (en.inventory == Inventory::Common) {
      if (en.convention != "asl-lex" && en.convention != "slpaa" && en.convention != "hamnosys" &&
          en.convention != "none")
        return Error{nw +
                     ".convention: a common name must say which \"bent\" convention it "
                     "follows: asl-lex, slpaa, hamnosys or none"};
    } else if (!en.convention.empty() && en.convention != bentConvention(en.inventory)) {
      return Error{nw + ".convention: " + inventory + " names follow the " +
                   std::string(bentConvention(en.inventory)) + " convention"};
    }
    e.names.push_back(std::move(en));
  }

  // Contacts and allowed overlaps.
  if (const auto it = v.find("contacts"); it != v.end()) {
    if (!it->is_array()) return Error{where + ".contacts: expected an array"};
    for (std::size_t i = 0; i < it->size(); ++i) {
      Result<Contact> c = contactFromJson((*it)[i], where + ".contacts[" + std::to_string(i) + "]");
      if (!c) return Error{c.error()};
      e.contacts.push_back(std::move(c).value());
    }
  }
  if (const auto it = v.find("allowed_overlaps"); it != v.end()) {
    if (!it->is_array()) return Error{where + ".allowed_overlaps: expected an array"};
    for (std::size_t i = 0; i < it->size(); ++i) {
      const json& o = (*it)[i];
      const std::string ow = where + ".allowed_overlaps[" + std::to_string(i) + "]";
      if (!o.is_object()) return Error{ow + ": expected an object"};
      HANDSHAPE_TRY(rejectUnknown(o, ow, {"a", "b", "max_depth_mm", "reason"}));
      AllowedOverlap a;
      std::string pa, pb;
      HANDSHAPE_TRY(requireString(o, "a", ow, &pa));
      HANDSHAPE_TRY(requireString(o, "b", ow, &pb));
      const std::optional<Part> part_a = partByName(pa), part_b = partByName(pb);
      if (!part_a) return Error{ow + ".a: unknown part '" + pa + "'"};
      if (!part_b) return Error{ow + ".b: unknown part '" + pb + "'"};
      a.a = *part_a;
      a.b = *part_b;
      if (!o.contains("max_depth_mm")) return Error{ow + ".max_depth_mm: missing"};
      Result<double> depth = readFiniteNumber(o["max_depth_mm"], ow + ".max_depth_mm");
      if (!depth) return Error{depth.error()};
      if (depth.value() <= 0) return Error{ow + ".max_depth_mm: must be positive"};
      a.max_depth_mm = depth.value();
      HANDSHAPE_TRY(requireString(o, "reason", ow, &a.reason));
      e.allowed_overlaps.push_back(std::move(a));
    }
  }

  if (const auto it = v.find("solver_controls"); it != v.end()) {
    const std::string cw = where + ".solver_controls";
    if (!it->is_array()) return Error{cw + ": expected an array of control or digit names"};
    std::vector<std::string> words;
    for (const json& w : *it) {
      if (!w.is_string()) return Error{cw + ": expected strings, got " + typeName(w)};
      words.push_back(w.get<std::string>());
    }
    Result<std::vector<Control>> controls = parseControlList(words);
    if (!controls) return Error{cw + ": " + controls.error()};
    e.solver_controls = std::move(controls).value();
  }

  // SLPAA transcription and the explained disagreements.
  if (const auto it = v.find("slpaa"); it != v.end()) {
    const std::string sw = where + ".slpaa";
    if (!it->is_object()) return Error{sw + ": expected an object"};
    HANDSHAPE_TRY(rejectUnknown(*it, sw, {"thumb", "contact", "index", "middle", "ring", "pinky"}));
    std::string thumb, contact;
    std::array<std::string, kFingerCount> fingers;
    HANDSHAPE_TRY(requireString(*it, "thumb", sw, &thumb));
    HANDSHAPE_TRY(requireString(*it, "contact", sw, &contact));
    for (Finger f : kFingers)
      HANDSHAPE_TRY(requireString(*it, std::string(name(f)).c_str(), sw, &fingers[index(f)]));
    Result<SlpaaTranscription> t = parseSlpaa(thumb, contact, fingers);
    if (!t) return Error{where + "." + t.error()};
    e.slpaa = std::move(t).value();
  }
  if (const auto it = v.find("slpaa_disagreements"); it != v.end()) {
    const std::string dw = where + ".slpaa_disagreements";
    if (!it->is_object()) return Error{dw + ": expected an object {feature: reason}"};
    if (!e.slpaa) return Error{dw + ": given without an slpaa transcription"};
    for (const auto& [feature, reason] : it->items()) {
      if (!reason.is_string() || reason.get<std::string>().empty())
        return Error{dw + "." + feature + ": expected the reason as a string"};
      e.slpaa_disagreements[feature] = reason.get<std::string>();
    }
  }

  // The handshape: its own, or the one of the entry it shares.
  const auto hs = v.find("handshape");
  if (!e.same_handshape_as.empty()) {
    if (hs != v.end())
      return Error{where +
                   ".handshape: an entry with same_handshape_as takes its handshape from "
                   "that entry"};
    if (e.movement.empty() && e.orientation.empty())
      return Error{where + ".same_handshape_as: say what tells it apart (movement or orientation)"};
    e.handshape.name = e.displayName();
    // Its own orientation (H = U pointing sideways): the handshape/1
    // orientation block, beside the prose "orientation".
    if (const auto o = v.find("hand_orientation"); o != v.end()) {
      Result<HandOrientation> parsed = parseOrientationJson(*o);
      if (!parsed) return Error{where + ".hand_" + parsed.error()};
      e.handshape.orientation = parsed.value();
    }
  } else {
    if (hs == v.end()) return Error{where + ".handshape: missing"};
    Result<Handshape> h = handshapeFromJson(*hs);
    if (!h) return Error{where + ".handshape." + h.error()};
    e.handshape = std::move(h).value();
    if (e.handshape.side != Side::Right)
      return Error{where +
                   ".handshape.hand: library entries are right hands (a left hand is "
                   "the mirror image)"};
  }
  return e;
}

Result<LibraryFile> libraryFileFromJson(const json& value) {
  if (!value.is_object()) return Error{"library: expected a JSON object, got " + typeName(value)};
  HANDSHAPE_TRY(rejectUnknown(value, "library", {"format", "group", "description", "entries"}));
  const auto format = value.find("format");
  if (format == value.end() || !format->is_string())
    return Error{"format: expected \"" + std::string(kLibraryFormat) + "\""};
  if (format->get<std::string>() != kLibraryFormat)
    return Error{"format: unsupported \"" + format->get<std::string>() +
                 "\" (this version reads \"" + std::string(kLibraryFormat) + "\")"};
  LibraryFile file;
  HANDSHAPE_TRY(requireString(value, "group", "library", &file.group));
  HANDSHAPE_TRY(readString(value, "description", "library", &file.description));
  const auto entries = value.find("entries");
  if (entries == value.end() || !entries->is_array())
    return Error{"entries: expected an array of entries"};
  for (std::size_t i = 0; i < entries->size(); ++i) {
    Result<LibraryEntry> e = entryFromJson((*entries)[i], file.group);
    if (!e) return Error{"entries[" + std::to_string(i) + "]: " + e.error()};
    file.entries.push_back(std::move(e).value());
  }
  return file;
}

Result<LibraryFile> parseLibraryFile(std::string_view text) {
  Result<json> value = detail::parseJsonText(text);
  if (!value) return Error{value.error()};
  return libraryFileFromJson(value.value());
}

ordered_json toJson(const LibraryEntry& e) {
  ordered_json j;
  j["id"] = e.id;
  ordered_json names = ordered_json::array();
  for (const EntryName& n : e.names) {
    ordered_json nj{{"inventory", name(n.inventory)}, {"name", n.name}};
    if (n.inventory == Inventory::Common) nj["convention"] = n.convention;
    names.push_back(std::move(nj));
  }
  j["names"] = std::move(names);
  j["description"] = e.description;
  if (!e.movement.empty()) j["movement"] = e.movement;
  if (!e.orientation.empty()) j["orientation"] = e.orientation;
  if (!e.same_handshape_as.empty()) j["same_handshape_as"] = e.same_handshape_as;
  if (!e.same_handshape_as.empty() && e.handshape.orientation)
    j["hand_orientation"] = orderedOrientation(*e.handshape.orientation);
  if (!e.contacts.empty()) {
    ordered_json contacts = ordered_json::array();
    for (const Contact& c : e.contacts) contacts.push_back(toJson(c));
    j["contacts"] = std::move(contacts);
  }
  if (!e.allowed_overlaps.empty()) {
    ordered_json overlaps = ordered_json::array();
    for (const AllowedOverlap& o : e.allowed_overlaps)
      overlaps.push_back({{"a", name(o.a)},
                          {"b", name(o.b)},
                          {"max_depth_mm", o.max_depth_mm},
                          {"reason", o.reason}});
    j["allowed_overlaps"] = std::move(overlaps);
  }
  if (e.slpaa) {
    ordered_json s{{"thumb", e.slpaa->thumb}, {"contact", e.slpaa->contact}};
    for (Finger f : kFingers) s[std::string(name(f))] = e.slpaa->fingers[index(f)];
    j["slpaa"] = std::move(s);
  }
  if (!e.slpaa_disagreements.empty()) {
    ordered_json d = ordered_json::object();
    for (const auto& [feature, reason] : e.slpaa_disagreements) d[feature] = reason;
    j["slpaa_disagreements"] = std::move(d);
  }
  if (!e.solver_controls.empty()) {
    ordered_json controls = ordered_json::array();
    for (Control c : e.solver_controls) controls.push_back(name(c));
    j["solver_controls"] = std::move(controls);
  }
  if (!e.notes.empty()) j["notes"] = e.notes;
  if (e.same_handshape_as.empty()) {
    j["handshape"] = orderedJson(e.handshape);
  }
  return j;
}

ordered_json toJson(const LibraryFile& file) {
  ordered_json j;
  j["format"] = kLibraryFormat;
  j["group"] = file.group;
  if (!file.description.empty()) j["description"] = file.description;
  ordered_json entries = ordered_json::array();
  for (const LibraryEntry& e : file.entries) entries.push_back(toJson(e));
  j["entries"] = std::move(entries);
  return j;
}

Result<std::vector<Control>> parseControlList(const std::vector<std::string>& words) {
  std::vector<bool> chosen(kControlCount, false);
  for (const std::string& w : words) {
    bool found = false;
    for (int i = 0; i < kControlCount; ++i) {
      const std::string n(name(static_cast<Control>(i)));
      if (n == w || n.rfind(w + ".", 0) == 0) {
        chosen[static_cast<std::size_t>(i)] = true;
        found = true;
      }
    }
    if (!found) return Error{"unknown control or digit '" + w + "'"};
  }
  std::vector<Control> out;
  for (int i = 0; i < kControlCount; ++i)
    if (chosen[static_cast<std::size_t>(i)]) out.push_back(static_cast<Control>(i));
  return out;
}

// The orientation block in a fixed order: directions, then the wrist.
static ordered_json orderedOrientation(const HandOrientation& orientation) {
  const json o = toJson(orientation);
  ordered_json out;
  for (const char* key :
       {"fingers", "palm", "wrist_flexion", "wrist_deviation", "forearm_rotation"})
    out[key] = o[key];
  return out;
}

ordered_json orderedJson(const Handshape& handshape) {
  const json h = toJson(handshape);
  ordered_json out;
  for (const char* key : {"format", "name", "hand", "thumb", "index", "middle", "ring", "pinky"}) {
    if (!h.contains(key)) continue;
    if (!h[key].is_object()) {
      out[key] = h[key];
      continue;
    }
    ordered_json inner;
    for (const char* k : {"spread", "bend", "mcp", "ip", "hook"})
      if (h[key].contains(k)) inner[k] = h[key][k];
    out[key] = std::move(inner);
  }
  if (handshape.orientation) out["orientation"] = orderedOrientation(*handshape.orientation);
  return out;
}

std::string formatJson(const ordered_json& value) {
  std::string out;
  formatInto(value, 0, out);
  out += '\n';
  return out;
}

}  // namespace handshape
