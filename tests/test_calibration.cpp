// Calibration (calibration/calibrate.hpp) judged on synthetic data made here: a true arm built by hand
// from the nominal one with its lengths and radii a few percent off, its base mount and joint offset a
// few millimetres and degrees off, and actuator zeros a few millimetres off; 200 commands, the true
// arm's frames at them with seeded noise of 0.2 mm and 0.2 degrees. The judges: each identifiable
// parameter's error measured in the standard errors the fit reports, the calibrated arm's tip error on
// fresh commands against the true arm (noise-free), the combinations the data cannot see named, and
// the parameter gradient against central differences of the cost.

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "modalkin/arm/routed_arm.hpp"
#include "modalkin/calibration/calibrate.hpp"
#include "modalkin/paper/prototype.hpp"
#include "test_support.hpp"
#include "tracker_noise.hpp"

namespace mk = modalkin;
using mk::test::kPi;
using mk::test::rigid;

namespace {

using ExtensorArm = mk::Arm<double, Eigen::Dynamic, mk::Exact, mk::Extensors>;
using TendonChain = mk::Arm<double, Eigen::Dynamic, mk::Exact, mk::TendonPairs>;
using TendonArm = mk::RoutedArm<TendonChain>;

const Eigen::Isometry3d kCeiling = rigid(kPi, Eigen::Vector3d::UnitX(), Eigen::Vector3d(0.1, -0.2, 1.5));

// The rig: a routed two-section tendon arm hung from the ceiling, its second section turned
// 30 degrees about z. `truth` makes the real one: lengths +3 % and -2 %, radii -4 % and +3 %, the base
// 3 mm and 2 degrees off, the joint offset 2 mm and 1.5 degrees about z.
TendonArm tendon_arm(bool truth) {
  const double f = truth ? 1.0 : 0.0;
  TendonChain::SectionList s{mk::TendonPairsParametersd{}
                                 .with_length(0.18 * (1 + 0.03 * f))
                                 .with_radius(0.010 * (1 - 0.04 * f))
                                 .with_max_pull(0.012),
                             mk::TendonPairsParametersd{}
                                 .with_length(0.16 * (1 - 0.02 * f))
                                 .with_radius(0.008 * (1 + 0.03 * f))
                                 .with_max_pull(0.008)};
  TendonChain::OffsetList offsets{
      rigid(kPi / 6 + f * 1.5 * kPi / 180, Eigen::Vector3d::UnitZ(), {0, 0, 0.01 + 0.002 * f}),
      Eigen::Isometry3d::Identity()};
  const Eigen::Isometry3d base = kCeiling *
      (truth ? rigid(2 * kPi / 180, Eigen::Vector3d(1, -1, 0.5), {0.003, -0.002, 0.001})
             : Eigen::Isometry3d::Identity());
  return TendonArm(TendonChain(s, offsets, base));
}
const Eigen::Vector4d kTendonZeros(0.0015, -0.001, 0.0008, 0.0012);  // m of motor pull

// The paper's kind: two extensor sections, the same deviations, zeros of 1-3 mm.
ExtensorArm extensor_arm(bool truth) {
  const double f = truth ? 1.0 : 0.0;
  ExtensorArm::SectionList s{mk::SectionParametersd{}
                                 .with_rest_length(0.20 * (1 + 0.03 * f))
                                 .with_radius(0.015 * (1 - 0.04 * f))
                                 .with_limits(0, 0.06),
                             mk::SectionParametersd{}
                                 .with_rest_length(0.18 * (1 - 0.02 * f))
                                 .with_radius(0.013 * (1 + 0.03 * f))
                                 .with_limits(0, 0.05)};
  ExtensorArm::OffsetList offsets{
      rigid(0.3 + f * 1.5 * kPi / 180, Eigen::Vector3d(0.2, 0.1, 1), {0.002 * f, -0.001 * f, 0.01 + 0.002 * f}),
      Eigen::Isometry3d::Identity()};
  const Eigen::Isometry3d base = kCeiling *
      (truth ? rigid(2 * kPi / 180, Eigen::Vector3d(1, -1, 0.5), {0.003, -0.002, 0.001})
             : Eigen::Isometry3d::Identity());
  return ExtensorArm(s, offsets, base);
}
const Eigen::Matrix<double, 6, 1> kExtensorZeros =
    (Eigen::Matrix<double, 6, 1>() << 0.002, -0.001, 0.003, 0.001, 0.002, -0.002).finished();

// The true value of each parameter as the calibration names it, from the deviations above.
double truth_of(const std::string& name, const std::vector<std::pair<std::string, double>>& table) {
  for (const auto& [n, v] : table)
    if (n == name) return v;
  ADD_FAILURE() << "no true value for " << name;
  return 0;
}
std::vector<std::pair<std::string, double>> common_truth() {
  const Eigen::Vector3d base_r = 2 * kPi / 180 * Eigen::Vector3d(1, -1, 0.5).normalized();
  return {{"base.x", 0.003},      {"base.y", -0.002},     {"base.z", 0.001},
          {"base.rx", base_r[0]}, {"base.ry", base_r[1]}, {"base.rz", base_r[2]}};
}

// `count` commands feasible for the true arm (q = command + zeros), and what the tracker sees at each:
// the frames at both section tips, seeded noise; every `outlier_every`-th sample's second frame (if
// given) replaced by a gross error of 5-30 mm and 3-20 degrees.
template <class A>
mk::CalibrationSamples<double> record(const A& truth, const Eigen::VectorXd& zeros, int count, std::uint64_t seed,
                                      bool noise = true, int outlier_every = 0, double noise_scale = 1.0) {
  std::mt19937_64 rng(seed);
  mk::CalibrationSamples<double> samples;
  for (int i = 0; i < count; ++i) {
    const typename A::Joints q = mk::test::random_feasible(truth, rng);
    mk::CalibrationSample<double> sample{q - zeros, {}};
    for (int k = 1; k <= truth.num_sections(); ++k) {
      const Eigen::Isometry3d T = mk::pose(truth, q, double(k), mk::JointFrame::before_offset);
      Eigen::Isometry3d seen = noise ? mk::test::noisy(T, rng, noise_scale) : T;
      if (outlier_every > 0 && i % outlier_every == 0 && k == 2) {
        const Eigen::Vector3d dir =
            Eigen::Vector3d(mk::test::gaussian(rng), mk::test::gaussian(rng), mk::test::gaussian(rng));
        seen.translation() += mk::test::uniform(rng, 0.005, 0.03) * dir.normalized();
        seen.linear() = seen.linear() * rigid(mk::test::uniform(rng, 3, 20) * kPi / 180, dir, {0, 0, 0}).linear();
      }
      sample.observations.frames.push_back({double(k), seen, Eigen::Isometry3d::Identity()});
    }
    samples.push_back(sample);
  }
  return samples;
}

// RMS tip position error of `model` (commanded with its zeros) against the true arm, noise-free, on
// fresh commands.
template <class A>
double tip_error(const A& model, const Eigen::VectorXd& model_zeros, const A& truth, const Eigen::VectorXd& zeros) {
  std::mt19937_64 rng(99);
  double sum = 0;
  const int count = 100;
  for (int i = 0; i < count; ++i) {
    const typename A::Joints q = mk::test::random_feasible(truth, rng);
    const Eigen::VectorXd command = q - zeros;
    const typename A::Joints q_model = command + model_zeros;
    sum += (mk::tip_pose(model, q_model).translation() - mk::tip_pose(truth, q).translation()).squaredNorm();
  }
  return std::sqrt(sum / count);
}

template <class A>
void print_report(const char* what, const mk::Calibration<A>& c) {
  std::printf(
      "[%s] status %s, %d iterations, rank %d of %zu; whitened RMS %.3f -> %.3f, position RMS %.3f -> %.3f mm\n", what,
      mk::to_string(c.status), c.iterations, c.rank, c.parameters.size(), c.residual_rms_before, c.residual_rms,
      1e3 * c.position_rms_before, 1e3 * c.position_rms);
  for (const auto& d : c.unidentifiable) std::printf("[%s]   unidentifiable: %s\n", what, d.description.c_str());
}

// Every identifiable parameter within 3 of its standard errors of the truth; returns the largest ratio.
double expect_within_three_sigma(const std::vector<mk::CalibrationParameter>& parameters,
                                 const std::vector<std::pair<std::string, double>>& truth) {
  double worst = 0;
  for (const auto& p : parameters) {
    if (!p.identifiable) continue;
    const double ratio = std::abs(p.estimate - truth_of(p.name, truth)) / p.standard_error;
    EXPECT_LT(ratio, 3.0) << p.name << ": estimate " << p.estimate << ", truth " << truth_of(p.name, truth)
                          << ", standard error " << p.standard_error;
    worst = std::max(worst, ratio);
  }
  return worst;
}

std::vector<std::pair<std::string, double>> tendon_truth() {
  auto t = common_truth();
  const TendonArm truth = tendon_arm(true);
  for (int k = 0; k < 2; ++k) {
    const std::string s = "section" + std::to_string(k + 1);
    t.emplace_back(s + ".length", truth.chain().sections()[k].length);
    t.emplace_back(s + ".radius", truth.chain().sections()[k].radius);
  }
  t.emplace_back("offset1.z", 0.002);
  t.emplace_back("offset1.rz", 1.5 * kPi / 180);
  for (int j = 0; j < 4; ++j) t.emplace_back("zero.q" + std::to_string(j + 1), kTendonZeros[j]);
  return t;
}

}  // namespace

