#pragma once
// The contact solver: adjusts a handshape's controls, within their ranges,
// until its declared contacts hold without interpenetration
// (docs/handshapes.md, "Contact solver"). Authoring contacts to the
// millimetre by hand is slow; this does it and reports what it changed.
//
// It is a bounded nonlinear least-squares problem solved with Ceres
// (Levenberg-Marquardt, numeric central differences: a handful of controls,
// each residual a cheap forward-kinematics evaluation). Residuals, all in
// millimetres:
//   - each contact's gap outside its range, aimed a margin inside it;
//   - each named surface's angle beyond its cone (0.1 mm per degree);
//   - each capsule overlap deeper than allowed, aimed a margin below it;
//   - a small pull of every free control back to its starting value, so the
//     solver changes as little as it can.
// Contact gaps and overlaps are hinge functions: zero inside their range, so a
// satisfied contact leaves the controls alone.
//
// This lives in its own target (handshape_contact_solver) so that the core
// library does not depend on Ceres.

#include "handshape/controls/controls.h"
#include "handshape/library/library_entry.h"
#include "handshape/library/validity.h"
#include "handshape/model/hand_model.h"

#include <string>
#include <vector>

namespace handshape {

struct ContactSolverSettings {
  CheckSettings check;  ///< capsules and tolerances, as `handshape check` uses them
  /// Controls the solver may change. Empty: the entry's solver_controls, or
  /// else every control of each digit that a contact names (the palm has none).
  std::vector<Control> free_controls;
  /// How far inside the accepted gap range the solver aims, mm.
  double gap_margin_mm = 0.3;
  /// How far below the allowed overlap depth the solver aims, mm.
  double overlap_margin_mm = 0.3;
  /// How far inside a surface's cone the solver aims, degrees.
  double cone_margin_deg = 5.0;
  /// Weight of the pull back to the start, mm of residual per degree changed.
  double start_weight_per_deg = 0.02;
  /// Iterations of one Ceres solve.
  int max_iterations = 200;
  /// Further starts (deterministic perturbations of the controls) tried when
  /// the first solve does not meet every contact; the one that succeeds with
  /// the smallest change wins.
  int restarts = 12;
  /// Results are rounded to this step (degrees) when rounding keeps them
  /// valid, so data files stay readable. 0: no rounding.
  double round_to_deg = 0.1;

  [[nodiscard]] bool isValid(std::string* why) const;
};

/// One control the solver moved.
struct ControlChange {
  Control control;
  double from = 0;
  double to = 0;
};

struct ContactSolveReport {
  /// Every contact holds and no overlap is deeper than allowed (the controls
  /// are then written back). When false, `controls` is the best attempt.
  bool solved = false;
  HandshapeControls controls;
  std::vector<ControlChange> changes;        ///< moved by at least 0.05 degrees
  std::vector<CheckedContact> contacts;      ///< final measures
  std::vector<CheckedCollision> collisions;  ///< final overlaps
  std::vector<Control> free_controls;        ///< what the solver was allowed to move
  int starts = 0;                            ///< solves run (0: it already met its contacts)
  double initial_cost = 0;
  double final_cost = 0;
  std::string message;  ///< Ceres's termination of the winning run
};

/// Solves the contacts of `entry` (its contacts, allowed overlaps and
/// controls, the start). An entry that already meets its contacts without
/// interpenetration is returned unchanged (solved, no starts). Asserts valid
/// settings.
ContactSolveReport solveContacts(const HandModel& model, const LibraryEntry& entry,
                                 const ContactSolverSettings& settings = {});

/// The controls of the digits a contact list names (thumb: 4; finger: 3).
std::vector<Control> controlsOfContactDigits(const std::vector<Contact>& contacts);

}  // namespace handshape
