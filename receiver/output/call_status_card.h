// CallStatusCard: the call's state drawn for the far face's window — while
// connected, a name tag in the lower left (a green dot, the peer's name,
// their address); otherwise a card in the lower middle saying what is
// happening and what the user can expect ("Waiting for the peer" and where
// we listen; "Peer lost: bob", reconnecting; "Call ended"; "Passphrases
// differ"). Composed on the CPU with TextPainter (FreeType), translucent,
// handed to the renderer as an overlay (FaceRenderer::SetOverlay), so it is
// tested without a display.
//
// Units: pixels of the window's framebuffer; sizes scale with its height
// (the layout is drawn for 480 and scaled).
// Thread-safety: not thread-safe (the painters' glyph caches).
#pragma once

#include <memory>

#include "common/render/image.h"
#include "common/render/text_painter.h"
#include "receiver/pipeline/bundle_source.h"

namespace mimic {

struct StatusCardImage {
  RgbaImage image;   // empty for CallPhase::kNone
  int x = 0, y = 0;  // its top-left corner in the window
};

class CallStatusCard {
 public:
  // Errors from the fonts (kNotFound: fonts-dejavu-core not installed).
  static StatusOr<std::unique_ptr<CallStatusCard>> Create();

  StatusCardImage Draw(const CallStatus& status, int window_width, int window_height);

  // The card's two lines for a state (title, detail): what Draw writes.
  static std::pair<std::string, std::string> Lines(const CallStatus& status);
  // The state's colour (the dot).
  static Rgb Colour(CallPhase phase);

 private:
  CallStatusCard() = default;
  std::unique_ptr<TextPainter> regular_, bold_;
};

}  // namespace mimic
