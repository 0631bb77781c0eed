// JsonKeyReader: the strict-key checks shared by the JSON formats in io/
// (scenario, IMU calibration): errors name the file and the key path
// ("sensors[0].gyro.cross_axis"), unknown keys are rejected so a misspelt
// option cannot be silently ignored. Internal to io's .cpp files (io links
// nlohmann_json privately; do not include from a public header).
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>

#include "io/diagnostics.h"

namespace dualheading::io {

class JsonKeyReader {
 public:
  explicit JsonKeyReader(std::string name) : name_(std::move(name)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw ParseError(name_, 0, "key '" + key + "': " + what);
  }

  // Rejects keys of object `j` (at path `key`) not in `allowed`.
  void CheckKeys(const nlohmann::json& j, const std::string& key,
                 const std::set<std::string>& allowed) const {
    if (!j.is_object()) Fail(key, "must be an object");
    for (auto it = j.begin(); it != j.end(); ++it)
      if (!allowed.count(it.key())) Fail(Join(key, it.key()), "unknown key");
  }

  static std::string Join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }

  const std::string& name() const { return name_; }

 private:
  std::string name_;
};

}  // namespace dualheading::io
