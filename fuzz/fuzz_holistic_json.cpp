// libFuzzer: the MediaPipe Holistic JSON reader (formats/holistic_json.h) and
// the hands it gives, as `handshape fit` takes them: every input is a value
// or an Error, never a crash.
#include "handshape/formats/holistic_json.h"

#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto file = handshape::parseIfHolisticJson(text);
  if (!file || !*file) return 0;
  for (handshape::Side side : {handshape::Side::Left, handshape::Side::Right}) {
    const handshape::Result<handshape::LandmarkSequence> hand =
        handshape::poseHandLandmarks(file->value().pose, side);
    if (hand) (void)handshape::imageHandScale(hand.value(), 80.0);
  }
  return 0;
}