TEST(Calibration, RecoversARoutedTendonArmWithinThreeStandardErrors) {
  const TendonArm nominal = tendon_arm(false), truth = tendon_arm(true);
  const auto samples = record(truth, kTendonZeros, 200, 1);
  const auto c = mk::calibrate(nominal, samples);
  print_report("tendon", c);
  ASSERT_EQ(c.status, mk::CalibrationStatus::ok);
  EXPECT_EQ(c.parameters.size(), 16u);  // 2 x 2 geometry, 6 base, z and rz between, 4 motor zeros
  EXPECT_EQ(c.rank, 16);
  EXPECT_TRUE(c.unidentifiable.empty());
  const double worst = expect_within_three_sigma(c.parameters, tendon_truth());
  // The residual is the noise's: 0.2 mm per axis is 0.35 mm per position.
  EXPECT_NEAR(c.residual_rms, 1.0, 0.05);
  EXPECT_NEAR(c.position_rms / (std::sqrt(3.0) * mk::test::kPositionSigma), 1.0, 0.1);
  EXPECT_TRUE(c.outliers.empty());
  const double before = tip_error(nominal, Eigen::VectorXd::Zero(4), truth, kTendonZeros);
  const double after = tip_error(c.arm, c.zeros, truth, kTendonZeros);
  std::printf("[tendon] worst error %.2f standard errors; tip error on fresh commands %.3f mm -> %.4f mm\n", worst,
              1e3 * before, 1e3 * after);
  EXPECT_GT(before, 5e-3);
  EXPECT_LT(after, 0.5 * mk::test::kPositionSigma);  // below the noise of one frame: 200 of them averaged
}

