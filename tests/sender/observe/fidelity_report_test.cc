#include "sender/observe/fidelity_report.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "common/motor/motor_set.h"
#include "sender/observe/video_observer.h"
#include "tests/sender/observe/synthetic_face.h"

namespace mimic {
namespace {

using namespace testing_face;
constexpr double kTolerance = 1e-3;
constexpr int kFrames = 120;

// The synthetic face performing over time t (seconds): the jaw, a smile,
// blinks, a roll and a turn, each on its own rhythm.
struct Performance {
  double jaw(double t) const { return 0.5 + 0.5 * std::sin(2.1 * t); }
  double smile(double t) const { return 0.5 + 0.5 * std::sin(1.3 * t + 1); }
  double roll(double t) const { return 0.2 * std::sin(0.9 * t + 2); }
  double turn(double t) const { return 8 * std::sin(0.7 * t + 0.5); }
  bool blinks = true;
  bool blink(int frame) const { return blinks && frame % 40 >= 20 && frame % 40 < 23; }
  Landmarks Face(double t, int frame) const {
    Landmarks l = OpenMouth(WidenMouth(NeutralFace(), static_cast<float>(6 * smile(t))),
                            static_cast<float>(20 * jaw(t)));
    if (blink(frame)) l = CloseEye(CloseEye(l, 36, 0.9f), 42, 0.9f);
    l = ShiftNose(l, static_cast<float>(turn(t)), 0);
    return Transform(l, static_cast<float>(roll(t)));
  }
};

std::string ObserverCsv(const Performance& p, double fps, int frames, double delay_s = 0) {
  std::string text = ObserverCsvHeader() + "\n";
  for (int i = 0; i < frames; ++i) {
    const double t = i / fps;
    const double shown = t - delay_s;  // the output shows the input of `delay_s` ago
    text += ObserverCsvRow(i, t, p.Face(shown, static_cast<int>(std::lround(shown * 30)))) + "\n";
  }
  return text;
}

// A sender log that follows the performance exactly, in mimic-send's layout.
std::string SenderCsv(const Performance& p, double fps, int frames, bool lids = true) {
  std::string text = "frame,time_s,face_found,confidence,x_face";
  for (const auto& c : Controls()) text.append(",").append(c.name);
  text += "\n";
  for (int i = 0; i < frames; ++i) {
    const double t = i / fps;
    MotorVector y = NeutralMotorVector();
    y[kJawOpen] = static_cast<float>(p.jaw(t));
    y[kZygomaticMajorL] = y[kZygomaticMajorR] = static_cast<float>(p.smile(t));
    y[kUpperEyelidL] = y[kUpperEyelidR] = lids && p.blink(i) ? 0.9f : 0.05f;
    y[kFrontalisInnerL] = static_cast<float>(0.1 * (i % 7));  // brows: the face never moves them
    y[kHeadRoll] = static_cast<float>(p.roll(t));
    y[kHeadYaw] = static_cast<float>(0.02 * p.turn(t));
    text.append(std::to_string(i)).append(",").append(std::to_string(t)).append(",1,0.9,0.8;0.7");
    for (int c = 0; c < kNumControls; ++c) text.append(",").append(std::to_string(y[c]));
    text += "\n";
  }
  return text;
}

const FidelityMeasure* Find(const std::vector<FidelityMeasure>& m, const std::string& name) {
  for (const auto& x : m)
    if (x.name == name) return &x;
  return nullptr;
}

TEST(FidelityReportTest, ASenderThatFollowsTheFaceScoresFullMarks) {
  const Performance p;
  auto sender = CsvTable::Parse(SenderCsv(p, 30, kFrames), "send.csv");
  auto input = CsvTable::Parse(ObserverCsv(p, 30, kFrames), "in.csv");
  ASSERT_TRUE(sender.ok() && input.ok());
  auto m = ComputeFidelity(*sender, *input, nullptr);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  for (const char* name : {"sender_roll_corr", "sender_yaw_corr"}) {
    ASSERT_NE(Find(*m, name), nullptr) << name;
    EXPECT_GT(Find(*m, name)->value, 0.99) << name;
  }
  // The inner lip widens with the smile, so mouth opening is not quite
  // linear in the jaw.
  EXPECT_GT(Find(*m, "sender_jaw_corr")->value, 0.95);
  // Mouth width over IOD is linear in the widening: r = 1.
  EXPECT_NEAR(Find(*m, "sender_smile_corr")->value, 1.0, kTolerance);
  EXPECT_GT(Find(*m, "sender_lid_corr")->value, 0.95);
  EXPECT_NEAR(Find(*m, "blink_f1")->value, 1.0, kTolerance);
  // The face's brows never move: no correlation, reported as 0.
  EXPECT_EQ(Find(*m, "sender_brow_corr")->value, 0.0);
  EXPECT_NE(Find(*m, "sender_brow_corr")->note.find("undefined"), std::string::npos);
  EXPECT_EQ(Find(*m, "e2e_mouth_open_corr"), nullptr);
}

TEST(FidelityReportTest, LidsThatNeverMoveScoreNoBlinks) {
  const Performance p;
  auto sender = CsvTable::Parse(SenderCsv(p, 30, kFrames, false), "send.csv");
  auto input = CsvTable::Parse(ObserverCsv(p, 30, kFrames), "in.csv");
  auto m = ComputeFidelity(*sender, *input, nullptr);
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(Find(*m, "blink_f1")->value, 0.0);
  EXPECT_EQ(Find(*m, "sender_lid_corr")->value, 0.0);
}

TEST(FidelityReportTest, EndToEndFindsTheChainsDelayAcrossFrameRates) {
  // The far face shows the input 0.3 s late, in a 25 fps video of a 30 fps
  // input.
  const Performance p;
  auto sender = CsvTable::Parse(SenderCsv(p, 30, 240), "send.csv");
  auto input = CsvTable::Parse(ObserverCsv(p, 30, 240), "in.csv");
  auto output = CsvTable::Parse(ObserverCsv(p, 25, 200, 0.3), "out.csv");
  ASSERT_TRUE(output.ok());
  auto m = ComputeFidelity(*sender, *input, &*output);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_NEAR(Find(*m, "e2e_lag_s")->value, 0.3, 0.05);
  EXPECT_GT(Find(*m, "e2e_mouth_open_corr")->value, 0.95);
  EXPECT_GT(Find(*m, "e2e_mouth_width_corr")->value, 0.95);
  EXPECT_GT(Find(*m, "e2e_head_roll_corr")->value, 0.95);
  EXPECT_GT(Find(*m, "e2e_eye_closure_corr")->value, 0.7);
  // Every blink (3 input frames, 2-3 of the video's) is on the far face.
  EXPECT_NEAR(Find(*m, "e2e_blink_f1")->value, 1.0, kTolerance);
}

TEST(FidelityReportTest, AFarFaceThatNeverBlinksScoresNoFarBlinks) {
  const Performance p;
  Performance still;
  still.blinks = false;
  auto sender = CsvTable::Parse(SenderCsv(p, 30, 240), "send.csv");
  auto input = CsvTable::Parse(ObserverCsv(p, 30, 240), "in.csv");
  auto output = CsvTable::Parse(ObserverCsv(still, 30, 240, 0.1), "out.csv");
  auto m = ComputeFidelity(*sender, *input, &*output);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(Find(*m, "e2e_blink_f1")->value, 0.0);
  EXPECT_GT(Find(*m, "e2e_mouth_open_corr")->value, 0.95);
}

TEST(FidelityReportTest, AVideoThatStartedLateIsPlacedOnTheInputsClock) {
  // The receiver's video begins 2 s into the input (its session opened
  // late) and shows it 0.2 s late from there.
  const Performance p;
  auto sender = CsvTable::Parse(SenderCsv(p, 30, 300), "send.csv");
  auto input = CsvTable::Parse(ObserverCsv(p, 30, 300), "in.csv");
  std::string text = ObserverCsvHeader() + "\n";
  for (int i = 0; i < 200; ++i) {
    const double shown = 2.0 + i / 30.0 - 0.2;
    text += ObserverCsvRow(i, i / 30.0, p.Face(shown, static_cast<int>(std::lround(shown * 30)))) +
            "\n";
  }
  auto output = CsvTable::Parse(text, "out.csv");
  FidelityOptions o;
  o.output_start_s = 2.0;
  auto m = ComputeFidelity(*sender, *input, &*output, o);
  ASSERT_TRUE(m.ok());
  EXPECT_NEAR(Find(*m, "e2e_lag_s")->value, 0.2, 0.04);
  EXPECT_GT(Find(*m, "e2e_mouth_open_corr")->value, 0.95);
  // Without the offset no lag in 0..1 s lines them up.
  auto unplaced = ComputeFidelity(*sender, *input, &*output);
  EXPECT_LT(Find(*unplaced, "e2e_mouth_open_corr")->value,
            Find(*m, "e2e_mouth_open_corr")->value - 0.2);
}

TEST(FidelityReportTest, TwoObserversReadingAlikeAgreeFully) {
  const Performance p;
  auto judge = CsvTable::Parse(ObserverCsv(p, 30, kFrames), "judge.csv");
  auto second = CsvTable::Parse(ObserverCsv(p, 30, kFrames), "second.csv");
  ASSERT_TRUE(judge.ok() && second.ok());
  auto m = ObserverAgreement(*judge, *second);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  for (const char* name : {"observers_mouth_open_corr", "observers_mouth_width_corr",
                           "observers_eye_closure_corr", "observers_blink_f1"}) {
    ASSERT_NE(Find(*m, name), nullptr) << name;
    EXPECT_NEAR(Find(*m, name)->value, 1.0, kTolerance) << name;
  }
}

// A second reading that never sees the eyes shut: no blink agrees, and
// the eye signal no longer follows the judge's.
TEST(FidelityReportTest, AnObserverMissingTheBlinksAgreesOnNone) {
  const Performance p;
  Performance open_eyed;
  open_eyed.blinks = false;
  auto judge = CsvTable::Parse(ObserverCsv(p, 30, kFrames), "judge.csv");
  auto second = CsvTable::Parse(ObserverCsv(open_eyed, 30, kFrames), "second.csv");
  ASSERT_TRUE(judge.ok() && second.ok());
  auto m = ObserverAgreement(*judge, *second);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(Find(*m, "observers_blink_f1")->value, 0.0);
  EXPECT_LT(Find(*m, "observers_eye_closure_corr")->value, 0.5);
  EXPECT_NEAR(Find(*m, "observers_mouth_width_corr")->value, 1.0, kTolerance);
}

TEST(FidelityReportTest, LogsThatShareNoFrameAreRefused) {
  const Performance p;
  auto sender = CsvTable::Parse("frame,jaw_open\n", "send.csv");
  auto input = CsvTable::Parse(ObserverCsv(p, 30, 10), "in.csv");
  auto m = ComputeFidelity(*sender, *input, nullptr);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().code(), StatusCode::kCorrupt);
}

TEST(FidelityReportTest, AMissingControlColumnIsNamed) {
  const Performance p;
  auto sender = CsvTable::Parse("frame,time_s\n0,0\n", "send.csv");
  auto input = CsvTable::Parse(ObserverCsv(p, 30, 10), "in.csv");
  auto m = ComputeFidelity(*sender, *input, nullptr);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.status().message().find("jaw_open"), std::string::npos);
}

