// `handshape`: the command-line tool. This file only parses flags into the
// settings of commands.h and calls one run function.

#include "handshape/mesh/hand_mesh.h"

#include <CLI/CLI.hpp>

#include "commands.h"
#include "export_commands.h"
#include "fit_commands.h"
#include "lexicon_commands.h"
#include "library_commands.h"
#include "notation_commands.h"
#include "render_commands.h"
#include "spell_commands.h"
#include "studio_commands.h"
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <string>

namespace {
// Beyond these no model is meant (HandModel::create refuses what it cannot
// build within them); CLI11's own PositiveNumber would print its bound,
// DBL_MIN, with 309 digits.
const CLI::Range kHandSizeRange(1.0, 10000.0);

// --hand-length / --hand-breadth on a command that builds a model.
void addHandSizeOptions(CLI::App* cmd, handshape::cli::HandSizeSettings& size) {
  cmd->add_option("--hand-length", size.hand_length_mm,
                  "hand length in mm, wrist crease to middle fingertip (default 190)")
      ->check(kHandSizeRange);
  cmd->add_option("--hand-breadth", size.hand_breadth_mm,
                  "hand breadth in mm across the MCPs of index to pinky (default 84)")
      ->check(kHandSizeRange);
}

// Finite angles only: CLI11 reads "nan" and "inf" as numbers, and an orbit
// camera at NaN degrees draws nothing.
const CLI::Validator kFiniteDegrees(
    [](const std::string& text) -> std::string {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !std::isfinite(v))
        return "expected a finite number of degrees, got " + text;
      return {};
    },
    "DEGREES");
}  // namespace

