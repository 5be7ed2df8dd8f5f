#pragma once
// `handshape render` and `handshape chart` (docs/cli.md, docs/rendering.md).

#include "handshape/core/result.h"
#include "handshape/formats/handshape_json.h"
#include "handshape/render/camera.h"

#include <CLI/CLI.hpp>

#include "commands.h"
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace handshape::cli {

struct CliContext;

/// Named handshapes, for `render NAME` and a `chart` without --dir. The
/// built-in handshape library provides them (handshapeCatalog()); a catalog
/// with empty functions makes NAME arguments fail with a message that says so.
struct HandshapeCatalog {
  /// The shape called `name`, or an error naming what was asked.
  std::function<Result<Handshape>(std::string_view name)> find;
  /// Every shape as (id, shape), in the order a chart shows them.
  std::function<std::vector<std::pair<std::string, Handshape>>()> all;
};
/// The catalog the commands use.
HandshapeCatalog handshapeCatalog();

struct ImageSettings {
  ViewSettings view;
  int size = 512;            ///< pixels, square
  std::optional<Side> side;  ///< overrides the handshape's own hand
};

struct RenderSettings {
  std::string shape;  ///< a handshape file (.json, or "-"), or a library name
  /// A handshape-sequence/1 file to render as an animation instead of
  /// `shape`: `output` is then .mp4, .gif or a directory of PNG frames.
  std::string sequence;
  double fps = 30.0;      ///< animation frames per second (sequence)
  bool caption = true;    ///< sequence: the current letter in the corner
  std::string output;     ///< PNG path
  std::string landmarks;  ///< optional JSON path: the 21 landmarks projected by the same camera
  ImageSettings image;
};
int runRender(const RenderSettings& settings);

struct ChartSettings {
  std::string output;  ///< PNG path
  std::string dir;     ///< handshape files (*.json) to chart instead of the library
  std::string filter;  ///< keep shapes whose id or name contains this (case-insensitive)
  int columns = 0;     ///< 0: about square
  /// Cells use the close-up frame, so that a person scanning the chart sees
  /// each hand large (`--view` changes the view, not the frame).
  ImageSettings image{.view = kCloseUpView, .size = 224, .side = std::nullopt};
};
int runChart(const ChartSettings& settings);

/// Registers render and chart on the app (cli_context.h).
void registerRenderCommands(CLI::App& app, CliContext& context);

}  // namespace handshape::cli
