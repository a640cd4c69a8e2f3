// CallStatusCard: every call state the far face's window can be in has a
// card that says it in words, lies inside the window, is translucent (the
// face shows through) and carries the state's colour; a replay has none.
#include "receiver/output/call_status_card.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

std::unique_ptr<CallStatusCard> Card() {
  auto c = CallStatusCard::Create();
  EXPECT_TRUE(c.ok()) << c.status().message();
  return c.ok() ? std::move(*c) : nullptr;
}

bool HasColour(const RgbaImage& img, Rgb c) {
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.alpha(x, y) == 255 && img.at(x, y) == c) return true;
  return false;
}

TEST(CallStatusCardTest, EachStateSaysWhatIsHappening) {
  using L = std::pair<std::string, std::string>;
  EXPECT_EQ(CallStatusCard::Lines({CallPhase::kWaiting, "", "0.0.0.0:5004"}),
            (L{"Waiting for the peer\xe2\x80\xa6", "listening on 0.0.0.0:5004"}));
  EXPECT_EQ(CallStatusCard::Lines({CallPhase::kConnected, "bob", "10.0.0.2:40000"}),
            (L{"bob", "10.0.0.2:40000"}));
  EXPECT_EQ(CallStatusCard::Lines({CallPhase::kConnected, "10.0.0.2:40000", "10.0.0.2:40000"}),
            (L{"10.0.0.2:40000", ""}));
  EXPECT_EQ(CallStatusCard::Lines({CallPhase::kPeerLost, "bob", "10.0.0.2:40000"}).first,
            "Peer lost: bob");
  EXPECT_NE(CallStatusCard::Lines({CallPhase::kPeerLost, "bob", ""}).second.find("reconnecting"),
            std::string::npos);
  EXPECT_EQ(CallStatusCard::Lines({CallPhase::kClosed, "bob", ""}),
            (L{"Call ended", "bob hung up"}));
  const L mismatch = CallStatusCard::Lines({CallPhase::kKeyMismatch, "", "127.0.0.1:5005"});
  EXPECT_EQ(mismatch.first, "Passphrases differ");
  EXPECT_EQ(mismatch.second.rfind("127.0.0.1:5005 uses another key", 0), 0u);
}

TEST(CallStatusCardTest, CardsLieInsideTheWindowInTheirStatesColour) {
  auto card = Card();
  ASSERT_TRUE(card);
  for (CallPhase phase : {CallPhase::kWaiting, CallPhase::kConnected, CallPhase::kPeerLost,
                          CallPhase::kClosed, CallPhase::kKeyMismatch}) {
    for (auto [w, h] : {std::pair{640, 480}, std::pair{320, 240}, std::pair{1280, 960}}) {
      const StatusCardImage c = card->Draw({phase, "bob", "10.0.0.2:40000", "text"}, w, h);
      SCOPED_TRACE(testing::Message() << static_cast<int>(phase) << " at " << w << "x" << h);
      ASSERT_FALSE(c.image.empty());
      EXPECT_GE(c.x, 0);
      EXPECT_GE(c.y, 0);
      EXPECT_LE(c.x + c.image.width, w);
      EXPECT_LE(c.y + c.image.height, h);
      EXPECT_GE(c.y + c.image.height, h / 2);  // the lower half: the face stays in view
      EXPECT_TRUE(HasColour(c.image, CallStatusCard::Colour(phase)));
      // Translucent background, opaque text.
      const int mid_y = c.image.height / 2;
      EXPECT_GT(c.image.alpha(c.image.width - 3, mid_y), 100);
      EXPECT_LT(c.image.alpha(c.image.width - 3, mid_y), 255);
      EXPECT_TRUE(HasColour(c.image, {245, 245, 247}));
    }
  }
}

TEST(CallStatusCardTest, TheCardScalesWithTheWindow) {
  auto card = Card();
  ASSERT_TRUE(card);
  const CallStatus s{CallPhase::kConnected, "bob", "10.0.0.2:40000", "connected: bob"};
  const StatusCardImage small = card->Draw(s, 320, 240), big = card->Draw(s, 1280, 960);
  EXPECT_NEAR(big.image.height, 4 * small.image.height, 4);
}

TEST(CallStatusCardTest, ALongNameIsCutToFitANarrowWindow) {
  auto card = Card();
  ASSERT_TRUE(card);
  const std::string name(120, 'w');
  const StatusCardImage c = card->Draw({CallPhase::kConnected, name, "10.0.0.2:40000"}, 200, 150);
  EXPECT_LE(c.x + c.image.width, 200);
  const StatusCardImage lost = card->Draw({CallPhase::kPeerLost, name, "10.0.0.2:40000"}, 200, 150);
  EXPECT_LE(lost.x + lost.image.width, 200);
}

TEST(CallStatusCardTest, AReplayHasNoCard) {
  auto card = Card();
  ASSERT_TRUE(card);
  EXPECT_TRUE(card->Draw({}, 640, 480).image.empty());
}

}  // namespace
}  // namespace mimic
