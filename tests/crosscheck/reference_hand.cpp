#include "reference_hand.h"

#include "handshape/core/assert.h"

#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/segment.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <type_traits>

namespace handshape::reference {
namespace {

static_assert(std::is_same_v<mjtNum, double>, "the cross-check needs MuJoCo in double precision");

constexpr std::array<std::string_view, kDigitCount> kDigitNames = {"thumb", "index", "middle",
                                                                   "ring", "pinky"};
constexpr std::array<std::string_view, kHingesPerDigit> kThumbHinges = {"cmc_bend", "cmc_spread",
                                                                        "cmc_twist", "mcp", "ip"};
constexpr std::array<std::string_view, kHingesPerDigit> kFingerHinges = {"spread", "twist", "bend",
                                                                         "pip", "dip"};
// First body and first landmark of each digit (thumb, index..pinky).
constexpr std::array<Body, kDigitCount> kFirstBody = {Body::ThumbMetacarpal, Body::IndexProximal,
                                                      Body::MiddleProximal, Body::RingProximal,
                                                      Body::PinkyProximal};
constexpr std::array<Landmark, kDigitCount> kFirstLandmark = {
    Landmark::ThumbCmc, Landmark::IndexMcp, Landmark::MiddleMcp, Landmark::RingMcp,
    Landmark::PinkyMcp};

std::size_t at(int i) { return static_cast<std::size_t>(i); }
std::string digitName(int digit) { return std::string(kDigitNames[at(digit)]); }
const FingerGeometry& fingerOf(const HandModel& model, int digit) {
  return model.finger(kFingers[at(digit - 1)]);
}

// The three segment lengths of a digit, proximal to distal.
std::array<double, 3> segmentLengths(const HandModel& model, int digit) {
  if (digit == 0) {
    const ThumbGeometry& t = model.thumb();
    return {t.metacarpal_length, t.proximal_length, t.distal_length};
  }
  const FingerGeometry& f = fingerOf(model, digit);
  return {f.proximal_length, f.middle_length, f.distal_length};
}

Vec3 toVec3(const KDL::Vector& v) { return {v.x(), v.y(), v.z()}; }
Mat3 toMat3(const KDL::Rotation& r) {
  Mat3 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r(i, j);
  return m;
}

// Numbers in MJCF: 17 significant digits round-trip every double exactly.
std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}
std::string vec(double x, double y, double z) { return num(x) + " " + num(y) + " " + num(z); }
std::string vec(const Vec3& v) { return vec(v.x(), v.y(), v.z()); }

// A moving MuJoCo body needs a positive mass and inertia; their values do not
// enter kinematics.
constexpr std::string_view kInertial =
    R"(<inertial pos="0 0 0" mass="0.001" diaginertia="1e-6 1e-6 1e-6"/>)";

}  // namespace

DigitHinges digitHinges(const JointAngles& angles, int digit) {
  HANDSHAPE_ASSERT(digit >= 0 && digit < kDigitCount, "digit is 0 (thumb) .. 4 (pinky)");
  if (digit == 0) {
    const ThumbJoints& t = angles.thumb;
    return {t.cmc_bend, t.cmc_spread, t.cmc_twist, t.mcp, t.ip};
  }
  const FingerJoints& f = angles.fingers[at(digit - 1)];
  return {f.mcp_spread, f.mcp_twist, f.mcp_bend, f.pip, f.dip};
}

std::string hingeName(int digit, int hinge) {
  HANDSHAPE_ASSERT(digit >= 0 && digit < kDigitCount && hinge >= 0 && hinge < kHingesPerDigit,
                   "hinge index out of range");
  const auto& hinges = digit == 0 ? kThumbHinges : kFingerHinges;
  return digitName(digit) + "_" + std::string(hinges[at(hinge)]);
}

// ---------------------------------------------------------------------------
// KDL: a segment is a joint followed by a fixed frame (f_tip); a chain's
// frames compose left to right, so each chain spells the documented product.

