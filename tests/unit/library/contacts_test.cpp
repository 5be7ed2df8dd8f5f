// Contact sites and measures (library/contacts.h).
#include "handshape/library/contacts.h"

#include "handshape/library/handshape_library.h"

#include <gtest/gtest.h>

namespace handshape {
namespace {

struct Posed {
  HandPose pose;
  HandCapsules capsules;
};

Posed posed(const HandshapeControls& c) {
  Posed p;
  poseFromControls(HandModel::standard(), c, p.pose);
  p.capsules = handCapsules(HandModel::standard(), p.pose);
  return p;
}

Contact contact(const char* a, const char* b) {
  return {parseContactSite(a).value(), parseContactSite(b).value(), {}, {}, {}};
}

TEST(ContactSite, ParsesPartsSurfacesAndTips) {
  const ContactSite tip = parseContactSite("thumb.tip").value();
  EXPECT_EQ(tip.part, Part::ThumbDistal);
  EXPECT_EQ(tip.surface, Surface::Tip);
  EXPECT_DOUBLE_EQ(tip.from, 0.6);
  EXPECT_DOUBLE_EQ(tip.to, 1.0);
  const ContactSite side = parseContactSite("index.proximal.radial").value();
  EXPECT_EQ(side.part, Part::IndexProximal);
  EXPECT_EQ(side.surface, Surface::Radial);
  EXPECT_DOUBLE_EQ(side.from, 0.0);
  const ContactSite palm = parseContactSite("palm.ring.pad").value();
  EXPECT_EQ(palm.part, Part::PalmRing);
  EXPECT_EQ(parseContactSite("middle.distal").value().surface, Surface::Any);
  for (const char* s : {"thumb.tip", "index.proximal.radial", "palm.ring.pad", "middle.distal"})
    EXPECT_EQ(siteName(parseContactSite(s).value()), s);
}

TEST(ContactSite, RejectsUnknownWordsNamingThem) {
  const Result<ContactSite> digit = parseContactSite("toe.tip");
  ASSERT_FALSE(digit.ok());
  EXPECT_NE(digit.error().find("toe"), std::string::npos) << digit.error();
  const Result<ContactSite> surface = parseContactSite("index.distal.nail");
  ASSERT_FALSE(surface.ok());
  EXPECT_NE(surface.error().find("nail"), std::string::npos) << surface.error();
  EXPECT_FALSE(parseContactSite("index").ok());
  EXPECT_FALSE(parseContactSite("index.distal.tip").ok());  // tips are <digit>.tip
  EXPECT_FALSE(parseContactSite("palm.thumb").ok());
}

TEST(SurfaceNormal, PadFacesThePalmSideOfAStraightFinger) {
  const Posed p = posed(HandshapeControls{});
  // A straight finger's pad faces out of the palm (+x), its radial side the thumb (+y).
  EXPECT_GT(surfaceNormal(p.pose, Part::MiddleDistal, Surface::Pad).x(), 0.99);
  EXPECT_GT(surfaceNormal(p.pose, Part::MiddleDistal, Surface::Radial).y(), 0.99);
  EXPECT_LT(surfaceNormal(p.pose, Part::MiddleDistal, Surface::Back).x(), -0.99);
  EXPECT_TRUE(surfaceNormal(p.pose, Part::MiddleDistal, Surface::Any).isZero());
}

TEST(MeasureContact, TheLibrarysDHoldsItsThumbToMiddleTipContact) {
  const LibraryEntry& d = *HandshapeLibrary::builtin().resolve("D").value();
  const Posed p = posed(d.handshape.controls);
  const ContactMeasure m = measureContact(p.pose, p.capsules, contact("thumb.tip", "middle.tip"));
  EXPECT_TRUE(m.holds()) << m.gap_mm;
  EXPECT_GE(m.gap_mm, -ContactSettings{}.touch_tolerance_mm);
  EXPECT_LE(m.gap_mm, ContactSettings{}.max_touch_gap_mm);
}

TEST(MeasureContact, FailsWhenTheThumbMovesAway) {
  HandshapeControls c = HandshapeLibrary::builtin().resolve("D").value()->handshape.controls;
  c.thumb.spread -= 25;
  const Posed p = posed(c);
  const ContactMeasure m = measureContact(p.pose, p.capsules, contact("thumb.tip", "middle.tip"));
  EXPECT_FALSE(m.gap_ok);
  EXPECT_GT(m.gap_mm, 5.0);
}

TEST(MeasureContact, FailsWhenTheTouchingSurfacesAreNotTheNamedOnes) {
  // F's index and thumb tips touch pad to pad; their backs face away.
  const LibraryEntry& f = *HandshapeLibrary::builtin().resolve("F").value();
  const Posed p = posed(f.handshape.controls);
  const ContactMeasure tips = measureContact(p.pose, p.capsules, contact("thumb.tip", "index.tip"));
  EXPECT_TRUE(tips.holds());
  Contact backs = contact("thumb.distal.back", "index.distal.back");
  const ContactMeasure m = measureContact(p.pose, p.capsules, backs);
  EXPECT_TRUE(m.gap_ok);                                                 // the segments touch ...
  EXPECT_FALSE(m.surfaces_ok) << m.angle_a_deg << " " << m.angle_b_deg;  // ... but not there
}

TEST(MeasureContact, AGapRangeExpressesARequiredSeparation) {
  const LibraryEntry& c = *HandshapeLibrary::builtin().resolve("C").value();
  const Posed p = posed(c.handshape.controls);
  Contact apart = contact("thumb.tip", "index.tip");
  EXPECT_FALSE(measureContact(p.pose, p.capsules, apart).holds());  // C does not touch
  apart.min_gap_mm = 15;
  apart.max_gap_mm = 45;
  EXPECT_TRUE(measureContact(p.pose, p.capsules, apart).holds());
}

}  // namespace
}  // namespace handshape