namespace {
void expect_honest_covariance(double noise) {
  const TendonArm nominal = tendon_arm(false), truth = tendon_arm(true);
  const auto table = tendon_truth();
  double chi2 = 0, z2 = 0;
  int dof = 0;
  mk::CalibrationOptions options;
  if (noise > 1) {  // plain least squares: Huber's loss and the outlier test are set at the stated sigma
    options.huber = 0;
    options.reject_outliers = false;
    options.max_residual = 1.5 * noise;  // a noisier tracker than stated is a poor fit otherwise
  }
  for (std::uint64_t seed = 100; seed < 130; ++seed) {
    const auto c = mk::calibrate(nominal, record(truth, kTendonZeros, 200, seed, true, 0, noise), options);
    ASSERT_EQ(c.status, mk::CalibrationStatus::ok) << "seed " << seed << ", noise " << noise << " sigma";
    EXPECT_NEAR(c.residual_rms, noise, 0.05 * noise);
    Eigen::VectorXd e(c.parameters.size());
    for (std::size_t j = 0; j < c.parameters.size(); ++j) {
      e[static_cast<Eigen::Index>(j)] = c.parameters[j].estimate - truth_of(c.parameters[j].name, table);
      z2 += std::pow(e[static_cast<Eigen::Index>(j)] / c.parameters[j].standard_error, 2);
    }
    chi2 += e.dot(c.covariance.ldlt().solve(e));
    dof += static_cast<int>(e.size());
  }
  std::printf(
      "[tendon, 30 seeds, noise %.0f x the stated sigma] sum of e^T C^-1 e %.1f for %d degrees of freedom (sd %.1f); "
      "RMS error %.3f standard errors\n",
      noise, chi2, dof, std::sqrt(2.0 * dof), std::sqrt(z2 / dof));
  EXPECT_NEAR(chi2, dof, 3 * std::sqrt(2.0 * dof)) << "noise " << noise << " sigma";
}
}  // namespace

TEST(Calibration, TheCovarianceIsTheSpreadOfTheEstimates) {
  // Over 30 recordings (seeds), the error e of the 16 estimates against the truth: with an honest
  // covariance C, e^T C^-1 e is chi-square with 16 degrees of freedom, and its sum over the seeds
  // chi-square with 480: mean 480, standard deviation sqrt(960). Each error in its own standard
  // errors is unit normal too. Recorded at the stated sigma and at twice it: the covariance scales
  // with the residual's variance, so a covariance from the stated sigma alone fails the second
  // (its chi-square would be four times the degrees of freedom).
  for (const double noise : {1.0, 2.0}) {
    expect_honest_covariance(noise);
  }
}

