#include "receiver/output/call_status_card.h"

#include <algorithm>
#include <cmath>

namespace mimic {
namespace {

constexpr Rgb kCardColour{18, 20, 26};
constexpr uint8_t kCardAlpha = 200;
constexpr Rgb kTitleColour{245, 245, 247};
constexpr Rgb kDetailColour{178, 184, 196};

void Dot(int cx, int cy, int r, Rgb c, RgbaImage* image) {
  FillRoundedRect(cx - r, cy - r, 2 * r, 2 * r, r, c, 255, image);
}

}  // namespace

StatusOr<std::unique_ptr<CallStatusCard>> CallStatusCard::Create() {
  std::unique_ptr<CallStatusCard> c(new CallStatusCard());
  MIMIC_ASSIGN_OR_RETURN(c->regular_, TextPainter::Open(kDefaultFont));
  MIMIC_ASSIGN_OR_RETURN(c->bold_, TextPainter::Open(kDefaultBoldFont));
  return c;
}

Rgb CallStatusCard::Colour(CallPhase phase) {
  switch (phase) {
    case CallPhase::kConnected:
      return {72, 199, 116};
    case CallPhase::kWaiting:
      return {242, 182, 60};
    case CallPhase::kPeerLost:
      return {242, 128, 56};
    case CallPhase::kKeyMismatch:
      return {232, 72, 72};
    case CallPhase::kClosed:
    case CallPhase::kNone:
      break;
  }
  return {150, 154, 164};
}

std::pair<std::string, std::string> CallStatusCard::Lines(const CallStatus& s) {
  switch (s.phase) {
    case CallPhase::kNone:
      return {"", ""};
    case CallPhase::kWaiting:
      return {"Waiting for the peer\xe2\x80\xa6", "listening on " + s.address};
    case CallPhase::kConnected:
      return {s.peer, s.peer == s.address ? "" : s.address};
    case CallPhase::kPeerLost:
      return {"Peer lost: " + s.peer, "reconnecting \xe2\x80\x94 waiting for their stream"};
    case CallPhase::kClosed:
      return {"Call ended", s.peer + " hung up"};
    case CallPhase::kKeyMismatch:
      return {"Passphrases differ", s.address + " uses another key \xe2\x80\x94 check --key-file"};
  }
  return {"", ""};
}

StatusCardImage CallStatusCard::Draw(const CallStatus& status, int w, int h) {
  StatusCardImage out;
  if (status.phase == CallPhase::kNone || w < 64 || h < 64) return out;
  const double k = std::clamp(h / 480.0, 0.5, 3.0);
  auto px = [k](double v) { return std::max(1, static_cast<int>(std::lround(v * k))); };
  const auto [title, detail] = Lines(status);
  const Rgb dot = Colour(status.phase);
  const int margin = px(14);
  if (status.phase == CallPhase::kConnected) {
    // A name tag: dot, name (bold), address (regular), one line.
    const int title_px = px(17), detail_px = px(13), pad = px(12), gap = px(8), r = px(5);
    const int max_text = w - 2 * margin - 2 * pad - 2 * r - gap;
    const std::string name = bold_->Fit(title, title_px, max_text);
    const int name_w = bold_->Measure(name, title_px);
    // The address only where there is room for some of it.
    const int room = max_text - name_w - gap;
    const std::string where =
        detail.empty() || room < px(48) ? "" : regular_->Fit(detail, detail_px, room);
    const int where_w = where.empty() ? 0 : gap + regular_->Measure(where, detail_px);
    const int card_h = px(36), card_w = pad + 2 * r + gap + name_w + where_w + pad;
    RgbaImage card(card_w, card_h);
    FillRoundedRect(0, 0, card_w, card_h, card_h / 2, kCardColour, kCardAlpha, &card);
    Dot(pad + r, card_h / 2, r, dot, &card);
    const int baseline = card_h / 2 + (bold_->Ascent(title_px) - bold_->Descent(title_px)) / 2;
    int x = bold_->Draw(name, pad + 2 * r + gap, baseline, title_px, kTitleColour, &card);
    if (!where.empty()) regular_->Draw(where, x + gap, baseline, detail_px, kDetailColour, &card);
    out.image = std::move(card);
    out.x = margin;
    out.y = h - margin - card_h;
    return out;
  }
  // A card: dot and title on the first line, the detail under it.
  const int title_px = px(21), detail_px = px(14), pad = px(18), gap = px(10), r = px(6);
  const int card_w = std::min(w - 2 * margin, px(460));
  const int text_w = card_w - 2 * pad - 2 * r - gap;
  const std::string t = bold_->Fit(title, title_px, text_w);
  const std::string d = regular_->Fit(detail, detail_px, text_w);
  const int line1 = pad + bold_->Ascent(title_px);
  const int line2 = line1 + bold_->Descent(title_px) + px(6) + regular_->Ascent(detail_px);
  const int card_h = line2 + regular_->Descent(detail_px) + pad;
  RgbaImage card(card_w, card_h);
  FillRoundedRect(0, 0, card_w, card_h, px(14), kCardColour, kCardAlpha, &card);
  const int text_x = pad + 2 * r + gap;
  Dot(pad + r, line1 - title_px * 36 / 100, r, dot, &card);  // the caps' middle
  bold_->Draw(t, text_x, line1, title_px, kTitleColour, &card);
  regular_->Draw(d, text_x, line2, detail_px, kDetailColour, &card);
  out.image = std::move(card);
  out.x = (w - card_w) / 2;
  out.y = h - px(28) - card_h;
  return out;
}

}  // namespace mimic
