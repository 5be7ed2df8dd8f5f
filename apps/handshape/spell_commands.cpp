#include "spell_commands.h"

#include "handshape/core/file_io.h"

#include <CLI/CLI.hpp>

#include "cli_context.h"
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

namespace handshape::cli {
namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// The report's table: the straight baseline beside the planned transitions.
std::string reportMarkdown(const LetterPairReport& r, const SpellSettings& s, double fps) {
  std::ostringstream out;
  const std::string pairs = std::to_string(r.pairs);
  const auto row = [&](const std::string& what, const std::string& straight,
                       const std::string& planned) {
    out << "| " << what << " | " << straight << " | " << planned << " |\n";
  };
  out << "All " << pairs << " ordered letter pairs A-Z at " << fixed(s.letters_per_second, 1)
      << " letters/s (hold fraction " << fixed(s.hold_fraction, 2) << ", final hold "
      << fixed(s.final_hold_s, 2) << " s), sampled at " << fixed(fps, 0)
      << " fps; planner checks at " << fixed(s.planner.check_fps, 0) << " samples/s.\n\n";
  out << "| measure | straight (baseline) | planned |\n|---|---|---|\n";
  row("pairs with a penetrating frame",
      std::to_string(r.straight_penetrating_pairs) + " / " + pairs,
      std::to_string(r.planned_penetrating_pairs) + " / " + pairs);
  row("frames penetrating / frames",
      std::to_string(r.straight.penetrating_frames) + " / " + std::to_string(r.straight.frames),
      std::to_string(r.planned.penetrating_frames) + " / " + std::to_string(r.planned.frames));
  const auto with = [](double v, const std::string& where, int digits) {
    return fixed(v, digits) + (v > 0 && !where.empty() ? " (" + where + ")" : "");
  };
  row("worst penetration beyond the allowance, mm",
      with(r.straight.worst_penetration_mm, r.straight.worst_penetration_where, 2),
      with(r.planned.worst_penetration_mm, r.planned.worst_penetration_where, 2));
  row("worst contact outside its range while held, mm",
      with(r.straight.worst_contact_miss_mm, r.straight.worst_contact_where, 2),
      with(r.planned.worst_contact_miss_mm, r.planned.worst_contact_where, 2));
  row("largest touching-contact gap while held, mm", fixed(r.straight.worst_touch_gap_mm, 2),
      fixed(r.planned.worst_touch_gap_mm, 2));
  row("peak joint speed, deg/s", fixed(r.straight.peak_speed_deg_s, 0),
      fixed(r.planned.peak_speed_deg_s, 0));
  row("peak joint acceleration, deg/s²", fixed(r.straight.peak_acceleration_deg_s2, 0),
      fixed(r.planned.peak_acceleration_deg_s2, 0));
  row("waypoints inserted (double-letter bounces not counted)", "0", std::to_string(r.waypoints));
  if (!r.planned_failures.empty()) {
    out << "\nPairs still penetrating after planning (worst depth beyond the allowance):";
    for (std::size_t i = 0; i < r.planned_failures.size(); ++i)
      out << (i ? "; " : " ") << r.planned_failures[i];
    out << ".\n";
  }
  return out.str();
}

bool isLandmarksName(const std::string& path) { return path.ends_with(".landmarks.json"); }

}  // namespace

