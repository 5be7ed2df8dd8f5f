// BVH writer and reader (docs/file_formats.md, "BVH"). Format: Biovision
// BVH as documented in the University of Wisconsin CS 838 notes (1999) and
// read by Blender's io_anim_bvh: HIERARCHY (ROOT / JOINT / End Site with
// OFFSET and CHANNELS), then MOTION (Frames, Frame Time, one line of channel
// values per frame, depth-first declaration order). A joint's rotation is
// the product of its rotation channels in the order listed; its world
// transform is parent · T(offset + position channels) · R.

#include "handshape/formats/bvh.h"

#include "handshape/core/assert.h"
#include "handshape/core/file_io.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace handshape {
namespace {

// Rotation orders the writer uses (channel order = multiplication order).
enum class EulerOrder { ZYX, YXZ };

// Thumb joints: Y X Z. The metacarpal relative to the palm is, in file axes,
// R_Y(-θ) · R_Z(-φ) · R_Y(ρ) with ρ = rest twist + τ in [-40°, +5°]
// (docs/model.md). Scanned over the CMC's range (θ -25..120°, φ 10..90°), the
// Y X Z decomposition's middle angle stays within 40°; Z Y X reaches 82° and
// Y Z X 85° (near gimbal lock) at full spread. (With the earlier rest twist of
// -90°, Y Z X was the order that stayed within 45°.) Fingers: Z Y X = spread,
// twist, bend, the middle being the small twist (q_i ± 10°).
// The palm relative to the forearm: Y X Z too, since forearmFromPalm =
// R_z(-pronation) R_y(flexion) R_x(-deviation) in the palm's axes is
// R_Y(-pronation) R_X(flexion) R_Z(-deviation) in the file's (palm z = file
// Y, palm y = file X, palm x = file Z): the three channels are the wrist's
// angles themselves (a left hand's pronation and deviation change sign, the
// mirror S R S), and the middle one, flexion, stays within its 80° range.
EulerOrder orderOf(Body b) {
  return (b == Body::Palm || b == Body::ThumbMetacarpal || b == Body::ThumbProximal ||
          b == Body::ThumbDistal)
             ? EulerOrder::YXZ
             : EulerOrder::ZYX;
}

constexpr std::array<BvhChannel, 3> channelsOf(EulerOrder order) {
  return order == EulerOrder::ZYX
             ? std::array{BvhChannel::Zrotation, BvhChannel::Yrotation, BvhChannel::Xrotation}
             : std::array{BvhChannel::Yrotation, BvhChannel::Xrotation, BvhChannel::Zrotation};
}

constexpr std::array<std::string_view, 6> kChannelNames = {"Xposition", "Yposition", "Zposition",
                                                           "Xrotation", "Yrotation", "Zrotation"};

std::string_view channelName(BvhChannel c) { return kChannelNames[static_cast<std::size_t>(c)]; }

double clampUnit(double v) { return std::clamp(v, -1.0, 1.0); }

// Angles (radians) in channel order such that R = R_a(first) R_b(second) R_c(third).
Vec3 decompose(const Mat3& r, EulerOrder order) {
  if (order == EulerOrder::ZYX) {
    // R = Rz(a) Ry(b) Rx(c): R20 = -sin b, R10/R00 = tan a, R21/R22 = tan c.
    const double b = std::asin(clampUnit(-r(2, 0)));
    return {std::atan2(r(1, 0), r(0, 0)), b, std::atan2(r(2, 1), r(2, 2))};
  }
  // R = Ry(a) Rx(b) Rz(c): R12 = -sin b, R02/R22 = tan a, R10/R11 = tan c.
  const double b = std::asin(clampUnit(-r(1, 2)));
  return {std::atan2(r(0, 2), r(2, 2)), b, std::atan2(r(1, 0), r(1, 1))};
}

Mat3 elementary(BvhChannel c, double radians) {
  switch (c) {
    case BvhChannel::Xrotation:
      return rotationX(radians);
    case BvhChannel::Yrotation:
      return rotationY(radians);
    case BvhChannel::Zrotation:
      return rotationZ(radians);
    default:
      break;
  }
  HANDSHAPE_ASSERT(false, "not a rotation channel");
}

// The tip landmark of each leaf body (the End Site), or -1.
int tipLandmark(Body b) {
  switch (b) {
    case Body::ThumbDistal:
      return static_cast<int>(Landmark::ThumbTip);
    case Body::IndexDistal:
      return static_cast<int>(Landmark::IndexTip);
    case Body::MiddleDistal:
      return static_cast<int>(Landmark::MiddleTip);
    case Body::RingDistal:
      return static_cast<int>(Landmark::RingTip);
    case Body::PinkyDistal:
      return static_cast<int>(Landmark::PinkyTip);
    default:
      return -1;
  }
}

class Writer {
 public:
  explicit Writer(int decimals) : decimals_(decimals) {}
  void number(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals_, v);
    std::string_view s(buf);
    // "-0.000000" reads as zero everywhere but looks like a sign error.
    if (s.front() == '-' && s.find_first_not_of("-0.") == std::string_view::npos)
      s.remove_prefix(1);
    out_ += s;
  }
  void vec(const Vec3& v) {
    for (int k = 0; k < 3; ++k) {
      out_ += ' ';
      number(v[k]);
    }
  }
  void indent(int depth) { out_.append(static_cast<std::size_t>(2 * depth), ' '); }
  std::string& text() { return out_; }

