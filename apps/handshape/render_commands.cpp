#include "render_commands.h"

#include "handshape/core/file_io.h"
#include "handshape/formats/handshape_sequence.h"
#include "handshape/formats/pose_json.h"
#include "handshape/library/handshape_library.h"
#include "handshape/render/chart.h"
#include "handshape/render/hand_renderer.h"
#include "handshape/render/video.h"

#include <CLI/CLI.hpp>

#include "cli_context.h"
#include "library_commands.h"
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

namespace handshape::cli {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// Errors read "<file>: <reason>", printed after "Error loading " as every
// command does.
Result<Handshape> loadFile(const std::string& path) {
  const std::string shown = path == "-" ? "<stdin>" : path;
  Result<std::string> text = readTextFile(path, kMaxHandshapeFileBytes, "a handshape file");
  if (!text) return Error{text.error()};  // it names the file
  Result<Handshape> shape = parseHandshape(text.value());
  if (!shape) return Error{shown + ": " + shape.error()};
  return shape;
}

// A FILE if it is "-", ends in .json or exists; a library NAME otherwise.
bool isFileArgument(const std::string& arg) {
  return arg == "-" || arg.ends_with(".json") || std::filesystem::exists(arg);
}

nlohmann::json landmarksJson(const HandshapeRenderer::Output& out, Side side,
                             const ViewSettings& view) {
  nlohmann::json pixels = nlohmann::json::array(), depth = nlohmann::json::array(),
                 world = nlohmann::json::array();
  for (const Vec3& p : out.pose.landmarks) {
    const Vec3 px = out.camera.project(p);
    pixels.push_back({px.x(), px.y()});
    depth.push_back(px.z());
    world.push_back({p.x(), p.y(), p.z()});
  }
  nlohmann::json names = nlohmann::json::array();
  for (std::string_view n : kLandmarkNames) names.push_back(n);
  return {{"format", "handshape-landmarks-2d/1"},
          {"image", {{"width", out.camera.width}, {"height", out.camera.height}}},
          {"hand", name(side)},
          {"view", name(view.view)},
          {"landmark_names", names},
          {"pixels", pixels},
          {"depth_mm", depth},
          {"landmarks_mm", world},
          {"eye_mm", {out.camera.eye.x(), out.camera.eye.y(), out.camera.eye.z()}},
          {"clamped", clampsJson(out.clamps)}};
}

void warnClamps(const ClampReport& clamps, std::string_view what) {
  for (const ClampedControl& c : clamps)
    std::cerr << "warning: " << what << ": " << name(c.control) << " clamped from " << c.asked
              << " to " << c.used << '\n';
}

Result<std::unique_ptr<HandshapeRenderer>> openRenderer() {
  Result<std::unique_ptr<HandshapeRenderer>> r = HandshapeRenderer::create(HandModel::standard());
  if (!r) return Error{"cannot render: " + r.error()};
  return r;
}

}  // namespace

HandshapeCatalog handshapeCatalog() {
  // The built-in handshape library (data/handshapes/*.json): names resolve
  // across inventories as in `handshape show`; a chart shows every entry in
  // the library's order (alphabet, numbers, phonological).
  return {.find = [](std::string_view n) { return handshapeByName(std::string(n)); },
          .all =
              [] {
                std::vector<std::pair<std::string, Handshape>> shapes;
                for (const LibraryEntry& e : HandshapeLibrary::builtin().entries()) {
                  Handshape h = e.handshape;
                  h.name = e.displayName();
                  shapes.emplace_back(e.id, std::move(h));
                }
                return shapes;
              }};
}

namespace {

// The caption of a key reference: "letter:h" → "H", "number:7" → "7", other
// names as they are.
std::string captionOf(const std::string& reference) {
  const std::size_t colon = reference.find(':');
  std::string text = colon == std::string::npos ? reference : reference.substr(colon + 1);
  if (text.size() == 1)
    text[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(text[0])));
  return text;
}

