#include "handshape/formats/pose_format.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

namespace handshape {
namespace {

// Bytes in, little-endian values out; every read checks what is left first,
// and an error names the offset where the value starts.
class Cursor {
 public:
  explicit Cursor(std::string_view bytes) : bytes_(bytes) {}
  std::size_t offset() const { return offset_; }
  std::size_t left() const { return bytes_.size() - offset_; }

  Error fail(std::size_t at, const std::string& what) const {
    return Error{"offset " + std::to_string(at) + ": " + what};
  }
  Error truncated(std::string_view what, std::size_t need) const {
    return fail(offset_, "file ends inside the " + std::string(what) + " (needs " +
                             std::to_string(need) + " bytes, " + std::to_string(left()) + " left)");
  }
  template <class T>
  Result<T> read(std::string_view what) {
    if (left() < sizeof(T)) return truncated(what, sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + offset_, sizeof(T));  // x86/ARM: little-endian
    offset_ += sizeof(T);
    return value;
  }
  Result<std::string> string(std::string_view what) {
    const std::size_t start = offset_;
    Result<std::uint16_t> length = read<std::uint16_t>(what);
    if (!length) return Error{length.error()};
    if (left() < length.value())
      return fail(start, "file ends inside the " + std::string(what) + " (needs " +
                             std::to_string(2 + length.value()) + " bytes, " +
                             std::to_string(2 + left()) + " left)");
    std::string s(bytes_.substr(offset_, length.value()));
    offset_ += length.value();
    return s;
  }
  // Reads `count` float32 values into out (appended); the caller has checked
  // the size against left().
  void floats(std::size_t count, std::vector<float>& out) {
    if (count == 0) return;  // memcpy from/to a null pointer is undefined even for 0 bytes
    const std::size_t first = out.size();
    out.resize(first + count);
    std::memcpy(out.data() + first, bytes_.data() + offset_, count * sizeof(float));
    offset_ += count * sizeof(float);
  }
  void skip(std::size_t n) { offset_ += n; }