 private:
  int decimals_;
  std::string out_;
};

// The offset of each body's origin in its parent's frame (palm-frame mm), and
// of each tip in its distal body's frame, from one pose of the model.
struct Offsets {
  std::array<Vec3, kBodyCount> joint{};
  std::array<Vec3, kBodyCount> tip{};
};

Offsets offsetsOf(const HandPose& pose) {
  Offsets o;
  for (int b = 1; b < kBodyCount; ++b) {
    const Transform& p =
        pose.bodies[static_cast<std::size_t>(kBodyParents[static_cast<std::size_t>(b)])];
    const Transform& c = pose.bodies[static_cast<std::size_t>(b)];
    o.joint[static_cast<std::size_t>(b)] = p.rotation.transpose() * (c.translation - p.translation);
    if (const int tip = tipLandmark(static_cast<Body>(b)); tip >= 0)
      o.tip[static_cast<std::size_t>(b)] =
          c.rotation.transpose() * (pose.landmarks[static_cast<std::size_t>(tip)] - c.translation);
  }
  return o;
}

bool hasChildren(int b) {
  return std::find(kBodyParents.begin(), kBodyParents.end(), b) != kBodyParents.end();
}

}  // namespace

std::array<std::string, kBodyCount> bvhJointNames(BvhNaming naming, Side side) {
  std::array<std::string, kBodyCount> names;
  if (naming == BvhNaming::Model) {
    for (std::size_t b = 0; b < names.size(); ++b) names[b] = std::string(kBodyNames[b]);
    return names;
  }
  // Mixamo's hand rig: <Side>Hand, then <Side>Hand<Digit>1..3 from proximal
  // to distal; the thumb's 1 is its metacarpal.
  const std::string hand = side == Side::Right ? "RightHand" : "LeftHand";
  names[0] = hand;
  constexpr std::array<const char*, 5> kDigits = {"Thumb", "Index", "Middle", "Ring", "Pinky"};
  for (std::size_t d = 0; d < kDigits.size(); ++d)
    for (std::size_t k = 0; k < 3; ++k)
      names[1 + 3 * d + k] = hand + kDigits[d] + std::to_string(k + 1);
  return names;
}

std::string bvhForearmName(BvhNaming naming, Side side) {
  if (naming == BvhNaming::Model) return "forearm";
  return side == Side::Right ? "RightForeArm" : "LeftForeArm";
}