KdlHand::KdlHand(const HandModel& model) : tree_("palm"), q_(kHingesPerDigit) {
  using KDL::Frame;
  using KDL::Joint;
  using KDL::Rotation;
  using KDL::Segment;
  using KDL::Vector;
  auto hinge = [](int digit, int h, Joint::JointType type, double scale = 1.0) {
    return Joint(hingeName(digit, h), type, scale);
  };
  auto along_z = [](double length) { return Frame(Vector(0.0, 0.0, length)); };
  for (int d = 0; d < kDigitCount; ++d) {
    const std::string n = digitName(d);
    const std::array<double, 3> len = segmentLengths(model, d);
    // Each bone's segment is named after its body: its end frame is the
    // body's frame moved to the bone's distal end.
    const std::size_t b = index(kFirstBody[at(d)]);
    const std::string bone0(kBodyNames[b]), bone1(kBodyNames[b + 1]), bone2(kBodyNames[b + 2]);
    std::vector<Segment> segments;
    if (d == 0) {
      // R_z(-θ) · R_x(-φ) · R_z(rest_twist + τ) at the CMC centre.
      const ThumbGeometry& t = model.thumb();
      const Vec3& c = t.cmc_position;
      segments.emplace_back(n + "_cmc", Joint(Joint::Fixed), Frame(Vector(c.x(), c.y(), c.z())));
      segments.emplace_back(n + "_cmc_bend", hinge(d, 0, Joint::RotZ, -1.0));
      segments.emplace_back(n + "_cmc_spread", hinge(d, 1, Joint::RotX, -1.0),
                            Frame(Rotation::RotZ(t.rest_twist)));
      segments.emplace_back(bone0, hinge(d, 2, Joint::RotZ), along_z(len[0]));
    } else {
      // R_x(radiation + spread) · R_z(q + twist) · R_y(bend) at the MCP.
      const FingerGeometry& f = fingerOf(model, d);
      const Vec3& m = f.mcp_position;
      segments.emplace_back(n + "_mcp", Joint(Joint::Fixed),
                            Frame(Rotation::RotX(f.radiation), Vector(m.x(), m.y(), m.z())));
      segments.emplace_back(n + "_spread", hinge(d, 0, Joint::RotX),
                            Frame(Rotation::RotZ(f.convergence_twist)));
      segments.emplace_back(n + "_twist", hinge(d, 1, Joint::RotZ));
      segments.emplace_back(bone0, hinge(d, 2, Joint::RotY), along_z(len[0]));
    }
    // The two distal hinges about the local y (finger PIP, DIP; thumb MCP, IP).
    segments.emplace_back(bone1, hinge(d, 3, Joint::RotY), along_z(len[1]));
    segments.emplace_back(bone2, hinge(d, 4, Joint::RotY), along_z(len[2]));

    std::string hook = "palm";
    for (const Segment& s : segments) {
      const bool added = tree_.addSegment(s, hook);
      HANDSHAPE_ASSERT(added, "KDL rejected a segment");
      hook = s.getName();
    }
    const bool found = tree_.getChain("palm", bone2, chains_[at(d)]);
    HANDSHAPE_ASSERT(found, "KDL found no chain from the palm to the tip");
    HANDSHAPE_ASSERT(chains_[at(d)].getNrOfJoints() == kHingesPerDigit, "five hinges per digit");
  }
  for (const KDL::Chain& c : chains_)
    solvers_.push_back(std::make_unique<KDL::ChainFkSolverPos_recursive>(c));
  frames_.resize(chains_[0].getNrOfSegments());
}

void KdlHand::solve(const JointAngles& angles, int digit) {
  const DigitHinges h = digitHinges(angles, digit);
  for (int i = 0; i < kHingesPerDigit; ++i) q_(static_cast<unsigned>(i)) = h[at(i)];
  const int status = solvers_[at(digit)]->JntToCart(q_, frames_);
  HANDSHAPE_ASSERT(status >= 0, "KDL forward kinematics failed");
}

