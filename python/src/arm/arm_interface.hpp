#pragma once
// The Python module's one arm type: an arm of any section kind and model behind virtual calls, so that
// the model is chosen by name at run time over compiled instantiations (typed_arm.hpp implements it
// for each). Plain C++ and Eigen here; numpy and the GIL are module.cpp's business.
//
// Arrays cross this interface as raw row-major storage (numpy's C order): a pose as 16 doubles,
// T(i, c) at 4 i + c; a Jacobian as 6 x n, J(i, j) at n i + j. The kinematics and solver calls are
// noexcept and report a Status, as the C++ hot path does (the descriptive ones build strings).

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "modalkin/arm/routed_arm.hpp"
#include "modalkin/batch/batch.hpp"
#include "modalkin/batch/pose_solves.hpp"
#include "modalkin/ik/pose.hpp"
#include "modalkin/ik/position.hpp"
#include "modalkin/kinds/extensible_bending.hpp"
#include "modalkin/kinds/inextensible_bending.hpp"
#include "modalkin/kinds/segmented_extensors.hpp"
#include "modalkin/kinds/tendon_pairs.hpp"
#include "modalkin/batch/workers.hpp"
#include "modalkin/analysis/model_accuracy.hpp"
#include "modalkin/sensing/shape_sensing.hpp"
#include "dynamics/dynamics_factory.hpp"

namespace modalkin::python {

using Vector = Eigen::VectorXd;
using Result = SolveResult<Vector, double>;

class AnyArm {
 public:
  virtual ~AnyArm() = default;

  virtual const char* kind() const noexcept = 0;  // "extensors", "tendon_pairs", ...
  virtual std::string model() const = 0;          // "msf11", "exact", "cp", ...
  virtual int num_sections() const noexcept = 0;
  virtual int num_joints() const noexcept = 0;
  virtual int dof() const noexcept = 0;  // joint variables per section
  virtual bool box_limits() const noexcept = 0;
  virtual std::string joint_name(int j) const = 0;
  virtual Vector lower_limits() const = 0;
  virtual Vector upper_limits() const = 0;
  virtual bool within_limits(const Vector& q) const noexcept = 0;
  virtual void project_to_limits(Vector& q) const noexcept = 0;
  virtual std::string diagnose(const Vector& q, double xi) const = 0;
  virtual Eigen::Isometry3d joint_offset(int k) const = 0;
  virtual Eigen::Isometry3d base() const = 0;
  // A routed arm's motor map: motor pulls mu = M q of its sections' own pulls q (the identity for a
  // chain), and M^-1 (RoutedArm::motor_map, chain_joint_map).
  virtual Eigen::MatrixXd motor_map() const = 0;
  virtual Eigen::MatrixXd chain_joint_map() const = 0;
  // Offline (milliseconds): the model against the exact one over the feasible set, per section.
  virtual std::vector<SectionAccuracy> model_accuracy(int grid) const = 0;
  virtual int select_order(double max_error_percent, int grid) const = 0;

  // Scratch joints of the arm's size for the single-configuration calls, which hold the GIL.
  virtual Vector& joints_scratch() const noexcept = 0;
  virtual Status pose(const Vector& q, double xi, JointFrame frame, double* T) const noexcept = 0;
  virtual Status jacobian(const Vector& q, double xi, JointFrame frame, double* J, double* T) const noexcept = 0;
  virtual Status backbone(const Vector& q, int count, double* frames) const noexcept = 0;

  // M rows of Q at any strides; outputs row-major (M x 16, M x 6n). workers may be null (this thread).
  virtual std::size_t batch_pose(Workers* workers, BatchArray<const double> Q, std::size_t M, BatchXi xi,
                                 JointFrame frame, double* poses, Status* status) const noexcept = 0;
  virtual std::size_t batch_jacobian(Workers* workers, BatchArray<const double> Q, std::size_t M, BatchXi xi,
                                     JointFrame frame, double* jacobians, double* poses,
                                     Status* status) const noexcept = 0;

  virtual Result solve_position(const Eigen::Vector3d& target, const Vector& q0,
                                const PositionOptions& options) const noexcept = 0;
  virtual std::size_t batch_solve_position(Workers* workers, BatchArray<const double> targets, std::size_t M,
                                           BatchArray<const double> q0, double* Q, BatchSolution* solutions,
                                           const PositionOptions& options) const noexcept = 0;
  // position is ignored for orientation; for aim, column 2 of rotation is the direction.
  virtual Result solve_pose(PoseTask task, const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation,
                            const Vector& q0, const PoseOptions& options) const noexcept = 0;
  // batch_solve_pose of batch/pose_solves.hpp: positions M x 3, rotations M x 9 row-major, Q M x n.
  virtual std::size_t batch_solve_pose(Workers* workers, PoseTask task, BatchArray<const double> positions,
                                       BatchArray<const double> rotations, std::size_t M, BatchArray<const double> q0,
                                       double* Q, BatchSolution* solutions,
                                       const PoseOptions& options) const noexcept = 0;

  // Shape sensing (sensing/shape_sensing.hpp), holding the GIL: `previous` may be null.
  virtual SensingStatus estimate_shape(const Observations<double>& observations, const Vector* previous,
                                       const SensingOptions<double>& options,
                                       ShapeEstimate<double, Eigen::Dynamic>& out) const noexcept = 0;

  // The arm's dynamics with these physical parameters: a routed arm's is its chain's (the sections'
  // own joints). Throws std::invalid_argument for a model without compiled dynamics or invalid
  // parameters. New: the caller owns the result (dynamics_factory.hpp says why a raw pointer).
  virtual AnyDynamics* new_dynamics(const DynamicsSpec& spec) const = 0;
};

// What every kind's factory takes besides the sections: the joint offsets and the base mount.
struct ArmSpec {
  std::vector<Eigen::Isometry3d> joint_offsets;  // one per section, after it
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  RoutedLimits routed_limits = RoutedLimits::motor_travel;  // a routed arm's: what max_pull bounds
};

// Factories, one per kind (each in a file of its own: arm/kinds/<kind>.cpp). `model` is a name from
// model_names(); they throw std::invalid_argument for an unknown model or invalid parameters.
std::unique_ptr<AnyArm> make_extensors_arm(const std::string& model, const std::vector<SectionParameters<double>>& s,
                                           const ArmSpec& spec);
std::unique_ptr<AnyArm> make_extensible_bending_arm(const std::string& model,
                                                    const std::vector<ExtensibleBendingParameters<double>>& s,
                                                    const ArmSpec& spec);
std::unique_ptr<AnyArm> make_inextensible_bending_arm(const std::string& model,
                                                      const std::vector<InextensibleBendingParameters<double>>& s,
                                                      const ArmSpec& spec);
std::unique_ptr<AnyArm> make_tendon_pairs_arm(const std::string& model,
                                              const std::vector<TendonPairsParameters<double>>& s, const ArmSpec& spec);
// Tendon pairs with their tendons routed through the proximal sections, motors as joints (RoutedArm).
std::unique_ptr<AnyArm> make_routed_tendon_pairs_arm(const std::string& model,
                                                     const std::vector<TendonPairsParameters<double>>& s,
                                                     const ArmSpec& spec);
std::unique_ptr<AnyArm> make_segmented_extensors_arm(const std::string& model,
                                                     const std::vector<SegmentedSectionParameters<double>>& s,
                                                     const ArmSpec& spec);

// Every model name the module was compiled with, in the order the docs list them.
std::vector<std::string> model_names();

}  // namespace modalkin::python
