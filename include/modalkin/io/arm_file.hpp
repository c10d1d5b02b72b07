#pragma once
// Arm files: an ArmDescription (io/arm_description.hpp) as JSON, schema version kArmFileVersion
// (docs/arm_file.md). This header alone needs nlohmann-json: link modalkin::arm_file.
//
// Reading checks everything a file can get wrong (syntax, a missing or unknown field, a string where
// a number belongs, a unit word, a kind, a section's parameters) and throws ArmFileError naming the
// file, the line and the field. Writing is exact: each double is written in the shortest form that
// reads back to the same bits, so a written file rebuilds the same arm to the last bit.

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "modalkin/io/arm_description.hpp"
#include "modalkin/io/arm_file_error.hpp"
#include "modalkin/io/detail/arm_file_reader.hpp"
#include "modalkin/io/detail/arm_file_writer.hpp"

namespace modalkin::io {

// The description in a text: `source` names it in errors (a file's path, "<dict>", ...), and so do
// its lines unless the text is not the user's (report_lines false: errors say line 0).
inline ArmDescription parse_arm_description(std::string_view text, const std::string& source = "<text>",
                                            bool report_lines = true) {
  detail::arm_file::LocatedJson doc = detail::arm_file::parse_located(text, source);
  if (!report_lines) doc.lines.clear();
  return detail::arm_file::read_description(doc, source);
}

inline ArmDescription read_arm_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ArmFileError(path, 0, "", "cannot be opened");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_arm_description(text.str(), path);
}

// The description as JSON text, two spaces an indent and a row of numbers on a line. Throws
// std::invalid_argument for a description no file could hold (a non-finite number, counts that
// disagree).
inline std::string arm_description_json(const ArmDescription& d) {
  using detail::arm_file::Json;
  const std::size_t n = d.num_sections();
  if (d.joint_offsets.size() != n)
    throw std::invalid_argument("modalkin: arm description: joint offsets for " +
                                std::to_string(d.joint_offsets.size()) + " of " + std::to_string(n) + " sections");
  if (d.has_physics && (d.physics.physics.size() != n || (!d.physics.tips.empty() && d.physics.tips.size() != n))) {
    throw std::invalid_argument("modalkin: arm description: physics or tip bodies not one per section");
  }
  Json out = Json::object();
  out["modalkin_arm"] = kArmFileVersion;
  if (!d.name.empty()) out["name"] = d.name;
  out["units"] = {{"length", "m"}, {"angle", "rad"}};
  out["kind"] = d.kind();
  out["model"] = d.model;
  if (d.routed) out["routed"] = true;
  if (d.routed && d.routed_limits == RoutedLimits::section_pulls) out["limits"] = "section_pulls";
  if (!detail::arm_file::is_identity(d.base)) out["base"] = detail::arm_file::transform_json(d.base);
  Json sections = Json::array();
  std::visit(
      [&](const auto& list) {
        for (std::size_t k = 0; k < list.size(); ++k) {
          Json s = Json::object();
          detail::arm_file::write_section(s, list[k]);
          if (!detail::arm_file::is_identity(d.joint_offsets[k])) {
            s["joint_offset"] = detail::arm_file::transform_json(d.joint_offsets[k]);
          }
          if (d.has_physics) {
            s["physics"] = detail::arm_file::physics_json(d.physics.physics[k]);
            if (!d.physics.tips.empty() && d.physics.tips[k].mass > 0) {
              s["tip_body"] = detail::arm_file::tip_body_json(d.physics.tips[k]);
            }
          }
          sections.push_back(s);
        }
      },
      d.sections);
  out["sections"] = sections;
  if (d.has_physics) {
    out["dynamics"] = {{"gravity", detail::arm_file::vector_json(d.physics.gravity)},
                       {"quadrature_nodes", d.physics.nodes}};
  }
  if (!detail::arm_file::all_finite(out)) {  // nlohmann would write null, which reads back as an error
    throw std::invalid_argument("modalkin: arm description: a number is not finite");
  }
  std::string text;
  detail::arm_file::print(text, out, 0);
  return text + "\n";
}

inline void write_arm_file(const ArmDescription& d, const std::string& path) {
  const std::string text = arm_description_json(d);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw ArmFileError(path, 0, "", "cannot be written");
  out << text;
  if (!out.flush()) throw ArmFileError(path, 0, "", "could not be written completely");
}

}  // namespace modalkin::io