// Segment end frames of each chain: [0] the first joint centre (CMC, MCP), then
// three hinges without length, then [3], [4], [5] = the three bones' frames
// with their distal ends (next joint centre, tip).
void KdlHand::pose(const JointAngles& angles, HandPose& out) {
  out.bodies[index(Body::Palm)] = Transform::identity();
  out.landmarks[index(Landmark::Wrist)] = Vec3::Zero();
  for (int d = 0; d < kDigitCount; ++d) {
    solve(angles, d);
    const std::size_t b = index(kFirstBody[at(d)]);
    const std::size_t l = index(kFirstLandmark[at(d)]);
    out.landmarks[l] = toVec3(frames_[0].p);
    for (std::size_t k = 0; k < 3; ++k) {
      out.bodies[b + k].rotation = toMat3(frames_[3 + k].M);
      out.bodies[b + k].translation = out.landmarks[l + k];
      out.landmarks[l + k + 1] = toVec3(frames_[3 + k].p);
    }
  }
}

void KdlHand::landmarks(const JointAngles& angles, std::array<Vec3, kLandmarkCount>& out) {
  out[index(Landmark::Wrist)] = Vec3::Zero();
  for (int d = 0; d < kDigitCount; ++d) {
    solve(angles, d);
    const std::size_t l = index(kFirstLandmark[at(d)]);
    out[l] = toVec3(frames_[0].p);
    for (std::size_t k = 0; k < 3; ++k) out[l + k + 1] = toVec3(frames_[3 + k].p);
  }
}

// ---------------------------------------------------------------------------
// The wrist in KDL: three revolute joints through the wrist's centre.

KDL::Chain wristChain() {
  KDL::Chain chain;
  chain.addSegment(
      KDL::Segment("wrist_pronation", KDL::Joint("wrist_pronation", KDL::Vector::Zero(),
                                                 KDL::Vector(0, 0, -1), KDL::Joint::RotAxis)));
  chain.addSegment(KDL::Segment("wrist_flexion", KDL::Joint("wrist_flexion", KDL::Joint::RotY)));
  chain.addSegment(
      KDL::Segment("wrist_deviation", KDL::Joint("wrist_deviation", KDL::Vector::Zero(),
                                                 KDL::Vector(-1, 0, 0), KDL::Joint::RotAxis)));
  return chain;
}

Transform kdlForearmFromPalm(const WristAngles& wrist) {
  static const KDL::Chain chain = wristChain();
  KDL::ChainFkSolverPos_recursive solver(chain);
  KDL::JntArray q(3);
  constexpr double kRad = 3.14159265358979323846 / 180.0;
  q(0) = wrist.forearm_rotation * kRad;
  q(1) = wrist.flexion * kRad;
  q(2) = wrist.deviation * kRad;
  KDL::Frame f;
  const int status = solver.JntToCart(q, f);
  HANDSHAPE_ASSERT(status >= 0, "KDL could not solve the wrist chain");
  return {toMat3(f.M), toVec3(f.p)};
}

// ---------------------------------------------------------------------------
// MuJoCo: hinges in one body compose intrinsically in document order, each
// about its axis in the frame the previous ones produced.

