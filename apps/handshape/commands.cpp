#include "commands.h"

#include "handshape/controls/controls.h"
#include "handshape/core/file_io.h"
#include "handshape/formats/handshape_json.h"
#include "handshape/formats/handshape_sequence.h"
#include "handshape/formats/pose_json.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/model/hand_model.h"

#include "cli_util.h"
#include "library_commands.h"
#include <iostream>

namespace handshape::cli {
namespace {

void print(const nlohmann::json& j, const OutputSettings& out) {
  std::cout << (out.compact ? j.dump() : j.dump(2)) << '\n';
}

// The default hand, or one built for the requested size (errors name the flag).
Result<HandModel> modelFor(const HandSizeSettings& size) {
  if (!size.hand_length_mm && !size.hand_breadth_mm) return HandModel::standard();
  HandModelSettings settings;
  if (size.hand_length_mm) settings.hand_length_mm = *size.hand_length_mm;
  if (size.hand_breadth_mm) settings.hand_breadth_mm = *size.hand_breadth_mm;
  return HandModel::create(settings);
}

}  // namespace

int runPose(const PoseSettings& settings) {
  // --shape NAME: a handshape of the library (library_commands.h) instead of a file.
  Result<std::string> text =
      settings.shape ? std::string()
                     : readTextFile(settings.input, kMaxHandshapeFileBytes, "a handshape file");
  if (!text) {  // the message already names the file
    std::cerr << "Error loading " << text.error() << '\n';
    return kExitBadInput;
  }
  Result<Handshape> shape =
      settings.shape ? handshapeByName(*settings.shape) : parseHandshape(text.value());
  if (!shape) {
    std::cerr << (settings.shape ? "Error" : "Error loading " + displayName(settings.input)) << ": "
              << shape.error() << '\n';
    return kExitBadInput;
  }
  // --hand: the shape for that hand, its orientation mirrored (handshapeForSide).
  const Handshape posed =
      handshapeForSide(shape.value(), settings.side.value_or(shape.value().side));
  const Side side = posed.side;
  Result<HandModel> built = modelFor(settings.size);
  if (!built) {
    std::cerr << "Error: " << built.error() << '\n';
    return kExitBadInput;
  }
  const HandModel& model = built.value();
  ClampReport clamps;
  const JointAngles angles = jointAngles(model, posed.controls, &clamps);
  // The orientation: the file's, or the citation form. Landmarks and bodies
  // stay in the palm frame; the orientation says where that frame points.
  HandOrientation orientation = posed.orientation.value_or(HandOrientation{});
  bool wrist_clamped = false;
  const WristAngles asked = orientation.wrist;
  orientation.wrist = clampWrist(model.limits(), asked, &wrist_clamped);
  HandPose pose;
  forwardKinematics(model, angles, pose, {.side = side, .wrist = orientation.wrist});
  nlohmann::json out = poseJson(angles, pose, clamps, side);
  out["orientation"] = orientationJson(orientation, pose);
  print(out, settings.output);
  for (const ClampedControl& c : clamps)
    std::cerr << "warning: " << name(c.control) << " clamped from " << c.asked << " to " << c.used
              << '\n';
  if (wrist_clamped)
    std::cerr << "warning: the wrist was clamped to its range (flexion " << asked.flexion << " -> "
              << orientation.wrist.flexion << ", deviation " << asked.deviation << " -> "
              << orientation.wrist.deviation << ", forearm rotation " << asked.forearm_rotation
              << " -> " << orientation.wrist.forearm_rotation << ")\n";
  return kExitOk;
}

int runModel(const ModelSettings& settings) {
  Result<HandModel> model = modelFor(settings.size);
  if (!model) {
    std::cerr << "Error: " << model.error() << '\n';
    return kExitBadInput;
  }
  print(modelJson(model.value()), settings.output);
  return kExitOk;
}

}  // namespace handshape::cli
