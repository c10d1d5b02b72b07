#pragma once
// The paper's prototype (section 5): identical sections with L0 = 0.15 m, r = 0.0125 m, extending
// actuators l in [0, 0.06] m, adjacent sections offset by T^J = Rz(pi/3) (eq. 22).
//
// The paper prints the offset three ways (pi/3 in eq. 22, pi/6 in Figure 14's caption, an illegible
// fraction in section 5's text); `joint_offset_angle` runs any reading, eq. 22 by default. The
// report's Figure 19 frames study compares them (docs/paper.md, "Figure 19's frames").

#include <Eigen/Geometry>

#include "modalkin/arm/arm.hpp"

namespace modalkin::paper {

template <class Scalar>
SectionParameters<Scalar> prototype_section() {
  return {Scalar(0.15), Scalar(0.0125), Scalar(0), Scalar(0.06)};
}

inline constexpr double kPrototypeJointOffsetAngle = EIGEN_PI / 3;  // rad, eq. (22)

template <class Scalar>
Eigen::Transform<Scalar, 3, Eigen::Isometry> prototype_joint_offset(double angle = kPrototypeJointOffsetAngle) {
  Eigen::Transform<Scalar, 3, Eigen::Isometry> T = Eigen::Transform<Scalar, 3, Eigen::Isometry>::Identity();
  if (angle != 0.0) {  // exactly the identity for no offset
    T.linear() = Eigen::AngleAxis<Scalar>(Scalar(angle), Eigen::Matrix<Scalar, 3, 1>::UnitZ()).toRotationMatrix();
  }
  return T;
}

// Sections = 3 is the paper's arm; 4 is the whole-arm manipulation arm of section 5.5.
template <class Scalar, class Model, int Sections = 3>
Arm<Scalar, Sections, Model> prototype_arm(double joint_offset_angle = kPrototypeJointOffsetAngle) {
  static_assert(Sections != Eigen::Dynamic, "use prototype_arm_dynamic for a runtime section count");
  typename Arm<Scalar, Sections, Model>::SectionList s;
  typename Arm<Scalar, Sections, Model>::OffsetList o;
  for (int i = 0; i < Sections; ++i) {
    s[i] = prototype_section<Scalar>();
    o[i] = prototype_joint_offset<Scalar>(joint_offset_angle);
  }
  return Arm<Scalar, Sections, Model>(s, o);
}

template <class Scalar, class Model>
Arm<Scalar, Eigen::Dynamic, Model> prototype_arm_dynamic(int sections,
                                                         double joint_offset_angle = kPrototypeJointOffsetAngle) {
  typename Arm<Scalar, Eigen::Dynamic, Model>::SectionList s(static_cast<std::size_t>(sections < 0 ? 0 : sections),
                                                             prototype_section<Scalar>());
  typename Arm<Scalar, Eigen::Dynamic, Model>::OffsetList o(s.size(),
                                                            prototype_joint_offset<Scalar>(joint_offset_angle));
  return Arm<Scalar, Eigen::Dynamic, Model>(s, o);
}

}  // namespace modalkin::paper
