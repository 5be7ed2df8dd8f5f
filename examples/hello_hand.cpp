// hello_hand: the smallest complete use of the library, compiled in every
// build so it never goes stale.
//
//   build/release/examples/hello_hand
//
// 1. Take the default hand model (or build one for your hand's size).
// 2. Set the 16 controls of a handshape, in degrees.
// 3. Turn them into joint angles (clamping and reporting what is out of range).
// 4. Run forward kinematics into a caller-owned pose, and read the landmarks.

#include "handshape/controls/controls.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/model/hand_model.h"

#include <cstdio>

int main() {
  using namespace handshape;

  // 1. A hand 10% larger than the default (lengths scale with the hand
  //    length, widths with the breadth). HandModel::standard() is the default.
  HandModelSettings settings;
  settings.hand_length_mm = 209;
  settings.hand_breadth_mm = 92.4;
  Result<HandModel> built = HandModel::create(settings);
  if (!built) {
    std::fprintf(stderr, "cannot build the model: %s\n", built.error().c_str());
    return 1;
  }
  const HandModel& model = built.value();

  // 2. The letter "I": pinky straight up, the other fingers closed into the
  //    palm with straight DIPs (bend past 90 moves the PIP alone), the thumb
  //    across them. The index hook is deliberately too large to show clamping.
  HandshapeControls i_hand;
  for (Finger f : {Finger::Index, Finger::Middle, Finger::Ring}) i_hand.finger(f).bend = 190;
  i_hand.finger(Finger::Index).hook = 150;  // range is 0..120: it will be clamped
  i_hand.thumb = {.spread = 25, .bend = 85, .mcp = 30, .ip = 30};

  // 3. Controls -> joint angles, every correlation of the paper applied.
  ClampReport clamps;
  const JointAngles angles = jointAngles(model, i_hand, &clamps);
  for (const ClampedControl& c : clamps)
    std::printf("clamped %s: asked %.1f, used %.1f\n", std::string(name(c.control)).c_str(),
                c.asked, c.used);

  // 4. Forward kinematics writes into storage you own; it does not allocate.
  HandPose pose;
  forwardKinematics(model, angles, pose);
  for (int l = 0; l < kLandmarkCount; ++l) {
    const Vec3& p = pose.landmarks[static_cast<std::size_t>(l)];
    std::printf("%-11s %7.1f %7.1f %7.1f mm\n",
                std::string(kLandmarkNames[static_cast<std::size_t>(l)]).c_str(), p.x(), p.y(),
                p.z());
  }
  return 0;
}
