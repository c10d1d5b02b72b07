#pragma once
// An arm file's content read into an ArmDescription (io/arm_file.hpp, docs/arm_file.md): each kind's
// section fields, joint offsets, physics and tip bodies, checked as the arm and its dynamics check them.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "modalkin/dynamics/physical_parameters.hpp"
#include "modalkin/io/arm_description.hpp"
#include "modalkin/io/detail/json_reader.hpp"

namespace modalkin::io::detail::arm_file {

template <class Kind, class F>
bool with_kind_named(const std::string& name, F&& f) {
  if (name != Kind::name()) return false;
  f(Kind{});
  return true;
}
template <class F>
bool with_kind(const std::string& name, F&& f) {
  return with_kind_named<Extensors>(name, f) || with_kind_named<ExtensibleBending>(name, f) ||
      with_kind_named<InextensibleBending>(name, f) || with_kind_named<TendonPairs>(name, f) ||
      with_kind_named<SegmentedExtensors>(name, f);
}

// Each kind's parameters by their C++ field names; lengths and angles in the file's units.
template <class Parameters>  // the extensor fields, shared by the segmented kind
Parameters read_extensor_fields(Reader& r, const Units& u) {
  Parameters p;
  p.rest_length = u.length(r.number("rest_length", "length"));
  p.radius = u.length(r.number("radius", "length"));
  p.l_min = u.length(r.number("l_min", "length"));
  p.l_max = u.length(r.number("l_max", "length"));
  return p;
}
inline SectionParameters<double> read_section(Reader& r, const Units& u, Extensors) {
  return read_extensor_fields<SectionParameters<double>>(r, u);
}
inline ExtensibleBendingParameters<double> read_section(Reader& r, const Units& u, ExtensibleBending) {
  ExtensibleBendingParameters<double> p;
  p.max_bend = u.angle(r.number("max_bend", "angle"));
  p.min_length = u.length(r.number("min_length", "length"));
  p.max_length = u.length(r.number("max_length", "length"));
  return p;
}
inline InextensibleBendingParameters<double> read_section(Reader& r, const Units& u, InextensibleBending) {
  InextensibleBendingParameters<double> p;
  p.length = u.length(r.number("length", "length"));
  p.max_bend = u.angle(r.number("max_bend", "angle"));
  return p;
}
inline TendonPairsParameters<double> read_section(Reader& r, const Units& u, TendonPairs) {
  TendonPairsParameters<double> p;
  p.length = u.length(r.number("length", "length"));
  p.radius = u.length(r.number("radius", "length"));
  p.max_pull = u.length(r.number("max_pull", "length"));
  return p;
}
inline SegmentedSectionParameters<double> read_section(Reader& r, const Units& u, SegmentedExtensors) {
  auto p = read_extensor_fields<SegmentedSectionParameters<double>>(r, u);
  p.segments = r.integer("segments", "rigid links");
  return p;
}
inline std::vector<std::string> section_fields(const std::string& kind) {
  if (kind == Extensors::name()) return {"rest_length", "radius", "l_min", "l_max"};
  if (kind == ExtensibleBending::name()) return {"max_bend", "min_length", "max_length"};
  if (kind == InextensibleBending::name()) return {"length", "max_bend"};
  if (kind == TendonPairs::name()) return {"length", "radius", "max_pull"};
  return {"rest_length", "radius", "l_min", "l_max", "segments"};
}

// The field a library message names ("... (got radius = -1)"), so the error points at its line.
inline std::string field_named_in(const std::string& message, const std::vector<std::string>& fields) {
  for (const auto& f : fields) {
    if (message.find("got " + f + " =") != std::string::npos) return f;
  }
  for (const auto& f : fields) {
    if (message.find(": " + f + " ") != std::string::npos) return f;
  }
  return "";
}

// Physics is SI whatever the file's units (docs/arm_file.md).
template <int Dof>
SectionPhysicsOfAnyKind read_physics(Reader r, std::size_t k) {
  SectionPhysicsOfAnyKind p;
  p.mass = r.number("mass", "kg");
  if (r.has("slice_inertia") && r.has("disc_radius"))
    r.fail("disc_radius", "give slice_inertia or disc_radius, not both");
  if (r.has("disc_radius")) {
    const double radius = r.number("disc_radius", "m");
    p.slice_inertia = p.mass * radius * radius * Eigen::Vector3d(0.25, 0.25, 0.5);
  } else {
    p.slice_inertia = r.numbers("slice_inertia", 3, "kg m^2");
  }
  p.bending_stiffness = r.number_or("bending_stiffness", 0, "N m^2");
  p.axial_stiffness = r.number_or("axial_stiffness", 0, "N/m");
  p.rest_arc_length = r.has("rest_arc_length") ? r.number("rest_arc_length", "m") : p.rest_arc_length;
  const auto per_joint = [&](const char* key, Eigen::VectorXd& out) {
    if (!r.has(key)) return;
    const Json& v = r.get(key);
    if (v.is_number()) {
      out = Eigen::VectorXd::Constant(1, r.number(key, "per joint"));
    } else {
      out = r.numbers(key, 0, "per joint");
      if (out.size() != 1 && out.size() != Dof) {
        r.fail(key,
               "has " + std::to_string(out.size()) + " values: one for every joint, or one each (" +
                   std::to_string(Dof) + ")");
      }
    }
  };
  per_joint("joint_stiffness", p.joint_stiffness);
  per_joint("joint_damping", p.joint_damping);
  p.limit_stiffness = r.number_or("limit_stiffness", 0, "per joint unit");
  p.limit_tolerance = r.number_or("limit_tolerance", 0.05, "fraction of the range");
  if (r.has("limit_restitution")) p.limit_restitution = r.number("limit_restitution", "0 to 1");
  r.done({"mass", "slice_inertia", "disc_radius", "bending_stiffness", "axial_stiffness", "rest_arc_length",
          "joint_stiffness", "joint_damping", "limit_stiffness", "limit_tolerance", "limit_restitution"});
  try {
    modalkin::detail::validate_physics(p.for_kind<Dof>(k), static_cast<int>(k));
  } catch (const std::invalid_argument& e) {
    r.fail("", without_prefix(e.what()));
  }
  return p;
}

inline TipBody<double> read_tip_body(Reader r, std::size_t k) {
  TipBody<double> b;
  b.mass = r.number("mass", "kg");
  if (r.has("center")) b.center = r.numbers("center", 3, "m");
  if (r.has("inertia")) {
    const Eigen::VectorXd I = r.numbers("inertia", 9, "kg m^2, row by row");
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) b.inertia(i, j) = I[3 * i + j];
  }
  r.done({"mass", "center", "inertia"});
  try {
    modalkin::detail::validate_tip_body(b, static_cast<int>(k));
  } catch (const std::invalid_argument& e) {
    r.fail("", without_prefix(e.what()));
  }
  return b;
}