TEST(Calibration, NamesWhatTheDataCannotSeeAndFitsTheRest) {
  // An extensor section's rest length and the mean of its actuators' zeros move s alike: the data
  // cannot tell them apart, and the calibration says so instead of returning either.
  const ExtensorArm nominal = extensor_arm(false), truth = extensor_arm(true);
  const auto samples = record(truth, kExtensorZeros, 200, 2);
  const auto c = mk::calibrate(nominal, samples);
  print_report("extensors", c);
  ASSERT_EQ(c.status, mk::CalibrationStatus::ok);
  EXPECT_EQ(c.parameters.size(), 4u + 6u + 6u + 6u);
  ASSERT_EQ(c.unidentifiable.size(), 2u);
  EXPECT_EQ(c.rank, 20);
  for (int k = 0; k < 2; ++k) {
    const std::string s = "section" + std::to_string(k + 1);
    EXPECT_FALSE(c.find(s + ".rest_length")->identifiable);
    EXPECT_TRUE(std::isinf(c.find(s + ".rest_length")->standard_error));
    for (int j = 0; j < 3; ++j) EXPECT_FALSE(c.find("zero.q" + std::to_string(3 * k + j + 1))->identifiable);
    EXPECT_TRUE(c.find(s + ".radius")->identifiable);
  }
  // Each unseen direction is one section's rest length against its three zeros.
  for (const auto& d : c.unidentifiable) {
    ASSERT_EQ(d.terms.size(), 4u) << d.description;
    const std::string first = c.parameters[static_cast<std::size_t>(d.terms[0].first)].name;
    EXPECT_NE(first.find("rest_length"), std::string::npos) << d.description;
  }
  auto truth_table = common_truth();
  for (int k = 0; k < 2; ++k)
    truth_table.emplace_back("section" + std::to_string(k + 1) + ".radius", truth.sections()[k].radius);
  const Eigen::Vector3d offset_r = 1.5 * kPi / 180 * Eigen::Vector3d(0.2, 0.1, 1).normalized();
  const Eigen::Isometry3d off = nominal.joint_offset(0).inverse() * truth.joint_offset(0);  // the correction
  const Eigen::Vector3d off_r = mk::detail::rotation_log<double>(off.linear());
  EXPECT_LT((off_r - offset_r).norm(), 1e-12);  // the true correction is the 1.5 degrees about the offset's own axis
  const char* axes[] = {"x", "y", "z", "rx", "ry", "rz"};
  for (int i = 0; i < 3; ++i) {
    truth_table.emplace_back(std::string("offset1.") + axes[i], off.translation()[i]);
    truth_table.emplace_back(std::string("offset1.") + axes[3 + i], off_r[i]);
  }
  const double worst = expect_within_three_sigma(c.parameters, truth_table);
  EXPECT_NEAR(c.residual_rms, 1.0, 0.05);
  // The unseen combinations stay as they were: the fitted model still predicts the true arm.
  const double after = tip_error(c.arm, c.zeros, truth, kExtensorZeros);
  std::printf("[extensors] worst error %.2f standard errors; tip error on fresh commands %.4f mm\n", worst,
              1e3 * after);
  EXPECT_LT(after, 0.5 * mk::test::kPositionSigma);

  // With the rest lengths held, the zeros absorb their error, s = L0 + mean(l): each section's zeros
  // then estimate the true zeros plus (true L0 - nominal L0), each within 3 standard errors.
  mk::CalibrationOptions held;
  held.fixed = {"section1.rest_length", "section2.rest_length"};
  const auto h = mk::calibrate(nominal, samples, held);
  print_report("extensors, rest lengths held", h);
  ASSERT_EQ(h.status, mk::CalibrationStatus::ok);
  EXPECT_TRUE(h.unidentifiable.empty());
  for (int j = 0; j < 6; ++j) {
    const int k = j / 3;
    truth_table.emplace_back("zero.q" + std::to_string(j + 1),
                             kExtensorZeros[j] + truth.sections()[k].rest_length - nominal.sections()[k].rest_length);
  }
  expect_within_three_sigma(h.parameters, truth_table);
}

TEST(Calibration, SeesEveryDirectionAtAnIdentityBaseAndZRotationOffsets) {
  // The paper's prototype (fixed size): no base mount and offsets about z alone, which the arm of
  // doubles multiplies by in short forms. The autodiff arm must not: at the nominal parameters its
  // base is the identity and its offsets z-rotations in value, not in derivative.
  const auto nominal = mk::paper::prototype_arm<double, mk::Exact>();
  const auto c = mk::calibrate(nominal, record(nominal, Eigen::VectorXd::Zero(9), 40, 8, false));
  print_report("prototype, noise-free", c);
  EXPECT_EQ(c.status, mk::CalibrationStatus::ok);
  EXPECT_EQ(c.parameters.size(), 6u + 6u + 12u + 9u);
  EXPECT_EQ(c.rank, 30);  // all but each section's rest length against its zeros' mean
  ASSERT_EQ(c.unidentifiable.size(), 3u);
  for (int k = 1; k <= 3; ++k) {
    EXPECT_EQ(c.unidentifiable[static_cast<std::size_t>(k - 1)].description,
              "section" + std::to_string(k) + ".rest_length - zero.q" + std::to_string(3 * k - 2) + " - zero.q" +
                  std::to_string(3 * k - 1) + " - zero.q" + std::to_string(3 * k));
  }
  EXPECT_TRUE(c.find("base.x")->identifiable);
  EXPECT_TRUE(c.find("offset1.rx")->identifiable);
  EXPECT_LT(c.residual_rms, 1e-6);
}

