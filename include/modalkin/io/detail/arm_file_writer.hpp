#pragma once
// An ArmDescription as JSON (io/arm_file.hpp): SI units, every double in its shortest round-trip form,
// printed with a row of numbers on one line.
#include <cmath>
#include <cstddef>
#include <string>

#include "modalkin/io/arm_description.hpp"
#include "modalkin/io/detail/located_json.hpp"

namespace modalkin::io::detail::arm_file {

inline bool all_finite(const Json& v) {
  if (v.is_number_float()) return std::isfinite(v.get<double>());
  if (v.is_structured()) {
    for (const auto& e : v) {
      if (!all_finite(e)) return false;
    }
  }
  return true;
}
// Writing: SI units, every double in nlohmann's shortest round-trip form.
inline Json vector_json(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}
inline Json transform_json(const Eigen::Isometry3d& T) {
  Json out = Json::object();
  if (!T.translation().isZero(0)) out["translation"] = vector_json(T.translation());
  if (!T.linear().isIdentity(0)) {
    Json rows = Json::array();
    for (int i = 0; i < 3; ++i) rows.push_back(vector_json(T.linear().row(i).transpose()));
    out["rotation"] = rows;
  }
  return out;
}
inline bool is_identity(const Eigen::Isometry3d& T) { return T.matrix().isIdentity(0); }

template <class Parameters>  // the extensor fields, shared by the segmented kind
void write_extensor_fields(Json& s, const Parameters& p) {
  s["rest_length"] = p.rest_length;
  s["radius"] = p.radius;
  s["l_min"] = p.l_min;
  s["l_max"] = p.l_max;
}
inline void write_section(Json& s, const SectionParameters<double>& p) { write_extensor_fields(s, p); }
inline void write_section(Json& s, const ExtensibleBendingParameters<double>& p) {
  s["max_bend"] = p.max_bend;
  s["min_length"] = p.min_length;
  s["max_length"] = p.max_length;
}
inline void write_section(Json& s, const InextensibleBendingParameters<double>& p) {
  s["length"] = p.length;
  s["max_bend"] = p.max_bend;
}
inline void write_section(Json& s, const TendonPairsParameters<double>& p) {
  s["length"] = p.length;
  s["radius"] = p.radius;
  s["max_pull"] = p.max_pull;
}
inline void write_section(Json& s, const SegmentedSectionParameters<double>& p) {
  write_extensor_fields(s, p);
  s["segments"] = p.segments;
}

inline Json physics_json(const SectionPhysicsOfAnyKind& p) {
  Json out = Json::object();
  out["mass"] = p.mass;
  out["slice_inertia"] = vector_json(p.slice_inertia);
  out["bending_stiffness"] = p.bending_stiffness;
  out["axial_stiffness"] = p.axial_stiffness;
  if (!std::isnan(p.rest_arc_length)) out["rest_arc_length"] = p.rest_arc_length;  // NaN: the unloaded length
  const auto per_joint = [](const Eigen::VectorXd& v) { return v.size() == 1 ? Json(v[0]) : vector_json(v); };
  out["joint_stiffness"] = per_joint(p.joint_stiffness);
  out["joint_damping"] = per_joint(p.joint_damping);
  out["limit_stiffness"] = p.limit_stiffness;
  out["limit_tolerance"] = p.limit_tolerance;
  if (!std::isnan(p.limit_restitution)) out["limit_restitution"] = p.limit_restitution;  // NaN: no rigid limits
  return out;
}
inline Json tip_body_json(const TipBody<double>& b) {
  Json out = Json::object();
  out["mass"] = b.mass;
  out["center"] = vector_json(b.center);
  Json I = Json::array();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) I.push_back(b.inertia(i, j));
  out["inertia"] = I;
  return out;
}

// nlohmann's dump puts every number of an array on a line of its own; a row here reads as one.
inline void print(std::string& out, const Json& v, int depth) {
  const std::string pad(static_cast<std::size_t>(2 * depth + 2), ' ');
  if (v.is_object() && !v.empty()) {
    out += "{\n";
    std::size_t i = 0;
    for (auto it = v.begin(); it != v.end(); ++it, ++i) {
      out += pad + Json(it.key()).dump() + ": ";
      print(out, it.value(), depth + 1);
      out += i + 1 < v.size() ? ",\n" : "\n";
    }
    out += std::string(pad.size() - 2, ' ') + "}";
  } else if (v.is_array() && !v.empty()) {
    bool flat = true;
    for (const auto& e : v) flat = flat && !e.is_structured();
    out += flat ? "[" : "[\n";
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!flat) out += pad;
      print(out, v[i], depth + 1);
      if (i + 1 < v.size()) out += flat ? ", " : ",\n";
    }
    out += flat ? "]" : "\n" + std::string(pad.size() - 2, ' ') + "]";
  } else {
    out += v.dump();  // a scalar: a double in its shortest round-trip form
  }
}

}  // namespace modalkin::io::detail::arm_file
