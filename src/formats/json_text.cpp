#include "json_text.h"

#include <array>
#include <cctype>
#include <optional>

namespace handshape::detail {
namespace {

constexpr std::array<std::string_view, 3> kNonFinite = {"-Infinity", "Infinity", "NaN"};

bool isTokenChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '_' || c == '+' ||
         c == '-';
}

// Rewrites the bare literals NaN, Infinity and -Infinity outside strings into
// quoted strings, or returns nullopt when there are none (the common case,
// so the text is not copied).
std::optional<std::string> quoteNonFiniteLiterals(std::string_view text) {
  if (text.find("NaN") == std::string_view::npos && text.find("Infinity") == std::string_view::npos)
    return std::nullopt;
  std::string out;
  out.reserve(text.size() + 16);
  bool in_string = false;
  bool changed = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < text.size()) {
        out += text[++i];
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
      out += c;
      continue;
    }
    bool replaced = false;
    if (i == 0 || !isTokenChar(text[i - 1])) {
      for (std::string_view literal : kNonFinite) {
        const std::size_t end = i + literal.size();
        if (text.substr(i, literal.size()) == literal &&
            (end == text.size() || !isTokenChar(text[end]))) {
          out += '"';
          out += literal;
          out += '"';
          i = end - 1;
          replaced = changed = true;
          break;
        }
      }
    }
    if (!replaced) out += c;
  }
  if (!changed) return std::nullopt;
  return out;
}

}  // namespace

Result<nlohmann::json> parseJsonText(std::string_view text, bool mark_non_finite) {
  std::optional<std::string> rewritten;
  if (mark_non_finite) rewritten = quoteNonFiniteLiterals(text);
  const std::string_view source = rewritten ? std::string_view(*rewritten) : text;
  try {
    return nlohmann::json::parse(source.begin(), source.end());
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the 1-based offset where parsing stopped; in rewritten text it
    // can be off by the quotes added before it, so only name it for the
    // original text.
    std::string what = e.what();
    const auto colon = what.rfind(": ");
    const std::string reason = colon == std::string::npos ? what : what.substr(colon + 2);
    if (rewritten) return Error{"invalid JSON: " + reason};
    return Error{"invalid JSON at byte " + std::to_string(e.byte) + ": " + reason};
  } catch (const nlohmann::json::exception& e) {
    // out_of_range 406: "number overflow parsing '1e999'".
    std::string what = e.what();
    const auto bracket = what.find("] ");
    return Error{
        "invalid JSON: " + (bracket == std::string::npos ? what : what.substr(bracket + 2)) +
        " (not a finite double)"};
  }
}

bool isNonFiniteMarker(const nlohmann::json& value) {
  if (!value.is_string()) return false;
  const auto& s = value.get_ref<const std::string&>();
  for (std::string_view literal : kNonFinite)
    if (s == literal) return true;
  return false;
}

}  // namespace handshape::detail