TEST(Calibration, TenPercentOutliersAreHandledByTheRobustLoss) {
  const TendonArm nominal = tendon_arm(false), truth = tendon_arm(true);
  const auto samples = record(truth, kTendonZeros, 200, 3, true, 5);  // 40 of 400 frames: 10 %
  const auto c = mk::calibrate(nominal, samples);
  print_report("tendon, 10 % outliers", c);
  ASSERT_EQ(c.status, mk::CalibrationStatus::ok);
  // Every gross error found, and nothing else.
  EXPECT_EQ(c.outliers.size(), 40u);
  for (const auto& o : c.outliers) {
    EXPECT_EQ(o.sample % 5, 0);
    EXPECT_EQ(o.observation, 1);
  }
  const double worst = expect_within_three_sigma(c.parameters, tendon_truth());
  const double after = tip_error(c.arm, c.zeros, truth, kTendonZeros);
  // For comparison: Huber's loss alone (the outliers kept in the fit with their bounded pull), and
  // plain least squares, which they drag off.
  mk::CalibrationOptions huber_alone, plain;
  huber_alone.reject_outliers = plain.reject_outliers = false;
  plain.huber = 0;
  const auto h = mk::calibrate(nominal, samples, huber_alone), p = mk::calibrate(nominal, samples, plain);
  const double huber_after = tip_error(h.arm, h.zeros, truth, kTendonZeros);
  const double plain_after = tip_error(p.arm, p.zeros, truth, kTendonZeros);
  std::printf(
      "[tendon, 10 %% outliers] worst error %.2f standard errors; tip error %.4f mm (Huber alone %.4f mm, "
      "plain least squares %.3f mm)\n",
      worst, 1e3 * after, 1e3 * huber_after, 1e3 * plain_after);
  EXPECT_LT(after, 0.5 * mk::test::kPositionSigma);
  EXPECT_LT(huber_after, 0.5 * mk::test::kPositionSigma);
  EXPECT_GT(plain_after, 4 * after);
  EXPECT_NE(p.status, mk::CalibrationStatus::ok);  // and says so: its residual is far beyond the noise
}

TEST(Calibration, AModelThatDoesNotFitIsPoorFitNotOutliers) {
  // The zeros alone fitted while the lengths and the base are as drawn: every frame misses by
  // millimetres. That is no 10 % of gross errors to set aside but a misfit, and it says so.
  const TendonArm nominal = tendon_arm(false), truth = tendon_arm(true);
  mk::CalibrationOptions zeros_only;
  zeros_only.geometry = zeros_only.base_mount = zeros_only.joint_offsets = false;
  const auto c = mk::calibrate(nominal, record(truth, kTendonZeros, 50, 7), zeros_only);
  print_report("tendon, zeros alone", c);
  EXPECT_EQ(c.status, mk::CalibrationStatus::poor_fit);
  EXPECT_EQ(c.parameters.size(), 4u);
  EXPECT_GT(c.residual_rms, 10.0);    // over every observation: none set aside
  EXPECT_GT(c.outliers.size(), 25u);  // beyond the threshold, reported, yet kept in the fit
  EXPECT_GT(c.position_rms, 10 * mk::test::kPositionSigma);
}

