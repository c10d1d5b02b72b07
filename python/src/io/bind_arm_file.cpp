// Arm files from Python: Arm.load / from_dict / save / to_dict and Dynamics' same four, through the
// C++ reader and writer (io/arm_file.hpp), so that a file means the same arm in both languages.
#include <string>

#include "bindings.hpp"
#include "dynamics/dynamics_object.hpp"
#include "modalkin/io/arm_file.hpp"

namespace modalkin::python {

using namespace nb::literals;

namespace {

std::string path_text(nb::handle path) {
  const nb::object text = nb::module_::import_("os").attr("fspath")(path);
  if (!nb::isinstance<nb::str>(text)) throw nb::type_error("path: a str or os.PathLike of str");
  return nb::cast<std::string>(text);
}

io::ArmDescription description_of(nb::handle self) {
  PyDynamics* dynamics = nullptr;
  if (nb::try_cast(self, dynamics) && dynamics != nullptr) {
    io::ArmDescription d = description_of_arm(nb::cast<const PyArm&>(dynamics->arm));
    d.has_physics = true;
    d.physics = dynamics->spec;
    if (!dynamics->tips_given) d.physics.tips.clear();
    return d;
  }
  return description_of_arm(nb::cast<const PyArm&>(self));
}

nb::object built(const io::ArmDescription& d, const std::string& source, bool dynamics) {
  nb::object arm = arm_object(d);
  if (!dynamics) return arm;
  if (!d.has_physics) {
    throw io::ArmFileError(source, 0, "/sections",
                           "the sections have no physics: Dynamics needs each section's \"physics\" (Arm.load reads "
                           "the geometry alone)");
  }
  PyDynamics made;
  made.arm = arm;
  made.spec = d.physics;
  made.tips_given = !d.physics.tips.empty();
  made.impl.reset(nb::cast<const PyArm&>(arm).impl->new_dynamics(made.spec));
  return nb::cast(std::move(made));
}

}  // namespace

io::ArmDescription description_of_arm(const PyArm& arm) {
  io::ArmDescription d;
  d.name = arm.name;
  d.sections = arm.sections;
  d.model = arm.impl->model();
  d.routed = arm.routed;
  d.routed_limits = arm.routed_limits;
  for (int k = 0; k < arm.impl->num_sections(); ++k) d.joint_offsets.push_back(arm.impl->joint_offset(k));
  d.base = arm.impl->base();
  return d;
}

nb::object arm_object(const io::ArmDescription& d) {
  ArmSpec spec;
  spec.joint_offsets = d.joint_offsets;
  spec.base = d.base;
  spec.routed_limits = d.routed_limits;
  PyArm made = make_arm_object(d.sections, spec, d.model, d.routed);
  made.name = d.name;
  return nb::cast(std::move(made));
}

nb::object load_arm_file(nb::handle path, bool dynamics) {
  const std::string file = path_text(path);
  return built(io::read_arm_file(file), file, dynamics);
}

nb::object arm_from_dict(nb::handle description, bool dynamics) {
  if (!nb::isinstance<nb::dict>(description)) throw nb::type_error("from_dict: a dict, as to_dict() gives");
  // numpy values (arrays, float64) are written as the lists and numbers they hold.
  const nb::object as_lists = nb::cpp_function([](nb::handle value) -> nb::object {
    if (nb::hasattr(value, "tolist")) return value.attr("tolist")();
    throw nb::type_error(("from_dict: a " + nb::cast<std::string>(nb::handle(value.type()).attr("__name__")) +
                          " is not a number, string, list or dict")
                             .c_str());
  });
  const nb::object text =
      nb::module_::import_("json").attr("dumps")(description, "default"_a = as_lists, "allow_nan"_a = true);
  const io::ArmDescription d = io::parse_arm_description(nb::cast<std::string>(text), "<dict>", false);
  return built(d, "<dict>", dynamics);
}

void save_arm_file(nb::handle self, nb::handle path) { io::write_arm_file(description_of(self), path_text(path)); }

nb::object arm_to_dict(nb::handle self) {
  return nb::module_::import_("json").attr("loads")(io::arm_description_json(description_of(self)));
}

void bind_arm_file(nb::module_& m) {
  static nb::exception<io::ArmFileError> error(m, "ArmFileError", PyExc_ValueError);
  error.doc() =
      "An arm file (or dict) that cannot be read: str(e) names the file, the line and the field, e.g.\n"
      "\"arm.json:12: /sections/1/radius: expected a number (length), got a string\". The attributes\n"
      "source, line (0 when not known) and field (a JSON pointer) say the same. A ValueError.";
  // The one above gives the message; this one adds the attributes (translators registered later run first).
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const io::ArmFileError& e) {
      nb::object instance = error(e.what());
      instance.attr("source") = e.source();
      instance.attr("line") = e.line();
      instance.attr("field") = e.field();
      PyErr_SetObject(error.ptr(), instance.ptr());
    }
  });
}

}  // namespace modalkin::python