std::string MujocoHand::mjcf(const HandModel& model, const Transform& root, bool wrist) {
  const Quat root_q(root.rotation);
  std::string x;
  x += "<mujoco model=\"handshape\">\n";
  x += "  <compiler angle=\"radian\"/>\n";
  x += "  <worldbody>\n";
  const std::string placed = "pos=\"" + vec(root.translation) + "\" quat=\"" + num(root_q.w()) +
                             " " + num(root_q.x()) + " " + num(root_q.y()) + " " + num(root_q.z()) +
                             "\"";
  if (wrist) {
    // The forearm at the root; the palm turned by the wrist's three hinges
    // about the wrist's centre (the palm's origin).
    x += "    <body name=\"forearm\" " + placed + ">\n";
    x += "    <body name=\"palm\">\n";
    x += "      " + std::string(kInertial) + "\n";
    x += "      <joint name=\"wrist_pronation\" type=\"hinge\" axis=\"0 0 -1\"/>\n";
    x += "      <joint name=\"wrist_flexion\" type=\"hinge\" axis=\"0 1 0\"/>\n";
    x += "      <joint name=\"wrist_deviation\" type=\"hinge\" axis=\"-1 0 0\"/>\n";
  } else {
    x += "    <body name=\"palm\" " + placed + ">\n";
  }
  x += "      <site name=\"wrist\"/>\n";
  for (int d = 0; d < kDigitCount; ++d) {
    const std::string n = digitName(d);
    const std::array<double, 3> len = segmentLengths(model, d);
    // Bodies of this digit, proximal to distal, and the rest rotation that
    // must follow the first body's hinges (see reference_hand.h).
    const std::array<std::string, 3> bodies = {
        std::string(kBodyNames[index(kFirstBody[at(d)])]),
        std::string(kBodyNames[index(kFirstBody[at(d)]) + 1]),
        std::string(kBodyNames[index(kFirstBody[at(d)]) + 2])};
    auto joint = [&](int h, const std::string& axis) {
      return "<joint name=\"" + hingeName(d, h) + "\" type=\"hinge\" axis=\"" + axis + "\"/>";
    };
    double rest_twist = 0;
    if (d == 0) {
      const ThumbGeometry& t = model.thumb();
      rest_twist = t.rest_twist;
      // R_z(-θ) · R_x(-φ) · R_z(τ), and R_z(rest_twist) after them: the two z
      // rotations commute.
      x += "      <body name=\"" + bodies[0] + "\" pos=\"" + vec(t.cmc_position) + "\">\n";
      x += "        " + std::string(kInertial) + "\n";
      x += "        " + joint(0, "0 0 -1") + "\n";
      x += "        " + joint(1, "-1 0 0") + "\n";
      x += "        " + joint(2, "0 0 1") + "\n";
    } else {
      const FingerGeometry& f = fingerOf(model, d);
      rest_twist = f.convergence_twist;
      // R_x(radiation) · R_x(spread) · R_z(twist) · R_{R_z(q) ŷ}(bend), and
      // R_z(q) after them.
      x += "      <body name=\"" + bodies[0] + "\" pos=\"" + vec(f.mcp_position) +
           "\" axisangle=\"1 0 0 " + num(f.radiation) + "\">\n";
      x += "        " + std::string(kInertial) + "\n";
      x += "        " + joint(0, "1 0 0") + "\n";
      x += "        " + joint(1, "0 0 1") + "\n";
      x += "        " + joint(2, vec(-std::sin(rest_twist), std::cos(rest_twist), 0.0)) + "\n";
    }
    const std::string twist = "0 0 1 " + num(rest_twist);
    x += "        <site name=\"" + bodies[0] + "_frame\" axisangle=\"" + twist + "\"/>\n";
    x += "        <body name=\"" + bodies[1] + "\" pos=\"" + vec(0, 0, len[0]) + "\" axisangle=\"" +
         twist + "\">\n";
    x += "          " + std::string(kInertial) + "\n";
    x += "          " + joint(3, "0 1 0") + "\n";
    x += "          <body name=\"" + bodies[2] + "\" pos=\"" + vec(0, 0, len[1]) + "\">\n";
    x += "            " + std::string(kInertial) + "\n";
    x += "            " + joint(4, "0 1 0") + "\n";
    x += "            <site name=\"" + n + "_tip\" pos=\"" + vec(0, 0, len[2]) + "\"/>\n";
    x += "          </body>\n";
    x += "        </body>\n";
    x += "      </body>\n";
  }
  x += "    </body>\n";
  if (wrist) x += "    </body>\n";
  x += "  </worldbody>\n";
  x += "</mujoco>\n";
  return x;
}