inline ArmDescription read_description(const LocatedJson& doc, const std::string& source) {
  Reader top(doc, doc.root, "", source);
  // The version first: a newer file's fields would otherwise be reported as unknown.
  if (!top.has("modalkin_arm")) top.fail("", "missing field 'modalkin_arm' (the schema version): not an arm file");
  const int version = top.integer("modalkin_arm", "schema version");
  if (version != kArmFileVersion) {
    top.fail("modalkin_arm",
             "schema version " + std::to_string(version) + ": this modalkin reads version " +
                 std::to_string(kArmFileVersion));
  }
  ArmDescription d;
  if (top.has("name")) d.name = top.text("name");
  const Units u = read_units(top);
  const std::string kind = top.text("kind");
  if (top.has("model")) d.model = top.text("model");
  if (top.has("routed")) d.routed = top.boolean("routed");
  if (d.routed && kind != TendonPairs::name()) top.fail("routed", "routing is for tendon_pairs sections, not " + kind);
  if (top.has("limits")) {
    if (!d.routed) top.fail("limits", "limits say what max_pull bounds in a routed arm: this one is not routed");
    const std::string limits = top.text("limits");
    if (limits == "section_pulls") {
      d.routed_limits = RoutedLimits::section_pulls;
    } else if (limits != "motor_travel") {
      top.fail("limits", "unknown limits '" + limits + "': expected motor_travel or section_pulls");
    }
  }
  if (top.has("base")) d.base = read_transform(top.child("base"), u);

  if (!with_kind(kind, [](auto) {})) {
    top.fail("kind",
             "unknown kind '" + kind +
                 "': expected extensors, extensible_bending, inextensible_bending, tendon_pairs or "
                 "segmented_extensors");
  }
  const Json& list = top.get("sections");
  if (!list.is_array() || list.empty()) top.fail("sections", "expected an array of one or more sections");
  bool physics_given = false;
  with_kind(kind, [&](auto k) {
    using Kind = decltype(k);
    std::vector<typename Kind::template Parameters<double>> sections;
    for (std::size_t i = 0; i < list.size(); ++i) {
      Reader r(doc, list[i], "/sections/" + std::to_string(i), source);
      sections.push_back(read_section(r, u, k));
      try {
        Kind::validate(sections.back(), static_cast<int>(i));
      } catch (const std::invalid_argument& e) {
        r.fail(field_named_in(e.what(), section_fields(kind)), without_prefix(e.what()));
      }
      d.joint_offsets.push_back(r.has("joint_offset") ? read_transform(r.child("joint_offset"), u)
                                                      : Eigen::Isometry3d::Identity());
      if (i == 0) physics_given = r.has("physics");
      if (r.has("physics") != physics_given) {
        r.fail("",
               "physics is given for every section or for none (section 1 " +
                   std::string(physics_given ? "has it" : "has none") + ")");
      }
      if (physics_given) d.physics.physics.push_back(read_physics<Kind::kDof>(r.child("physics"), i));
      if (r.has("tip_body")) {
        if (!physics_given) r.fail("tip_body", "a tip body needs the sections' physics");
        d.physics.tips.resize(list.size());
        d.physics.tips[i] = read_tip_body(r.child("tip_body"), i);
      }
      std::vector<std::string> fields = section_fields(kind);
      for (const char* f : {"joint_offset", "physics", "tip_body"}) fields.push_back(f);
      r.done(fields);
    }
    d.sections = std::move(sections);
  });
  d.has_physics = physics_given;
  if (top.has("dynamics")) {
    if (!physics_given) top.fail("dynamics", "gravity and nodes need the sections' physics");
    Reader r = top.child("dynamics");
    if (r.has("gravity")) d.physics.gravity = r.numbers("gravity", 3, "m/s^2, world frame");
    if (r.has("quadrature_nodes")) {
      d.physics.nodes = r.integer("quadrature_nodes", "per section; 0: the model's");
      if (d.physics.nodes < 0) r.fail("quadrature_nodes", "must be >= 0");
    }
    r.done({"gravity", "quadrature_nodes"});
  }
  top.done({"modalkin_arm", "name", "units", "kind", "model", "routed", "limits", "base", "sections", "dynamics"});
  return d;
}

}  // namespace modalkin::io::detail::arm_file
