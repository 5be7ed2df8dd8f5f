// `handshape export`: every format from a handshape file and from a sequence,
// read back with the library's readers; errors and atomic writes.
#include "handshape/core/file_io.h"
#include "handshape/formats/bvh.h"
#include "handshape/formats/landmarks.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_command.h"
#include <filesystem>
#include <optional>
#include <string>

namespace handshape {
namespace {

using testing::runCommand;
using testing::shellQuote;

const std::string kCli = HANDSHAPE_CLI;
const std::string kSample = std::string(HANDSHAPE_SAMPLES_DIR) + "/letter_d.json";

// The world rotation of the glTF node `name`: its rotation composed with its
// ancestors' (a node without a rotation is the identity).
Eigen::Matrix3d worldRotation(const nlohmann::json& gltf, const std::string& name) {
  const auto& nodes = gltf["nodes"];
  auto local = [&](std::size_t i) -> Eigen::Matrix3d {
    if (!nodes[i].contains("rotation")) return Eigen::Matrix3d::Identity();
    const auto& q = nodes[i]["rotation"];  // x, y, z, w
    return Eigen::Quaterniond(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(),
                              q[2].get<double>())
        .normalized()
        .toRotationMatrix();
  };
  std::optional<std::size_t> node;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].value("name", "") == name) node = i;
  if (!node) return Eigen::Matrix3d::Zero();
  Eigen::Matrix3d r = local(*node);
  for (bool found = true; found;) {
    found = false;
    for (std::size_t i = 0; i < nodes.size(); ++i)
      for (const auto& child : nodes[i].value("children", nlohmann::json::array()))
        if (child.get<std::size_t>() == *node) {
          r = local(i) * r;
          node = i;
          found = true;
        }
  }
  return r;
}

class ExportCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("handshape_export_cli_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const {
    ASSERT_TRUE(writeFileAtomic(path(name), text).ok());
  }
  std::string read(const std::string& name) const {
    Result<std::string> r = readTextFile(path(name));
    return r.ok() ? r.value() : std::string();
  }
  std::string sequence() const {
    // Keys naming *.json are handshape files beside the sequence.
    const std::string d = std::filesystem::path(kSample).filename().string();
    return R"({"format": "handshape-sequence/1", "name": "d-fist-d", "keys": [
      {"time": 0.0, "handshape": ")" +
           d + R"("},
      {"time": 0.5, "handshape": {"index": {"bend": 200}, "middle": {"bend": 200},
                                  "ring": {"bend": 200}, "pinky": {"bend": 200}}},
      {"time": 1.0, "handshape": ")" +
           d + R"("}]})";
  }
  std::filesystem::path dir_;
};

TEST_F(ExportCli, GlbAndGltfFromAHandshapeFile) {
  const auto glb =
      runCommand(kCli + " export " + shellQuote(kSample) + " -o " + shellQuote(path("d.glb")));
  ASSERT_EQ(glb.exit_code, 0) << glb.err;
  EXPECT_EQ(read("d.glb").substr(0, 4), "glTF");  // the GLB magic
  const auto gltf = runCommand(kCli + " export " + shellQuote(kSample) + " --format gltf -o " +
                               shellQuote(path("d.out")));
  ASSERT_EQ(gltf.exit_code, 0) << gltf.err;
  const auto j = nlohmann::json::parse(read("d.out"));
  EXPECT_EQ(j["asset"]["version"], "2.0");
  EXPECT_EQ(j["skins"][0]["joints"].size(), 17u);  // the 16 bodies and the forearm
  const auto bare = runCommand(kCli + " export " + shellQuote(kSample) + " --no-mesh -o " +
                               shellQuote(path("bare.gltf")));
  ASSERT_EQ(bare.exit_code, 0) << bare.err;
  EXPECT_FALSE(nlohmann::json::parse(read("bare.gltf")).contains("meshes"));
}

