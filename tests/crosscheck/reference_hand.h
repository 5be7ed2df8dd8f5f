#pragma once
// The hand model rebuilt in two independent kinematics libraries, Orocos KDL
// and MuJoCo, for the cross-check tests and the benchmarks.
//
// Both are built from HandModel's geometry numbers only (MCP positions,
// radiation angles, convergence twists, segment lengths, the thumb's CMC
// position and rest twist); neither calls the project's forward kinematics or
// its rotation helpers. Each digit is a chain of five 1-DOF hinges that
// reproduces the composition documented in src/kinematics/forward_kinematics.cpp:
//   finger: R_x(radiation + spread) · R_z(q + twist) · R_y(bend), PIP and DIP about y
//   thumb:  R_z(-θ) · R_x(-φ) · R_z(rest_twist + τ), MCP and IP about y
// The two libraries express it differently on purpose:
//   - KDL: one chain per digit, exactly the composition above, one segment per
//     fixed offset or hinge (KDL::Tree rooted at the palm).
//   - MuJoCo: the same 16 bodies as the model, several hinges per body. A
//     fixed rotation cannot sit between two hinges of one body, so the rest
//     twists are moved past the hinges that follow them, using
//     R_z(q) · R_y(b) = R_{R_z(q) ŷ}(b) · R_z(q): the bend hinge's axis is
//     the twisted y, and the rest twist becomes the child body's rotation (and
//     a site's, for the body's own frame).

#include "handshape/controls/controls.h"
#include "handshape/core/math.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/model/hand_model.h"

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace handshape::reference {

/// Digits of the reference chains: 0 = thumb, 1..4 = index..pinky.
inline constexpr int kDigitCount = 5;
/// Hinges per digit, in chain order: thumb θ, φ, τ, MCP, IP; fingers spread,
/// twist, bend, PIP, DIP.
inline constexpr int kHingesPerDigit = 5;
using DigitHinges = std::array<double, kHingesPerDigit>;

/// The hinge values of one digit (radians), in chain order.
DigitHinges digitHinges(const JointAngles& angles, int digit);
/// Hinge names, "<digit>_<hinge>", e.g. "thumb_cmc_bend", "index_pip".
std::string hingeName(int digit, int hinge);

/// The wrist as a KDL::Chain, forearm → palm, of three revolute joints in
/// the ISB's order (docs/conventions.md, "Wrist and forearm"): about the
/// forearm's -z (pronation), then y (flexion), then -x (deviation), each
/// about the axis the previous ones moved. Built from the convention's words
/// alone, not from forearmFromPalm.
KDL::Chain wristChain();
/// The palm's frame in the forearm's for `wrist` (degrees), by KDL's
/// ChainFkSolverPos_recursive over wristChain().
Transform kdlForearmFromPalm(const WristAngles& wrist);

/// The hand as a KDL::Tree rooted at the palm, with one KDL::Chain per digit
/// (palm → tip) solved by ChainFkSolverPos_recursive. Right hand, palm frame.
/// Not copyable or movable: the solvers hold references to the chains.
class KdlHand {
 public:
  explicit KdlHand(const HandModel& model);
  KdlHand(const KdlHand&) = delete;
  KdlHand& operator=(const KdlHand&) = delete;

  /// Every body transform and landmark, in HandPose's layout.
  void pose(const JointAngles& angles, HandPose& out);
  /// Only the 21 landmarks (what the benchmarks time).
  void landmarks(const JointAngles& angles, std::array<Vec3, kLandmarkCount>& out);

  const KDL::Tree& tree() const { return tree_; }
  const KDL::Chain& chain(int digit) const { return chains_[static_cast<std::size_t>(digit)]; }

 private:
  // Runs the chain of `digit`, leaving every segment's end frame in frames_.
  void solve(const JointAngles& angles, int digit);

  KDL::Tree tree_;
  std::array<KDL::Chain, kDigitCount> chains_;
  std::vector<std::unique_ptr<KDL::ChainFkSolverPos_recursive>> solvers_;
  KDL::JntArray q_;
  std::vector<KDL::Frame> frames_;
};

/// The hand as an MJCF model loaded into MuJoCo (from memory, through a VFS),
/// evaluated by mj_kinematics. Right hand; the palm body sits at `root`.
class MujocoHand {
 public:
  /// With `wrist`, a forearm body sits at `root` and the palm hangs from it
  /// by three hinges (pronation about -z, flexion about y, deviation about
  /// -x, composed in document order): then every frame MuJoCo gives is in
  /// the forearm's frame. Without, the palm sits at `root` (the benchmarks'
  /// hand).
  explicit MujocoHand(const HandModel& model, const Transform& root = Transform::identity(),
                      bool wrist = false);
  ~MujocoHand();
  MujocoHand(const MujocoHand&) = delete;
  MujocoHand& operator=(const MujocoHand&) = delete;

  /// The MJCF document for a model (angles in radians, lengths in mm).
  static std::string mjcf(const HandModel& model, const Transform& root, bool wrist = false);

  /// Writes the hinge values into qpos.
  void setJoints(const JointAngles& angles);
  /// Writes the wrist's hinges (degrees in; the hand must have a wrist).
  void setWrist(const WristAngles& wrist);
  /// mj_kinematics: body, site and geom frames from qpos.
  void kinematics();
  /// Reads the bodies (xpos, and xmat or the frame sites' xmat) and the
  /// landmarks (body origins, tip sites) after kinematics().
  void read(HandPose& out) const;
  /// Reads only the 21 landmarks after kinematics().
  void readLandmarks(std::array<Vec3, kLandmarkCount>& out) const;

  const mjModel* model() const { return model_; }

 private:
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  std::array<int, kDigitCount * kHingesPerDigit> qpos_address_{};
  std::array<int, kBodyCount> body_id_{};
  std::array<int, kBodyCount> frame_site_id_{};  // site carrying the body's frame, or -1
  std::array<int, kDigitCount> tip_site_id_{};
  std::array<int, 3> wrist_qpos_address_{-1, -1, -1};  // pronation, flexion, deviation
};

}  // namespace handshape::reference
