#pragma once
// The validity report of a handshape (docs/handshapes.md, "Validity rules"),
// as `handshape check` prints it. A handshape is valid when
//   1. in range:      no control is clamped;
//   2. no interpenetration: no two capsules overlap deeper than the touch
//      tolerance (or the depth an entry allows, with its reason);
//   3. contacts met:  every declared contact holds (contacts.h);
//   4. distinct:      no other library entry is within the distance threshold
//      at its most-moved landmark, unless the two entries declare that they
//      share one handshape (J = I + movement);
//   5. agrees with the linguists: every joint class that differs from the
//      entry's SLPAA transcription is explained in the entry, and every
//      explanation is of a real difference.

#include "handshape/controls/controls.h"
#include "handshape/library/classification.h"
#include "handshape/library/collision.h"
#include "handshape/library/contacts.h"
#include "handshape/library/distance.h"
#include "handshape/library/handshape_library.h"
#include "handshape/model/hand_model.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace handshape {

/// Every tolerance of the checks in one place.
struct CheckSettings {
  CapsuleSettings capsules;
  ContactSettings contacts;  ///< touch_tolerance_mm also bounds collisions
  ClassificationSettings classification;
  double distinct_threshold_mm = kDistinctMaxLandmarkMm;
};

/// An overlapping pair and whether it is within what is allowed.
struct CheckedCollision {
  Collision collision;
  double allowed_mm = 0;  ///< the touch tolerance, or the entry's allowance
  std::string reason;     ///< the entry's reason, when it allows more
  bool ok() const { return collision.depth_mm <= allowed_mm; }
};

struct CheckedContact {
  Contact contact;
  ContactMeasure measure;
};

struct NearEntry {
  const LibraryEntry* entry = nullptr;
  HandshapeDistance distance;
  bool shares_handshape = false;  ///< declared with same_handshape_as: allowed
};

struct ValidityReport {
  std::string id;  ///< the entry's id, or the handshape's name
  ClampReport clamps;
  std::vector<CheckedCollision> collisions;  ///< every overlapping pair
  std::vector<CheckedContact> contacts;
  std::optional<NearEntry> nearest;  ///< the closest other entry of the library
  std::vector<NearEntry> too_close;  ///< every other entry within the threshold
  bool distinct_required = true;     ///< false for a handshape outside the library
  HandClassification classes;
  std::vector<FeatureComparison> slpaa;    ///< empty without a transcription
  std::vector<std::string> unexplained;    ///< differing features with no reason
  std::vector<std::string> stale_reasons;  ///< reasons given for features that agree

  bool inRange() const { return clamps.empty(); }
  bool noInterpenetration() const;
  bool contactsMet() const;
  bool distinct() const;
  bool agreesWithSlpaa() const { return unexplained.empty() && stale_reasons.empty(); }
  bool valid() const {
    return inRange() && noInterpenetration() && contactsMet() && distinct() && agreesWithSlpaa();
  }
};

/// Checks the overlaps of posed capsules against the tolerance and an
/// entry's allowances (shared by the check and the contact solver).
std::vector<CheckedCollision> checkCollisions(const HandCapsules& capsules,
                                              const std::vector<AllowedOverlap>& allowed,
                                              const ContactSettings& settings);

/// Checks an entry. `library` supplies the other entries for the distinctness
/// rule (entries with the entry's own id are skipped); pass
/// `distinct_required = false` for a handshape that is not meant to join the
/// library (the nearest entries are still reported).
ValidityReport checkEntry(const HandModel& model, const HandshapeLibrary& library,
                          const LibraryEntry& entry, const CheckSettings& settings = {},
                          bool distinct_required = true);

/// The report as JSON (what `handshape check --json` prints).
nlohmann::ordered_json toJson(const ValidityReport& report);

}  // namespace handshape