std::string writeBvh(const HandModel& model, Side side, std::span<const HandPose> poses,
                     double frame_time, const BvhSettings& settings) {
  HANDSHAPE_ASSERT(!poses.empty(), "a BVH needs at least one frame");
  HANDSHAPE_ASSERT(frame_time > 0 && std::isfinite(frame_time), "frame time must be positive");
  HANDSHAPE_ASSERT(settings.units_per_mm > 0 && std::isfinite(settings.units_per_mm),
                   "units_per_mm must be positive");
  HANDSHAPE_ASSERT(settings.decimals >= 1 && settings.decimals <= 12, "decimals in [1, 12]");
  const Mat3 a = palmToYUp();
  const double scale = settings.units_per_mm;

  HandPose rest;
  poseFromControls(model, HandshapeControls{}, rest, nullptr, {.side = side});
  const Offsets offsets = offsetsOf(rest);
  const std::array<std::string, kBodyCount> names = bvhJointNames(settings.naming, side);

  Writer w(settings.decimals);
  std::string& out = w.text();
  out += "HIERARCHY\n";
  // Bodies are stored parents first with each chain contiguous, so Body order
  // is the depth-first order BVH declares joints (and motion values) in.
  // The forearm is the ROOT (docs/file_formats.md, "BVH"): its origin is the
  // wrist's centre, the palm's, so the palm's OFFSET is zero.
  out += "ROOT " + bvhForearmName(settings.naming, side) + "\n{\n";
  w.indent(1);
  out += "OFFSET";
  w.vec(Vec3::Zero());
  out += "\n";
  w.indent(1);
  out += "CHANNELS 6 Xposition Yposition Zposition";
  for (BvhChannel c : channelsOf(EulerOrder::ZYX)) out += " " + std::string(channelName(c));
  out += "\n";
  std::vector<int> open{-1};  // bodies whose block is open, innermost last; -1 the forearm
  for (int b = 0; b < kBodyCount; ++b) {
    const int parent = kBodyParents[static_cast<std::size_t>(b)];
    while (!open.empty() && open.back() != parent) {
      open.pop_back();
      w.indent(static_cast<int>(open.size()));
      out += "}\n";
    }
    const int depth = static_cast<int>(open.size());
    w.indent(depth);
    out += "JOINT " + names[static_cast<std::size_t>(b)] + "\n";
    w.indent(depth);
    out += "{\n";
    w.indent(depth + 1);
    out += "OFFSET";
    w.vec(b == 0 ? Vec3::Zero() : Vec3(a * offsets.joint[static_cast<std::size_t>(b)] * scale));
    out += "\n";
    w.indent(depth + 1);
    out += "CHANNELS 3";
    for (BvhChannel c : channelsOf(orderOf(static_cast<Body>(b))))
      out += " " + std::string(channelName(c));
    out += "\n";
    open.push_back(b);
    if (!hasChildren(b)) {
      w.indent(depth + 1);
      out += "End Site\n";
      w.indent(depth + 1);
      out += "{\n";
      w.indent(depth + 2);
      out += "OFFSET";
      w.vec(a * offsets.tip[static_cast<std::size_t>(b)] * scale);
      out += "\n";
      w.indent(depth + 1);
      out += "}\n";
    }
  }
  while (!open.empty()) {
    open.pop_back();
    w.indent(static_cast<int>(open.size()));
    out += "}\n";
  }

  out += "MOTION\nFrames: " + std::to_string(poses.size()) + "\nFrame Time: ";
  w.number(frame_time);
  out += "\n";
  // Channel sets in file order: the forearm, then the bodies.
  std::array<Vec3, kBodyCount + 1> previous{};
  for (std::size_t f = 0; f < poses.size(); ++f) {
    const HandPose& pose = poses[f];
    // The hierarchy is fixed: every pose must be of this model and side.
    const Offsets o = offsetsOf(pose);
    for (std::size_t b = 1; b < o.joint.size(); ++b)
      HANDSHAPE_ASSERT((o.joint[b] - offsets.joint[b]).norm() < 1e-6,
                       "poses must come from this model and side");
    {
      const Vec3 p = a * pose.forearm.translation * scale;
      for (int k = 0; k < 3; ++k) {
        w.number(p[k]);
        out += ' ';
      }
    }
    // j = 0: the forearm (its world rotation); j = 1 + b: body b relative to
    // its parent, the palm's to the forearm (the wrist, Y X Z = the forearm
    // rotation, flexion, deviation: see orderOf).
    for (int j = 0; j <= kBodyCount; ++j) {
      const auto ji = static_cast<std::size_t>(j);
      Mat3 relative = pose.forearm.rotation;
      EulerOrder order = EulerOrder::ZYX;
      if (j > 0) {
        const auto bi = ji - 1;
        const int parent = kBodyParents[bi];
        const Mat3& parent_rotation = parent < 0
                                          ? pose.forearm.rotation
                                          : pose.bodies[static_cast<std::size_t>(parent)].rotation;
        relative = parent_rotation.transpose() * pose.bodies[bi].rotation;
        order = orderOf(static_cast<Body>(bi));
      }
      Vec3 angles = decompose(a * relative * a.transpose(), order);
      angles *= kRadToDeg;
      // Keep each channel within 180° of the previous frame so that readers
      // interpolating the values never spin the long way round.
      if (f > 0)
        for (int k = 0; k < 3; ++k)
          angles[k] -= 360.0 * std::round((angles[k] - previous[ji][k]) / 360.0);
      previous[ji] = angles;
      for (int k = 0; k < 3; ++k) {
        w.number(angles[k]);
        out += (j == kBodyCount && k == 2) ? '\n' : ' ';
      }
    }
  }
  return out;
}