 private:
  std::string_view bytes_;
  std::size_t offset_ = 0;
};

// a * b, or nullopt on overflow of size_t.
std::optional<std::size_t> times(std::size_t a, std::size_t b) {
  if (a != 0 && b > std::numeric_limits<std::size_t>::max() / a) return std::nullopt;
  return a * b;
}

#define HANDSHAPE_TRY_READ(var, expr)          \
  auto var##_r = (expr);                       \
  if (!var##_r) return Error{var##_r.error()}; \
  const auto var = var##_r.value()

Result<PoseComponent> readComponent(Cursor& in, std::size_t index) {
  const std::string where = "component " + std::to_string(index) + "'s ";
  PoseComponent c;
  HANDSHAPE_TRY_READ(name, in.string(where + "name"));
  c.name = name;
  HANDSHAPE_TRY_READ(format, in.string(where + "point format"));
  c.format = format;
  HANDSHAPE_TRY_READ(points, in.read<std::uint16_t>(where + "number of points"));
  HANDSHAPE_TRY_READ(limbs, in.read<std::uint16_t>(where + "number of limbs"));
  HANDSHAPE_TRY_READ(colors, in.read<std::uint16_t>(where + "number of colours"));
  // Each point name takes at least its 2-byte length: bound before reserving.
  if (in.left() < std::size_t{2} * points)
    return in.truncated(where + "point names", std::size_t{2} * points);
  c.points.reserve(points);
  for (std::size_t i = 0; i < points; ++i) {
    HANDSHAPE_TRY_READ(p, in.string(where + "point " + std::to_string(i) + " name"));
    c.points.push_back(p);
  }
  const std::size_t limb_bytes = std::size_t{4} * limbs, color_bytes = std::size_t{6} * colors;
  if (in.left() < limb_bytes) return in.truncated(where + "limbs", limb_bytes);
  c.limbs.reserve(limbs);
  for (std::size_t i = 0; i < limbs; ++i) {
    const std::uint16_t from = in.read<std::uint16_t>("limb").value();
    const std::uint16_t to = in.read<std::uint16_t>("limb").value();
    c.limbs.push_back({from, to});
  }
  if (in.left() < color_bytes) return in.truncated(where + "colours", color_bytes);
  c.colors.reserve(colors);
  for (std::size_t i = 0; i < colors; ++i) {
    std::array<std::uint16_t, 3> rgb{};
    for (std::uint16_t& v : rgb) v = in.read<std::uint16_t>("colour").value();
    c.colors.push_back(rgb);
  }
  return c;
}

enum class Layout { V00, V01, V02 };

// The reference reader's version test: 0 exactly, or 0.1 / 0.2 to 3 decimals.
std::optional<Layout> layoutOf(float version) {
  if (version == 0.0f) return Layout::V00;
  const double rounded = std::round(static_cast<double>(version) * 1000.0) / 1000.0;
  if (rounded == 0.1) return Layout::V01;
  if (rounded == 0.2) return Layout::V02;
  return std::nullopt;
}

// Version 0.0: per frame a person count, per person an id and per component
// its points with all of the component's own format (coordinates, then the
// confidence). Only the first person is kept, as the reference does.
Status readBodyV00(Cursor& in, PoseFile& f) {
  HANDSHAPE_TRY_READ(fps, in.read<std::uint16_t>("frame rate"));
  HANDSHAPE_TRY_READ(frames, in.read<std::uint16_t>("number of frames"));
  f.fps = fps;
  const std::size_t points = f.header.totalPoints(), dims = f.header.dims;
  // Each frame takes at least its 2-byte person count.
  if (in.left() < std::size_t{2} * frames)
    return in.truncated("frames (" + std::to_string(frames) + " declared)",
                        std::size_t{2} * frames);
  // A frame without people is zeros from 2 bytes: bound what is decoded.
  const std::optional<std::size_t> decoded = times(std::size_t{frames}, points * (dims + 1));
  if (!decoded || *decoded > kMaxPoseFileBytes / sizeof(float))
    return in.fail(in.offset(), std::to_string(frames) + " frames × " + std::to_string(points) +
                                    " points decode to more than " + byteSize(kMaxPoseFileBytes));
  f.frames = frames;
  f.people = 1;
  std::vector<float> values;
  for (std::size_t frame = 0; frame < frames; ++frame) {
    const std::string where = "frame " + std::to_string(frame) + "'s ";
    HANDSHAPE_TRY_READ(people, in.read<std::uint16_t>(where + "number of people"));
    for (std::size_t person = 0; person < people; ++person) {
      if (in.left() < 2) return in.truncated(where + "person id", 2);
      in.skip(2);
      for (const PoseComponent& c : f.header.components) {
        const std::size_t count = c.points.size() * c.format.size();
        if (in.left() / sizeof(float) < count)
          return in.truncated(where + "points of " + c.name, count * sizeof(float));
        values.clear();
        in.floats(count, values);
        if (person != 0) continue;
        const std::size_t stride = c.format.size();
        for (std::size_t p = 0; p < c.points.size(); ++p) {
          for (std::size_t d = 0; d < dims; ++d)
            f.data.push_back(d + 1 < stride ? values[p * stride + d] : 0.0f);
          f.confidence.push_back(stride > 0 ? values[p * stride + stride - 1] : 0.0f);
        }
      }
    }
    if (people == 0) {
      f.data.resize(f.data.size() + points * dims, 0.0f);
      f.confidence.resize(f.confidence.size() + points, 0.0f);
    }
  }
  return Ok{};
}

// Versions 0.1 and 0.2: all coordinates, then all confidences.
Status readBodyV01V02(Cursor& in, PoseFile& f, Layout layout) {
  std::size_t declared_frames = 0;
  if (layout == Layout::V01) {
    HANDSHAPE_TRY_READ(fps, in.read<std::uint16_t>("frame rate"));
    HANDSHAPE_TRY_READ(frames, in.read<std::uint16_t>("number of frames"));
    f.fps = static_cast<double>(fps);
    declared_frames = frames;
  } else {
    HANDSHAPE_TRY_READ(fps, in.read<float>("frame rate"));
    HANDSHAPE_TRY_READ(frames, in.read<std::uint32_t>("number of frames"));
    f.fps = static_cast<double>(fps);
    declared_frames = frames;
  }
  if (!std::isfinite(f.fps) || f.fps < 0)
    return Error{"the frame rate is not a finite non-negative number"};
  HANDSHAPE_TRY_READ(people, in.read<std::uint16_t>("number of people"));
  f.people = people;
  const std::size_t points = f.header.totalPoints(), dims = f.header.dims;
  const std::optional<std::size_t> per_frame_values = times(people, points);
  const std::optional<std::size_t> per_frame_bytes =
      per_frame_values ? times(*per_frame_values, (dims + 1) * sizeof(float)) : std::nullopt;
  if (!per_frame_bytes) return in.fail(in.offset(), "people × points overflows");
  if (layout == Layout::V01) {
    // v0.1's 16-bit frame count overflows on long videos; the reference
    // reader takes as many whole frames as the bytes left hold.
    // A remainder means a cut or corrupt file; the reference ignores it,
    // this reader refuses it (docs/file_formats.md).
    f.frames = *per_frame_bytes == 0 ? 0 : in.left() / *per_frame_bytes;
    if (*per_frame_bytes != 0 && in.left() % *per_frame_bytes != 0)
      return in.fail(in.offset() + in.left(),
                     "file ends inside a frame: the body of " + std::to_string(in.left()) +
                         " bytes is not a whole number of " + std::to_string(*per_frame_bytes) +
                         "-byte frames");
  } else {
    const std::optional<std::size_t> need = times(declared_frames, *per_frame_bytes);
    if (!need || in.left() < *need)
      return in.fail(in.offset(), "file ends inside the body: " + std::to_string(declared_frames) +
                                      " frames × " + std::to_string(people) + " people × " +
                                      std::to_string(points) + " points need " +
                                      (need ? std::to_string(*need) : std::string("too many")) +
                                      " bytes, " + std::to_string(in.left()) + " left");
    f.frames = declared_frames;
  }
  // Bounded by the bytes left (checked above), so these allocations are too.
  in.floats(f.frames * *per_frame_values * dims, f.data);
  in.floats(f.frames * *per_frame_values, f.confidence);
  return Ok{};
}

#undef HANDSHAPE_TRY_READ

}  // namespace

std::size_t PoseHeader::totalPoints() const {
  std::size_t n = 0;
  for (const PoseComponent& c : components) n += c.points.size();
  return n;
}

std::optional<std::size_t> PoseHeader::componentOffset(std::string_view name) const {
  std::size_t n = 0;
  for (const PoseComponent& c : components) {
    if (c.name == name) return n;
    n += c.points.size();
  }
  return std::nullopt;
}

const PoseComponent* PoseHeader::component(std::string_view name) const {
  for (const PoseComponent& c : components)
    if (c.name == name) return &c;
  return nullptr;
}

float PoseFile::coordinate(std::size_t frame, std::size_t person, std::size_t point,
                           std::size_t dim) const {
  const std::size_t points = header.totalPoints();
  HANDSHAPE_ASSERT(frame < frames && person < people && point < points && dim < header.dims,
                   "PoseFile::coordinate out of range");
  return data[((frame * people + person) * points + point) * header.dims + dim];
}

float PoseFile::pointConfidence(std::size_t frame, std::size_t person, std::size_t point) const {
  const std::size_t points = header.totalPoints();
  HANDSHAPE_ASSERT(frame < frames && person < people && point < points,
                   "PoseFile::pointConfidence out of range");
  return confidence[(frame * people + person) * points + point];
}

Result<PoseFile> parsePoseFile(std::string_view bytes) {
  Cursor in(bytes);
  PoseFile f;
  Result<float> version = in.read<float>("version");
  if (!version) return Error{version.error()};
  f.header.version = version.value();
  const std::optional<Layout> layout = layoutOf(f.header.version);
  if (!layout)
    return in.fail(0, "unsupported pose-format version " + std::to_string(f.header.version) +
                          " (known: 0.0, 0.1, 0.2)");
  for (std::uint16_t* d : {&f.header.width, &f.header.height, &f.header.depth}) {
    Result<std::uint16_t> v = in.read<std::uint16_t>("dimensions");
    if (!v) return Error{v.error()};
    *d = v.value();
  }
  Result<std::uint16_t> count = in.read<std::uint16_t>("number of components");
  if (!count) return Error{count.error()};
  // A component takes at least 10 bytes (two string lengths, three counts).
  if (in.left() < std::size_t{10} * count.value())
    return in.truncated("components (" + std::to_string(count.value()) + " declared)",
                        std::size_t{10} * count.value());
  std::size_t longest_format = 0;
  for (std::size_t i = 0; i < count.value(); ++i) {
    Result<PoseComponent> c = readComponent(in, i);
    if (!c) return Error{c.error()};
    longest_format = std::max(longest_format, c.value().format.size());
    f.header.components.push_back(std::move(c).value());
  }
  if (!f.header.components.empty() && longest_format < 2)
    return in.fail(in.offset(),
                   "no component has a point format with coordinates and a "
                   "confidence (e.g. \"XYZC\")");
  f.header.dims = longest_format == 0 ? 0 : longest_format - 1;
  const Status body = *layout == Layout::V00 ? readBodyV00(in, f) : readBodyV01V02(in, f, *layout);
  if (!body) return Error{body.error()};
  return f;
}

Result<PoseFile> readPoseFile(const std::string& path) {
  Result<std::string> bytes = readTextFile(path, kMaxPoseFileBytes, "a pose-format file");
  if (!bytes) return Error{bytes.error()};
  Result<PoseFile> parsed = parsePoseFile(bytes.value());
  if (!parsed) return Error{(path == "-" ? "<stdin>" : path) + ": " + parsed.error()};
  return parsed;
}

std::optional<std::string_view> poseHandComponent(const PoseHeader& header, Side side) {
  const std::array<std::string_view, 2> names =
      side == Side::Left
          ? std::array<std::string_view, 2>{"LEFT_HAND_LANDMARKS", "hand_left_keypoints_2d"}
          : std::array<std::string_view, 2>{"RIGHT_HAND_LANDMARKS", "hand_right_keypoints_2d"};
  for (std::string_view n : names)
    if (header.component(n) != nullptr) return n;
  return std::nullopt;
}

namespace {

// Where a body component holds the arm points of one side, by point name
// (docs/file_formats.md, "pose-format files"): MediaPipe Holistic's
// POSE_LANDMARKS (LEFT_SHOULDER, RIGHT_ELBOW, ...; the full 33 points or a
// subset, so never by index) and OpenPose BODY_25's pose_keypoints_2d
// (RShoulder, LElbow, ...).
struct ArmIndices {
  std::size_t wrist = 0, elbow = 0, shoulder = 0, other_shoulder = 0;
  std::size_t dims = 0;  ///< the component's coordinates per point
};

std::optional<std::size_t> pointIndex(const PoseComponent& c, std::string_view point) {
  for (std::size_t i = 0; i < c.points.size(); ++i)
    if (c.points[i] == point) return i;
  return std::nullopt;
}

std::optional<ArmIndices> armIndices(const PoseHeader& header, Side side) {
  struct Names {
    std::string_view component, wrist, elbow, shoulder, other_shoulder;
  };
  const std::array<Names, 2> known =
      side == Side::Left
          ? std::array<Names, 2>{Names{"POSE_LANDMARKS", "LEFT_WRIST", "LEFT_ELBOW",
                                       "LEFT_SHOULDER", "RIGHT_SHOULDER"},
                                 Names{"pose_keypoints_2d", "LWrist", "LElbow", "LShoulder",
                                       "RShoulder"}}
          : std::array<Names, 2>{
                Names{"POSE_LANDMARKS", "RIGHT_WRIST", "RIGHT_ELBOW", "RIGHT_SHOULDER",
                      "LEFT_SHOULDER"},
                Names{"pose_keypoints_2d", "RWrist", "RElbow", "RShoulder", "LShoulder"}};
  for (const Names& n : known) {
    const PoseComponent* c = header.component(n.component);
    if (c == nullptr) continue;
    const std::optional<std::size_t> wrist = pointIndex(*c, n.wrist);
    const std::optional<std::size_t> elbow = pointIndex(*c, n.elbow);
    if (!wrist || !elbow) continue;  // no arm without both
    const std::size_t first = *header.componentOffset(n.component);
    ArmIndices a;
    a.wrist = first + *wrist;
    a.elbow = first + *elbow;
    const std::optional<std::size_t> shoulder = pointIndex(*c, n.shoulder);
    const std::optional<std::size_t> other = pointIndex(*c, n.other_shoulder);
    // A missing shoulder reads as not observed (its index is never used).
    a.shoulder = shoulder ? first + *shoulder : header.totalPoints();
    a.other_shoulder = other ? first + *other : header.totalPoints();
    a.dims = c->format.empty() ? 0 : std::min(c->format.size() - 1, header.dims);
    return a;
  }
  return std::nullopt;
}

// PoseHandOptions::ArmDepth::Lengths: the arm points' depth from their image
// distances and the arm's proportions (docs/fitting.md, "Orientation from
// the arm").
void depthFromLengths(LandmarkSequence& sequence, const PoseHandOptions& options) {
  constexpr std::size_t kWrist = 0, kMiddleMcp = 9;
  std::vector<double> palms;
  for (const LandmarkFrame& f : sequence.frames)
    if (f.present[kWrist] && f.present[kMiddleMcp])
      palms.push_back((f.points[kMiddleMcp] - f.points[kWrist]).norm());
  if (palms.empty()) return;
  const auto mid = palms.begin() + static_cast<std::ptrdiff_t>(palms.size() / 2);
  std::nth_element(palms.begin(), mid, palms.end());
  const double forearm = options.forearm_per_palm * *mid;
  const double upper_arm = options.upper_arm_per_palm * *mid;
  // Depth behind `from` (larger z: farther from the camera) of a point at
  // image distance d, for a segment of `length`.
  auto behind = [](const Vec3& from, const Vec3& to, double length) {
    const double d = std::hypot(to.x() - from.x(), to.y() - from.y());
    return from.z() + std::sqrt(std::max(0.0, length * length - d * d));
  };
  for (LandmarkFrame& f : sequence.frames) {
    if (!f.arm) continue;
    ArmLandmarks& a = *f.arm;
    const Vec3 wrist = f.points[kWrist];
    if (a.elbow.present()) a.elbow.position.z() = behind(wrist, a.elbow.position, forearm);
    if (a.shoulder.present())
      a.shoulder.position.z() =
          a.elbow.present() ? behind(a.elbow.position, a.shoulder.position, upper_arm) : wrist.z();
    if (a.other_shoulder.present())
      a.other_shoulder.position.z() = a.shoulder.present() ? a.shoulder.position.z() : wrist.z();
  }
}

}  // namespace

Result<LandmarkSequence> poseHandLandmarks(const PoseFile& file, Side side,
                                           const PoseHandOptions& options) {
  const std::optional<std::string_view> name = poseHandComponent(file.header, side);
  if (!name)
    return Error{"no " + std::string(handshape::name(side)) +
                 " hand component (LEFT_HAND_LANDMARKS / RIGHT_HAND_LANDMARKS or "
                 "hand_left_keypoints_2d / hand_right_keypoints_2d)"};
  const PoseComponent& c = *file.header.component(*name);
  if (c.points.size() != kLandmarkCount)
    return Error{std::string(*name) + ": " + std::to_string(c.points.size()) +
                 " points, expected " + std::to_string(kLandmarkCount)};
  if (file.frames > 0 && options.person >= file.people)
    return Error{"person " + std::to_string(options.person) + " asked for, the file has " +
                 std::to_string(file.people)};
  const std::size_t first = *file.header.componentOffset(*name);
  // The component's own coordinates: its format minus the confidence letter.
  const std::size_t dims = c.format.empty() ? 0 : std::min(c.format.size() - 1, file.header.dims);
  const double z_scale = static_cast<double>(file.header.width);
  // The arm, placed by its offsets from the body's wrist point at the hand's
  // wrist landmark: the body's and the hand's z have different origins (the
  // hips, the wrist), their x and y are the same image's pixels.
  const std::optional<ArmIndices> arm = options.arm ? armIndices(file.header, side) : std::nullopt;
  auto armPoints = [&](std::size_t frame, const Vec3& hand_wrist) -> std::optional<ArmLandmarks> {
    auto point = [&](std::size_t index, Vec3* p) -> double {
      if (index >= file.header.totalPoints()) return 0;
      const auto conf = static_cast<double>(file.pointConfidence(frame, options.person, index));
      if (!(conf > 0) || !std::isfinite(conf)) return 0;
      *p = Vec3::Zero();
      for (std::size_t d = 0; d < std::min<std::size_t>(arm->dims, 3); ++d)
        (*p)[static_cast<Eigen::Index>(d)] =
            static_cast<double>(file.coordinate(frame, options.person, index, d));
      if (arm->dims >= 3) p->z() *= z_scale;
      return p->allFinite() ? std::min(conf, 1.0) : 0.0;
    };
    Vec3 wrist = Vec3::Zero();
    if (!(point(arm->wrist, &wrist) > 0)) return std::nullopt;
    ArmLandmarks a;
    for (const auto& [index, target] : {std::pair<std::size_t, ArmPoint*>{arm->elbow, &a.elbow},
                                        {arm->shoulder, &a.shoulder},
                                        {arm->other_shoulder, &a.other_shoulder}}) {
      Vec3 p = Vec3::Zero();
      const double conf = point(index, &p);
      if (!(conf > 0)) continue;
      target->position = hand_wrist + (p - wrist);
      target->confidence = conf;
    }
    if (!a.any()) return std::nullopt;
    return a;
  };
  LandmarkSequence out;
  out.units = LandmarkUnits::ImagePixels;
  if (file.fps > 0) out.fps = file.fps;
  out.handedness = side;
  out.frames.reserve(file.frames);
  for (std::size_t frame = 0; frame < file.frames; ++frame) {
    LandmarkFrame lf;
    lf.points.fill(Vec3::Zero());  // Eigen leaves a default vector unset
    for (std::size_t i = 0; i < kLandmarkCount; ++i) {
      const std::size_t point = first + i;
      const auto conf = static_cast<double>(file.pointConfidence(frame, options.person, point));
      Vec3 p = Vec3::Zero();
      for (std::size_t d = 0; d < std::min<std::size_t>(dims, 3); ++d)
        p[static_cast<Eigen::Index>(d)] =
            static_cast<double>(file.coordinate(frame, options.person, point, d));
      if (dims >= 3) p.z() *= z_scale;
      if (!(conf > 0) || !std::isfinite(conf) || !p.allFinite()) continue;
      lf.points[i] = p;
      lf.present[i] = true;
      lf.confidence[i] = std::min(conf, 1.0);
    }
    // MediaPipe's z has its origin at the hand (the wrist); the stored
    // offset (625 in the shared files) times the width would put the hand
    // hundreds of metres away: take z from the mean of the frame's points.
    double z_sum = 0;
    int z_count = 0;
    for (std::size_t i = 0; i < kLandmarkCount; ++i)
      if (lf.present[i]) {
        z_sum += lf.points[i].z();
        ++z_count;
      }
    for (std::size_t i = 0; i < kLandmarkCount; ++i)
      if (lf.present[i]) lf.points[i].z() -= z_sum / z_count;
    if (lf.handPresent()) lf.handedness = side;
    if (arm && lf.present[0]) lf.arm = armPoints(frame, lf.points[0]);
    out.frames.push_back(lf);
  }
  if (arm && options.arm_depth == PoseHandOptions::ArmDepth::Lengths)
    depthFromLengths(out, options);
  return out;
}

Result<ImageHandScale> imageHandScale(const LandmarkSequence& sequence, double palm_length_mm) {
  HANDSHAPE_ASSERT(palm_length_mm > 0, "imageHandScale: palm length must be positive");
  constexpr std::size_t kWrist = 0, kMiddleMcp = 9;
  std::vector<double> lengths;
  for (const LandmarkFrame& f : sequence.frames)
    if (f.present[kWrist] && f.present[kMiddleMcp])
      lengths.push_back((f.points[kMiddleMcp] - f.points[kWrist]).norm());
  if (lengths.empty()) return Error{"no frame has both the wrist and the middle-finger MCP"};
  const auto mid = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2);
  std::nth_element(lengths.begin(), mid, lengths.end());
  const double median = *mid;
  if (!(median > 0) || !std::isfinite(median))
    return Error{"the median wrist to middle-finger MCP distance is not positive"};
  return ImageHandScale{palm_length_mm / median, median, lengths.size()};
}

LandmarkSequence scaledToWorldMetres(const LandmarkSequence& sequence, double mm_per_unit) {
  LandmarkSequence out = sequence;
  out.units = LandmarkUnits::WorldMetres;
  const double factor = mm_per_unit / 1000.0;
  for (LandmarkFrame& f : out.frames) {
    for (std::size_t i = 0; i < kLandmarkCount; ++i)
      if (f.present[i]) f.points[i] *= factor;
    if (f.arm)
      for (ArmPoint* a : {&f.arm->elbow, &f.arm->shoulder, &f.arm->other_shoulder})
        a->position *= factor;
  }
  return out;
}

}  // namespace handshape