int runSpell(const SpellCommandSettings& s) {
  const HandModel& model = HandModel::standard();
  const HandshapeLibrary& library = HandshapeLibrary::builtin();
  if (s.report) {
    if (!(s.exp.fps > 0) || !std::isfinite(s.exp.fps) || s.exp.fps > kMaxAnimationFps) {
      std::cerr << "Error: --fps must be a positive number up to " << kMaxAnimationFps << '\n';
      return kExitBadInput;
    }
    const std::string table =
        reportMarkdown(letterPairReport(model, library, s.spell, s.exp.fps), s.spell, s.exp.fps);
    if (s.exp.output.empty()) {
      std::cout << table;
      return kExitOk;
    }
    if (Status w = writeFileAtomic(s.exp.output, table); !w) {
      std::cerr << "Error writing " << w.error() << '\n';
      return kExitBadInput;
    }
    return kExitOk;
  }
  if (s.exp.output.empty()) {
    std::cerr << "Error: spell needs -o FILE (or --report)\n";
    return kExitBadInput;
  }
  Result<Fingerspelling> spelled = spell(model, library, s.text, s.spell);
  if (!spelled) {
    std::cerr << "Error: " << spelled.error() << '\n';
    return kExitBadInput;
  }
  const Fingerspelling& sp = spelled.value();
  double worst = 0;
  std::size_t waypoints = 0;
  for (const PlannedTransition& t : sp.transitions) {
    worst = std::max(worst, t.worst_excess_mm);
    waypoints += t.waypoints.size();
  }
  if (worst > 0)
    std::cerr << "warning: a transition still penetrates by " << fixed(worst, 2)
              << " mm after planning\n";

  const bool to_sequence =
      s.output ? *s.output == SpellOutput::Sequence
               : !s.exp.format && s.exp.output.ends_with(".json") && !isLandmarksName(s.exp.output);
  int code = kExitOk;
  if (to_sequence) {
    if (Status w = writeFileAtomic(s.exp.output, toJson(sp.sequence).dump(1) + "\n"); !w) {
      std::cerr << "Error writing " << w.error() << '\n';
      return kExitBadInput;
    }
  } else {
    ExportSettings e = s.exp;
    if (!e.format && isLandmarksName(e.output)) e.format = ExportFormat::Landmarks;
    code = exportSequence(e, sp.sequence);
  }
  if (code == kExitOk)
    std::cout << "spelled " << sp.letters.size() << " letters in "
              << fixed(sp.sequence.duration(), 2) << " s (" << sp.sequence.keys.size() << " keys, "
              << waypoints << " waypoints) to " << s.exp.output << '\n';
  return code;
}

void registerSpellCommands(CLI::App& app, CliContext& context) {
  // Filled during the parse, read when the command runs (cli_context.h).
  struct State {
    SpellCommandSettings spl;
    std::string format, hand;
    bool straight = false, no_mesh = false;
  };
  const auto st = std::make_shared<State>();
  SpellCommandSettings& spl = st->spl;
  spl.exp.fps = 60.0;
  CLI::App* spell_cmd = app.add_subcommand(
      "spell", "Fingerspell text (A-Z, 0-9) as an animation: sequence JSON, GLB, BVH or landmarks");
  spell_cmd->add_option("text", spl.text, "the letters and digits to spell");
  spell_cmd->add_option("-o,--output", spl.exp.output,
                        ".json sequence, .landmarks.json, .glb, .gltf or .bvh");
  spell_cmd->add_option("--format", st->format, "default: from the output's extension")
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
  spell_cmd->add_option("--hand", st->hand, "the spelling hand")
      ->check(CLI::IsMember({"left", "right"}));
  spell_cmd->add_option("--fps", spl.exp.fps, "animation samples per second")
      ->capture_default_str()
      ->check(CLI::Range(1.0, kMaxAnimationFps));
  spell_cmd->add_flag("--straight", st->straight,
                      "no planning: the holds joined by smooth interpolation (the baseline)");
  spell_cmd->add_flag("--no-mesh", st->no_mesh, "glTF: the skeleton only, no skinned mesh");
  spell_cmd->add_flag("--report", spl.report,
                      "print the all-letter-pairs report (Markdown) instead of spelling");
  spell_cmd->callback([&context, st] {
    if (!st->spl.report && (st->spl.text.empty() || st->spl.exp.output.empty()))
      throw CLI::ValidationError("spell", "give TEXT and -o FILE (or --report)");
    context.command = [&context, st] {
      SpellCommandSettings& s = st->spl;
      if (st->format == "sequence")
        s.output = SpellOutput::Sequence;
      else if (!st->format.empty())
        s.exp.format = exportFormatFromName(st->format);
      if (!st->hand.empty())
        s.spell.side = s.exp.side.emplace(st->hand == "left" ? Side::Left : Side::Right);
      s.spell.plan = !st->straight;
      s.exp.mesh = !st->no_mesh;
      s.exp.mesh_builder = context.mesh_builder;  // the skinned hand surface (cli_context.h)
      return runSpell(s);
    };
  });
}

}  // namespace handshape::cli