std::string bvhFromHandshape(const HandModel& model, const Handshape& handshape,
                             const BvhSettings& settings) {
  HandPose pose;
  // Held as its orientation says: the forearm (the root joint) and the wrist
  // carry it.
  poseFromControls(
      model, handshape.controls, pose, nullptr,
      heldPoseOptions(model, handshape.side, handshape.orientation.value_or(HandOrientation{})));
  return writeBvh(model, handshape.side, std::span<const HandPose>(&pose, 1), 1.0 / 30.0, settings);
}

std::string bvhFromSequence(const HandModel& model, const HandshapeSequence& sequence, double fps,
                            const BvhSettings& settings) {
  HANDSHAPE_ASSERT(checkAnimationSize(sequence, fps).ok(), "check the animation's size first");
  const auto last = static_cast<std::size_t>(std::ceil(sequence.duration() * fps - 1e-9));
  std::vector<HandPose> poses(last + 1);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double t = static_cast<double>(i) / fps;
    // The forearm turns with the keys' orientations (sampleOrientation) and
    // moves along the root trajectory (samplePosition), the palm turns with
    // the wrist's angles.
    poseFromControls(model, sampleControls(model, sequence, t), poses[i], nullptr,
                     heldPoseOptions(model, sequence.side, sampleOrientation(sequence, t),
                                     samplePosition(sequence, t)));
  }
  return writeBvh(model, sequence.side, poses, 1.0 / fps, settings);
}

// --- Reader -------------------------------------------------------------------

std::size_t BvhClip::channelCount() const {
  std::size_t n = 0;
  for (const BvhJoint& j : joints) n += j.channels.size();
  return n;
}

namespace {

// Bounds that keep a hostile file from exhausting memory before it is
// rejected; real mocap skeletons have < 300 joints.
constexpr std::size_t kMaxJoints = 10000;
constexpr std::size_t kMaxBvhFileBytes = 256 * kMiB;  // 100,000 frames of a full-body clip

struct Token {
  std::string_view text;
  int line;
};

std::vector<Token> tokenize(std::string_view text, int first_line) {
  std::vector<Token> tokens;
  int line = first_line;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
    } else {
      std::size_t j = i;
      while (j < text.size() && text[j] != ' ' && text[j] != '\t' && text[j] != '\r' &&
             text[j] != '\n')
        ++j;
      tokens.push_back({text.substr(i, j - i), line});
      i = j;
    }
  }
  return tokens;
}