// Parses the flags and runs one command; main checks what it printed.
int run(int argc, char** argv) {
  using namespace handshape;
  CLI::App app{"Handshape: an articulated model of the human hand for sign language"};
  app.require_subcommand(1);

  cli::PoseSettings pose;
  std::string pose_hand;
  CLI::App* pose_cmd = app.add_subcommand(
      "pose", "Pose a handshape file and print landmarks, joint angles and bodies as JSON");
  pose_cmd->add_option("file", pose.input, "handshape JSON file, or - for standard input")
      ->default_val("-");
  pose_cmd->add_option("--hand", pose_hand, "override the file's hand")
      ->check(CLI::IsMember({"left", "right"}));
  pose_cmd->add_flag("--compact", pose.output.compact, "print one-line JSON");
  addHandSizeOptions(pose_cmd, pose.size);
  std::string pose_shape;  // the handshape library: pose --shape NAME
  pose_cmd->add_option("--shape", pose_shape, "pose a library handshape by name instead of a file");

  cli::ModelSettings model;
  CLI::App* model_cmd =
      app.add_subcommand("model", "Print the model: geometry, rest frames, twists q_i, limits");
  model_cmd->add_flag("--compact", model.output.compact, "print one-line JSON");
  addHandSizeOptions(model_cmd, model.size);

  cli::LibraryCommands library_commands(app);    // list, show, check, solve, report
  cli::NotationCommands notation_commands(app);  // notate, from-notation (notation_commands.h)
  // export (export_commands.h): handshape or sequence -> glTF / GLB / BVH / landmarks.
  cli::ExportSettings exp;
  std::string exp_format, exp_hand, exp_bvh_units = "cm", exp_bvh_names = "model",
                                    exp_landmarks = "mediapipe";
  bool exp_no_mesh = false;
  CLI::App* export_cmd = app.add_subcommand(
      "export", "Export a handshape (or a sequence) as glTF/GLB, BVH or landmark JSON");
  export_cmd->add_option("input", exp.input, "handshape file, - for standard input, or a name");
  export_cmd->add_option("--sequence", exp.sequence,
                         "handshape-sequence/1 file: export an animation");
  export_cmd->add_option("-o,--output", exp.output, "file to write")->required();
  export_cmd->add_option("--format", exp_format, "default: from the output's extension")
      ->check(CLI::IsMember({"glb", "gltf", "bvh", "landmarks"}));
  export_cmd->add_option("--hand", exp_hand, "override the hand")
      ->check(CLI::IsMember({"left", "right"}));
  export_cmd->add_option("--fps", exp.fps, "animation samples per second")->default_val(30.0);
  export_cmd->add_flag("--no-mesh", exp_no_mesh, "glTF: the skeleton only, no skinned mesh");
  export_cmd->add_option("--bvh-units", exp_bvh_units, "BVH lengths")
      ->check(CLI::IsMember({"cm", "mm", "m"}));
  export_cmd->add_option("--bvh-names", exp_bvh_names, "BVH joint names")
      ->check(CLI::IsMember({"model", "mixamo"}));
  export_cmd->add_option("--landmarks-shape", exp_landmarks, "landmark JSON shape")
      ->check(CLI::IsMember({"mediapipe", "arrays", "envelope"}));
  export_cmd->callback([&] {
    if (exp.input.empty() == exp.sequence.empty())
      throw CLI::ValidationError("export", "give either a handshape (FILE or NAME) or --sequence");
  });

  // spell (spell_commands.h): text -> a fingerspelled animation.
  cli::SpellCommandSettings spl;
  spl.exp.fps = 60.0;
  std::string spl_format, spl_hand;
  bool spl_straight = false, spl_no_mesh = false;
  CLI::App* spell_cmd = app.add_subcommand(
      "spell", "Fingerspell text (A-Z, 0-9) as an animation: sequence JSON, GLB, BVH or landmarks");
  spell_cmd->add_option("text", spl.text, "the letters and digits to spell");
  spell_cmd->add_option("-o,--output", spl.exp.output,
                        ".json sequence, .landmarks.json, .glb, .gltf or .bvh");
  spell_cmd->add_option("--format", spl_format, "default: from the output's extension")
      ->check(CLI::IsMember({"sequence", "landmarks", "glb", "gltf", "bvh"}));
  spell_cmd->add_option("--rate", spl.spell.letters_per_second, "letters per second")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 20.0));
  spell_cmd
      ->add_option("--hold", spl.spell.hold_fraction,
                   "fraction of each letter's time spent holding it, (0, 1)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 0.99));
  spell_cmd->add_option("--final-hold", spl.spell.final_hold_s, "seconds the last letter is held")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
  spell_cmd
      ->add_option("--double-relax", spl.spell.double_letter_relax,
                   "double letters: how far the hand relaxes between the two, [0, 1]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  spell_cmd->add_option("--hand", spl_hand, "the spelling hand")
      ->check(CLI::IsMember({"left", "right"}));
  spell_cmd->add_option("--fps", spl.exp.fps, "animation samples per second")
      ->capture_default_str()
      ->check(CLI::Range(1.0, kMaxAnimationFps));
  spell_cmd->add_flag("--straight", spl_straight,
                      "no planning: the holds joined by smooth interpolation (the baseline)");
  spell_cmd->add_flag("--no-mesh", spl_no_mesh, "glTF: the skeleton only, no skinned mesh");
  spell_cmd->add_flag("--report", spl.report,
                      "print the all-letter-pairs report (Markdown) instead of spelling");
  spell_cmd->callback([&] {
    if (!spl.report && (spl.text.empty() || spl.exp.output.empty()))
      throw CLI::ValidationError("spell", "give TEXT and -o FILE (or --report)");
  });

  // ---- render, chart (render_commands.h) ----
  cli::RenderSettings render;
  cli::ChartSettings chart;
  std::string render_view = "signer", render_hand, chart_view = "signer", chart_hand;
  CLI::App* render_cmd = app.add_subcommand(
      "render", "Render a handshape to a PNG image, or a sequence to a video (.mp4, .gif, PNGs)");
  render_cmd->add_option("shape", render.shape,
                         "handshape file (.json, - for stdin) or library name");
  render_cmd->add_option("--sequence", render.sequence,
                         "handshape-sequence/1 file: render an animation instead");
  render_cmd->add_option("--fps", render.fps, "animation frames per second (--sequence)")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 240.0));
  bool render_no_caption = false;
  render_cmd->add_flag("--no-caption", render_no_caption,
                       "--sequence: no caption of the current letter");
  render_cmd
      ->add_option("-o,--output", render.output,
                   "PNG file to write; with --sequence .mp4, .gif or a directory of PNGs")
      ->required();
  render_cmd->callback([&] {
    if (render.shape.empty() == render.sequence.empty())
      throw CLI::ValidationError("render", "give either a handshape (FILE or NAME) or --sequence");
  });
  const auto views = CLI::IsMember({"signer", "palm", "back", "side", "orbit"});
  render_cmd->add_option("--view", render_view, "signer, palm, back, side or orbit")
      ->default_val("signer")
      ->check(views);
  render_cmd
      ->add_option("--azimuth", render.image.view.azimuth_deg,
                   "orbit: degrees from the palm toward the thumb side")
      ->check(kFiniteDegrees);
  render_cmd
      ->add_option("--elevation", render.image.view.elevation_deg,
                   "orbit: degrees above the hand's centre")
      ->check(kFiniteDegrees);
  render_cmd->add_option("--size", render.image.size, "image size in pixels (square)")
      ->default_val(512);
  render_cmd->add_option("--hand", render_hand, "override the file's hand")
      ->check(CLI::IsMember({"left", "right"}));
  render_cmd->add_option("--landmarks", render.landmarks,
                         "also write the 21 landmarks projected by the same camera (JSON)");
  CLI::App* chart_cmd =
      app.add_subcommand("chart", "Render a labelled grid of handshapes to a PNG image");
  chart_cmd->add_option("-o,--output", chart.output, "PNG file to write")->required();
  chart_cmd->add_option("--dir", chart.dir, "chart the handshape files in this folder");
  chart_cmd->add_option("--filter", chart.filter, "only shapes whose id or name contains this");
  chart_cmd->add_option("--view", chart_view, "signer, palm, back, side or orbit")
      ->default_val("signer")
      ->check(views);
  chart_cmd->add_option("--size", chart.image.size, "pixels per handshape")->default_val(224);
  chart_cmd->add_option("--columns", chart.columns, "columns (default: about square)");
  chart_cmd->add_option("--hand", chart_hand, "draw every shape with this hand")
      ->check(CLI::IsMember({"left", "right"}));
  // ---- end render, chart ----

  // fit (fit_commands.h): landmarks -> controls, pose and size per frame.
  cli::FitSettings fit;
  std::string fit_hand, fit_residual;
  CLI::App* fit_cmd = app.add_subcommand(
      "fit", "Fit the controls, pose and size to hand landmarks (one frame or a sequence)");
  fit_cmd
      ->add_option(
          "landmarks", fit.input,
          "landmark JSON (MediaPipe, tfjs arrays, handshape-landmarks/1), a pose-format .pose "
          "file (each hand fitted), or -")
      ->required();
  fit_cmd->add_option("-o,--output", fit.output, "write the fit here (default: standard output)");
  fit_cmd
      ->add_option("--hand", fit_hand,
                   "the hand the landmarks show (default: inferred; .pose: both)")
      ->check(CLI::IsMember({"left", "right"}));
  fit_cmd
      ->add_option("--residual", fit_residual,
                   "compare positions, or bones by direction (default: bones for MediaPipe)")
      ->check(CLI::IsMember({"positions", "bones"}));
  std::string fit_palm_offsets = "tracker";
  fit_cmd
      ->add_option("--palm-offsets", fit_palm_offsets,
                   "palm landmarks vs joint centres: tracker (default), none, or calibrate on "
                   "this input")
      ->check(CLI::IsMember({"tracker", "none", "calibrate"}));
  fit_cmd->add_option("--shapes", fit.shapes,
                      "named handshapes to rank each frame against (default: the library)");
  fit_cmd->add_option("--nearest", fit.nearest_count, "candidates listed per frame")
      ->default_val(3)
      ->check(CLI::Range(1, 100));
  fit_cmd->add_flag("!--no-arm", fit.use_arm,
                    "ignore the arm points (elbow, shoulders): no wrist angles, H read as U");
  fit_cmd->add_flag("--compact", fit.output_format.compact, "write one-line JSON");

  // `handshape studio` (studio_commands.h).
  cli::StudioCommandSettings studio;
  CLI::App* studio_cmd = app.add_subcommand(
      "studio", "Serve the transcription studio: shape hands in the browser, save signs");
  studio_cmd
      ->add_option("--db", studio.db,
                   "the lexicon: an SQLite file (created if missing) or a PostgreSQL database "
                   "(postgresql://... or host=... dbname=...)")
      ->capture_default_str();
  studio_cmd
      ->add_option("--db-connections", studio.db_connections,
                   "PostgreSQL: the most connections this studio opens")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  studio_cmd->add_option("--port", studio.port, "port; 0 picks a free one")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  studio_cmd->add_option("--host", studio.host, "address to bind (0.0.0.0: every interface)")
      ->capture_default_str();
  studio_cmd->add_flag("!--no-seed", studio.seed,
                       "do not fill a new lexicon with the library handshapes");
  studio_cmd->add_flag("--accounts", studio.accounts,
                       "require sign-in (always on beyond loopback and on PostgreSQL)");
  studio_cmd->add_option("--web-root", studio.web_root,
                         "serve the page from this directory instead of the built-in files");
  studio_cmd->add_option("--hamnosys-font", studio.hamnosys_font,
                         "the HamNoSysUnicode.ttf the notation panel writes glyphs in (default: "
                         "texlive-fonts-extra's, when installed)");

  // `handshape lexicon copy` (lexicon_commands.h).
  CLI::App* lexicon_cmd = app.add_subcommand("lexicon", "Whole-lexicon operations");
  lexicon_cmd->require_subcommand(1);
  cli::LexiconCopySettings lexicon_copy;
  CLI::App* copy_cmd = lexicon_cmd->add_subcommand(
      "copy", "Copy a lexicon with every revision into an empty one (SQLite or PostgreSQL)");
  copy_cmd->add_option("FROM", lexicon_copy.from, "source: a lexicon file or a PostgreSQL URI")
      ->required();
  copy_cmd->add_option("TO", lexicon_copy.to, "target, empty or new: a file or a PostgreSQL URI")
      ->required();
  cli::LexiconFindSettings lexicon_find;  // `handshape lexicon find` (lexicon_commands.h)
  CLI::App* find_cmd = cli::addLexiconFind(*lexicon_cmd, lexicon_find);
  // `handshape lexicon user ...`: accounts (docs/studio.md, "Accounts").
  cli::LexiconUserSettings lexicon_user;
  CLI::App* user_cmd =
      lexicon_cmd->add_subcommand("user", "Manage the accounts of a lexicon (studio sign-in)");
  user_cmd->require_subcommand(1);
  using UserAction = cli::LexiconUserSettings::Action;
  auto user_action = [&](const char* name, const char* help, UserAction action, bool named,
                         bool with_role) {
    CLI::App* cmd = user_cmd->add_subcommand(name, help);
    cmd->add_option("--db", lexicon_user.db, "the lexicon: an SQLite file or a PostgreSQL URI")
        ->capture_default_str();
    if (named) cmd->add_option("NAME", lexicon_user.name, "the user name")->required();
    if (with_role && action == UserAction::Add)
      cmd->add_option("--role", lexicon_user.role, "transcriber, reviewer or admin")
          ->check(CLI::IsMember({"transcriber", "reviewer", "admin"}))
          ->capture_default_str();
    if (with_role && action == UserAction::Role)
      cmd->add_option("ROLE", lexicon_user.role, "transcriber, reviewer or admin")
          ->check(CLI::IsMember({"transcriber", "reviewer", "admin"}))
          ->required();
    cmd->callback([&lexicon_user, action] { lexicon_user.action = action; });
    return cmd;
  };
  user_action("add", "Add a user; the password is read from standard input", UserAction::Add, true,
              true);
  user_action("role", "Change a user's role", UserAction::Role, true, true);
  user_action("password", "Set a user's password (read from standard input)", UserAction::Password,
              true, false);
  user_action("disable", "Disable a user (no sign-in; its sessions end)", UserAction::Disable, true,
              false);
  user_action("enable", "Enable a disabled user", UserAction::Enable, true, false);
  user_action("list", "List the users with their roles", UserAction::List, false, false);

  CLI11_PARSE(app, argc, argv);

  if (const std::optional<int> code = library_commands.run()) return *code;
  if (const std::optional<int> code = notation_commands.run()) return *code;
  if (*render_cmd || *chart_cmd) {
    render.image.view.view = parseView(render_view).value();  // checked by IsMember
    chart.image.view.view = parseView(chart_view).value();
    if (!render_hand.empty()) render.image.side = render_hand == "left" ? Side::Left : Side::Right;
    render.caption = !render_no_caption;
    if (!chart_hand.empty()) chart.image.side = chart_hand == "left" ? Side::Left : Side::Right;
    return *render_cmd ? cli::runRender(render) : cli::runChart(chart);
  }

  if (*fit_cmd) {
    if (!fit_hand.empty()) fit.side = fit_hand == "left" ? Side::Left : Side::Right;
    if (!fit_residual.empty())
      fit.residual =
          fit_residual == "positions" ? FitResidual::Positions : FitResidual::BoneDirections;
    using PalmOffsets = cli::FitSettings::PalmOffsets;
    fit.palm_offsets = fit_palm_offsets == "none"        ? PalmOffsets::None
                       : fit_palm_offsets == "calibrate" ? PalmOffsets::Calibrate
                                                         : PalmOffsets::Tracker;
    return cli::runFit(fit);
  }

  if (*spell_cmd) {
    if (spl_format == "sequence")
      spl.output = cli::SpellOutput::Sequence;
    else if (!spl_format.empty())
      spl.exp.format = cli::exportFormatFromName(spl_format);
    if (!spl_hand.empty())
      spl.spell.side = spl.exp.side.emplace(spl_hand == "left" ? Side::Left : Side::Right);
    spl.spell.plan = !spl_straight;
    spl.exp.mesh = !spl_no_mesh;
    spl.exp.mesh_builder = [](const HandModel& m) -> Result<SkinnedMesh> {
      Result<HandMesh> mesh = buildHandMesh(m);
      if (!mesh) return Error{mesh.error()};
      return std::move(mesh).value().skin;
    };
    return cli::runSpell(spl);
  }
  if (*studio_cmd) return cli::runStudio(studio);
  if (*copy_cmd) return cli::runLexiconCopy(lexicon_copy);
  if (*user_cmd) return cli::runLexiconUser(lexicon_user);
  if (*find_cmd) return cli::runLexiconFind(lexicon_find);

  if (*pose_cmd) {
    if (!pose_hand.empty()) pose.side = pose_hand == "left" ? Side::Left : Side::Right;
    if (!pose_shape.empty()) pose.shape = pose_shape;
    return cli::runPose(pose);
  }
  if (*model_cmd) return cli::runModel(model);
  if (*export_cmd) {
    exp.format = cli::exportFormatFromName(exp_format);
    if (!exp_hand.empty()) exp.side = exp_hand == "left" ? Side::Left : Side::Right;
    exp.mesh = !exp_no_mesh;
    exp.bvh.units_per_mm = exp_bvh_units == "mm" ? 1.0 : exp_bvh_units == "m" ? 1e-3 : 0.1;
    exp.bvh.naming = exp_bvh_names == "mixamo" ? BvhNaming::Mixamo : BvhNaming::Model;
    exp.landmarks_shape = exp_landmarks == "arrays"     ? LandmarkShape::Arrays
                          : exp_landmarks == "envelope" ? LandmarkShape::Envelope
                                                        : LandmarkShape::MediaPipe;
    // Names in `export NAME` and in sequences resolve through the built-in library.
    exp.resolver = [](std::string_view name) { return cli::handshapeByName(std::string(name)); };
    // `export j`, `export z`: the letter's movement (animation/letter_movements.h).
    exp.movement = [](std::string_view name) { return cli::movementByName(name); };
    // The procedural hand surface (mesh/hand_mesh.h), built for the export's model.
    exp.mesh_builder = [](const HandModel& m) -> Result<SkinnedMesh> {
      Result<HandMesh> mesh = buildHandMesh(m);
      if (!mesh) return Error{mesh.error()};
      return std::move(mesh).value().skin;
    };
    return cli::runExport(exp);
  }
  return cli::kExitOk;
}

int main(int argc, char** argv) {
  const int code = run(argc, argv);
  // Output is buffered: a full disk or a closed pipe on standard output is
  // only seen here, and must not end in exit 0.
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "Error writing <stdout>: " << std::strerror(errno) << '\n';
    return code == handshape::cli::kExitOk ? handshape::cli::kExitBadInput : code;
  }
  return code;
}
