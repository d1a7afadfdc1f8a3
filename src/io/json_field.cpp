// The JSON parse shared by tpg's file readers (json_field.hpp): bounded nesting, UTF-8 named by offset.
#include "json_field.hpp"

namespace tpg::json_io {

// nlohmann's messages start with "[json.exception.parse_error.101] "; the rest is worth showing. Its
// "last read: '...'" quotes the file's bytes: anything outside printable ASCII is shown as \xNN, so a
// message is always valid UTF-8 (Python turns a what() that is not into an empty RuntimeError).
std::string plain(const json::exception& e) {
  std::string s = e.what();
  if (s.rfind("[json.exception.", 0) == 0 && s.find("] ") != std::string::npos) s = s.substr(s.find("] ") + 2);
  std::string out;
  for (const char ch : s) {
    const auto b = static_cast<unsigned char>(ch);
    if (b >= 0x20 && b < 0x7f)
      out += ch;
    else
      out += fmt::format("\\x{:02X}", b);
  }
  return out;
}

// The offset of the first byte that does not belong to a well-formed UTF-8 sequence (RFC 3629: no
// overlong forms, no surrogates, nothing above U+10FFFF), or npos.
std::size_t first_non_utf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto b = static_cast<unsigned char>(s[i]);
    if (b < 0x80) {
      ++i;
      continue;
    }
    std::size_t n = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (b >= 0xC2 && b <= 0xDF) {
      n = 1;
    } else if (b >= 0xE0 && b <= 0xEF) {
      n = 2;
      if (b == 0xE0) lo = 0xA0;
      if (b == 0xED) hi = 0x9F;
    } else if (b >= 0xF0 && b <= 0xF4) {
      n = 3;
      if (b == 0xF0) lo = 0x90;
      if (b == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    for (std::size_t k = 1; k <= n; ++k) {
      if (i + k >= s.size()) return i;
      const auto c = static_cast<unsigned char>(s[i + k]);
      if (k == 1 ? (c < lo || c > hi) : (c < 0x80 || c > 0xBF)) return i;
    }
    i += n + 1;
  }
  return std::string_view::npos;
}

// JSON has no infinities: non-finite values are written as the strings "inf", "-inf", "nan".
json number(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

namespace {

// Deeper nesting than any tpg file has is refused while parsing (nlohmann's dump and the checks here
// recurse, and a file of a million '[' must not exhaust the stack).
constexpr int kMaxJsonDepth = 32;

// nlohmann's DOM parser with the nesting checked at every value, key and container start, as a parse
// callback would (`open` is the callback's depth). Not a callback: nlohmann's callback parser rescans
// the enclosing array at the end of every object, so a team of n learners took n^2 / 2 steps (issue 31).
// json_sax_dom_parser is nlohmann's own DOM builder (detail namespace; nlohmann-json3-dev 3.11.2 in Debian 12),
// the one json::parse uses without a callback.
struct DepthLimitedParser : nlohmann::detail::json_sax_dom_parser<json> {
  using Dom = nlohmann::detail::json_sax_dom_parser<json>;
  DepthLimitedParser(json& result, const std::string& file) : Dom(result, true), file(file) {}
  const std::string& file;
  std::size_t open = 0;  // containers open
  void check() const {
    if (open > static_cast<std::size_t>(kMaxJsonDepth))
      throw FileError(fmt::format("{}: not a tpg file: JSON nested deeper than {} levels", file, kMaxJsonDepth));
  }
  bool null() { return check(), Dom::null(); }
  bool boolean(bool v) { return check(), Dom::boolean(v); }
  bool number_integer(json::number_integer_t v) { return check(), Dom::number_integer(v); }
  bool number_unsigned(json::number_unsigned_t v) { return check(), Dom::number_unsigned(v); }
  bool number_float(json::number_float_t v, const json::string_t& s) { return check(), Dom::number_float(v, s); }
  bool string(json::string_t& v) { return check(), Dom::string(v); }
  bool binary(json::binary_t& v) { return check(), Dom::binary(v); }
  bool key(json::string_t& v) { return check(), Dom::key(v); }
  bool start_object(std::size_t n) { return check(), ++open, Dom::start_object(n); }
  bool start_array(std::size_t n) { return check(), ++open, Dom::start_array(n); }
  bool end_object() { return --open, Dom::end_object(); }
  bool end_array() { return --open, Dom::end_array(); }
};

}  // namespace

json parse_json_text(const std::string& text, const std::string& file) {
  try {
    json doc;
    DepthLimitedParser parser(doc, file);
    json::sax_parse(text, &parser);
    return doc;
  } catch (const json::parse_error& e) {
    // JSON is UTF-8 (RFC 8259): a byte that is not is named by its offset, not quoted.
    if (const std::size_t at = first_non_utf8(text); at != std::string_view::npos)
      throw FileError(fmt::format("{}: not valid JSON: byte offset {} holds 0x{:02X}, which is not UTF-8; expected a "
                                  "UTF-8 text file",
                                  file, at, static_cast<unsigned char>(text[at])));
    throw FileError(fmt::format("{}: not valid JSON (truncated or corrupt?): {}", file, plain(e)));
  } catch (const json::exception& e) {  // out_of_range.406: a number beyond the double range
    throw FileError(fmt::format("{}: not valid JSON for tpg: {}", file, plain(e)));
  }
}

}  // namespace tpg::json_io
