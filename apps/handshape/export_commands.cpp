#include "export_commands.h"

#include "handshape/core/file_io.h"
#include "handshape/formats/gltf.h"
#include "handshape/formats/handshape_json.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/mesh/bone_box_mesh.h"

#include <CLI/CLI.hpp>

#include "cli_context.h"
#include "cli_util.h"
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

namespace handshape::cli {
namespace {

int fail(const std::string& what, const std::string& why) {
  // readTextFile's errors already start with the path.
  const std::string prefix = what + ": ";
  std::cerr << "Error loading " << what << ": "
            << (why.starts_with(prefix) ? why.substr(prefix.size()) : why) << '\n';
  return kExitBadInput;
}

std::optional<ExportFormat> formatFromExtension(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".glb") return ExportFormat::Glb;
  if (ext == ".gltf") return ExportFormat::Gltf;
  if (ext == ".bvh") return ExportFormat::Bvh;
  if (ext == ".json") return ExportFormat::Landmarks;
  return std::nullopt;
}

void warnClamps(const HandModel& model, const HandshapeControls& controls,
                const std::string& where) {
  ClampReport clamps;
  (void)jointAngles(model, controls, &clamps);
  for (const ClampedControl& c : clamps)
    std::cerr << "warning: " << where << name(c.control) << " clamped from " << c.asked << " to "
              << c.used << '\n';
}

// NAME or file: a path that exists (or "-") is a file; anything else is a
// name for the resolver.
Result<Handshape> loadHandshape(const ExportSettings& s) {
  std::error_code ec;
  if (s.input == "-" || std::filesystem::exists(s.input, ec)) {
    Result<std::string> text = readTextFile(s.input, kMaxHandshapeFileBytes, "a handshape file");
    if (!text) return Error{text.error()};
    return parseHandshape(text.value());
  }
  if (!s.resolver)
    return Error{"no such file, and no handshape library is connected to resolve it as a name"};
  return s.resolver(s.input);
}

// The movement of a NAME input that is no file (J, Z), if it has one.
std::optional<HandshapeSequence> movementOf(const ExportSettings& s) {
  std::error_code ec;
  if (!s.movement || s.input == "-" || std::filesystem::exists(s.input, ec)) return std::nullopt;
  return s.movement(s.input);
}

Result<HandshapeSequence> loadSequence(const ExportSettings& s) {
  Result<std::string> text = readTextFile(s.sequence, kMaxSequenceFileBytes, "a sequence file");
  if (!text) return Error{text.error()};
  const std::filesystem::path base = std::filesystem::path(s.sequence).parent_path();
  const HandshapeResolver resolver = [&](std::string_view key) -> Result<Handshape> {
    const std::string name(key);
    if (name.size() > 5 && name.ends_with(".json")) {
      const std::string path = (base / name).string();
      Result<std::string> t = readTextFile(path, kMaxHandshapeFileBytes, "a handshape file");
      if (!t) return Error{t.error()};
      Result<Handshape> h = parseHandshape(t.value());
      if (!h) return Error{path + ": " + h.error()};
      return h;
    }
    if (!s.resolver) return Error{"no handshape library is connected to resolve names"};
    return s.resolver(key);
  };
  return parseHandshapeSequence(text.value(), resolver);
}

// Landmarks of a sequence at i / fps, as the BVH frames.
LandmarkSequence landmarkFrames(const HandModel& model, const HandshapeSequence& seq, double fps) {
  LandmarkSequence out;
  out.units = LandmarkUnits::WorldMetres;
  out.fps = fps;
  out.handedness = seq.side;
  // Bounded by checkAnimationSize.
  const auto last = static_cast<std::size_t>(std::ceil(seq.duration() * fps - 1e-9));
  HandPose pose;
  for (std::size_t i = 0; i <= last; ++i) {
    poseFromControls(model, sampleControls(model, seq, static_cast<double>(i) / fps), pose, nullptr,
                     {.side = seq.side});
    out.frames.push_back(landmarkFrameFromPose(pose, seq.side));
  }
  return out;
}

// The output's format and the frame rate, or an error printed.
std::optional<ExportFormat> checkOutput(const ExportSettings& s) {
  const std::optional<ExportFormat> format = s.format ? s.format : formatFromExtension(s.output);
  if (!format) {
    std::cerr << "Error: cannot tell the format of " << s.output
              << " from its extension; pass --format glb|gltf|bvh|landmarks\n";
    return std::nullopt;
  }
  if (!(s.fps > 0) || !std::isfinite(s.fps)) {
    std::cerr << "Error: --fps must be a positive number\n";
    return std::nullopt;
  }
  if (s.fps > kMaxAnimationFps) {
    std::cerr << "Error: --fps " << s.fps << " is over the limit of " << kMaxAnimationFps << '\n';
    return std::nullopt;
  }
  return format;
}

// The part of `export` after loading: the bytes of the format, written
// atomically. Exactly one of `seq` and `shape` is set.
int writeExport(const ExportSettings& s, ExportFormat format, const HandModel& model,
                const HandshapeSequence* seq, const Handshape* shape) {
  const bool is_sequence = seq != nullptr;
  std::string bytes;
  switch (format) {
    case ExportFormat::Glb:
    case ExportFormat::Gltf: {
      std::optional<SkinnedMesh> mesh;
      if (s.mesh) {
        if (s.mesh_builder) {
          Result<SkinnedMesh> built = s.mesh_builder(model);
          if (!built) return fail("the hand mesh", built.error());
          mesh = std::move(built).value();
        } else {
          mesh = boneBoxMesh(model);
        }
      }
      GltfSettings g;
      g.binary = format == ExportFormat::Glb;
      g.fps = s.fps;
      const SkinnedMesh* m = mesh ? &*mesh : nullptr;
      Result<GltfFile> file = is_sequence ? gltfFromSequence(model, *seq, m, g)
                                          : gltfFromHandshape(model, *shape, m, g);
      if (!file)
        return fail(!is_sequence         ? displayName(s.input)
                    : s.sequence.empty() ? std::string("the animation")
                                         : displayName(s.sequence),
                    file.error());
      bytes = std::move(file).value().bytes;
      break;
    }
    case ExportFormat::Bvh:
      bytes = is_sequence ? bvhFromSequence(model, *seq, s.fps, s.bvh)
                          : bvhFromHandshape(model, *shape, s.bvh);
      break;
    case ExportFormat::Landmarks: {
      LandmarkSequence frames;
      if (is_sequence) {
        frames = landmarkFrames(model, *seq, s.fps);
      } else {
        HandPose pose;
        poseFromControls(model, shape->controls, pose, nullptr, {.side = shape->side});
        frames.handedness = shape->side;
        frames.frames.push_back(landmarkFrameFromPose(pose, shape->side));
      }
      Result<nlohmann::json> j = landmarksToJson(
          frames, {.shape = s.landmarks_shape,
                   .single_frame = !is_sequence && s.landmarks_shape != LandmarkShape::Envelope});
      if (!j) return fail("landmarks", j.error());
      bytes = j.value().dump(1) + "\n";
      break;
    }
  }
  if (Status w = writeFileAtomic(s.output, bytes); !w) {
    std::cerr << "Error writing " << w.error() << '\n';
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

std::optional<ExportFormat> exportFormatFromName(const std::string& text) {
  if (text == "glb") return ExportFormat::Glb;
  if (text == "gltf") return ExportFormat::Gltf;
  if (text == "bvh") return ExportFormat::Bvh;
  if (text == "landmarks") return ExportFormat::Landmarks;
  return std::nullopt;
}

int runExport(const ExportSettings& s) {
  const std::optional<ExportFormat> format = checkOutput(s);
  if (!format) return kExitBadInput;
  const HandModel& model = HandModel::standard();
  const bool is_sequence = !s.sequence.empty();
  std::optional<Handshape> shape;
  std::optional<HandshapeSequence> seq;
  if (is_sequence) {
    Result<HandshapeSequence> r = loadSequence(s);
    if (!r) return fail(displayName(s.sequence), r.error());
    seq = std::move(r).value();
    if (Status size = checkAnimationSize(*seq, s.fps); !size)
      return fail(displayName(s.sequence), size.error());
    if (s.side) seq = sequenceForSide(*seq, *s.side);
    for (std::size_t i = 0; i < seq->keys.size(); ++i)
      warnClamps(model, seq->keys[i].handshape.controls, "keys[" + std::to_string(i) + "] ");
  } else if (std::optional<HandshapeSequence> moving = movementOf(s)) {
    // `export j`: the letter's movement, exported as an animation.
    seq = s.side ? sequenceForSide(*moving, *s.side) : std::move(*moving);
    if (Status size = checkAnimationSize(*seq, s.fps); !size) return fail(s.input, size.error());
  } else {
    Result<Handshape> r = loadHandshape(s);
    if (!r) return fail(displayName(s.input), r.error());
    shape = std::move(r).value();
    if (s.side) shape = handshapeForSide(*shape, *s.side);
    warnClamps(model, shape->controls, "");
  }

  return writeExport(s, *format, model, seq ? &*seq : nullptr, shape ? &*shape : nullptr);
}

int exportSequence(const ExportSettings& s, HandshapeSequence seq) {
  const std::optional<ExportFormat> format = checkOutput(s);
  if (!format) return kExitBadInput;
  if (Status size = checkAnimationSize(seq, s.fps); !size)
    return fail("the animation", size.error());
  if (s.side) seq = sequenceForSide(seq, *s.side);
  return writeExport(s, *format, HandModel::standard(), &seq, nullptr);
}

void registerExportCommands(CLI::App& app, CliContext& context) {
  // Filled during the parse, read when the command runs (cli_context.h).
  struct State {
    ExportSettings exp;
    std::string format, hand, bvh_units = "cm", bvh_names = "model", landmarks = "mediapipe";
    bool no_mesh = false;
  };
  const auto st = std::make_shared<State>();
  ExportSettings& exp = st->exp;
  CLI::App* export_cmd = app.add_subcommand(
      "export", "Export a handshape (or a sequence) as glTF/GLB, BVH or landmark JSON");
  export_cmd->add_option("input", exp.input, "handshape file, - for standard input, or a name");
  export_cmd->add_option("--sequence", exp.sequence,
                         "handshape-sequence/1 file: export an animation");
  export_cmd->add_option("-o,--output", exp.output, "file to write")->required();
  export_cmd->add_option("--format", st->format, "default: from the output's extension")
      ->check(CLI::IsMember({"glb", "gltf", "bvh", "landmarks"}));
  export_cmd->add_option("--hand", st->hand, "override the hand")
      ->check(CLI::IsMember({"left", "right"}));
  export_cmd->add_option("--fps", exp.fps, "animation samples per second")->default_val(30.0);
  export_cmd->add_flag("--no-mesh", st->no_mesh, "glTF: the skeleton only, no skinned mesh");
  export_cmd->add_option("--bvh-units", st->bvh_units, "BVH lengths")
      ->check(CLI::IsMember({"cm", "mm", "m"}));
  export_cmd->add_option("--bvh-names", st->bvh_names, "BVH joint names")
      ->check(CLI::IsMember({"model", "mixamo"}));
  export_cmd->add_option("--landmarks-shape", st->landmarks, "landmark JSON shape")
      ->check(CLI::IsMember({"mediapipe", "arrays", "envelope"}));
  export_cmd->callback([&context, st] {
    if (st->exp.input.empty() == st->exp.sequence.empty())
      throw CLI::ValidationError("export", "give either a handshape (FILE or NAME) or --sequence");
    context.command = [&context, st] {
      ExportSettings& s = st->exp;
      s.format = exportFormatFromName(st->format);
      if (!st->hand.empty()) s.side = st->hand == "left" ? Side::Left : Side::Right;
      s.mesh = !st->no_mesh;
      s.bvh.units_per_mm = st->bvh_units == "mm" ? 1.0 : st->bvh_units == "m" ? 1e-3 : 0.1;
      s.bvh.naming = st->bvh_names == "mixamo" ? BvhNaming::Mixamo : BvhNaming::Model;
      s.landmarks_shape = st->landmarks == "arrays"     ? LandmarkShape::Arrays
                          : st->landmarks == "envelope" ? LandmarkShape::Envelope
                                                        : LandmarkShape::MediaPipe;
      // Names in `export NAME` and in sequences, `export j`'s movement and the
      // skinned hand surface: the context's (cli_context.h).
      s.resolver = context.resolver;
      s.movement = context.movement;
      s.mesh_builder = context.mesh_builder;
      return runExport(s);
    };
  });
}

}  // namespace handshape::cli