// `render --sequence`: every frame i / fps of the sequence, captioned with
// the last named key at or before it (the letter being spelled or left).
int renderSequence(const RenderSettings& settings) {
  Result<std::string> text =
      readTextFile(settings.sequence, kMaxSequenceFileBytes, "a sequence file");
  if (!text) {
    std::cerr << "Error loading " << text.error() << '\n';
    return kExitBadInput;
  }
  Result<HandshapeSequence> seq = parseHandshapeSequence(
      text.value(), [](std::string_view n) { return handshapeByName(std::string(n)); });
  if (!seq) {
    std::cerr << "Error loading " << settings.sequence << ": " << seq.error() << '\n';
    return kExitBadInput;
  }
  if (Status size = checkAnimationSize(seq.value(), settings.fps); !size) {
    std::cerr << "Error: " << settings.sequence << ": " << size.error() << '\n';
    return kExitBadInput;
  }
  const int size = settings.image.size + settings.image.size % 2;  // H.264: even
  if (size < 16 || size > 4096) {
    std::cerr << "Error: --size must be between 16 and 4096 pixels\n";
    return kExitBadInput;
  }
  const std::string ext = std::filesystem::path(settings.output).extension().string();
  const bool video = ext == ".mp4" || ext == ".gif";
  const bool filmstrip = ext == ".png";  // every frame in one row, labelled
  std::vector<ChartCell> cells;
  std::unique_ptr<VideoWriter> writer;
  if (video) {
    Result<std::unique_ptr<VideoWriter>> w =
        VideoWriter::open(settings.output, size, size, settings.fps);
    if (!w) {
      std::cerr << "Error: " << w.error() << '\n';
      return kExitBadInput;
    }
    writer = std::move(w).value();
  } else if (!filmstrip) {
    std::error_code ec;
    std::filesystem::create_directories(settings.output, ec);
    if (ec) {
      std::cerr << "Error: cannot create " << settings.output << ": " << ec.message() << '\n';
      return kExitBadInput;
    }
  }
  Result<std::unique_ptr<HandshapeRenderer>> renderer = openRenderer();
  if (!renderer) {
    std::cerr << "Error: " << renderer.error() << '\n';
    return kExitBadInput;
  }
  std::unique_ptr<TextRenderer> font;
  if (settings.caption) {
    Result<std::unique_ptr<TextRenderer>> f =
        TextRenderer::create(kDefaultBoldFontPath, std::max(12, size / 8));
    if (!f) {
      std::cerr << "Error: " << f.error() << '\n';
      return kExitBadInput;
    }
    font = std::move(f).value();
  }
  // --hand: every key for that hand, orientations mirrored (sequenceForSide).
  const HandshapeSequence s =
      sequenceForSide(seq.value(), settings.image.side.value_or(seq.value().side));
  const Side side = s.side;
  // Frames 0 .. ceil(duration × fps), as export samples a sequence.
  const auto last = static_cast<std::size_t>(std::ceil(s.duration() * settings.fps - 1e-9));
  std::size_t key = 0;
  std::string caption;
  for (std::size_t i = 0; i <= last; ++i) {
    const double t = static_cast<double>(i) / settings.fps;
    while (key < s.keys.size() && s.keys[key].time <= t + 1e-9) {
      if (!s.keys[key].reference.empty()) caption = captionOf(s.keys[key].reference);
      ++key;
    }
    const HandOrientation orientation = sampleOrientation(s, t);
    Result<HandshapeRenderer::Output> out =
        renderer.value()->render(sampleControls(HandModel::standard(), s, t), side,
                                 settings.image.view, size, size, {}, orientation);
    if (!out) {
      std::cerr << "Error: " << out.error() << '\n';
      return kExitBadInput;
    }
    Image& image = out.value().image;
    if (font && !caption.empty())
      font->draw(image, size / 20, size - size / 20, caption, 0xf0f0f0u);
    if (filmstrip) {
      char label[32];
      std::snprintf(label, sizeof label, "%.3f s", t);
      cells.push_back({std::move(image), caption, label});
      continue;
    }
    if (writer) {
      if (Status w = writer->write(image); !w) {
        std::cerr << "Error writing " << w.error() << '\n';
        return kExitBadInput;
      }
    } else {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05zu.png", i);
      if (Status w = writePng(image, (std::filesystem::path(settings.output) / name).string());
          !w) {
        std::cerr << "Error writing " << w.error() << '\n';
        return kExitBadInput;
      }
    }
  }
  if (filmstrip) {
    Result<Image> strip = composeChart(cells, {.columns = static_cast<int>(cells.size()),
                                               .heading = s.name.empty() ? std::string() : s.name});
    if (!strip) {
      std::cerr << "Error: " << strip.error() << '\n';
      return kExitBadInput;
    }
    if (Status w = writePng(strip.value(), settings.output); !w) {
      std::cerr << "Error writing " << w.error() << '\n';
      return kExitBadInput;
    }
  }
  if (writer) {
    if (Status w = writer->finish(); !w) {
      std::cerr << "Error writing " << w.error() << '\n';
      return kExitBadInput;
    }
  }
  std::cout << "rendered " << last + 1 << " frames (" << size << "x" << size << ", " << settings.fps
            << " fps) to " << settings.output << '\n';
  return kExitOk;
}

}  // namespace

