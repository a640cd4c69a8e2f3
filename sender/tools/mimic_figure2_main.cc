// mimic-figure2: the paper's Figure 2 for a run of the sender
// (sender/viz/figure2.h), from `mimic-send --csv` and the input video.
#include <cstdio>
#include <string>

#include "common/base/flags.h"
#include "sender/viz/figure2.h"
#include "sender/viz/line_chart.h"

int main(int argc, char** argv) {
  std::string csv, video, out;
  int64_t panels = 5, thumb = 200;
  mimic::Flags flags("mimic-figure2", "--csv FRAMES.csv --video INPUT --out FIGURE.png",
                     "Draws the paper's Figure 2 for a sender run: (a) input frames, (b) view\n"
                     "scores X(t) per region, (c) muscle activations Y(t), (d) the face model\n"
                     "rendered with the same frames' activations. FRAMES.csv comes from\n"
                     "`mimic-send --csv`; INPUT is the video the sender read.");
  flags.AddString("csv", &csv, "per-frame scores and activations from mimic-send --csv", "FILE");
  flags.AddString("video", &video, "the sender's input video", "FILE");
  flags.AddString("out", &out, "PNG to write", "FILE");
  flags.AddInt("panels", &panels, "number of frames shown in rows (a) and (d)");
  flags.AddInt("thumb", &thumb, "height of each frame in pixels");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    using namespace mimic;
    if (csv.empty() || video.empty() || out.empty()) {
      return InvalidArgument("--csv, --video and --out are required");
    }
    if (panels < 1 || panels > 12) return InvalidArgument("--panels must be 1..12");
    if (thumb < 64 || thumb > 720) return InvalidArgument("--thumb must be 64..720");
    MIMIC_ASSIGN_OR_RETURN(const std::vector<FrameCsvRow> rows, ReadFrameCsv(csv));
    MIMIC_ASSIGN_OR_RETURN(const Figure2 figure, DrawFigure2(rows, video, static_cast<int>(panels),
                                                             static_cast<int>(thumb)));
    MIMIC_RETURN_IF_ERROR(WritePng(out, figure.image));
    std::printf("wrote %s (%dx%d): %zu frames, panels at", out.c_str(), figure.image.cols,
                figure.image.rows, rows.size());
    for (double t : figure.panel_times) std::printf(" %.2fs", t);
    std::printf("\n");
    return kExitOk;
  });
}
