// What the modal model neglects, measured (docs/dynamics.md, "What the model neglects"): one section
// of the paper's prototype held horizontal, sagging under its own weight and under a payload at its
// tip. Its constant-curvature answer beside the Euler-Bernoulli cantilever's small-deflection closed
// forms; scripts/cosserat_cantilever.py puts a Cosserat rod (PyElastica) with the same mass, length
// and bending stiffness beside both (cantilever.csv).
//
// In the small-deflection limit the one-curvature model minimises 1/2 EI k^2 L - W(k) over k: its
// weight mu g gives a tip sag mu g L^4 / (12 EI), a tip load F one of F L^3 / (4 EI), against the
// beam's mu g L^4 / (8 EI) and F L^3 / (3 EI): two thirds and three quarters of the true sag. The
// program checks that limit on a stiff section and prints the prototype's own, large, sags.
// Usage: cantilever OUT [--short]

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "example_support.hpp"
#include "modalkin/dynamics/dynamics.hpp"
#include "modalkin/dynamics/statics.hpp"
#include "modalkin/modalkin.hpp"
#include "modalkin/paper/prototype_dynamics.hpp"

namespace mk = modalkin;
using Section = mk::Arm<double, 1, mk::Modal<11>, mk::InextensibleBending>;

namespace {

constexpr double kLength = 0.15;  // m, the prototype's rest length (docs/dynamics.md, parameters)
constexpr double kGravity = 9.81;

struct Sag {
  double sag = 0;    // m, the tip's drop below the base's height
  double reach = 0;  // m, the tip's horizontal distance from the base
  double bend = 0;   // rad, the tip's rotation
  bool ok = false;
};

// The section clamped at the origin pointing along +x, gravity along -z, EI and an optional payload.
Sag settle(double EI, double payload) {
  const auto section = mk::InextensibleBendingParametersd{}.with_length(kLength).with_max_bend(3.0);
  const Eigen::Isometry3d base(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));  // local z to world x
  const Section arm({section}, {Eigen::Isometry3d::Identity()}, base);
  mk::ArmDynamics<Section>::PhysicsList physics;
  physics[0] = mk::ArmDynamics<Section>::Physics{}
                   .with_mass(mk::paper::kPrototypeSectionMass)
                   .with_disc_inertia(0.0125)
                   .with_bending_stiffness(EI);
  mk::ArmDynamics<Section>::BodyList tips;
  tips[0] = mk::TipBody<double>::point_mass(payload);
  const mk::ArmDynamics<Section> dyn(arm, physics, tips, Eigen::Vector3d(0, 0, -kGravity));
  mk::DynamicsWorkspace<Section> ws(dyn);
  Section::Joints q = Section::Joints::Zero();
  const mk::StaticsStatus s = mk::try_equilibrium(dyn, ws, Section::Joints::Zero(), q);
  const Eigen::Isometry3d tip = mk::tip_pose(arm, q);
  Sag out;
  out.sag = -tip.translation().z();
  out.reach = tip.translation().x();
  out.bend = q.norm();
  out.ok = s == mk::StaticsStatus::converged;
  if (!out.ok) std::printf("  EI %.4g, payload %.3g kg: %s\n", EI, payload, mk::to_string(s));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const example::Args args = example::parse(argc, argv);
  const double mu = mk::paper::kPrototypeSectionMass / kLength, L = kLength;
  const double EI0 = mk::paper::kPrototypeBendingStiffness, payload = 0.05;
  example::Csv csv(args.out / "cantilever.csv", "case,EI,payload,modal_sag,modal_reach,modal_bend,beam_small_sag");
  bool ok = true;

  // The limit: 100 x stiffer, sags of a few tenths of a millimetre, the closed forms' ratios exact.
  const double EI_stiff = 100 * EI0;
  const Sag weight = settle(EI_stiff, 0), loaded = settle(EI_stiff, payload);
  const double cc_weight = mu * kGravity * std::pow(L, 4) / (12 * EI_stiff);
  const double cc_load = payload * kGravity * std::pow(L, 3) / (4 * EI_stiff);
  const double load_alone = loaded.sag - weight.sag;
  std::printf("stiff section (EI = %.4g N m^2): own weight: sag %.4e m, one curvature's closed form %.4e (%.4f)\n",
              EI_stiff, weight.sag, cc_weight, weight.sag / cc_weight);
  std::printf("  a %.0f g payload's part: %.4e m, closed form %.4e (%.4f)\n", payload * 1e3, load_alone, cc_load,
              load_alone / cc_load);
  std::printf("  so the modal model sags %.3f x (weight) and %.3f x (tip load) the Euler-Bernoulli beam\n",
              weight.sag / (mu * kGravity * std::pow(L, 4) / (8 * EI_stiff)),
              load_alone / (payload * kGravity * std::pow(L, 3) / (3 * EI_stiff)));
  ok = ok && weight.ok && loaded.ok && std::abs(weight.sag / cc_weight - 1) < 0.01 &&
      std::abs(load_alone / cc_load - 1) < 0.01;
  std::fprintf(csv.get(), "stiff_weight,%.6g,0,%.8e,%.8e,%.8e,%.8e\n", EI_stiff, weight.sag, weight.reach, weight.bend,
               mu * kGravity * std::pow(L, 4) / (8 * EI_stiff));
  std::fprintf(csv.get(), "stiff_payload,%.6g,%.3g,%.8e,%.8e,%.8e,%.8e\n", EI_stiff, payload, loaded.sag, loaded.reach,
               loaded.bend,
               mu * kGravity * std::pow(L, 4) / (8 * EI_stiff) + payload * kGravity * std::pow(L, 3) / (3 * EI_stiff));

  // The prototype's own stiffness: large bends, where only a rod model can say the truth.
  for (const double m : {0.0, payload}) {
    const Sag s = settle(EI0, m);
    std::printf("prototype section (EI = %.4g N m^2), payload %.0f g: sag %.4f m, reach %.4f m, bend %.3f rad\n", EI0,
                m * 1e3, s.sag, s.reach, s.bend);
    std::fprintf(csv.get(), "%s,%.6g,%.3g,%.8e,%.8e,%.8e,nan\n", m == 0 ? "prototype_weight" : "prototype_payload", EI0,
                 m, s.sag, s.reach, s.bend);
    ok = ok && s.ok;
  }
  return ok ? 0 : 1;
}
