#pragma once
// Internal to the readers and writers of tpg's JSON files (io: agent files, checkpoints; eval: the
// evaluation jobs and results of the MPI wire's JSON form): a JSON value with the place it sits in its
// file, so every message names the file and the field, and the parse that bounds nesting and names
// bytes that are not UTF-8. Not installed: nlohmann stays out of the public headers.

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "tpg/io/files.hpp"

namespace tpg::json_io {

using nlohmann::json;

// A JSON value and where it sits in its file, so that every message names the file and the field
// ("checkpoint.json: field 'teams[3].id' = -1 is out of range; ...") instead of nlohmann's own text.
// Integers are read only from JSON integers and range-checked before any cast: a float such as
// 4294967296.0 or 1.1e74 where an integer belongs is refused, never converted.
struct Field {
  const json& v;
  const std::string& file;
  std::string path;

  [[noreturn]] void fail(std::string_view what) const {
    throw FileError(fmt::format("{}: field '{}' {}", file, path, what));
  }
  std::string shown() const {
    std::string s = v.dump();
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return s;
  }
  [[noreturn]] void wrong_type(std::string_view expect) const {
    fail(fmt::format("= {} has the wrong type; expected {}", shown(), expect));
  }
  [[noreturn]] void out_of_range(std::string_view expect) const {
    fail(fmt::format("= {} is out of range; expected {}", shown(), expect));
  }
  std::string child(std::string_view key) const { return path.empty() ? std::string(key) : path + "." + std::string(key); }

  bool has(std::string_view key) const { return v.is_object() && v.contains(key); }
  Field at(std::string_view key) const {
    if (!v.is_object()) wrong_type("an object");
    const auto it = v.find(key);
    if (it == v.end()) throw FileError(fmt::format("{}: field '{}' is missing", file, child(key)));
    return {*it, file, child(key)};
  }
  Field operator[](std::size_t i) const { return {v[i], file, fmt::format("{}[{}]", path, i)}; }
  /// The array's elements; `n` (if set) is the exact size required.
  std::size_t array(std::string_view expect, std::optional<std::size_t> n = std::nullopt) const {
    if (!v.is_array() || (n && v.size() != *n)) wrong_type(expect);
    return v.size();
  }
  std::uint64_t integer(std::uint64_t lo, std::uint64_t hi) const {
    const std::string expect = fmt::format("an integer in [{}, {}]", lo, hi);
    if (v.is_number_unsigned()) {
      const auto u = v.get<std::uint64_t>();
      if (u < lo || u > hi) out_of_range(expect);
      return u;
    }
    if (v.is_number_integer()) out_of_range(expect);  // nlohmann stores only negative values as signed
    wrong_type(expect);
  }
  std::uint32_t u32(std::uint32_t lo = 0, std::uint32_t hi = std::numeric_limits<std::uint32_t>::max()) const {
    return static_cast<std::uint32_t>(integer(lo, hi));
  }
  std::uint64_t u64() const { return integer(0, std::numeric_limits<std::uint64_t>::max()); }
  std::int64_t i64(std::int64_t lo, std::int64_t hi) const {
    const std::string expect = fmt::format("an integer in [{}, {}]", lo, hi);
    if (v.is_number_unsigned()) {
      const auto u = v.get<std::uint64_t>();
      if (hi < 0 || u > static_cast<std::uint64_t>(hi)) out_of_range(expect);
      return static_cast<std::int64_t>(u);
    }
    if (v.is_number_integer()) {
      const auto i = v.get<std::int64_t>();
      if (i < lo || i > hi) out_of_range(expect);
      return i;
    }
    wrong_type(expect);
  }
  bool boolean() const {
    if (!v.is_boolean()) wrong_type("true or false");
    return v.get<bool>();
  }
  std::string string() const {
    if (!v.is_string()) wrong_type("a string");
    return v.get<std::string>();
  }
  // JSON has no infinities: non-finite values are the strings "inf", "-inf", "nan".
  double number() const {
    if (v.is_number()) return v.get<double>();
    if (v.is_string()) {
      const std::string& s = v.get_ref<const std::string&>();
      if (s == "inf") return std::numeric_limits<double>::infinity();
      if (s == "-inf") return -std::numeric_limits<double>::infinity();
      if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    }
    wrong_type("a number or \"inf\"/\"-inf\"/\"nan\"");
  }
};

/// nlohmann's message without its "[json.exception...] " prefix, bytes outside printable ASCII as \xNN.
std::string plain(const json::exception& e);
/// The offset of the first byte that is not part of well-formed UTF-8, or npos.
std::size_t first_non_utf8(std::string_view s);
/// A double as JSON: non-finite values as the strings "inf", "-inf", "nan".
json number(double v);
/// Parses `text` (named `file` in messages), refusing nesting deeper than kMaxJsonDepth.
json parse_json_text(const std::string& text, const std::string& file);

}  // namespace tpg::json_io