TEST(CsvTableTest, ReadsColumnsByNameWithGapsAsNaN) {
  auto t = CsvTable::Parse("a,b,c\n1,,x;y\n2.5,3\r\n", "t.csv");
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->rows(), 2u);
  EXPECT_EQ((*t->Column("a"))[1], 2.5);
  EXPECT_TRUE(std::isnan((*t->Column("b"))[0]));
  EXPECT_EQ((*t->Column("b"))[1], 3);
  EXPECT_TRUE(std::isnan((*t->Column("c"))[0]));
  EXPECT_TRUE(std::isnan((*t->Column("c"))[1]));
  EXPECT_EQ(t->Column("d"), nullptr);
}

TEST(CsvTableTest, ARowWiderThanTheHeaderIsCorrupt) {
  auto t = CsvTable::Parse("a,b\n1,2,3\n", "t.csv");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().code(), StatusCode::kCorrupt);
  EXPECT_NE(t.status().message().find("t.csv:2"), std::string::npos);
}

TEST(CsvTableTest, ObserverRowsMatchTheHeader) {
  auto t = CsvTable::Parse(ObserverCsvHeader() + "\n" + ObserverCsvRow(0, 0, NeutralFace()) + "\n" +
                               ObserverCsvRow(1, 0.04, std::nullopt) + "\n",
                           "obs.csv");
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_EQ(t->names().size(), 12u + 2 * kNumLandmarks);
  EXPECT_NEAR((*t->Column("mouth_width"))[0], 0.6, 1e-4);
  EXPECT_EQ((*t->Column("x36"))[0], 150);
  EXPECT_EQ((*t->Column("found"))[1], 0);
  EXPECT_TRUE(std::isnan((*t->Column("mouth_width"))[1]));
}

}  // namespace
}  // namespace mimic