// ---- frames that are not the identity, and the tool offset -------------------------------------------
// What the tracker sees is composed here by hand: tracker_from_world * pose(xi) * F for a tracked body
// with frame offset F, tracker_from_world * (pose(xi) * m) for a marker at m. Noise-free, the true arm
// must come back to rounding; the tracker frame dropped, or an offset composed on the wrong side, leave
// millimetres in the parameters.
TEST(Calibration, FitsRingsAndABodySeenInATiltedTrackerFrame) {
  const TendonArm nominal = tendon_arm(false), truth = tendon_arm(true);
  const Eigen::Isometry3d world_from_tracker = rigid(0.8, Eigen::Vector3d(-0.3, 1, 0.4), {1.2, -0.4, 0.3});
  const Eigen::Isometry3d body = rigid(0.9, Eigen::Vector3d(1, -2, 0.7), {0.011, -0.017, 0.024});  // on section 1
  std::mt19937_64 rng(12);
  mk::CalibrationSamples<double> samples;
  for (int i = 0; i < 40; ++i) {
    const TendonArm::Joints q = mk::test::random_feasible(truth, rng);
    mk::CalibrationSample<double> sample{q - kTendonZeros, {}};
    sample.observations.world_from_tracker = world_from_tracker;
    const Eigen::Isometry3d tracker_from_world = world_from_tracker.inverse();
    sample.observations.frames.push_back(
        {1.0, tracker_from_world * mk::pose(truth, q, 1.0, mk::JointFrame::before_offset) * body, body});
    const Eigen::Isometry3d tip = mk::pose(truth, q, 2.0, mk::JointFrame::before_offset);
    for (int m = 0; m < 3; ++m) {
      const double a = 2 * kPi * m / 3 + 0.2;
      const Eigen::Vector3d offset(0.014 * std::cos(a), 0.014 * std::sin(a), 0.003);
      sample.observations.points.push_back({2.0, tracker_from_world * (tip * offset), offset});
    }
    samples.push_back(sample);
  }
  const auto c = mk::calibrate(nominal, samples);
  print_report("tendon, rings in a tracker frame", c);
  ASSERT_EQ(c.status, mk::CalibrationStatus::ok);
  EXPECT_EQ(c.rank, 16);
  EXPECT_TRUE(c.outliers.empty()) << c.outliers.size() << " outliers in noise-free data";  // none set aside
  const auto table = tendon_truth();
  for (const auto& p : c.parameters) EXPECT_NEAR(p.estimate, truth_of(p.name, table), 1e-8) << p.name;
  EXPECT_LT(tip_error(c.arm, c.zeros, truth, kTendonZeros), 1e-9);
  // Read as if the tracker were the world, the base mount takes the tracker frame up: the same data
  // fits with the base the tracker sees, inverse(world_from_tracker) * the true base.
  for (auto& sample : samples) sample.observations.world_from_tracker = Eigen::Isometry3d::Identity();
  const auto blind = mk::calibrate(nominal, samples);
  EXPECT_LT((blind.arm.chain().base().matrix() - (world_from_tracker.inverse() * truth.chain().base()).matrix()).norm(),
            1e-8);
}

TEST(Calibration, SaysTheToolOffsetIsUnseenWhenEveryMarkerIsBeforeIt) {
  // Observations at xi = N are the last section's tip before its joint offset, the tool: nothing the
  // tracker sees moves with the tool offset's six corrections, and the calibration names all six
  // unidentifiable, leaves them at zero (to rounding), and fits the rest as without them.
  const TendonArm nominal = tendon_arm(false), truth = tendon_arm(true);
  const auto samples = record(truth, kTendonZeros, 200, 1);
  mk::CalibrationOptions options;
  options.tool_offset = true;
  const auto c = mk::calibrate(nominal, samples, options);
  print_report("tendon, tool offset asked for", c);
  ASSERT_EQ(c.status, mk::CalibrationStatus::ok);
  EXPECT_EQ(c.parameters.size(), 16u + 6u);
  EXPECT_EQ(c.rank, 16);
  ASSERT_EQ(c.unidentifiable.size(), 6u);
  for (const char* axis : {"x", "y", "z", "rx", "ry", "rz"}) {
    const auto* p = c.find(std::string("offset2.") + axis);
    ASSERT_NE(p, nullptr) << axis;
    EXPECT_EQ(p->group, mk::ParameterGroup::tool_offset);
    EXPECT_FALSE(p->identifiable) << axis;
    EXPECT_TRUE(std::isinf(p->standard_error)) << axis;
    EXPECT_LT(std::abs(p->estimate), 1e-9) << axis;  // left where it was, to the solver's rounding
  }
  for (const auto& d : c.unidentifiable) {
    ASSERT_EQ(d.terms.size(), 1u) << d.description;  // each a tool correction alone, tied to nothing seen
    EXPECT_EQ(c.parameters[static_cast<std::size_t>(d.terms[0].first)].group, mk::ParameterGroup::tool_offset);
  }
  EXPECT_LT((c.arm.chain().joint_offset(1).matrix() - nominal.chain().joint_offset(1).matrix()).norm(), 1e-9);
  expect_within_three_sigma(c.parameters, tendon_truth());
}