// --hand for the other hand mirrors the orientation (handshapeForSide), as
// pose and render do: a left-handed signer's H points to the other side.
TEST_F(ExportCli, OtherHandMirrorsTheOrientation) {
  for (const char* hand : {"right", "left"}) {
    const auto r = runCommand(kCli + " export h --no-mesh --hand " + hand + " -o " +
                              shellQuote(path(std::string(hand) + ".gltf")));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const Eigen::Matrix3d right = worldRotation(nlohmann::json::parse(read("right.gltf")), "palm");
  const Eigen::Matrix3d left = worldRotation(nlohmann::json::parse(read("left.gltf")), "palm");
  // The palm's z (the fingers) is the file's y; H's point across the body.
  const Eigen::Vector3d right_fingers = right.col(1), left_fingers = left.col(1);
  constexpr double kTolerance = 1e-6;
  EXPECT_GT(std::abs(right_fingers.x()), 0.5) << right_fingers.transpose();
  EXPECT_NEAR(left_fingers.x(), -right_fingers.x(), kTolerance);
  EXPECT_NEAR(left_fingers.y(), right_fingers.y(), kTolerance);
  EXPECT_NEAR(left_fingers.z(), right_fingers.z(), kTolerance);
  // And the palm's x (out of the palm) is the file's z.
  EXPECT_NEAR(left.col(2).x(), -right.col(2).x(), kTolerance);
  EXPECT_NEAR(left.col(2).z(), right.col(2).z(), kTolerance);
}

// `export j` / `export z`: the letters made by a movement export it as an
// animation whose forearm node moves (the root trajectory).
TEST_F(ExportCli, JAndZExportTheirMovement) {
  for (const char* letter : {"j", "z"}) {
    const std::string out = path(std::string(letter) + ".gltf");
    const auto r = runCommand(kCli + " export " + letter + " --no-mesh -o " + shellQuote(out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto g = nlohmann::json::parse(read(std::string(letter) + ".gltf"));
    ASSERT_EQ(g["animations"].size(), 1u) << letter;
    bool moves = false;
    for (const auto& c : g["animations"][0]["channels"])
      if (c["target"]["path"] == "translation" &&
          g["nodes"][c["target"]["node"].get<std::size_t>()]["name"] == "forearm")
        moves = true;
    EXPECT_TRUE(moves) << letter;
  }
  // I, J's handshape, is still one pose.
  const auto i = runCommand(kCli + " export i --no-mesh -o " + shellQuote(path("i.gltf")));
  ASSERT_EQ(i.exit_code, 0) << i.err;
  EXPECT_FALSE(nlohmann::json::parse(read("i.gltf")).contains("animations"));
}

TEST_F(ExportCli, LandmarksAreThePosesLandmarksInMetres) {
  const auto pose = runCommand(kCli + " pose " + shellQuote(kSample));
  ASSERT_EQ(pose.exit_code, 0) << pose.err;
  const auto mm = nlohmann::json::parse(pose.out)["landmarks"];
  const auto r =
      runCommand(kCli + " export " + shellQuote(kSample) + " -o " + shellQuote(path("d.json")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Result<LandmarkSequence> seq = readLandmarksFile(path("d.json"));
  ASSERT_TRUE(seq.ok()) << seq.error();
  EXPECT_EQ(seq.value().units, LandmarkUnits::WorldMetres);
  ASSERT_EQ(seq.value().frames.size(), 1u);
  for (std::size_t i = 0; i < 21; ++i)
    for (std::size_t k = 0; k < 3; ++k)
      EXPECT_NEAR(seq.value().frames[0].points[i][static_cast<Eigen::Index>(k)] * 1000,
                  mm[i][k].get<double>(), 1e-9);
}

TEST_F(ExportCli, SequenceToBvhAndLandmarks) {
  write("d_fist_d.json", sequence());
  std::filesystem::copy_file(kSample, path(std::filesystem::path(kSample).filename().string()));
  const auto bvh =
      runCommand(kCli + " export --sequence " + shellQuote(path("d_fist_d.json")) +
                 " --fps 24 --bvh-names mixamo --hand left -o " + shellQuote(path("s.bvh")));
  ASSERT_EQ(bvh.exit_code, 0) << bvh.err;
  Result<BvhClip> clip = readBvhFile(path("s.bvh"));
  ASSERT_TRUE(clip.ok()) << clip.error();
  EXPECT_EQ(clip.value().frames.size(), 25u);  // 0 .. 1 s at 24 fps
  EXPECT_EQ(clip.value().joints[0].name, "LeftForeArm");
  EXPECT_EQ(clip.value().joints[1].name, "LeftHand");

  const auto lm =
      runCommand(kCli + " export --sequence " + shellQuote(path("d_fist_d.json")) +
                 " --fps 10 --landmarks-shape envelope -o " + shellQuote(path("s.json")));
  ASSERT_EQ(lm.exit_code, 0) << lm.err;
  Result<LandmarkSequence> seq = readLandmarksFile(path("s.json"));
  ASSERT_TRUE(seq.ok()) << seq.error();
  EXPECT_EQ(seq.value().frames.size(), 11u);
  EXPECT_EQ(seq.value().fps, 10.0);
  // The first and last keys are the same handshape.
  for (std::size_t i = 0; i < 21; ++i)
    EXPECT_EQ(seq.value().frames.front().points[i], seq.value().frames.back().points[i]);

  const auto glb = runCommand(kCli + " export --sequence " + shellQuote(path("d_fist_d.json")) +
                              " -o " + shellQuote(path("s.glb")));
  ASSERT_EQ(glb.exit_code, 0) << glb.err;
}

TEST_F(ExportCli, BadInputsExitNonZeroWithOneLineAndLeaveTheOutputAlone) {
  write("out.bvh", "previous content");
  write("bad.json", R"({"format": "handshape-sequence/1", "keys": [
    {"time": 1, "handshape": {}}, {"time": 0.5, "handshape": {}}]})");
  const auto bad = runCommand(kCli + " export --sequence " + shellQuote(path("bad.json")) + " -o " +
                              shellQuote(path("out.bvh")));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("keys[1].time"), std::string::npos) << bad.err;
  EXPECT_EQ(read("out.bvh"), "previous content");

  // Names resolve through the built-in library: an unknown one is an error
  // with suggestions, and nothing is written.
  const auto name = runCommand(kCli + " export letter_qq -o " + shellQuote(path("w.glb")));
  EXPECT_EQ(name.exit_code, 1);
  EXPECT_NE(name.err.find("unknown handshape 'letter_qq'; did you mean"), std::string::npos)
      << name.err;
  EXPECT_FALSE(std::filesystem::exists(path("w.glb")));

  const auto unknown_key = runCommand(kCli + " export --sequence - -o " + shellQuote(path("k.glb")),
                                      R"({"format": "handshape-sequence/1",
                                          "keys": [{"time": 0, "handshape": "qq"}]})");
  EXPECT_EQ(unknown_key.exit_code, 1);
  EXPECT_NE(unknown_key.err.find("keys[0].handshape: \"qq\""), std::string::npos)
      << unknown_key.err;
  EXPECT_FALSE(std::filesystem::exists(path("k.glb")));

  const auto named_keys = runCommand(kCli + " export --sequence - -o " + shellQuote(path("w.bvh")),
                                     R"({"format": "handshape-sequence/1",
                                         "keys": [{"time": 0, "handshape": "w"},
                                                  {"time": 0.5, "handshape": "asl-lex:flat_b"}]})");
  EXPECT_EQ(named_keys.exit_code, 0) << named_keys.err;
  EXPECT_TRUE(std::filesystem::exists(path("w.bvh")));

  const auto ext =
      runCommand(kCli + " export " + shellQuote(kSample) + " -o " + shellQuote(path("x.abc")));
  EXPECT_EQ(ext.exit_code, 1);
  EXPECT_NE(ext.err.find("--format"), std::string::npos) << ext.err;

  const auto both = runCommand(kCli + " export " + shellQuote(kSample) + " --sequence " +
                               shellQuote(path("bad.json")) + " -o " + shellQuote(path("y.glb")));
  EXPECT_NE(both.exit_code, 0);
  const auto none = runCommand(kCli + " export -o " + shellQuote(path("y.glb")));
  EXPECT_NE(none.exit_code, 0);
  const auto fps = runCommand(kCli + " export " + shellQuote(kSample) + " --fps 0 -o " +
                              shellQuote(path("y.glb")));
  EXPECT_EQ(fps.exit_code, 1);
  EXPECT_FALSE(std::filesystem::exists(path("y.glb")));
}

}  // namespace
}  // namespace handshape
