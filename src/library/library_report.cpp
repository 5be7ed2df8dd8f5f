// Generated tables of docs/handshapes.md (library_report.h).

#include "handshape/library/library_report.h"

#include "handshape/library/asl_lex.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

namespace handshape {
namespace {

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// Markdown table cells must not contain '|'.
std::string cell(std::string s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string beginMarker(std::string_view s) {
  return "<!-- BEGIN GENERATED: " + std::string(s) + " -->";
}
std::string endMarker(std::string_view s) {
  return "<!-- END GENERATED: " + std::string(s) + " -->";
}

std::string namesCell(const LibraryEntry& e) {
  std::string out;
  for (const EntryName& n : e.names) {
    if (!out.empty()) out += ", ";
    out += std::string(name(n.inventory)) + ": " + n.name;
    if (n.inventory == Inventory::Common && n.convention != "none")
      out += " (" + n.convention + ")";
  }
  return cell(out);
}

std::string contactsCell(const LibraryEntry& e) {
  if (!e.same_handshape_as.empty()) return "as " + e.same_handshape_as;
  std::string out;
  for (const Contact& c : e.contacts) {
    if (!out.empty()) out += "; ";
    out += siteName(c.a) + " – " + siteName(c.b);
    if (c.min_gap_mm)
      out += " (" + fixed(*c.min_gap_mm, 0) + "…" + fixed(*c.max_gap_mm, 0) + " mm)";
  }
  return out.empty() ? "—" : cell(out);
}

std::string slpaaName(const LibraryEntry& e) {
  const std::string n = e.nameIn(Inventory::Slpaa);
  return n.empty() ? "—" : n;
}

}  // namespace

AslLexCoverage aslLexCoverage(const HandshapeLibrary& library) {
  AslLexCoverage c;
  std::set<std::string> codes;
  for (const LibraryEntry& e : library.entries())
    for (const EntryName& n : e.names)
      if (n.inventory == Inventory::AslLex) codes.insert(n.name);
  std::set<std::string> known;
  for (const AslLexHandshape& h : aslLexInventory()) {
    known.insert(std::string(h.code));
    c.total_signs += h.signs;
    ++c.total_codes;
    if (codes.count(std::string(h.code))) {
      c.covered_signs += h.signs;
      ++c.covered_codes;
    } else {
      c.missing_codes.emplace_back(h.code);
    }
  }
  for (const std::string& code : codes)
    if (!known.count(code)) c.unknown_codes.push_back(code);
  return c;
}

LibraryReport libraryReport(const HandModel& model, const HandshapeLibrary& library,
                            const CheckSettings& settings) {
  LibraryReport r;

  // Inventory.
  {
    std::string& s = r.inventory;
    s += "| id | group | names | contacts |\n|---|---|---|---|\n";
    for (const LibraryEntry& e : library.entries())
      s +=
          "| `" + e.id + "` | " + e.group + " | " + namesCell(e) + " | " + contactsCell(e) + " |\n";
    s += "\n" + std::to_string(library.entries().size()) + " entries.\n";
  }

  // Coverage.
  {
    r.aslLex = aslLexCoverage(library);
    const AslLexCoverage& c = r.aslLex;
    std::string& s = r.coverage;
    s += "The entries' ASL-LEX codes cover **" + std::to_string(c.covered_signs) + " of " +
         std::to_string(c.total_signs) + " signs (" + fixed(100.0 * c.fraction(), 1) +
         " %)** of ASL-LEX 2.0, with " + std::to_string(c.covered_codes) + " of its " +
         std::to_string(c.total_codes) + " handshape codes.";
    if (!c.missing_codes.empty()) {
      s += " Not in the library:";
      for (const AslLexHandshape& h : aslLexInventory())
        for (const std::string& m : c.missing_codes)
          if (h.code == m) s += " `" + m + "` (" + std::to_string(h.signs) + "),";
      s.back() = '.';
    }
    s += "\n";
  }

  // Agreement.
  {
    std::string& s = r.agreement;
    AgreementSummary& sum = r.summary;
    std::string table =
        "| id | SLPAA name | SLPAA thumb; I; M; R; P | model thumb; I; M; R; P | agree |\n"
        "|---|---|---|---|---|\n";
    std::string reasons;
    for (const LibraryEntry& e : library.entries()) {
      if (!e.slpaa) continue;
      const ValidityReport v = checkEntry(model, library, e, settings, false);
      int agreed = 0;
      for (const FeatureComparison& f : v.slpaa) {
        if (f.agrees()) ++agreed;
        if (f.agrees() && f.feature == "thumb") ++sum.thumb_agreed;
        if (f.agrees() && f.feature != "thumb") ++sum.joints_agreed;
      }
      ++sum.entries;
      sum.features += static_cast<int>(v.slpaa.size());
      sum.features_agreed += agreed;
      if (agreed == static_cast<int>(v.slpaa.size())) ++sum.entries_in_full;
      // Transcriptions side by side, differences in bold.
      auto joints = [](const std::array<JointClass, 3>& j, const std::array<JointClass, 3>* other) {
        std::string out;
        for (std::size_t k = 0; k < 3; ++k) {
          const std::string l(1, letter(j[k]));
          out += (k ? "-" : "") + ((other && (*other)[k] != j[k]) ? "**" + l + "**" : l);
        }
        return out;
      };
      std::string theirs(1, letter(e.slpaa->opposition)), ours(1, letter(v.classes.thumb));
      if (theirs != ours) ours = "**" + ours + "**";
      for (Finger f : kFingers) {
        theirs += "; " + joints(e.slpaa->joints[index(f)], nullptr);
        ours += "; " + joints(v.classes.fingers[index(f)], &e.slpaa->joints[index(f)]);
      }
      table += "| `" + e.id + "` | " + cell(slpaaName(e)) + " | " + theirs + " | " + ours + " | " +
               std::to_string(agreed) + "/" + std::to_string(v.slpaa.size()) + " |\n";
      for (const FeatureComparison& f : v.slpaa) {
        if (f.agrees()) continue;
        const auto it = e.slpaa_disagreements.find(f.feature);
        reasons +=
            "- `" + e.id + "` " + f.feature + " (model " + std::string(1, f.model) + ", SLPAA " +
            std::string(1, f.slpaa) + "): " +
            (it == e.slpaa_disagreements.end() ? std::string("**unexplained**") : it->second) +
            "\n";
      }
    }
    s += std::to_string(sum.entries) + " entries have an SLPAA transcription. They agree on " +
         std::to_string(sum.features_agreed) + " of " + std::to_string(sum.features) +
         " features (" + fixed(sum.features ? 100.0 * sum.features_agreed / sum.features : 0.0, 1) +
         " %): the thumb's opposition in " + std::to_string(sum.thumb_agreed) + " of " +
         std::to_string(sum.entries) + ", finger joints in " + std::to_string(sum.joints_agreed) +
         " of " + std::to_string(12 * sum.entries) + "; " + std::to_string(sum.entries_in_full) +
         " entries agree on all 13.\n\n";
    s += table;
    s += "\nEvery difference that is kept, and why:\n\n";
    s += reasons.empty() ? std::string("- none\n") : reasons;
  }
  return r;
}

std::vector<std::string_view> reportSectionNames() {
  return {"inventory", "coverage", "agreement"};
}

const std::string& reportSection(const LibraryReport& report, std::string_view section) {
  if (section == "inventory") return report.inventory;
  if (section == "coverage") return report.coverage;
  HANDSHAPE_ASSERT(section == "agreement", "unknown report section");
  return report.agreement;
}

Result<std::string> generatedSection(std::string_view document, std::string_view section) {
  const std::string begin = beginMarker(section), end = endMarker(section);
  const std::size_t b = document.find(begin);
  if (b == std::string_view::npos) return Error{"no '" + begin + "' marker"};
  const std::size_t start = b + begin.size();
  const std::size_t e = document.find(end, start);
  if (e == std::string_view::npos) return Error{"'" + begin + "' is not closed by '" + end + "'"};
  std::string_view inner = document.substr(start, e - start);
  // The markers sit on their own lines; the section is what lies between.
  if (!inner.empty() && inner.front() == '\n') inner.remove_prefix(1);
  return std::string(inner);
}

Result<std::string> updateGeneratedSections(std::string_view document,
                                            const LibraryReport& report) {
  std::string out(document);
  for (std::string_view section : reportSectionNames()) {
    const std::string begin = beginMarker(section), end = endMarker(section);
    const std::size_t b = out.find(begin);
    if (b == std::string::npos) return Error{"no '" + begin + "' marker"};
    const std::size_t start = b + begin.size();
    const std::size_t e = out.find(end, start);
    if (e == std::string::npos) return Error{"'" + begin + "' is not closed by '" + end + "'"};
    out.replace(start, e - start, "\n" + reportSection(report, section));
  }
  return out;
}

}  // namespace handshape