std::string at(int line) { return "line " + std::to_string(line); }

Result<double> parseNumber(std::string_view s, const std::string& where) {
  double v = 0;
  const char* begin = s.data();
  if (!s.empty() && s.front() == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size())
    return Error{where + ": expected a number, got \"" + std::string(s) + "\""};
  if (!std::isfinite(v)) return Error{where + ": not a finite number (" + std::string(s) + ")"};
  return v;
}

class HierarchyParser {
 public:
  explicit HierarchyParser(std::vector<Token> tokens) : tokens_(std::move(tokens)) {}

  Result<std::vector<BvhJoint>> parse() {
    if (Status s = expect("HIERARCHY"); !s) return Error{s.error()};
    if (Status s = expect("ROOT"); !s) return Error{s.error()};
    std::vector<BvhJoint> joints;
    // Iterative depth-first parse: `stack` holds the open joints.
    std::vector<int> stack;
    if (Status s = jointBody(joints, -1, stack); !s) return Error{s.error()};
    while (!stack.empty()) {
      if (pos_ >= tokens_.size())
        return Error{"unexpected end of file inside joint \"" +
                     joints[static_cast<std::size_t>(stack.back())].name + "\" (missing \"}\")"};
      const Token& t = tokens_[pos_];
      if (t.text == "}") {
        ++pos_;
        stack.pop_back();
      } else if (t.text == "JOINT") {
        ++pos_;
        if (Status s = jointBody(joints, stack.back(), stack); !s) return Error{s.error()};
      } else if (t.text == "End") {
        ++pos_;
        if (Status s = endSite(joints[static_cast<std::size_t>(stack.back())]); !s)
          return Error{s.error()};
      } else {
        return Error{at(t.line) + ": expected JOINT, End Site or \"}\", got \"" +
                     std::string(t.text) + "\""};
      }
    }
    if (pos_ < tokens_.size())
      return Error{at(tokens_[pos_].line) + ": expected MOTION after the hierarchy, got \"" +
                   std::string(tokens_[pos_].text) + "\""};
    return joints;
  }

 private:
  int lineHere() const {
    if (pos_ < tokens_.size()) return tokens_[pos_].line;
    return tokens_.empty() ? 1 : tokens_.back().line;
  }

  Status expect(std::string_view word) {
    if (pos_ >= tokens_.size())
      return Error{at(lineHere()) + ": expected \"" + std::string(word) + "\", got end of file"};
    if (tokens_[pos_].text != word)
      return Error{at(tokens_[pos_].line) + ": expected \"" + std::string(word) + "\", got \"" +
                   std::string(tokens_[pos_].text) + "\""};
    ++pos_;
    return Ok{};
  }

  Status vec3(Vec3* out) {
    for (int k = 0; k < 3; ++k) {
      if (pos_ >= tokens_.size())
        return Error{at(lineHere()) + ": expected OFFSET x y z, got end of file"};
      Result<double> v = parseNumber(tokens_[pos_].text, at(tokens_[pos_].line) + ": OFFSET");
      if (!v) return Error{v.error()};
      (*out)[k] = v.value();
      ++pos_;
    }
    return Ok{};
  }

