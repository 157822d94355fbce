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

// Parses JSON text strictly, for every reader of the project:
//   - syntax errors: Error(kParse, file, "invalid JSON: ...") as nlohmann reports them;
//   - nesting deeper than kMaxJsonDepth: Error(kParse, "file: path") (deep nesting would
//     otherwise exhaust the stack in later recursive copies);
//   - a key twice in one object: Error(`kind`, "file: path.key", "duplicate key"), instead of
//     nlohmann's last-one-wins;
//   - a number that overflows a double (1e999): Error(`kind`, "file: path", "number out of range").
// The path is the JSON path of the value (e.g. "clips[1].first").
template <class J>
J ParseJson(const std::string& text, const std::string& file, ErrorKind kind) {
  struct Frame {
    bool array = false;
    long index = -1;  // arrays: the current element
    std::string key;  // objects: the current key
    std::set<std::string> keys;
  };
  std::vector<Frame> stack;
  auto path = [&stack] {
    std::string p;
    for (const Frame& f : stack) {
      if (f.array && f.index >= 0) {
        p += "[" + std::to_string(f.index) + "]";
      } else if (!f.array && !f.key.empty()) {
        p += (p.empty() ? "" : ".") + Printable(f.key, 64);
      }
    }
    return p.empty() ? std::string("(top level)") : p;
  };
  auto where = [&](const std::string& p) { return file.empty() ? p : file + ": " + p; };
  using Event = typename J::parse_event_t;
  const typename J::parser_callback_t callback = [&](int depth, Event event, J& parsed) {
    const bool starts = event == Event::object_start || event == Event::array_start || event == Event::value;
    if (starts && !stack.empty() && stack.back().array) ++stack.back().index;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        if (depth >= kMaxJsonDepth) {
          throw Error(ErrorKind::kParse, where(path()),
                      "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        }
        stack.push_back({event == Event::array_start, -1, "", {}});
        break;
      case Event::object_end:
      case Event::array_end:
        if (!stack.empty()) stack.pop_back();
        break;
      case Event::key: {
        Frame& f = stack.back();
        f.key = parsed.template get<std::string>();
        if (!f.keys.insert(f.key).second) throw Error(kind, where(path()), "duplicate key");
        break;
      }
      case Event::value:
        break;
    }
    return true;
  };
  try {
    return J::parse(text, callback);
  } catch (const typename J::parse_error& e) {
    throw Error(ErrorKind::kParse, file, std::string("invalid JSON: ") + e.what());
  } catch (const typename J::out_of_range& e) {
    // The number that overflowed never reached the callback: in an array it is the next element.
    if (!stack.empty() && stack.back().array) ++stack.back().index;
    throw Error(kind, where(path()), "number out of range (" + std::string(e.what()) + ")");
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
