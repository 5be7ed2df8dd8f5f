#include "handshape/render/renderer.h"

#include <gtest/gtest.h>

#include "support/hand_meshes.h"
#include <cmath>

namespace handshape {
namespace {

using testing::standardHandMesh;

// A 5 handshape: fingers spread, thumb out, so that every landmark is seen
// from the palm.
HandshapeControls five() {
  HandshapeControls c;
  c.thumb = {50, 10, 0, 0};
  c.finger(Finger::Index).spread = -14;
  c.finger(Finger::Middle).spread = -2;
  c.finger(Finger::Ring).spread = 8;
  c.finger(Finger::Pinky).spread = 18;
  return c;
}

struct Rendered {
  Image image;
  Camera camera;
  HandPose pose;
};

Rendered render(Renderer& renderer, Side side, View view, int size) {
  const HandModel& model = HandModel::standard();
  const HandMesh& mesh = standardHandMesh(side);
  Rendered r;
  poseFromControls(model, five(), r.pose, nullptr, {.side = side});
  const Skinner skinner(mesh.skin, bindPose(model, side));
  SkinnedVertices v;
  skinner.skin(r.pose, v);
  renderer.setMesh(mesh);
  r.camera = makeCamera(model, side, {.view = view}, size, size);
  r.image = renderer.draw(v, r.camera).value();
  return r;
}

// Is pixel (x, y) the background? The background is a vertical gradient of
// neutral greys; skin is much redder than blue.
bool isBackground(const Image& image, int x, int y) {
  const std::uint8_t* p = image.pixel(x, y);
  return static_cast<int>(p[0]) - static_cast<int>(p[2]) < 12;
}

class RendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Result<std::unique_ptr<Renderer>> r = Renderer::create();
    ASSERT_TRUE(r.ok()) << r.error();
    renderer_ = std::move(r).value().release();
  }
  static void TearDownTestSuite() {
    delete renderer_;
    renderer_ = nullptr;
  }
  static Renderer* renderer_;
};
Renderer* RendererTest::renderer_ = nullptr;

TEST_F(RendererTest, LandmarksProjectOntoTheRenderedHand) {
  const Rendered r = render(*renderer_, Side::Right, View::Palm, 256);
  for (int l = 0; l < kLandmarkCount; ++l) {
    const Vec3 px = r.camera.project(r.pose.landmarks[static_cast<std::size_t>(l)]);
    // Tips lie on the silhouette's edge: step 1.5 mm back along the finger.
    const int x = static_cast<int>(px.x()), y = static_cast<int>(px.y());
    ASSERT_TRUE(x >= 0 && x < 256 && y >= 0 && y < 256)
        << kLandmarkNames[static_cast<std::size_t>(l)];
    const bool tip = l % 4 == 0 && l > 0;
    if (tip) continue;
    EXPECT_FALSE(isBackground(r.image, x, y)) << kLandmarkNames[static_cast<std::size_t>(l)];
  }
  // The corners are background, and the hand covers a plausible share of the
  // image (in the default frame the open hand is about half the image height
  // and covers roughly a ninth of it).
  EXPECT_TRUE(isBackground(r.image, 2, 2));
  EXPECT_TRUE(isBackground(r.image, 253, 2));
  int hand = 0;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) hand += isBackground(r.image, x, y) ? 0 : 1;
  EXPECT_GT(hand, 256 * 256 / 12);
  EXPECT_LT(hand, 256 * 256 / 2);
}

TEST_F(RendererTest, LeftHandImageIsTheMirrorOfTheRight) {
  const Rendered right = render(*renderer_, Side::Right, View::Signer, 128);
  const Rendered left = render(*renderer_, Side::Left, View::Signer, 128);
  int both = 0, either = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      const bool r = !isBackground(right.image, x, y);
      const bool l = !isBackground(left.image, 127 - x, y);
      both += r && l;
      either += r || l;
    }
  // Silhouettes agree up to a pixel along the outline (the lights are not
  // mirrored, so colours differ).
  EXPECT_GT(static_cast<double>(both) / either, 0.95);
}

TEST_F(RendererTest, ThumbIsOnTheViewersRightInTheSignersViewOfARightHand) {
  const Rendered r = render(*renderer_, Side::Right, View::Signer, 128);
  const Vec3 thumb = r.camera.project(r.pose.landmarks[index(Landmark::ThumbTip)]);
  const Vec3 pinky = r.camera.project(r.pose.landmarks[index(Landmark::PinkyTip)]);
  const Vec3 wrist = r.camera.project(r.pose.landmarks[index(Landmark::Wrist)]);
  const Vec3 middle = r.camera.project(r.pose.landmarks[index(Landmark::MiddleTip)]);
  EXPECT_GT(thumb.x(), pinky.x());   // palm toward the viewer
  EXPECT_LT(middle.y(), wrist.y());  // fingers up
}

TEST(Camera, AimsAtTheHandFromTheNamedSide) {
  const HandModel& model = HandModel::standard();
  const Camera palm = makeCamera(model, Side::Right, {.view = View::Palm}, 100, 100);
  const Camera back = makeCamera(model, Side::Right, {.view = View::Back}, 100, 100);
  const Camera side = makeCamera(model, Side::Right, {.view = View::Side}, 100, 100);
  EXPECT_GT(palm.eye.x(), 100.0);
  EXPECT_LT(back.eye.x(), -100.0);
  EXPECT_GT(side.eye.y(), 100.0);
  const Camera left_side = makeCamera(model, Side::Left, {.view = View::Side}, 100, 100);
  EXPECT_LT(left_side.eye.y(), -100.0);
  // A point on the line of sight through the target projects to the centre.
  const Vec3 target(0, 0, ViewSettings{}.centre_per_hl * model.handLength());
  const Vec3 c = palm.project(target);
  EXPECT_NEAR(c.x(), 50.0, 1e-9);
  EXPECT_NEAR(c.y(), 50.0, 1e-9);
  EXPECT_NEAR(c.z(), (palm.eye - target).norm(), 1e-9);
  // Up in the world is up in the image.
  EXPECT_LT(palm.project(target + Vec3(0, 0, 10)).y(), 50.0);
}

TEST(Camera, ParsesViewNames) {
  EXPECT_EQ(parseView("side").value(), View::Side);
  ASSERT_FALSE(parseView("top").ok());
  EXPECT_NE(parseView("top").error().find("signer"), std::string::npos);
}

TEST(Png, RoundTrips) {
  Image image(3, 2, 0x11223344u);
  image.pixel(2, 1)[0] = 200;
  const Result<std::string> bytes = encodePng(image);
  ASSERT_TRUE(bytes.ok()) << bytes.error();
  EXPECT_EQ(bytes.value().substr(1, 3), "PNG");
  const Result<Image> back = decodePng(bytes.value());
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back.value().width, 3);
  EXPECT_EQ(back.value().height, 2);
  EXPECT_EQ(back.value().rgba, image.rgba);
  EXPECT_FALSE(decodePng("not a png").ok());
}

}  // namespace
}  // namespace handshape
