#pragma once
// A JSON document parsed by nlohmann-json with the line of every member and element, by JSON pointer:
// what lets an arm file's errors say where (io/arm_file.hpp).
#include <cstddef>
#include <iterator>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "modalkin/io/arm_file_error.hpp"

namespace modalkin::io::detail::arm_file {

using Json = nlohmann::ordered_json;  // members kept in the file's order

// Reads the input one character at a time for nlohmann's parser and counts them, so that the SAX
// handler below knows where in the text each event is.
class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;
  CountingIterator(const char* p, std::size_t* consumed) : p_(p), consumed_(consumed) {}
  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    ++p_;
    ++*consumed_;
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator before = *this;
    ++*this;
    return before;
  }
  bool operator==(const CountingIterator& o) const { return p_ == o.p_; }
  bool operator!=(const CountingIterator& o) const { return p_ != o.p_; }

 private:
  const char* p_;
  std::size_t* consumed_;
};

// The document, with the line of every member and element, by JSON pointer.
struct LocatedJson {
  Json root;
  std::map<std::string, int> lines;

  int line_of(std::string pointer) const {  // the field's, else its nearest located parent's
    for (;;) {
      const auto it = lines.find(pointer);
      if (it != lines.end()) return it->second;
      const std::size_t slash = pointer.rfind('/');
      if (slash == std::string::npos || pointer.empty()) return 0;
      pointer.resize(slash);
    }
  }
};

// Builds the DOM as nlohmann's own handler would, noting each value's line as it goes. An event
// arrives after its token was read (a number's after one character more, hence `consumed - 1`).
class LocatingHandler : public nlohmann::json_sax<Json> {
 public:
  LocatingHandler(std::string_view text, const std::size_t& consumed, LocatedJson& out, std::string source)
      : text_(text), consumed_(consumed), out_(out), source_(std::move(source)) {}

  bool null() override { return add(Json(nullptr)); }
  bool boolean(bool v) override { return add(Json(v)); }
  bool number_integer(number_integer_t v) override { return add(Json(v)); }
  bool number_unsigned(number_unsigned_t v) override { return add(Json(v)); }
  bool number_float(number_float_t v, const string_t&) override { return add(Json(v)); }
  bool string(string_t& v) override { return add(Json(v)); }
  bool binary(binary_t&) override { return false; }  // not in JSON text
  bool start_object(std::size_t) override {
    Json* made = place(Json::object());
    stack_.push_back({made, pointer_of_next()});
    return true;
  }
  bool key(string_t& k) override {
    key_ = k;
    out_.lines[stack_.back().pointer + "/" + escape(k)] = line_now();
    return true;
  }
  bool end_object() override { return pop(); }
  bool start_array(std::size_t) override {
    Json* made = place(Json::array());
    stack_.push_back({made, pointer_of_next()});
    return true;
  }
  bool end_array() override { return pop(); }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::json::exception& e) override {
    const std::size_t at = position > 0 ? position - 1 : 0;
    int line = 1;
    std::size_t column = 1;
    for (std::size_t i = 0; i < at && i < text_.size(); ++i) {
      if (text_[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string why = e.what();
    const std::size_t colon = why.find(": ", why.find("parse error"));  // past nlohmann's "at line L, column C"
    if (colon != std::string::npos) why = why.substr(colon + 2);
    throw ArmFileError(source_, line, "", "column " + std::to_string(column) + ": not valid JSON: " + why);
  }

 private:
  struct Open {
    Json* container;
    std::string pointer;
  };

  static std::string escape(const std::string& k) {  // RFC 6901
    std::string out;
    for (char c : k) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
    return out;
  }
  int line_now() const {
    int line = 1;
    const std::size_t end = consumed_ > 0 ? consumed_ - 1 : 0;
    for (std::size_t i = 0; i < end && i < text_.size(); ++i) line += text_[i] == '\n';
    return line;
  }
  // The pointer of the value about to be placed in the innermost open container.
  std::string pointer_of_next() const {
    if (stack_.empty()) return "";
    const Open& top = stack_.back();
    if (top.container->is_array()) return top.pointer + "/" + std::to_string(top.container->size() - 1);
    return top.pointer + "/" + escape(key_);
  }
  Json* place(Json value) {
    if (stack_.empty()) {
      out_.lines[""] = line_now();
      out_.root = std::move(value);
      return &out_.root;
    }
    Json& c = *stack_.back().container;
    if (c.is_array()) {
      c.push_back(std::move(value));
      out_.lines[stack_.back().pointer + "/" + std::to_string(c.size() - 1)] = line_now();
      return &c.back();
    }
    c[key_] = std::move(value);
    return &c[key_];
  }
  bool add(Json value) {
    place(std::move(value));
    return true;
  }
  bool pop() {
    stack_.pop_back();
    return true;
  }

  std::string_view text_;
  const std::size_t& consumed_;
  LocatedJson& out_;
  std::string source_;
  std::vector<Open> stack_;
  std::string key_;
};

inline LocatedJson parse_located(std::string_view text, const std::string& source) {
  LocatedJson out;
  std::size_t consumed = 0;
  LocatingHandler handler(text, consumed, out, source);
  const CountingIterator first(text.data(), &consumed), last(text.data() + text.size(), &consumed);
  Json::sax_parse(first, last, &handler);
  return out;
}

}  // namespace modalkin::io::detail::arm_file
