// mimic-fidelity: issue 13's fidelity measures for one clip — Mimic's
// activations (mimic-send --csv) against the landmark observer on the
// input (mimic-observe), and, given the observer on the receiver's
// rendered video, the input against the far face end to end.
// sender/observe/fidelity_report.h defines every measure.
#include <cstdio>
#include <optional>
#include <string>

#include "common/base/flags.h"
#include "sender/observe/fidelity_report.h"
#include "sender/viz/fidelity_plot.h"
#include "sender/viz/line_chart.h"

int main(int argc, char** argv) {
  std::string sender_csv, input_csv, output_csv, second_csv, json, prefix = "fidelity";
  std::string plot, plot_title = "Mimic's activations against the landmark observer";
  mimic::FidelityOptions options;
  bool version = false;
  mimic::Flags flags(
      "mimic-fidelity",
      "--sender SEND.csv --observed-input IN.csv [--observed-output OUT.csv] --json FILE",
      "Compares Mimic with the landmark observer on one clip and writes a JSON list of\n"
      "{name, value, unit, note} rows: sender_jaw_corr, sender_smile_corr,\n"
      "sender_lid_corr, sender_brow_corr, sender_roll_corr, sender_yaw_corr, blink_f1\n"
      "and, with --observed-output, e2e_mouth_open_corr, e2e_mouth_width_corr,\n"
      "e2e_eye_closure_corr, e2e_head_roll_corr at the best lag (e2e_lag_s); with\n"
      "--second-observer, how far two readings of the input agree (observers_*).");
  flags.AddString("sender", &sender_csv, "mimic-send --csv log of the clip", "FILE");
  flags.AddString("observed-input", &input_csv, "mimic-observe CSV of the clip", "FILE");
  flags.AddString("observed-output", &output_csv,
                  "mimic-observe CSV of the receiver's rendered video", "FILE");
  flags.AddString("second-observer", &second_csv,
                  "another mimic-observe CSV of the clip (e.g. with tracking), read\n"
                  "against --observed-input: the bound an outside judge's noise sets",
                  "FILE");
  flags.AddString("json", &json, "write the rows here (atomically)", "FILE");
  flags.AddString("plot", &plot, "also draw Mimic's activations against the observer's "
                  "signals over time (PNG)", "FILE");
  flags.AddString("plot-title", &plot_title, "the plot's title", "TEXT");
  flags.AddString("prefix", &prefix, "row name prefix, e.g. fidelity.franck", "TEXT");
  flags.AddDouble("max-lag", &options.max_lag_s, "largest end-to-end lag searched", "S");
  flags.AddDouble("output-start", &options.output_start_s,
                  "input time of the rendered video's first frame (mimic-recv's\n"
                  "video_start_frame / the input's fps)",
                  "S");
  flags.AddBool("version", &version, "print the version and exit");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    if (version) {
      std::printf("mimic-fidelity %s\n", MIMIC_VERSION);
      return mimic::kExitOk;
    }
    if (sender_csv.empty() || input_csv.empty()) {
      return mimic::InvalidArgument("--sender and --observed-input are required");
    }
    if (!(options.max_lag_s >= 0 && options.max_lag_s <= 10)) {
      return mimic::InvalidArgument("--max-lag must be in [0, 10] s");
    }
    MIMIC_ASSIGN_OR_RETURN(const mimic::CsvTable sender, mimic::CsvTable::Read(sender_csv));
    MIMIC_ASSIGN_OR_RETURN(const mimic::CsvTable input, mimic::CsvTable::Read(input_csv));
    std::optional<mimic::CsvTable> output;
    if (!output_csv.empty()) {
      MIMIC_ASSIGN_OR_RETURN(output, mimic::CsvTable::Read(output_csv));
    }
    MIMIC_ASSIGN_OR_RETURN(
        auto measures, mimic::ComputeFidelity(sender, input, output ? &*output : nullptr, options));
    if (!second_csv.empty()) {
      MIMIC_ASSIGN_OR_RETURN(const mimic::CsvTable second, mimic::CsvTable::Read(second_csv));
      MIMIC_ASSIGN_OR_RETURN(const auto agreement, mimic::ObserverAgreement(input, second, options));
      measures.insert(measures.end(), agreement.begin(), agreement.end());
    }
    for (const auto& m : measures) {
      std::printf("  %s.%s = %.4f %s  (%s)\n", prefix.c_str(), m.name.c_str(), m.value,
                  m.unit.c_str(), m.note.c_str());
    }
    if (!json.empty()) MIMIC_RETURN_IF_ERROR(mimic::WriteFidelityJson(json, prefix, measures));
    if (!plot.empty()) {
      MIMIC_ASSIGN_OR_RETURN(const auto traces, mimic::FidelityTraces(sender, input));
      MIMIC_RETURN_IF_ERROR(mimic::WritePng(plot, mimic::DrawFidelityPlot(traces, plot_title)));
    }
    return mimic::kExitOk;
  });
}
