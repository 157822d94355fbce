// Strict JSON field access with messages naming the file and JSON path (shared by the clip list,
// config and model readers).
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"

namespace mfgp::io {

// The deepest nesting of arrays and objects any input may have (the model files need 4).
inline constexpr int kMaxJsonDepth = 64;
// Bounds on what one document may hold, so that no input file makes a reader exceed about 1.5 GB:
// nlohmann's DOM costs about 56 bytes per value and 110 per object (measured: 100 MB of "0," took
// 2.8 GB, 100 MB of "{}," 3.7 GB). A model of 100,000 frames holds about 10 million values and
// 100,000 arrays.
inline constexpr long kMaxJsonValues = 20000000;
inline constexpr long kMaxJsonContainers = 2000000;

// Parses JSON text strictly, for every reader of the project:
//   - syntax errors: Error(kParse, file, "invalid JSON: ...") as nlohmann reports them;
//   - nesting deeper than kMaxJsonDepth: Error(kParse, "file: path") (deep nesting would
//     otherwise exhaust the stack in later recursive copies);
//   - a key twice in one object: Error(`kind`, "file: path.key", "duplicate key"), instead of
//     nlohmann's last-one-wins;
//   - a number that overflows a double (1e999): Error(`kind`, "file: path", "number out of range");
//   - more than kMaxJsonValues values or kMaxJsonContainers arrays and objects: Error(kParse).
// The path is the JSON path of the value (e.g. "clips[1].first"). Time and memory are linear in
// the text's size.
// Checks the text in a first SAX pass that builds nothing, then parses it into J without a
// callback. (nlohmann's callback parser rescans the enclosing array at the end of every object,
// which made a clip list of 80,000 entries take 1.4 s and one of 2.4 million take hours.)
template <class J>
J ParseJson(const std::string& text, const std::string& file, ErrorKind kind) {
  struct Frame {
    bool array = false;
    long index = -1;  // arrays: the current element
    std::string key;  // objects: the current key
    std::set<std::string> keys;
  };
  struct Checker {
    using number_integer_t = typename J::number_integer_t;
    using number_unsigned_t = typename J::number_unsigned_t;
    using number_float_t = typename J::number_float_t;
    using string_t = typename J::string_t;
    using binary_t = typename J::binary_t;

    const std::string& file;
    ErrorKind kind;
    std::vector<Frame> stack;

    std::string Path() const {
      std::string p;
      for (const Frame& f : stack) {
        if (f.array && f.index >= 0) {
          p += "[" + std::to_string(f.index) + "]";
        } else if (!f.array && !f.key.empty()) {
          p += (p.empty() ? "" : ".") + Printable(f.key, 64);
        }
      }
      return p.empty() ? std::string("(top level)") : p;
    }
    std::string Where() const { return file.empty() ? Path() : file + ": " + Path(); }
    long values = 0, containers = 0;

    // Every value (scalar or container) advances the index of an enclosing array.
    bool Value() {
      if (!stack.empty() && stack.back().array) ++stack.back().index;
      if (++values > kMaxJsonValues) {
        throw Error(ErrorKind::kParse, Where(),
                    "more than " + std::to_string(kMaxJsonValues) + " JSON values in one file (kMaxJsonValues)");
      }
      return true;
    }
    bool Open(bool array) {
      Value();
      if (++containers > kMaxJsonContainers) {
        throw Error(ErrorKind::kParse, Where(),
                    "more than " + std::to_string(kMaxJsonContainers) +
                        " JSON arrays and objects in one file (kMaxJsonContainers)");
      }
      if (stack.size() >= static_cast<std::size_t>(kMaxJsonDepth)) {
        throw Error(ErrorKind::kParse, Where(), "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
      }
      stack.push_back({array, -1, "", {}});
      return true;
    }
    bool Close() {
      if (!stack.empty()) stack.pop_back();
      return true;
    }
    bool null() { return Value(); }
    bool boolean(bool) { return Value(); }
    bool number_integer(number_integer_t) { return Value(); }
    bool number_unsigned(number_unsigned_t) { return Value(); }
    bool number_float(number_float_t, const string_t&) { return Value(); }
    bool string(string_t&) { return Value(); }
    bool binary(binary_t&) { return Value(); }
    bool start_object(std::size_t) { return Open(false); }
    bool end_object() { return Close(); }
    bool start_array(std::size_t) { return Open(true); }
    bool end_array() { return Close(); }
    bool key(string_t& k) {
      Frame& f = stack.back();
      f.key = k;
      if (!f.keys.insert(f.key).second) throw Error(kind, Where(), "duplicate key");
      return true;
    }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
      if (e.id == 406) {  // out_of_range.406: a number that overflows a double, e.g. 1e999
        Value();          // it never reached number_float: in an array it is the next element
        throw Error(kind, Where(), "number out of range (" + std::string(e.what()) + ")");
      }
      throw Error(ErrorKind::kParse, file, std::string("invalid JSON: ") + e.what());
    }
  };
  Checker checker{file, kind, {}, 0, 0};
  J::sax_parse(text, &checker);
  try {
    return J::parse(text);
  } catch (const typename J::exception& e) {  // the first pass accepted it: not expected
    throw Error(ErrorKind::kParse, file, std::string("invalid JSON: ") + e.what());
  }
}

class JsonReader {
 public:
  JsonReader(std::string file, ErrorKind kind) : file_(std::move(file)), kind_(kind) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& message) const {
    throw Error(kind_, file_.empty() ? path : file_ + ": " + path, message);
  }
  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string Index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