TEST(Calibration, AppliesEachCorrectionInItsNominalFramesOwnAxes) {
  // Where a correction [Exp(r), t] goes: right-multiplied onto the nominal transform (docs/calibration.md),
  // so that t and r are in that frame's own axes. Built here with Eigen's AngleAxis from the tool
  // correction's six values; the tool frame a tracked body on the tool would see is tip_pose, and a
  // body there with frame offset F reads as tip_pose * F.
  // The rig with a gripper on its tip: a tool offset 30 mm out and turned (with the identity there, a
  // correction on either side would be the same).
  const TendonArm rig = tendon_arm(false);
  TendonChain::OffsetList offsets = rig.chain().joint_offsets();
  offsets[1] = rigid(0.8, Eigen::Vector3d(1, -2, 0.5), {0.01, 0.02, 0.03});
  const TendonArm nominal(TendonChain(rig.chain().sections(), offsets, rig.chain().base()));
  mk::CalibrationOptions options;
  options.geometry = options.joint_offsets = options.actuator_zeros = false;
  options.tool_offset = true;
  const mk::detail::ParameterSet<TendonArm> set(nominal, options);
  ASSERT_EQ(set.size(), 12);
  const Eigen::Matrix<double, 6, 1> base_twist =
      (Eigen::Matrix<double, 6, 1>() << 0.003, -0.002, 0.004, 0.02, -0.03, 0.05).finished();
  const Eigen::Matrix<double, 6, 1> tool_twist =
      (Eigen::Matrix<double, 6, 1>() << 0.01, 0.02, 0.035, -0.1, 0.25, 0.3).finished();
  std::vector<double> theta(12);
  for (int c = 0; c < 6; ++c)
    theta[static_cast<std::size_t>(c)] = base_twist[c], theta[static_cast<std::size_t>(6 + c)] = tool_twist[c];
  const TendonArm moved = set.arm(nominal, theta);
  const auto by_hand = [](const Eigen::Matrix<double, 6, 1>& twist) {
    const Eigen::Vector3d r = twist.tail<3>();
    return rigid(r.norm(), r, twist.head<3>());
  };
  EXPECT_TRUE(moved.chain().base().isApprox(nominal.chain().base() * by_hand(base_twist), 1e-14));
  std::mt19937_64 rng(3);
  const Eigen::Isometry3d F = rigid(0.7, Eigen::Vector3d(2, -1, 0.3), {0.01, 0.02, -0.005});
  for (int i = 0; i < 20; ++i) {
    const TendonArm::Joints q = mk::test::random_feasible(nominal, rng);
    const Eigen::Isometry3d tip_before = mk::pose(nominal, q, 2.0, mk::JointFrame::before_offset);
    const Eigen::Isometry3d expected = nominal.chain().base() * by_hand(base_twist) * nominal.chain().base().inverse() *
        tip_before * nominal.chain().joint_offset(1) * by_hand(tool_twist) * F;
    EXPECT_LT(((mk::tip_pose(moved, q) * F).matrix() - expected.matrix()).norm(), 1e-12) << "sample " << i;
  }
}

// ---- every kind: noise-free data read back to rounding --------------------------------------------
template <class Kind>
typename Kind::template Parameters<double> section_of(double scale);
template <>
mk::SectionParametersd section_of<mk::Extensors>(double f) {
  return mk::SectionParametersd{}.with_rest_length(0.15 * f).with_radius(0.008 / f).with_limits(0.0, 0.04);
}
template <>
mk::ExtensibleBendingParametersd section_of<mk::ExtensibleBending>(double) {
  return mk::ExtensibleBendingParametersd{}.with_max_bend(3.0).with_length_range(0.10, 0.16);
}
template <>
mk::InextensibleBendingParametersd section_of<mk::InextensibleBending>(double f) {
  return mk::InextensibleBendingParametersd{}.with_length(0.12 * f).with_max_bend(3.0);
}
template <>
mk::TendonPairsParametersd section_of<mk::TendonPairs>(double f) {
  return mk::TendonPairsParametersd{}.with_length(0.15 * f).with_radius(0.008 / f).with_max_pull(0.02);
}
template <>
mk::SegmentedSectionParametersd section_of<mk::SegmentedExtensors>(double f) {
  return mk::SegmentedSectionParametersd{}
      .with_rest_length(0.15 * f)
      .with_radius(0.008 / f)
      .with_limits(0.0, 0.04)
      .with_segments(5);
}

template <class Kind>
class CalibrationEveryKind : public ::testing::Test {};
using Kinds = ::testing::Types<mk::Extensors, mk::ExtensibleBending, mk::InextensibleBending, mk::TendonPairs,
                               mk::SegmentedExtensors>;
TYPED_TEST_SUITE(CalibrationEveryKind, Kinds);