int runRender(const RenderSettings& settings) {
  if (!settings.sequence.empty()) return renderSequence(settings);
  const bool from_file = isFileArgument(settings.shape);
  const HandshapeCatalog catalog = handshapeCatalog();
  Result<Handshape> shape =
      from_file      ? loadFile(settings.shape)
      : catalog.find ? catalog.find(settings.shape)
                     : Result<Handshape>(Error{"'" + settings.shape +
                                               "' is not a file, and no handshape library is "
                                               "connected"});
  if (!shape) {
    std::cerr << (from_file ? "Error loading " : "Error: ") << shape.error() << '\n';
    return kExitBadInput;
  }
  if (settings.image.size < 16 || settings.image.size > 4096) {
    std::cerr << "Error: --size must be between 16 and 4096 pixels\n";
    return kExitBadInput;
  }
  Result<std::unique_ptr<HandshapeRenderer>> renderer = openRenderer();
  if (!renderer) {
    std::cerr << "Error: " << renderer.error() << '\n';
    return kExitBadInput;
  }
  // The hand as its orientation holds it (the citation form without one),
  // mirrored for the other hand when --hand overrides the file's.
  const Handshape posed =
      handshapeForSide(shape.value(), settings.image.side.value_or(shape.value().side));
  Result<HandshapeRenderer::Output> out = renderer.value()->render(
      posed.controls, posed.side, settings.image.view, settings.image.size, settings.image.size, {},
      posed.orientation.value_or(HandOrientation{}));
  if (!out) {
    std::cerr << "Error: " << out.error() << '\n';
    return kExitBadInput;
  }
  warnClamps(out.value().clamps, settings.shape);
  if (Status s = writePng(out.value().image, settings.output); !s) {
    std::cerr << "Error writing " << s.error() << '\n';
    return kExitBadInput;
  }
  if (!settings.landmarks.empty()) {
    const std::string text =
        landmarksJson(out.value(), posed.side, settings.image.view).dump(2) + "\n";
    if (Status s = writeFileAtomic(settings.landmarks, text); !s) {
      std::cerr << "Error writing " << s.error() << '\n';
      return kExitBadInput;
    }
  }
  return kExitOk;
}

int runChart(const ChartSettings& settings) {
  std::vector<std::pair<std::string, Handshape>> shapes;
  if (!settings.dir.empty()) {
    std::error_code ec;
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(settings.dir, ec))
      if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
    if (ec) {
      std::cerr << "Error: cannot list " << settings.dir << ": " << ec.message() << '\n';
      return kExitBadInput;
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      Result<Handshape> s = loadFile(f.string());
      if (!s) {
        std::cerr << "Error loading " << s.error() << '\n';
        return kExitBadInput;
      }
      shapes.emplace_back(f.stem().string(), std::move(s).value());
    }
  } else {
    const HandshapeCatalog catalog = handshapeCatalog();
    if (!catalog.all) {
      std::cerr << "Error: no handshape library is connected; chart a folder of handshape "
                   "files with --dir\n";
      return kExitBadInput;
    }
    shapes = catalog.all();
  }
  if (!settings.filter.empty()) {
    const std::string f = lower(settings.filter);
    std::erase_if(shapes, [&](const auto& s) {
      return lower(s.first).find(f) == std::string::npos &&
             lower(s.second.name).find(f) == std::string::npos;
    });
  }
  if (shapes.empty()) {
    std::cerr << "Error: no handshape matches" << (settings.filter.empty() ? "" : " the filter")
              << '\n';
    return kExitBadInput;
  }
  if (settings.image.size < 32 || settings.image.size > 2048) {
    std::cerr << "Error: --size must be between 32 and 2048 pixels\n";
    return kExitBadInput;
  }
  Result<std::unique_ptr<HandshapeRenderer>> renderer = openRenderer();
  if (!renderer) {
    std::cerr << "Error: " << renderer.error() << '\n';
    return kExitBadInput;
  }
  std::vector<ChartCell> cells;
  for (const auto& [id, shape] : shapes) {
    const Handshape posed = handshapeForSide(shape, settings.image.side.value_or(shape.side));
    Result<HandshapeRenderer::Output> out = renderer.value()->render(
        posed.controls, posed.side, settings.image.view, settings.image.size, settings.image.size,
        {}, posed.orientation.value_or(HandOrientation{}));
    if (!out) {
      std::cerr << "Error: " << id << ": " << out.error() << '\n';
      return kExitBadInput;
    }
    warnClamps(out.value().clamps, id);
    cells.push_back({std::move(out).value().image, id, shape.name});
  }
  const std::string heading =
      std::to_string(cells.size()) + " handshapes, " + std::string(name(settings.image.view.view)) +
      " view" +
      (settings.image.side ? ", " + std::string(name(*settings.image.side)) + " hand" : "");
  Result<Image> chart = composeChart(cells, {.columns = settings.columns, .heading = heading});
  if (!chart) {
    std::cerr << "Error: " << chart.error() << '\n';
    return kExitBadInput;
  }
  if (Status s = writePng(chart.value(), settings.output); !s) {
    std::cerr << "Error writing " << s.error() << '\n';
    return kExitBadInput;
  }
  return kExitOk;
}