MujocoHand::MujocoHand(const HandModel& model, const Transform& root, bool wrist) {
  const std::string xml = mjcf(model, root, wrist);
  // mjVFS holds fixed-size name tables (about 2 MB): keep it off the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* file = "handshape.xml";
  const int made = mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(xml.size()));
  HANDSHAPE_ASSERT(made == 0, "MuJoCo VFS: could not make the model file");
  const int slot = mj_findFileVFS(vfs.get(), file);
  HANDSHAPE_ASSERT(slot >= 0, "MuJoCo VFS: model file missing");
  std::memcpy(vfs->filedata[slot], xml.data(), xml.size());
  char error[1000] = "";
  model_ = mj_loadXML(file, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (model_ == nullptr) std::fprintf(stderr, "MuJoCo: %s\n%s", error, xml.c_str());
  HANDSHAPE_ASSERT(model_ != nullptr, "MuJoCo could not load the generated MJCF");
  data_ = mj_makeData(model_);
  HANDSHAPE_ASSERT(data_ != nullptr, "MuJoCo could not allocate mjData");

  auto id = [&](mjtObj type, const std::string& name) {
    const int i = mj_name2id(model_, type, name.c_str());
    HANDSHAPE_ASSERT(i >= 0, "MuJoCo model lacks a named element");
    return i;
  };
  for (int d = 0; d < kDigitCount; ++d) {
    for (int h = 0; h < kHingesPerDigit; ++h)
      qpos_address_[at(d * kHingesPerDigit + h)] =
          model_->jnt_qposadr[id(mjOBJ_JOINT, hingeName(d, h))];
    tip_site_id_[at(d)] = id(mjOBJ_SITE, digitName(d) + "_tip");
  }
  for (std::size_t b = 0; b < kBodyCount; ++b) {
    const std::string name(kBodyNames[b]);
    body_id_[b] = id(mjOBJ_BODY, name);
    frame_site_id_[b] = mj_name2id(model_, mjOBJ_SITE, (name + "_frame").c_str());
  }
  if (wrist) {
    const std::array<const char*, 3> names = {"wrist_pronation", "wrist_flexion",
                                              "wrist_deviation"};
    for (std::size_t k = 0; k < names.size(); ++k)
      wrist_qpos_address_[k] = model_->jnt_qposadr[id(mjOBJ_JOINT, names[k])];
  }
  HANDSHAPE_ASSERT(model_->nq == kDigitCount * kHingesPerDigit + (wrist ? 3 : 0),
                   "one qpos per hinge");
}

MujocoHand::~MujocoHand() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

void MujocoHand::setJoints(const JointAngles& angles) {
  for (int d = 0; d < kDigitCount; ++d) {
    const DigitHinges h = digitHinges(angles, d);
    for (int i = 0; i < kHingesPerDigit; ++i)
      data_->qpos[qpos_address_[at(d * kHingesPerDigit + i)]] = h[at(i)];
  }
}

void MujocoHand::setWrist(const WristAngles& wrist) {
  HANDSHAPE_ASSERT(wrist_qpos_address_[0] >= 0, "this MuJoCo hand has no wrist");
  constexpr double kRad = 3.14159265358979323846 / 180.0;
  data_->qpos[wrist_qpos_address_[0]] = wrist.forearm_rotation * kRad;
  data_->qpos[wrist_qpos_address_[1]] = wrist.flexion * kRad;
  data_->qpos[wrist_qpos_address_[2]] = wrist.deviation * kRad;
}

void MujocoHand::kinematics() { mj_kinematics(model_, data_); }

void MujocoHand::read(HandPose& out) const {
  for (std::size_t b = 0; b < kBodyCount; ++b) {
    const int site = frame_site_id_[b];
    const mjtNum* m = site >= 0 ? data_->site_xmat + 9 * site : data_->xmat + 9 * body_id_[b];
    // MuJoCo stores 3x3 matrices row-major.
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) out.bodies[b].rotation(i, j) = m[3 * i + j];
    const mjtNum* p = data_->xpos + 3 * body_id_[b];
    out.bodies[b].translation = Vec3(p[0], p[1], p[2]);
  }
  readLandmarks(out.landmarks);
}

void MujocoHand::readLandmarks(std::array<Vec3, kLandmarkCount>& out) const {
  auto body_origin = [&](Body b) {
    const mjtNum* p = data_->xpos + 3 * body_id_[index(b)];
    return Vec3(p[0], p[1], p[2]);
  };
  out[index(Landmark::Wrist)] = body_origin(Body::Palm);
  for (int d = 0; d < kDigitCount; ++d) {
    const std::size_t b = index(kFirstBody[at(d)]);
    const std::size_t l = index(kFirstLandmark[at(d)]);
    for (std::size_t k = 0; k < 3; ++k) out[l + k] = body_origin(static_cast<Body>(b + k));
    const mjtNum* tip = data_->site_xpos + 3 * tip_site_id_[at(d)];
    out[l + 3] = Vec3(tip[0], tip[1], tip[2]);
  }
}

}  // namespace handshape::reference