  // After ROOT/JOINT: name { OFFSET x y z CHANNELS n ... ; leaves `{` open.
  Status jointBody(std::vector<BvhJoint>& joints, int parent, std::vector<int>& stack) {
    if (joints.size() >= kMaxJoints) return Error{at(lineHere()) + ": too many joints"};
    if (pos_ >= tokens_.size()) return Error{at(lineHere()) + ": expected a joint name"};
    BvhJoint j;
    j.parent = parent;
    j.name = std::string(tokens_[pos_].text);
    if (j.name == "{") return Error{at(tokens_[pos_].line) + ": joint without a name"};
    ++pos_;
    if (Status s = expect("{"); !s) return s;
    if (Status s = expect("OFFSET"); !s) return s;
    if (Status s = vec3(&j.offset); !s) return s;
    if (Status s = expect("CHANNELS"); !s) return s;
    if (pos_ >= tokens_.size()) return Error{at(lineHere()) + ": expected a channel count"};
    const Token& count = tokens_[pos_++];
    int n = -1;
    const auto [ptr, ec] =
        std::from_chars(count.text.data(), count.text.data() + count.text.size(), n);
    if (ec != std::errc() || ptr != count.text.data() + count.text.size() || n < 0 || n > 6)
      return Error{at(count.line) + ": CHANNELS: expected a count from 0 to 6, got \"" +
                   std::string(count.text) + "\""};
    for (int c = 0; c < n; ++c) {
      if (pos_ >= tokens_.size()) return Error{at(lineHere()) + ": expected a channel name"};
      const Token& t = tokens_[pos_++];
      const auto it = std::find(kChannelNames.begin(), kChannelNames.end(), t.text);
      if (it == kChannelNames.end())
        return Error{at(t.line) + ": unknown channel \"" + std::string(t.text) +
                     "\" (expected Xposition .. Zrotation)"};
      const auto channel = static_cast<BvhChannel>(it - kChannelNames.begin());
      if (std::find(j.channels.begin(), j.channels.end(), channel) != j.channels.end())
        return Error{at(t.line) + ": channel " + std::string(t.text) + " listed twice"};
      j.channels.push_back(channel);
    }
    joints.push_back(std::move(j));
    stack.push_back(static_cast<int>(joints.size()) - 1);
    return Ok{};
  }

  Status endSite(BvhJoint& joint) {
    if (Status s = expect("Site"); !s) return s;
    if (joint.end_site)
      return Error{at(lineHere()) + ": a second End Site in \"" + joint.name + "\""};
    if (Status s = expect("{"); !s) return s;
    if (Status s = expect("OFFSET"); !s) return s;
    Vec3 offset;
    if (Status s = vec3(&offset); !s) return s;
    if (Status s = expect("}"); !s) return s;
    joint.end_site = offset;
    return Ok{};
  }

  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
};

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

