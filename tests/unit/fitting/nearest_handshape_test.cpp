#include "handshape/fitting/nearest_handshape.h"

#include "handshape/lexicon/handshape_metric.h"
#include "handshape/library/distance.h"

#include <gtest/gtest.h>

#include "synthetic.h"
#include <array>
#include <random>

namespace handshape {
namespace {

const HandModel& model() { return HandModel::standard(); }

TEST(HandshapeDistance, IsZeroForEqualShapesSymmetricAndInMillimetres) {
  const std::vector<NamedHandshape> shapes = testing::libraryHandshapes();
  for (const NamedHandshape& a : shapes) {
    EXPECT_EQ(meanMovingLandmarkDistance(model(), a.controls, a.controls), 0.0);
    for (const NamedHandshape& b : shapes)
      EXPECT_DOUBLE_EQ(meanMovingLandmarkDistance(model(), a.controls, b.controls),
                       meanMovingLandmarkDistance(model(), b.controls, a.controls));
  }
  // Only the index tip moves when the index hooks by a tiny amount: bending
  // a straight index's DIP by δ moves its tip by distal_length·δ, i.e. the
  // mean over 15 landmarks is that / 15 (PIP moves too: add its arc).
  HandshapeControls bent;
  bent.fingers[0].hook = 0.3;  // PIP 0.3°, DIP 0.2°
  const FingerGeometry& g = model().finger(Finger::Index);
  const double pip = toRadians(0.3), dip = toRadians(0.2);
  const double dip_move = g.middle_length * pip;
  const double tip_move = (g.middle_length + g.distal_length) * pip + g.distal_length * dip;
  EXPECT_NEAR(meanMovingLandmarkDistance(model(), HandshapeControls{}, bent),
              (dip_move + tip_move) / 15.0, 1e-4);
}

// One distance for the user (library/distance.h): `handshape fit`'s nearest
// handshape, the studio's nearest library handshape and the lexicon's search
// by handshape report the same millimetres for the same pair.
TEST(HandshapeDistance, TheFitterAndTheLexiconReportTheSameMillimetresForAPair) {
  const std::vector<NamedHandshape> shapes = testing::libraryHandshapes();
  auto shape = [&shapes](std::string_view id) {
    for (const NamedHandshape& s : shapes)
      if (s.name == id) return s;
    ADD_FAILURE() << "no library handshape " << id;
    return NamedHandshape{};
  };
  for (const auto& [a_id, b_id] : {std::pair{"a", "s"}, std::pair{"b", "flat_o"}}) {
    const NamedHandshape a = shape(a_id), b = shape(b_id);
    const HandshapeMatcher matcher(model(), std::span<const NamedHandshape>(&b, 1));
    const double fitter_mm = matcher.nearest(a.controls).at(0).distance_mm;
    const double lexicon_and_studio_mm = landmarkMeanDistanceMm(a.controls, b.controls);
    EXPECT_GT(fitter_mm, 1.0) << a_id << " / " << b_id;
    EXPECT_EQ(fitter_mm, lexicon_and_studio_mm) << a_id << " / " << b_id;
    EXPECT_EQ(fitter_mm, meanMovingLandmarkDistance(model(), a.controls, b.controls));
    EXPECT_EQ(fitter_mm, handshapeDistance(model(), a.controls, b.controls).mean_mm);
  }
}

TEST(HandshapeMatcher, FindsEachShapeAndItsPerturbations) {
  const std::vector<NamedHandshape> shapes = testing::libraryHandshapes();
  const HandshapeMatcher matcher(model(), shapes);
  EXPECT_EQ(matcher.size(), shapes.size());
  std::mt19937 rng(41);
  std::normal_distribution<double> jitter(0.0, 4.0);
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const std::vector<HandshapeMatch> exact = matcher.nearest(shapes[i].controls, 3);
    ASSERT_EQ(exact.size(), 3u);
    EXPECT_EQ(exact[0].index, i);
    EXPECT_EQ(exact[0].name, shapes[i].name);
    EXPECT_EQ(exact[0].distance_mm, 0.0);
    EXPECT_LE(exact[1].distance_mm, exact[2].distance_mm);
    // A perturbation closer to shape i than half the distance from i to its
    // nearest neighbour: by the triangle inequality (the distance is a mean
    // of Euclidean distances, a metric), i must stay the nearest.
    const double neighbour_mm = exact[1].distance_mm;
    ASSERT_GT(neighbour_mm, 0.0) << shapes[i].name;
    std::array<double, kControlCount> offsets;
    for (double& o : offsets) o = jitter(rng);
    HandshapeControls near;
    for (double scale = 1.0;; scale /= 2) {
      near = shapes[i].controls;
      for (int c = 0; c < kControlCount; ++c)
        set(near, static_cast<Control>(c),
            get(near, static_cast<Control>(c)) + scale * offsets[static_cast<std::size_t>(c)]);
      if (meanMovingLandmarkDistance(model(), near, shapes[i].controls) < 0.5 * neighbour_mm) break;
    }
    EXPECT_EQ(matcher.nearest(near)[0].name, shapes[i].name);
  }
  EXPECT_EQ(matcher.nearest(HandshapeControls{}, 100).size(), shapes.size());
}

TEST(ParseNamedHandshapes, AcceptsBothLayoutsAndNamesErrors) {
  const std::string one = R"({"format": "handshape/1", "name": "x"})";
  ASSERT_TRUE(parseNamedHandshapes("[" + one + "]").ok());
  ASSERT_TRUE(parseNamedHandshapes(R"({"handshapes": [)" + one + "]}").ok());
  const Result<std::vector<NamedHandshape>> dup = parseNamedHandshapes("[" + one + "," + one + "]");
  ASSERT_FALSE(dup.ok());
  EXPECT_NE(dup.error().find("[1]: duplicate name"), std::string::npos) << dup.error();
  const Result<std::vector<NamedHandshape>> unnamed =
      parseNamedHandshapes(R"([{"format": "handshape/1"}])");
  ASSERT_FALSE(unnamed.ok());
  EXPECT_NE(unnamed.error().find("[0]"), std::string::npos) << unnamed.error();
  EXPECT_FALSE(parseNamedHandshapes("[]").ok());
  EXPECT_FALSE(parseNamedHandshapes("{").ok());
  const Result<std::vector<NamedHandshape>> bad =
      parseNamedHandshapes(R"([{"format": "handshape/1", "name": "y", "index": {"bend": "x"}}])");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("index.bend"), std::string::npos) << bad.error();
}

}  // namespace
}  // namespace handshape