  template <class J>
  void Keys(const J& object, const std::string& path, const std::set<std::string>& allowed,
            const std::set<std::string>& required) const {
    if (!object.is_object()) Fail(path.empty() ? "(top level)" : path, "expected a JSON object");
    for (const auto& item : object.items()) {
      if (!allowed.count(item.key())) Fail(Join(path, Printable(item.key(), 64)), "unknown key");
    }
    for (const std::string& key : required) {
      if (!object.contains(key)) Fail(Join(path, key), "missing key");
    }
  }

  template <class J>
  const J& At(const J& object, const std::string& path, const std::string& key) const {
    if (!object.contains(key)) Fail(Join(path, key), "missing key");
    return object.at(key);
  }

  template <class J>
  std::string String(const J& object, const std::string& path, const std::string& key, bool allow_empty = false) const {
    const J& v = At(object, path, key);
    if (!v.is_string()) Fail(Join(path, key), "expected a string");
    std::string s = v.template get<std::string>();
    if (s.empty() && !allow_empty) Fail(Join(path, key), "must not be empty");
    return s;
  }

  template <class J>
  long long Int(const J& object, const std::string& path, const std::string& key) const {
    const J& v = At(object, path, key);
    if (!v.is_number_integer()) Fail(Join(path, key), "expected an integer");
    return v.template get<long long>();
  }

  template <class J>
  double Number(const J& object, const std::string& path, const std::string& key) const {
    const J& v = At(object, path, key);
    if (!v.is_number()) Fail(Join(path, key), "expected a number");
    return v.template get<double>();
  }

  template <class J>
  bool Bool(const J& object, const std::string& path, const std::string& key) const {
    const J& v = At(object, path, key);
    if (!v.is_boolean()) Fail(Join(path, key), "expected true or false");
    return v.template get<bool>();
  }

  template <class J>
  const J& Array(const J& object, const std::string& path, const std::string& key, std::size_t size = 0) const {
    const J& v = At(object, path, key);
    if (!v.is_array()) Fail(Join(path, key), "expected an array");
    if (size > 0 && v.size() != size) {
      Fail(Join(path, key), "expected " + std::to_string(size) + " elements, found " + std::to_string(v.size()));
    }
    return v;
  }

 private:
  std::string file_;
  ErrorKind kind_;
};

}  // namespace mfgp::io
