#pragma once
// Joint-level classes of a handshape, in the terms linguists transcribe
// (SLPAA / Johnson & Liddell; handshape-reference §1.1, §1.6), and the
// comparison with an SLPAA transcription (docs/handshapes.md, agreement table).
//
// Each finger joint is extended (E), intermediate (i) or flexed (F), and the
// thumb is opposed (O), unopposed (U) or lateral (L). The class boundaries are
// the midpoints between the reference's proposed joint targets for E, i and F
// (handshape-reference §1.6: MCP 0/45/90, PIP 0/50/100, DIP 0/35/67); the
// thumb's come from the CMC angles θ (rotation in front of the palm) and φ
// (abduction away from the palm's z).

#include "handshape/controls/controls.h"
#include "handshape/core/result.h"
#include "handshape/model/digits.h"

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace handshape {

enum class JointClass { Extended, Intermediate, Flexed };
enum class ThumbOpposition { Opposed, Unopposed, Lateral };
/// SLPAA letters: E, i, F and O, U, L.
char letter(JointClass c);
char letter(ThumbOpposition t);

/// Class boundaries, degrees (docs/handshapes.md). A joint at or above the
/// first bound is intermediate, at or above the second flexed.
struct ClassificationSettings {
  std::array<double, 2> finger_mcp{22.5, 67.5};
  std::array<double, 2> finger_pip{25.0, 75.0};
  std::array<double, 2> finger_dip{17.5, 51.0};
  /// θ at or above this: the thumb's metacarpal is turned in front of the
  /// palm (its plane of motion nearer the palm normal than the palm plane).
  double thumb_opposed_bend_deg = 45.0;
  /// Not opposed and φ at or above this: abducted out to the radial side
  /// (lateral); below it the thumb lies alongside the index (unopposed).
  double thumb_lateral_spread_deg = 40.0;
};

/// The classes of one pose. fingers[f][0..2] = MCP, PIP, DIP.
struct HandClassification {
  ThumbOpposition thumb = ThumbOpposition::Unopposed;
  std::array<std::array<JointClass, 3>, kFingerCount> fingers{};
};
HandClassification classify(const JointAngles& angles, const ClassificationSettings& settings = {});

/// An SLPAA predefined handshape's transcription (handshape-reference §1.6),
/// in the reference's columns: thumb "O/{/i/i", contact "t,d / t,d ; f2" or
/// "none", index "E-E-E", middle/ring/pinky "< i-i-i" (relation to the previous
/// finger, then MCP-PIP-DIP).
struct SlpaaTranscription {
  std::string thumb;                              ///< opposition / abduction / MCP / IP
  std::string contact;                            ///< kept verbatim
  std::array<std::string, kFingerCount> fingers;  ///< as written, relation included
  ThumbOpposition opposition = ThumbOpposition::Unopposed;
  std::array<std::array<JointClass, 3>, kFingerCount> joints{};
};
/// Parses the columns; errors name the column and the bad text.
Result<SlpaaTranscription> parseSlpaa(std::string_view thumb, std::string_view contact,
                                      const std::array<std::string, kFingerCount>& fingers);

/// One compared feature: "thumb", "index.mcp", ... "pinky.dip".
struct FeatureComparison {
  std::string feature;
  char model = '?';
  char slpaa = '?';
  bool agrees() const { return model == slpaa; }
};
/// The 13 features compared: the thumb's opposition and 12 finger joints.
inline constexpr int kComparedFeatures = 13;
std::vector<FeatureComparison> compareWithSlpaa(const HandClassification& model,
                                                const SlpaaTranscription& slpaa);

}  // namespace handshape