namespace {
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

void registerRenderCommands(CLI::App& app, CliContext& context) {
  // Filled during the parse, read when the command runs (cli_context.h).
  struct State {
    RenderSettings render;
    ChartSettings chart;
    std::string render_view = "signer", render_hand, chart_view = "signer", chart_hand;
    bool render_no_caption = false;
  };
  const auto st = std::make_shared<State>();
  RenderSettings& render = st->render;
  ChartSettings& chart = st->chart;
  CLI::App* render_cmd = app.add_subcommand(
      "render", "Render a handshape to a PNG image, or a sequence to a video (.mp4, .gif, PNGs)");
  render_cmd->add_option("shape", render.shape,
                         "handshape file (.json, - for stdin) or library name");
  render_cmd->add_option("--sequence", render.sequence,
                         "handshape-sequence/1 file: render an animation instead");
  render_cmd->add_option("--fps", render.fps, "animation frames per second (--sequence)")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 240.0));
  render_cmd->add_flag("--no-caption", st->render_no_caption,
                       "--sequence: no caption of the current letter");
  render_cmd
      ->add_option("-o,--output", render.output,
                   "PNG file to write; with --sequence .mp4, .gif or a directory of PNGs")
      ->required();
  // Both commands turn the parsed strings into settings the same way.
  auto finish = [](State& s) {
    s.render.image.view.view = parseView(s.render_view).value();  // checked by IsMember
    s.chart.image.view.view = parseView(s.chart_view).value();
    if (!s.render_hand.empty())
      s.render.image.side = s.render_hand == "left" ? Side::Left : Side::Right;
    s.render.caption = !s.render_no_caption;
    if (!s.chart_hand.empty())
      s.chart.image.side = s.chart_hand == "left" ? Side::Left : Side::Right;
  };
  render_cmd->callback([&context, st, finish] {
    if (st->render.shape.empty() == st->render.sequence.empty())
      throw CLI::ValidationError("render", "give either a handshape (FILE or NAME) or --sequence");
    context.command = [st, finish] {
      finish(*st);
      return runRender(st->render);
    };
  });
  const auto views = CLI::IsMember({"signer", "palm", "back", "side", "orbit"});
  render_cmd->add_option("--view", st->render_view, "signer, palm, back, side or orbit")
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
  render_cmd->add_option("--hand", st->render_hand, "override the file's hand")
      ->check(CLI::IsMember({"left", "right"}));
  render_cmd->add_option("--landmarks", render.landmarks,
                         "also write the 21 landmarks projected by the same camera (JSON)");
  CLI::App* chart_cmd =
      app.add_subcommand("chart", "Render a labelled grid of handshapes to a PNG image");
  chart_cmd->add_option("-o,--output", chart.output, "PNG file to write")->required();
  chart_cmd->add_option("--dir", chart.dir, "chart the handshape files in this folder");
  chart_cmd->add_option("--filter", chart.filter, "only shapes whose id or name contains this");
  chart_cmd->add_option("--view", st->chart_view, "signer, palm, back, side or orbit")
      ->default_val("signer")
      ->check(views);
  chart_cmd->add_option("--size", chart.image.size, "pixels per handshape")->default_val(224);
  chart_cmd->add_option("--columns", chart.columns, "columns (default: about square)");
  chart_cmd->add_option("--hand", st->chart_hand, "draw every shape with this hand")
      ->check(CLI::IsMember({"left", "right"}));
  chart_cmd->callback([&context, st, finish] {
    context.command = [st, finish] {
      finish(*st);
      return runChart(st->chart);
    };
  });
}

}  // namespace handshape::cli
