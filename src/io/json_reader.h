// Strict JSON field access with messages naming the file and JSON path (shared by the clip list,
// config and model readers).
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "core/error.h"

namespace mfgp::io {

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
      if (!allowed.count(item.key())) Fail(Join(path, item.key()), "unknown key");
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
