// A recorded shape in configuration space. Trackers at the tips of a three-section arm's sections give
// one frame per section per sample; each section's transform, base to tip, is read back as its
// constant-curvature configuration (section_configuration: bending vector b and arc length s), converted
// to (kappa, phi, ell) and (theta, phi, ell), and to the actuator displacements of two layouts: four
// tendons at 90 degrees and the paper's three extensors at 120 degrees.
//
// The recording is synthetic, so that it can be checked: the exact model's frames of a seeded motion
// of three extensible sections, once as recorded (noise-free: read back to 1e-12) and once with the
// tracker noise of a typical electromagnetic system (0.2 mm, 0.2 degrees, seeded).
#include <cmath>
#include <random>
#include <string>

#include "example_support.hpp"
#include "modalkin/modalkin.hpp"

namespace mk = modalkin;
using Arm = mk::Arm<double, 3, mk::Exact, mk::ExtensibleBending>;

int main(int argc, char** argv) {
  const auto args = example::parse(argc, argv);
  const auto section = mk::ExtensibleBendingParametersd{}.with_max_bend(EIGEN_PI / 2).with_length_range(0.10, 0.14);
  const Arm arm({section, section, section});
  const double rest_length = 0.12;  // the layouts' displacements are from the straight 0.12 m section
  const auto tendons = mk::ActuatorLayout<double>::evenly_spaced(4, 0.008);
  const auto extensors = mk::ActuatorLayout<double>::evenly_spaced(3, 0.0125);
  const int samples = args.short_run ? 10 : 60;
  std::mt19937_64 rng(77);
  std::normal_distribution<double> position_noise(0.0, 0.2e-3), angle_noise(0.0, 0.2 * EIGEN_PI / 180);

  example::Csv csv(args.out / "shape_conversion.csv",
                   "sample,section,recording,bx,by,s,kappa,phi,ell,theta,true_bx,true_by,true_s,"
                   "position_residual,rotation_residual,d1,d2,d3,d4,l1,l2,l3");
  example::Csv shapes(args.out / "shape_conversion_frames.csv", example::kFrameHeader);
  double exact_worst = 0, noisy_worst_b = 0, noisy_worst_s = 0;
  for (int n = 0; n < samples; ++n) {
    const double t = double(n) / samples;
    Arm::Joints q;  // the motion: each section sweeps its bending plane while it bends and extends
    for (int k = 0; k < 3; ++k) {
      const double bend = 0.4 + 0.9 * std::sin(EIGEN_PI * (t + 0.2 * k)) * std::sin(EIGEN_PI * (t + 0.2 * k));
      const double plane = 2 * EIGEN_PI * t + 2.0 * k;
      q.segment<3>(3 * k) << bend * std::cos(plane), bend * std::sin(plane),
          0.11 + 0.02 * std::sin(2 * EIGEN_PI * t + k);
    }
    for (int noisy = 0; noisy < 2; ++noisy) {
      Eigen::Isometry3d previous = Eigen::Isometry3d::Identity();  // the base tracker
      Arm::Joints fitted;
      for (int k = 0; k < 3; ++k) {
        Eigen::Isometry3d tracker = mk::pose(arm, q, k + 1.0);
        if (noisy == 1) {
          const Eigen::Vector3d axis = Eigen::Vector3d(angle_noise(rng), angle_noise(rng), angle_noise(rng));
          tracker.linear() = (Eigen::AngleAxisd(axis.norm(), axis.normalized()) * tracker.linear()).eval();
          tracker.translation() += Eigen::Vector3d(position_noise(rng), position_noise(rng), position_noise(rng));
        }
        const auto fit = mk::section_configuration(Eigen::Isometry3d(previous.inverse() * tracker));
        previous = tracker;
        fitted.segment<3>(3 * k) << fit.b, fit.s;
        const auto curvature = mk::curvature_coordinates(fit.b, fit.s);
        const auto bend = mk::bend_coordinates(fit.b, fit.s);
        const Eigen::VectorXd d = tendons.displacements(fit.b, fit.s - rest_length);
        const Eigen::VectorXd l = extensors.displacements(fit.b, fit.s - rest_length);
        const Eigen::Vector3d truth = q.segment<3>(3 * k);
        const double db = (fit.b - truth.head<2>()).norm(), ds = std::abs(fit.s - truth[2]);
        if (noisy == 0) {
          exact_worst = std::max({exact_worst, db, ds, fit.position_residual, fit.rotation_residual});
        } else {
          noisy_worst_b = std::max(noisy_worst_b, db);
          noisy_worst_s = std::max(noisy_worst_s, ds);
        }
        std::fprintf(csv.get(),
                     "%d,%d,%s,%.7f,%.7f,%.7f,%.6f,%.6f,%.7f,%.7f,%.7f,%.7f,%.7f,%.3e,%.3e,%.7f,%.7f,%.7f,"
                     "%.7f,%.7f,%.7f,%.7f\n",
                     n, k + 1, noisy ? "noisy" : "exact", fit.b[0], fit.b[1], fit.s, curvature.kappa, curvature.phi,
                     curvature.ell, bend.theta, truth[0], truth[1], truth[2], fit.position_residual,
                     fit.rotation_residual, d[0], d[1], d[2], d[3], l[0], l[1], l[2]);
      }
      if (n == samples / 3) {  // the shape read back, drawn over the recorded one
        const auto backbone = mk::backbone(arm, fitted, 61);
        for (int i = 0; i < 61; ++i)
          example::write_frame(shapes.get(), noisy ? "noisy_fit" : "exact_fit", i, backbone[i]);
        if (noisy == 0) {
          const auto recorded = mk::backbone(arm, q, 61);
          for (int i = 0; i < 61; ++i) example::write_frame(shapes.get(), "recorded", i, recorded[i]);
        }
      }
    }
  }
  // Noise-free: the conversion is exact. Noisy: b within a few tracker angles, s within a few millimetres.
  const bool ok = exact_worst < 1e-12 && noisy_worst_b < 0.03 && noisy_worst_s < 3e-3;
  return example::verdict("shape_conversion", ok,
                          "noise-free recording read back to " + example::sci(exact_worst) + "; with tracker noise " +
                              "|b| off by at most " + example::sci(noisy_worst_b) + " rad, s by " +
                              example::sci(noisy_worst_s) + " m");
}
