// Figure 16: (a) pure extension from the unactuated length to l_max and back, the straight pose the
// CP model cannot compute; (b) bending, actuator 3 of each section in the ratio 3:4:5 until l_33 = l_max.
#include <cmath>
#include <string>

#include "example_support.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype.hpp"

namespace mk = modalkin;
using Arm = mk::Arm<double, 3, mk::Modal<11>>;

int main(int argc, char** argv) {
  const auto args = example::parse(argc, argv);
  const Arm arm = mk::paper::prototype_arm<double, mk::Modal<11>>();
  const auto cp = mk::paper::prototype_arm<double, mk::CurveParametric>();
  const int steps = args.short_run ? 6 : 11, points = 31;
  Arm::Frames frames(points);
  bool ok = true;
  int cp_nan = 0;
  example::Csv csv(args.out / "forward_motions.csv", example::kFrameHeader);
  for (int k = 0; k < steps; ++k) {
    const double s = double(k) / (steps - 1);
    // (a) up to l_max at s = 1/2 and back
    const Arm::Joints straight = Arm::Joints::Constant(0.06 * (s <= 0.5 ? 2 * s : 2 - 2 * s));
    mk::try_backbone(arm, straight, frames.data(), points);
    for (int m = 0; m < points; ++m) {
      example::write_frame(csv.get(), "straight" + std::to_string(k), m, frames[m]);
      ok = ok && frames[m].matrix().allFinite() && frames[m].translation().head<2>().norm() < 1e-12;
    }
    ok = ok && std::abs(frames.back().translation().z() - (0.45 + 3 * straight[0])) < 1e-12;
    cp_nan += mk::tip_pose(cp, straight).matrix().allFinite() ? 0 : 1;
    // (b) 3:4:5 bending
    Arm::Joints bend = Arm::Joints::Zero();
    bend[2] = 0.06 * s * 0.6;
    bend[5] = 0.06 * s * 0.8;
    bend[8] = 0.06 * s;
    mk::try_backbone(arm, bend, frames.data(), points);
    for (int m = 0; m < points; ++m) {
      example::write_frame(csv.get(), "bending" + std::to_string(k), m, frames[m]);
      ok = ok && frames[m].matrix().allFinite();
    }
  }
  return example::verdict("forward_motions", ok,
                          std::to_string(steps) + " straight and " + std::to_string(steps) +
                              " bending poses finite; the CP model gave NaN on " + std::to_string(cp_nan) + " of the " +
                              std::to_string(steps) + " straight ones");
}
