#pragma once
// Reading a located JSON document field by field (io/arm_file.hpp): numbers, units, transforms, each
// mistake an ArmFileError at the field's line, and every field not read an unknown one.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "modalkin/io/detail/located_json.hpp"

namespace modalkin::io::detail::arm_file {

// The library's "modalkin: section 2: radius ..." without the prefix: the file's error has its own.
inline std::string without_prefix(const std::string& what) {
  const std::string prefix = "modalkin: ";
  return what.compare(0, prefix.size(), prefix) == 0 ? what.substr(prefix.size()) : what;
}

// The members of one JSON object, read by name with its pointer and line known; every member must be
// read (or ignored by name) before done(), which rejects the rest as unknown fields.
struct Units {
  // Divided, not multiplied: "mm" reads 150 as exactly 0.15.
  bool millimetres = false;
  bool degrees = false;
  double length(double v) const { return millimetres ? v / 1000 : v; }
  double angle(double v) const { return degrees ? v / 180 * EIGEN_PI : v; }
};

class Reader {
 public:
  Reader(const LocatedJson& doc, const Json& object, std::string pointer, const std::string& source)
      : doc_(doc), object_(object), pointer_(std::move(pointer)), source_(source) {
    if (!object_.is_object()) fail("", "expected an object {...}, got " + type_words(object_));
  }

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    const std::string field = key.empty() ? pointer_ : pointer_ + "/" + key;
    throw ArmFileError(source_, doc_.line_of(field), field.empty() ? "/" : field, message);
  }
  static std::string type_words(const Json& v) {
    if (v.is_string()) return "a string";
    if (v.is_boolean()) return "a boolean";
    if (v.is_null()) return "null";
    if (v.is_array()) return "an array";
    if (v.is_object()) return "an object";
    return "a number";
  }

  bool has(const std::string& key) const { return object_.contains(key); }
  const Json& get(const std::string& key) {
    const auto it = object_.find(key);
    if (it == object_.end()) fail(key, "missing field '" + key + "'");
    read_.push_back(key);
    return *it;
  }
  std::string pointer(const std::string& key) const { return pointer_ + "/" + key; }
  Reader child(const std::string& key) { return Reader(doc_, get(key), pointer(key), source_); }

  double number(const std::string& key, const char* what) {
    const Json& v = get(key);
    if (!v.is_number()) fail(key, std::string("expected a number (") + what + "), got " + type_words(v));
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(key, "must be finite");
    return x;
  }
  double number_or(const std::string& key, double fallback, const char* what) {
    return has(key) ? number(key, what) : fallback;
  }
  int integer(const std::string& key, const char* what) {
    const Json& v = get(key);
    if (!v.is_number_integer() || v.get<long long>() < -(1LL << 30) || v.get<long long>() > (1LL << 30)) {
      fail(key,
           std::string("expected an integer (") + what + "), got " + type_words(v) +
               (v.is_number() ? " that is not one" : ""));
    }
    return v.get<int>();
  }
  std::string text(const std::string& key) {
    const Json& v = get(key);
    if (!v.is_string()) fail(key, "expected a string, got " + type_words(v));
    return v.get<std::string>();
  }
  bool boolean(const std::string& key) {
    const Json& v = get(key);
    if (!v.is_boolean()) fail(key, "expected true or false, got " + type_words(v));
    return v.get<bool>();
  }
  // n numbers (n = 0: any count but at least one), each through `convert`.
  template <class Convert>
  Eigen::VectorXd numbers(const std::string& key, Eigen::Index n, const char* what, Convert convert) {
    const Json& v = get(key);
    if (!v.is_array() || (n > 0 && static_cast<Eigen::Index>(v.size()) != n) || v.empty()) {
      fail(key,
           "expected " + (n > 0 ? std::to_string(n) + " numbers" : std::string("one or more numbers")) + " [" + what +
               "], got " + (v.is_array() ? std::to_string(v.size()) + " values" : type_words(v)));
    }
    Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string at = key + "/" + std::to_string(i);
      if (!v[i].is_number()) fail(at, std::string("expected a number (") + what + "), got " + type_words(v[i]));
      out[static_cast<Eigen::Index>(i)] = convert(v[i].get<double>());
      if (!std::isfinite(out[static_cast<Eigen::Index>(i)])) fail(at, "must be finite");
    }
    return out;
  }
  Eigen::VectorXd numbers(const std::string& key, Eigen::Index n, const char* what) {
    return numbers(key, n, what, [](double x) { return x; });
  }
  void ignore(const std::string& key) {
    if (has(key)) read_.push_back(key);
  }
  // Every member not read is a mistake: a misspelt field would otherwise be silently lost.
  void done(const std::vector<std::string>& expected) const {
    for (auto it = object_.begin(); it != object_.end(); ++it) {
      bool known = false;
      for (const auto& k : read_) known = known || k == it.key();
      if (known) continue;
      std::string list;
      for (const auto& e : expected) list += (list.empty() ? "'" : ", '") + e + "'";
      fail(it.key(), "unknown field '" + it.key() + "'" + (list.empty() ? "" : " (expected " + list + ")"));
    }
  }
  const std::string& where() const { return pointer_; }
  int line() const { return doc_.line_of(pointer_); }

 private:
  const LocatedJson& doc_;
  const Json& object_;
  std::string pointer_;
  const std::string& source_;
  std::vector<std::string> read_;
};

