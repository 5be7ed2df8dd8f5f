// `handshape`: the command-line tool. This file only parses flags into the
// settings of commands.h and calls one run function.

#include <CLI/CLI.hpp>

#include "commands.h"
#include "render_commands.h"
#include <map>
#include <string>

int main(int argc, char** argv) {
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

  cli::ModelSettings model;
  CLI::App* model_cmd =
      app.add_subcommand("model", "Print the model: geometry, rest frames, twists q_i, limits");
  model_cmd->add_flag("--compact", model.output.compact, "print one-line JSON");

  // ---- render, chart (render_commands.h) ----
  cli::RenderSettings render;
  cli::ChartSettings chart;
  std::string render_view = "signer", render_hand, chart_view = "signer", chart_hand;
  CLI::App* render_cmd = app.add_subcommand("render", "Render a handshape to a PNG image");
  render_cmd
      ->add_option("shape", render.shape, "handshape file (.json, - for stdin) or library name")
      ->required();
  render_cmd->add_option("-o,--output", render.output, "PNG file to write")->required();
  const auto views = CLI::IsMember({"signer", "palm", "back", "side", "orbit"});
  render_cmd->add_option("--view", render_view, "signer, palm, back, side or orbit")
      ->default_val("signer")
      ->check(views);
  render_cmd->add_option("--azimuth", render.image.view.azimuth_deg,
                         "orbit: degrees from the palm toward the thumb side");
  render_cmd->add_option("--elevation", render.image.view.elevation_deg,
                         "orbit: degrees above the hand's centre");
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

  CLI11_PARSE(app, argc, argv);

  if (*render_cmd || *chart_cmd) {
    render.image.view.view = parseView(render_view).value();  // checked by IsMember
    chart.image.view.view = parseView(chart_view).value();
    if (!render_hand.empty()) render.image.side = render_hand == "left" ? Side::Left : Side::Right;
    if (!chart_hand.empty()) chart.image.side = chart_hand == "left" ? Side::Left : Side::Right;
    return *render_cmd ? cli::runRender(render) : cli::runChart(chart);
  }

  if (*pose_cmd) {
    if (!pose_hand.empty()) pose.side = pose_hand == "left" ? Side::Left : Side::Right;
    return cli::runPose(pose);
  }
  if (*model_cmd) return cli::runModel(model);
  return cli::kExitOk;
}