Result<BvhClip> parseBvh(std::string_view text) {
  // Split at the MOTION line: the hierarchy is free-form tokens, the motion
  // is one frame per line.
  std::size_t motion = std::string_view::npos;
  int motion_line = 1;
  {
    int line = 1;
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t end = std::min(text.find('\n', start), text.size());
      if (trim(text.substr(start, end - start)) == "MOTION") {
        motion = start;
        motion_line = line;
        break;
      }
      if (end == text.size()) break;
      start = end + 1;
      ++line;
    }
  }
  if (motion == std::string_view::npos) {
    // Still parse the hierarchy first so that a broken one is named.
    Result<std::vector<BvhJoint>> joints = HierarchyParser(tokenize(text, 1)).parse();
    if (!joints) return Error{joints.error()};
    return Error{"missing MOTION section"};
  }
  Result<std::vector<BvhJoint>> joints =
      HierarchyParser(tokenize(text.substr(0, motion), 1)).parse();
  if (!joints) return Error{joints.error()};
  BvhClip clip;
  clip.joints = std::move(joints).value();
  const std::size_t channels = clip.channelCount();

  // Lines after MOTION.
  std::vector<std::pair<std::string_view, int>> lines;
  {
    std::size_t start = text.find('\n', motion);
    int line = motion_line + 1;
    while (start != std::string_view::npos && start < text.size()) {
      ++start;
      const std::size_t end = std::min(text.find('\n', start), text.size());
      const std::string_view l = trim(text.substr(start, end - start));
      if (!l.empty()) lines.emplace_back(l, line);
      ++line;
      start = end == text.size() ? std::string_view::npos : end;
    }
  }
  const auto header = [&](std::size_t i, std::string_view label) -> Result<std::string_view> {
    if (i >= lines.size())
      return Error{"MOTION: missing \"" + std::string(label) + "\" (end of file)"};
    if (lines[i].first.substr(0, label.size()) != label)
      return Error{at(lines[i].second) + ": expected \"" + std::string(label) + "\", got \"" +
                   std::string(lines[i].first) + "\""};
    return trim(lines[i].first.substr(label.size()));
  };
  Result<std::string_view> frames_text = header(0, "Frames:");
  if (!frames_text) return Error{frames_text.error()};
  std::size_t frame_count = 0;
  {
    const std::string_view s = frames_text.value();
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), frame_count);
    if (ec != std::errc() || ptr != s.data() + s.size() || s.empty())
      return Error{at(lines[0].second) + ": Frames: expected a whole number, got \"" +
                   std::string(s) + "\""};
  }
  Result<std::string_view> time_text = header(1, "Frame Time:");
  if (!time_text) return Error{time_text.error()};
  Result<double> frame_time = parseNumber(time_text.value(), at(lines[1].second) + ": Frame Time");
  if (!frame_time) return Error{frame_time.error()};
  if (frame_time.value() <= 0)
    return Error{at(lines[1].second) + ": Frame Time must be positive, got " +
                 std::string(time_text.value())};
  clip.frame_time = frame_time.value();

  const std::size_t given = lines.size() - 2;
  if (given < frame_count)
    return Error{"MOTION: Frames: " + std::to_string(frame_count) + " but only " +
                 std::to_string(given) + " frame lines (truncated?)"};
  if (given > frame_count)
    return Error{at(lines[2 + frame_count].second) +
                 ": more frame lines than Frames: " + std::to_string(frame_count)};
  clip.frames.reserve(frame_count);
  for (std::size_t f = 0; f < frame_count; ++f) {
    const auto& [l, line] = lines[2 + f];
    const std::string where = "frame " + std::to_string(f) + " (" + at(line) + ")";
    std::vector<double> values;
    values.reserve(channels);
    for (const Token& t : tokenize(l, line)) {
      Result<double> v = parseNumber(t.text, where);
      if (!v) return Error{v.error()};
      values.push_back(v.value());
    }
    if (values.size() != channels)
      return Error{where + ": expected " + std::to_string(channels) + " values, got " +
                   std::to_string(values.size())};
    clip.frames.push_back(std::move(values));
  }
  return clip;
}

Result<BvhClip> readBvhFile(const std::string& path) {
  Result<std::string> text = readTextFile(path, kMaxBvhFileBytes, "a BVH file");
  if (!text) return Error{text.error()};
  Result<BvhClip> clip = parseBvh(text.value());
  if (!clip) return Error{path + ": " + clip.error()};
  return clip;
}

BvhPositions bvhPositions(const BvhClip& clip, std::size_t frame) {
  HANDSHAPE_ASSERT(frame < clip.frames.size(), "frame index out of range");
  const std::vector<double>& values = clip.frames[frame];
  HANDSHAPE_ASSERT(values.size() == clip.channelCount(), "frame has one value per channel");
  std::vector<Transform> world(clip.joints.size());
  BvhPositions out;
  std::size_t v = 0;
  for (std::size_t j = 0; j < clip.joints.size(); ++j) {
    const BvhJoint& joint = clip.joints[j];
    Transform local;
    local.translation = joint.offset;
    for (BvhChannel c : joint.channels) {
      const double value = values[v++];
      switch (c) {
        case BvhChannel::Xposition:
          local.translation.x() += value;
          break;
        case BvhChannel::Yposition:
          local.translation.y() += value;
          break;
        case BvhChannel::Zposition:
          local.translation.z() += value;
          break;
        default:
          local.rotation = local.rotation * elementary(c, value * kDegToRad);
          break;
      }
    }
    HANDSHAPE_ASSERT(joint.parent < static_cast<int>(j), "joints are stored parents first");
    world[j] = joint.parent < 0 ? local : world[static_cast<std::size_t>(joint.parent)] * local;
    out.joints.push_back(world[j].translation);
  }
  for (std::size_t j = 0; j < clip.joints.size(); ++j)
    if (clip.joints[j].end_site) out.end_sites.push_back(world[j].apply(*clip.joints[j].end_site));
  return out;
}

}  // namespace handshape