inline Units read_units(Reader& top) {
  Units u;
  if (!top.has("units")) return u;
  Reader r = top.child("units");
  if (r.has("length")) {
    const std::string w = r.text("length");
    if (w == "mm") {
      u.millimetres = true;
    } else if (w != "m") {
      r.fail("length", "unknown unit '" + w + "': expected 'm' or 'mm'");
    }
  }
  if (r.has("angle")) {
    const std::string w = r.text("angle");
    if (w == "deg") {
      u.degrees = true;
    } else if (w != "rad") {
      r.fail("angle", "unknown unit '" + w + "': expected 'rad' or 'deg'");
    }
  }
  r.done({"length", "angle"});
  return u;
}

// {"translation": [x, y, z], "rotation": [[...], [...], [...]] or {"axis": [x, y, z], "angle": a}},
// both optional (none: the identity).
inline Eigen::Isometry3d read_transform(Reader r, const Units& u) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (r.has("translation")) {
    T.translation() = r.numbers("translation", 3, "length", [&](double x) { return u.length(x); });
  }
  if (r.has("rotation")) {
    const Json& v = r.get("rotation");
    if (v.is_object()) {
      Reader a(r.child("rotation"));
      const Eigen::Vector3d axis = a.numbers("axis", 3, "unit vector");
      const double angle = u.angle(a.number("angle", "angle"));
      if (!(axis.norm() > 0)) a.fail("axis", "must not be zero");
      a.done({"axis", "angle"});
      if (angle != 0.0) T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
    } else if (v.is_array() && v.size() == 3) {
      for (std::size_t i = 0; i < 3; ++i) {
        const std::string row = "rotation/" + std::to_string(i);
        if (!v[i].is_array() || v[i].size() != 3)
          r.fail(row, "expected a row of 3 numbers, got " + Reader::type_words(v[i]));
        for (std::size_t j = 0; j < 3; ++j) {
          if (!v[i][j].is_number()) {
            r.fail(row + "/" + std::to_string(j), "expected a number, got " + Reader::type_words(v[i][j]));
          }
          T.linear()(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = v[i][j].get<double>();
        }
      }
      const Eigen::Matrix3d R = T.linear();
      const double defect = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
      if (!(defect < 1e-5 && R.determinant() > 0)) {
        std::ostringstream m;
        m << "not a rotation matrix (max |R^T R - I| = " << defect << ", det R = " << R.determinant() << ")";
        r.fail("rotation", m.str());
      }
    } else {
      r.fail("rotation",
             "expected a 3 x 3 matrix [[...], [...], [...]] or {\"axis\": [x, y, z], \"angle\": a}, got " +
                 Reader::type_words(v));
    }
  }
  r.done({"translation", "rotation"});
  return T;
}

}  // namespace modalkin::io::detail::arm_file