TYPED_TEST(CalibrationEveryKind, ReadsNoiseFreeDataBackToRounding) {
  using Kind = TypeParam;
  using A = mk::Arm<double, Eigen::Dynamic, mk::Exact, Kind>;
  const auto make = [](double f, double shift) {
    typename A::OffsetList offsets{rigid(0.4 + shift, Eigen::Vector3d(0.1, 0.2, 1), {shift, 0, 0.01}),
                                   Eigen::Isometry3d::Identity()};
    return A({section_of<Kind>(f), section_of<Kind>(1 / f)}, offsets, rigid(0.1 + shift, {1, 2, 3}, {0, shift, 0.5}));
  };
  const A nominal = make(1.0, 0.0), truth = make(1.02, 0.002);
  Eigen::VectorXd zeros = Eigen::VectorXd::Zero(nominal.num_joints());
  mk::CalibrationOptions options;
  if constexpr (std::is_same_v<Kind, mk::Extensors> || std::is_same_v<Kind, mk::SegmentedExtensors>) {
    options.fixed = {"section1.rest_length", "section2.rest_length"};  // seen only with the zeros' mean
    for (int j = 0; j < zeros.size(); ++j) zeros[j] = 0.001 * ((j % 3) - 1);
  } else {
    for (int j = 0; j < zeros.size(); ++j)
      zeros[j] = (std::is_same_v<Kind, mk::TendonPairs> ? 0.0005 : 0.01) * ((j % 3) - 1);
  }
  const auto c = mk::calibrate(nominal, record(truth, zeros, 30, 4, false), options);
  EXPECT_EQ(c.status, mk::CalibrationStatus::ok) << Kind::name();
  EXPECT_TRUE(c.unidentifiable.empty()) << Kind::name() << ": "
                                        << (c.unidentifiable.empty() ? "" : c.unidentifiable[0].description);
  EXPECT_LT(c.residual_rms, 1e-6) << Kind::name();
  EXPECT_LT(tip_error(c.arm, c.zeros, truth, zeros), 1e-9) << Kind::name();
}

// ---- the parameter Jacobian -----------------------------------------------------------------------
TEST(Calibration, ParameterGradientMatchesCentralDifferencesOfTheCost) {
  // Tip frames and a marker 10 mm off the backbone half way along section 2; every group fitted
  // (the tool offset too), plain least squares: cost = |r|^2, gradient = J^T r.
  const TendonArm nominal = tendon_arm(false), truth = tendon_arm(true);
  auto samples = record(truth, kTendonZeros, 12, 5);
  const Eigen::Vector3d marker(0.01, 0, 0);
  for (auto& s : samples) {
    const TendonArm::Joints q = s.command + kTendonZeros;
    const Eigen::Vector3d seen = mk::pose(truth, q, 1.5, mk::JointFrame::before_offset) * marker;
    s.observations.points.push_back({1.5, seen, marker});
  }
  mk::CalibrationOptions options;
  options.huber = 0;
  options.tool_offset = true;
  const mk::detail::ParameterSet<TendonArm> set(nominal, options);
  std::vector<double> theta = set.nominal;
  for (std::size_t j = 0; j < theta.size(); ++j) theta[j] += 1e-3 * std::sin(double(j));  // off the nominal
  const auto at = mk::detail::accumulate(nominal, set, theta, samples, options, true);
  for (int j = 0; j < set.size(); ++j) {
    const double h = 1e-7;
    auto plus = theta, minus = theta;
    plus[static_cast<std::size_t>(j)] += h;
    minus[static_cast<std::size_t>(j)] -= h;
    const double difference = (mk::detail::accumulate(nominal, set, plus, samples, options, false).cost -
                               mk::detail::accumulate(nominal, set, minus, samples, options, false).cost) /
        (4 * h);
    EXPECT_NEAR(at.gradient[j], difference, 1e-6 * at.gradient.norm()) << set.names[j];
  }
}

TEST(Calibration, RejectsInvalidInputNamingIt) {
  const TendonArm nominal = tendon_arm(false);
  auto samples = record(nominal, Eigen::VectorXd::Zero(4), 5, 6);
  const auto message = [&](const mk::CalibrationSamples<double>& s, const mk::CalibrationOptions& o = {}) {
    try {
      mk::calibrate(nominal, s, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({}).find("no samples"), std::string::npos);
  auto short_command = samples;
  short_command[2].command.resize(3);
  EXPECT_NE(message(short_command).find("sample 2: the command needs 4"), std::string::npos);
  auto off_arm = samples;
  off_arm[1].observations.frames[0].xi = 2.5;
  EXPECT_NE(message(off_arm).find("sample 1: invalid observations"), std::string::npos);
  mk::CalibrationOptions unknown;
  unknown.fixed = {"section1.rest_length"};  // a tendon section has a length, not a rest length
  EXPECT_NE(message(samples, unknown).find("'section1.rest_length'"), std::string::npos);
  mk::CalibrationOptions bad_sigma;
  bad_sigma.position_sigma = 0;
  EXPECT_NE(message(samples, bad_sigma).find("position_sigma"), std::string::npos);
}
