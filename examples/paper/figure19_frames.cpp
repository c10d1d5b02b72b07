// Figure 19's frames: reachability of the line (a)-(c) and the sweep (d) of section 5.4 under each
// reading of the paper's frames (examples/paper/figure19_study.hpp: joint offset pi/3, pi/6 or none; tip frame
// before or after the last offset; the target or its inverse), every unreached point confirmed by an
// independent multistart, with Modal<11> and again with the exact model (so that the conclusion does
// not rest on the truncation). Writes figure19_frames.csv (one row per model, reading and line) and
// figure19_points.csv (every solve). Fails if any unreached point is not confirmed.
//   figure19_frames OUT [--short] [--reading N]   (N: index into the readings, to run one alone)
#include <string>
#include <type_traits>

#include "example_support.hpp"
#include "modalkin/modalkin.hpp"
#include "figure19_study.hpp"

namespace mk = modalkin;

int main(int argc, char** argv) {
  const auto args = example::parse(argc, argv);
  const int only = args.reading;
  const int points = args.short_run ? 5 : 20, starts = args.short_run ? 10 : 40;
  const auto readings = mk::paper::frame_readings();
  example::Csv table(args.out / "figure19_frames.csv",
                     "model,reading,joint_offset_rad,tip_frame,inverse_target,line,points,reached,confirmed,worst_"
                     "position_m,worst_orientation_rad");
  example::Csv solves(args.out / "figure19_points.csv", "model,reading,line,t,position_error,orientation_error,status");
  bool ok = true;
  std::string summary;
  const auto study = [&](auto model_tag, const char* model) {
    using Model = typename decltype(model_tag)::type;
    for (std::size_t k = 0; k < readings.size(); ++k) {
      if (only >= 0 && static_cast<int>(k) != only) continue;
      const auto& reading = readings[k];
      std::string row = std::string(model) + ", " + reading.name + ":";
      for (int line = 0; line < 4; ++line) {
        const auto r = mk::paper::track_figure19_line<Model>(
            reading, line, points, starts, [&](double t, const auto&, const auto& result) {
              std::fprintf(solves.get(), "%s,%zu,%c,%.4f,%.3e,%.3e,%s\n", model, k, char('a' + line), t,
                           result.position_error, result.orientation_error, mk::to_string(result.status));
            });
        std::fprintf(table.get(), "%s,\"%s\",%.6f,%s,%d,%c,%d,%d,%d,%.3e,%.3e\n", model, reading.name.c_str(),
                     reading.joint_offset_angle, mk::to_string(reading.tip_frame), reading.inverse_target ? 1 : 0,
                     char('a' + line), r.points, r.reached, r.confirmed, r.worst_position, r.worst_orientation);
        ok = ok && r.reached + r.confirmed == r.points;
        row += std::string(" ") + char('a' + line) + " " + std::to_string(r.reached) + "/" + std::to_string(r.points);
      }
      std::printf("  %s\n", row.c_str());
    }
  };
  study(std::common_type<mk::Modal<11>>{}, "msf11");
  study(std::common_type<mk::Exact>{}, "exact");
  summary = std::to_string(only >= 0 ? 1 : readings.size()) +
      " readings, msf11 and exact, every unreached point confirmed by multistart";
  return example::verdict("figure19_frames", ok, ok ? summary : "an unreached point was beaten by the multistart");
}
