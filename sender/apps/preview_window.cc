#include "sender/apps/preview_window.h"

#include <utility>

#include "common/base/log.h"

namespace mimic {
namespace {

constexpr int kIpv4UdpHeaderBytes = 28;  // the wire rate as the status line counts it

}  // namespace

PreviewWindow::PreviewWindow(std::string title, std::string name, const SenderLink* link)
    : title_(std::move(title)), link_(link) {
  status_.name = std::move(name);
}

PreviewStatus PreviewWindow::LinkStatus(const SenderLink::Snapshot& snap, bool was_connected) {
  PreviewStatus s;
  s.peer = snap.receiver.ToString();
  if (!snap.key_mismatch.empty()) {
    s.link = PreviewLinkState::kKeyMismatch;
  } else if (snap.state == SenderSession::State::kOpen) {
    s.link = PreviewLinkState::kConnected;
  } else {
    s.link = was_connected ? PreviewLinkState::kReconnecting : PreviewLinkState::kConnecting;
  }
  return s;
}

const cv::Mat& PreviewWindow::Picture(const Frame& frame) {
  return frame.colour.empty() ? frame.grey : frame.colour;
}

void PreviewWindow::ReadLink() {
  if (!link_) return;
  const PreviewStatus l = LinkStatus(link_->snapshot(), was_connected_);
  was_connected_ = was_connected_ || l.link == PreviewLinkState::kConnected;
  status_.link = l.link;
  status_.peer = l.peer;
}

Status PreviewWindow::Present(const RgbImage& picture) {
  if (!window_) {
    MIMIC_ASSIGN_OR_RETURN(window_, ImageWindow::Create(picture.width, picture.height, title_));
  }
  MIMIC_RETURN_IF_ERROR(window_->Show(picture));
  if (window_->ShouldClose()) {
    MIMIC_LOG_INFO("preview closed; still streaming");
    window_.reset();
    closed_ = true;
  }
  return Status::Ok();
}

Status PreviewWindow::ShowCalibration(const Frame& frame, const CalibrationProgress& p) {
  if (closed_) return Status::Ok();
  if (!screen_) {
    MIMIC_ASSIGN_OR_RETURN(screen_, PreviewScreen::Create());
  }
  ReadLink();
  static const PerceptualState kNothing;
  const PerceptualState& state = p.state ? *p.state : kNothing;
  const RegionWindows windows = p.tracker ? WindowsOf(*p.tracker) : RegionWindows{};
  return Present(screen_->DrawCalibrating(Picture(frame), state, windows, p.kept_s, p.needed_s,
                                          p.note, status_));
}

Status PreviewWindow::Show(const Frame& frame, const SenderFrameReport& report,
                           const SenderPipeline& pipeline) {
  if (closed_) return Status::Ok();
  if (!screen_) {
    MIMIC_ASSIGN_OR_RETURN(screen_, PreviewScreen::Create());
  }
  // Rates over about a second, from the pipeline's running totals.
  const SenderStats stats = pipeline.stats();
  if (window_start_ < 0 || frame.capture_time - window_start_ >= 1'000'000 ||
      frame.capture_time < window_start_) {
    if (window_start_ >= 0 && frame.capture_time > window_start_) {
      const double s = (frame.capture_time - window_start_) / 1e6;
      const int64_t frames = stats.frames - window_frames_;
      status_.fps = frames / s;
      status_.analysis_ms =
          frames > 0 ? (stats.analysis_us_total - window_analysis_us_) / frames / 1000.0 : 0.0;
      status_.wire_kbps = ((stats.payload_bytes - window_bytes_) +
                           (stats.packets - window_packets_) * kIpv4UdpHeaderBytes) *
                          8 / s / 1000.0;
    }
    window_start_ = frame.capture_time;
    window_frames_ = stats.frames, window_bytes_ = stats.payload_bytes;
    window_packets_ = stats.packets, window_analysis_us_ = stats.analysis_us_total;
  }
  ReadLink();
  return Present(screen_->Draw(Picture(frame), report.state, WindowsOf(pipeline.tracker()),
                               report.step.frame.motor, status_));
}

}  // namespace mimic
