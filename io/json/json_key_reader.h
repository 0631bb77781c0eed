// JsonKeyReader: what the JSON formats in io/ (scenario, IMU calibration)
// share: reading and parsing with the error's line, and strict-key checks
// whose errors name the file and the key path
// ("sensors[0].gyro.cross_axis"), unknown keys are rejected so a misspelt
// option cannot be silently ignored. Internal to io's .cpp files (io links
// nlohmann_json privately; do not include from a public header).
#pragma once

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include "dualheading/io/diagnostics.h"

namespace dualheading::io {

class JsonKeyReader {
 public:
  explicit JsonKeyReader(std::string name) : name_(std::move(name)) {}

  // Largest JSON file read [bytes]: the scenario and calibration files are a
  // few kB, so this only stops an endless stream (/dev/zero) or a wrong file.
  static constexpr std::size_t kMaxFileBytes = 16u << 20;

  // The whole file; ParseError if it cannot be opened or is larger than
  // kMaxFileBytes (read no further than that).
  static std::string ReadFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ParseError(path, 0, "cannot open file");
    std::string text;
    char chunk[65536];
    while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
      text.append(chunk, static_cast<std::size_t>(in.gcount()));
      if (text.size() > kMaxFileBytes)
        throw ParseError(path, 0,
                         "larger than " + std::to_string(kMaxFileBytes >> 20) +
                             " MiB: not a JSON file of this library");
    }
    return text;
  }

  // Parses `text` (from `name`); a syntax error names its line.
  static nlohmann::json ParseText(const std::string& text, const std::string& name) {
    try {
      return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      long line = 1;
      for (std::size_t i = 0; i < text.size() && i + 1 < e.byte; ++i)
        if (text[i] == '\n') ++line;
      throw ParseError(name, line, std::string("invalid JSON: ") + e.what());
    } catch (const nlohmann::json::exception& e) {
      // json::parse also throws out_of_range for a number beyond double ("1e1024").
      throw ParseError(name, 0, std::string("invalid JSON: ") + e.what());
    }
  }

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
