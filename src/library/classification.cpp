// Joint classes and the comparison with SLPAA transcriptions.

#include "handshape/library/classification.h"

#include "handshape/core/math.h"

#include <cctype>
#include <optional>

namespace handshape {
namespace {

JointClass classOf(double degrees, const std::array<double, 2>& bounds) {
  if (degrees >= bounds[1]) return JointClass::Flexed;
  if (degrees >= bounds[0]) return JointClass::Intermediate;
  return JointClass::Extended;
}

std::optional<JointClass> jointFromLetter(char c) {
  switch (c) {
    case 'E':
      return JointClass::Extended;
    case 'i':
      return JointClass::Intermediate;
    case 'F':
      return JointClass::Flexed;
    default:
      return std::nullopt;
  }
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

constexpr std::array<std::string_view, 3> kJointNames = {"mcp", "pip", "dip"};

}  // namespace

char letter(JointClass c) {
  switch (c) {
    case JointClass::Extended:
      return 'E';
    case JointClass::Intermediate:
      return 'i';
    case JointClass::Flexed:
      return 'F';
  }
  return '?';
}

char letter(ThumbOpposition t) {
  switch (t) {
    case ThumbOpposition::Opposed:
      return 'O';
    case ThumbOpposition::Unopposed:
      return 'U';
    case ThumbOpposition::Lateral:
      return 'L';
  }
  return '?';
}

HandClassification classify(const JointAngles& angles, const ClassificationSettings& settings) {
  HandClassification out;
  const double theta = toDegrees(angles.thumb.cmc_bend);
  const double phi = toDegrees(angles.thumb.cmc_spread);
  if (theta >= settings.thumb_opposed_bend_deg)
    out.thumb = ThumbOpposition::Opposed;
  else if (phi >= settings.thumb_lateral_spread_deg)
    out.thumb = ThumbOpposition::Lateral;
  else
    out.thumb = ThumbOpposition::Unopposed;
  for (Finger f : kFingers) {
    const FingerJoints& j = angles.finger(f);
    auto& c = out.fingers[index(f)];
    c[0] = classOf(toDegrees(j.mcp_bend), settings.finger_mcp);
    c[1] = classOf(toDegrees(j.pip), settings.finger_pip);
    c[2] = classOf(toDegrees(j.dip), settings.finger_dip);
  }
  return out;
}

Result<SlpaaTranscription> parseSlpaa(std::string_view thumb, std::string_view contact,
                                      const std::array<std::string, kFingerCount>& fingers) {
  SlpaaTranscription t;
  t.thumb = std::string(trim(thumb));
  t.contact = std::string(trim(contact));
  // Thumb: opposition / abduction / MCP / IP, e.g. "O/{/i/i".
  if (t.thumb.size() != 7 || t.thumb[1] != '/' || t.thumb[3] != '/' || t.thumb[5] != '/')
    return Error{"slpaa.thumb: expected opposition/abduction/MCP/IP such as \"O/{/i/i\", got \"" +
                 t.thumb + "\""};
  switch (t.thumb[0]) {
    case 'O':
      t.opposition = ThumbOpposition::Opposed;
      break;
    case 'U':
      t.opposition = ThumbOpposition::Unopposed;
      break;
    case 'L':
      t.opposition = ThumbOpposition::Lateral;
      break;
    default:
      return Error{"slpaa.thumb: opposition must be O, U or L, got '" + std::string(1, t.thumb[0]) +
                   "'"};
  }
  if (t.thumb[2] != '{' && t.thumb[2] != '<' && t.thumb[2] != '=')
    return Error{"slpaa.thumb: abduction must be {, < or =, got '" + std::string(1, t.thumb[2]) +
                 "'"};
  if (!jointFromLetter(t.thumb[4]) || !jointFromLetter(t.thumb[6]))
    return Error{"slpaa.thumb: MCP and IP must be E, i or F in \"" + t.thumb + "\""};
  if (t.contact.empty()) return Error{"slpaa.contact: empty (write \"none\" for no contact)"};
  for (Finger f : kFingers) {
    const std::string key = "slpaa." + std::string(name(f));
    std::string_view s = trim(fingers[index(f)]);
    t.fingers[index(f)] = std::string(s);
    // The relation to the previous finger comes first for middle, ring, pinky.
    if (f != Finger::Index) {
      const std::size_t space = s.find(' ');
      if (space == std::string_view::npos)
        return Error{key + ": expected a relation and MCP-PIP-DIP such as \"< i-i-i\", got \"" +
                     std::string(s) + "\""};
      const std::string_view relation = s.substr(0, space);
      if (relation != "{" && relation != "<" && relation != "=" && relation != "x-" &&
          relation != "x" && relation != "x+")
        return Error{key + ": relation must be one of { < = x- x x+, got \"" +
                     std::string(relation) + "\""};
      s = trim(s.substr(space + 1));
    }
    if (s.size() != 5 || s[1] != '-' || s[3] != '-')
      return Error{key + ": expected MCP-PIP-DIP such as \"E-i-F\", got \"" + std::string(s) +
                   "\""};
    for (std::size_t j = 0; j < 3; ++j) {
      const std::optional<JointClass> c = jointFromLetter(s[2 * j]);
      if (!c)
        return Error{key + ": joint classes must be E, i or F, got \"" + std::string(s) + "\""};
      t.joints[index(f)][j] = *c;
    }
  }
  return t;
}

std::vector<FeatureComparison> compareWithSlpaa(const HandClassification& model,
                                                const SlpaaTranscription& slpaa) {
  std::vector<FeatureComparison> out;
  out.reserve(kComparedFeatures);
  out.push_back({"thumb", letter(model.thumb), letter(slpaa.opposition)});
  for (Finger f : kFingers)
    for (std::size_t j = 0; j < 3; ++j)
      out.push_back({std::string(name(f)) + "." + std::string(kJointNames[j]),
                     letter(model.fingers[index(f)][j]), letter(slpaa.joints[index(f)][j])});
  return out;
}

}  // namespace handshape
