#include "json_document.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"
#include "hhpso/limits.hpp"

namespace hhpso::detail {
namespace {

using Json = nlohmann::json;

/// The documents are UTF-8 JSON: reject what is not UTF-8 text up front, with the
/// offset, so that no error message quotes undecodable bytes.
void check_text_encoding(const std::string& text, const std::string& what) {
  const auto* b = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  if (n >= 2 && ((b[0] == 0xFF && b[1] == 0xFE) || (b[0] == 0xFE && b[1] == 0xFF)))
    throw InvalidInput(what + " is UTF-16 or UTF-32 (byte-order mark); it must be UTF-8 JSON");
  auto bad = [&](std::size_t i, const char* problem) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", b[i]);
    throw InvalidInput(what + " is not UTF-8 JSON text: " + std::string(problem) + " " + hex + " at byte " +
                       std::to_string(i));
  };
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = b[i];
    if (c == 0) bad(i, "NUL byte");
    if (c < 0x80) {
      ++i;
      continue;
    }
    // Well-formed UTF-8 (RFC 3629): no overlongs, no surrogates, nothing above U+10FFFF.
    std::size_t len;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c == 0xE0) len = 3, lo = 0xA0;
    else if (c >= 0xE1 && c <= 0xEC) len = 3;
    else if (c == 0xED) len = 3, hi = 0x9F;
    else if (c >= 0xEE && c <= 0xEF) len = 3;
    else if (c == 0xF0) len = 4, lo = 0x90;
    else if (c >= 0xF1 && c <= 0xF3) len = 4;
    else if (c == 0xF4) len = 4, hi = 0x8F;
    else bad(i, "invalid byte");
    if (i + len > n) bad(i, "truncated sequence");
    if (b[i + 1] < lo || b[i + 1] > hi) bad(i + 1, "invalid byte");
    for (std::size_t k = 2; k < len; ++k)
      if (b[i + k] < 0x80 || b[i + k] > 0xBF) bad(i + k, "invalid byte");
    i += len;
  }
}

/// Builds the document like nlohmann's own DOM parser but records where parsing failed
/// (syntax errors, NaN/Infinity tokens, numbers that overflow to infinity) instead of
/// throwing, and stops at the document limits (Limits: nesting depth, items of one array,
/// values in all) before the document can exhaust the stack or the memory.
struct SaxBuilder : nlohmann::detail::json_sax_dom_parser<Json> {
  using Base = nlohmann::detail::json_sax_dom_parser<Json>;
  SaxBuilder(Json& root, std::size_t max_items) : Base(root, false), max_items_(max_items) {}

  template <class Exception>
  bool parse_error(std::size_t pos, const std::string& /*token*/, const Exception& ex) {
    failed = true;
    position = pos;
    // nlohmann's message carries the line and column; drop its "[json.exception...] " prefix.
    message = ex.what();
    const auto cut = message.find("] ");
    if (cut != std::string::npos) message = message.substr(cut + 2);
    return false;
  }

  bool null() { return value() && Base::null(); }
  bool boolean(bool v) { return value() && Base::boolean(v); }
  bool number_integer(number_integer_t v) { return value() && Base::number_integer(v); }
  bool number_unsigned(number_unsigned_t v) { return value() && Base::number_unsigned(v); }
  bool number_float(number_float_t v, const string_t& s) { return value() && Base::number_float(v, s); }
  bool string(string_t& v) { return value() && Base::string(v); }
  bool binary(binary_t& v) { return value() && Base::binary(v); }
  bool start_object(std::size_t n) { return open(false) && Base::start_object(n); }
  bool start_array(std::size_t n) { return open(true) && Base::start_array(n); }
  bool key(string_t& k) {
    if (!frames.empty()) frames.back().key = k;
    return Base::key(k);
  }
  bool end_object() {
    frames.pop_back();
    return Base::end_object();
  }
  bool end_array() {
    frames.pop_back();
    return Base::end_array();
  }

  /// The field path of the value being read, for the limit errors.
  std::string path() const {
    std::string out;
    for (const Frame& f : frames) {
      if (f.array) out += "[" + std::to_string(f.items == 0 ? 0 : f.items - 1) + "]";
      else if (!f.key.empty()) out += (out.empty() ? "" : ".") + f.key;
    }
    return out;
  }

  bool failed = false, limit = false;
  std::size_t position = 0;
  std::string message;

 private:
  struct Frame {
    bool array;
    std::size_t items;
    std::string key;
  };
  bool stop(const std::string& what) {
    limit = true;
    message = what;
    return false;
  }
  /// One more value: counts against the total and against its array's item limit.
  bool value() {
    if (++values > Limits::kMaxJsonValues)
      return stop("holds more than " + std::to_string(Limits::kMaxJsonValues) + " values (the limit)");
    if (!frames.empty() && frames.back().array && ++frames.back().items > max_items_) {
      const std::string p = path();
      return stop((p.empty() ? std::string("a list") : p.substr(0, p.rfind('['))) + " holds more than " +
                  std::to_string(max_items_) + " items (the limit)");
    }
    return true;
  }
  bool open(bool array) {
    if (!value()) return false;
    if (frames.size() >= static_cast<std::size_t>(Limits::kMaxJsonDepth))
      return stop("nests objects and lists more than " + std::to_string(Limits::kMaxJsonDepth) +
                  " deep (the limit) at " + path());
    frames.push_back({array, 0, ""});
    return true;
  }
  std::size_t max_items_;
  std::size_t values = 0;
  std::vector<Frame> frames;
};

/// The field path ("radars[0].range") of the value being read at byte `end` of `text`, so
/// that a parse error names its field like every other error does.
std::string path_at(const std::string& text, std::size_t end) {
  struct Frame {
    bool object;
    bool expecting_key;
    std::string key;
    std::size_t index;
  };
  std::vector<Frame> stack;
  end = std::min(end, text.size());
  for (std::size_t i = 0; i < end; ++i) {
    const char c = text[i];
    if (c == '"') {
      std::string s;
      for (++i; i < end && text[i] != '"'; ++i) {
        if (text[i] == '\\' && i + 1 < end) ++i;
        s += text[i];
      }
      if (!stack.empty() && stack.back().object && stack.back().expecting_key) stack.back().key = s;
    } else if (c == '{') {
      stack.push_back({true, true, "", 0});
    } else if (c == '[') {
      stack.push_back({false, false, "", 0});
    } else if ((c == '}' || c == ']') && !stack.empty()) {
      stack.pop_back();
    } else if (c == ',' && !stack.empty()) {
      if (stack.back().object) {
        stack.back().expecting_key = true;
        stack.back().key.clear();
      } else {
        ++stack.back().index;
      }
    } else if (c == ':' && !stack.empty()) {
      stack.back().expecting_key = false;
    }
  }
  std::string path;
  for (const Frame& f : stack) {
    if (f.object) {
      if (f.key.empty()) break;
      path += (path.empty() ? "" : ".") + f.key;
    } else {
      path += "[" + std::to_string(f.index) + "]";
    }
  }
  return path;
}

}  // namespace

/// `message` with control characters shown as \uXXXX: an error quoting the input (a key,
/// a token) stays on one line.
Json parse_json_document(const std::string& text, const std::string& what, std::size_t max_list_items) {
  if (text.size() > Limits::kMaxDocumentBytes)
    throw InvalidInput(what + " is " + std::to_string(text.size()) + " bytes, more than the limit " +
                       std::to_string(Limits::kMaxDocumentBytes));
  check_text_encoding(text, what);
  Json doc;
  SaxBuilder sax(doc, max_list_items);
  if (!Json::sax_parse(text, &sax) || sax.failed || sax.limit) {
    if (sax.limit) throw InvalidInput(what + " " + sax.message);
    const std::string field = path_at(text, sax.position);
    throw InvalidInput("malformed JSON" + (field.empty() ? std::string() : " at " + field) + ": " + sax.message);
  }
  return doc;
}

std::string read_document_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InvalidInput("cannot read " + what + " '" + printable(path) + "'");
  if (!std::filesystem::is_regular_file(status))
    throw InvalidInput(printable(path) + ": " + what + " is not a regular file (a FIFO or a device is never read)");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InvalidInput("cannot read " + what + " '" + printable(path) + "'");
  const std::streamoff size = in.tellg();
  if (size > static_cast<std::streamoff>(Limits::kMaxDocumentBytes))
    throw InvalidInput(printable(path) + ": " + what + " is " + std::to_string(size) + " bytes, more than the limit " +
                       std::to_string(Limits::kMaxDocumentBytes));
  in.seekg(0);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void JsonNode::fail(const std::string& what) const {
  throw InvalidInput((path_.empty() ? document_ : path_) + " " + what);
}

JsonNode JsonNode::child(const std::string& key) {
  used_.insert(key);
  if (!value_.contains(key)) throw InvalidInput(join(key) + " is required");
  return JsonNode(value_.at(key), join(key), document_);
}

JsonNode JsonNode::item(std::size_t i) const {
  return JsonNode(value_.at(i), path_ + "[" + std::to_string(i) + "]", document_);
}

void JsonNode::expect_object() const {
  if (!value_.is_object()) fail("must be an object, got " + type_name());
}

std::size_t JsonNode::expect_array(std::size_t min_size) const {
  if (!value_.is_array()) fail("must be a list, got " + type_name());
  if (value_.size() < min_size)
    fail("must hold at least " + std::to_string(min_size) + " items, got " + std::to_string(value_.size()));
  return value_.size();
}

double JsonNode::number() const {
  if (!value_.is_number()) fail("must be a number, got " + type_name());
  const double v = value_.get<double>();
  if (!std::isfinite(v)) fail("must be finite, got " + num(v));
  return v;
}

double JsonNode::number(const std::string& key, double fallback) {
  return has(key) ? child(key).number() : (used_.insert(key), fallback);
}

double JsonNode::positive(const std::string& key, double fallback) {
  const double v = number(key, fallback);
  if (!(v > 0)) throw InvalidInput(join(key) + " must be > 0, got " + num(v));
  return v;
}

std::string JsonNode::text() const {
  if (!value_.is_string()) fail("must be a string, got " + type_name());
  return value_.get<std::string>();
}

std::uint64_t JsonNode::unsigned_integer() const {
  if (!value_.is_number_integer() ||
      (value_.is_number_integer() && !value_.is_number_unsigned() && value_.get<long long>() < 0))
    fail("must be a non-negative integer, got " + value_.dump());
  return value_.get<std::uint64_t>();
}

std::vector<double> JsonNode::numbers(std::size_t min_size, std::size_t max_size) const {
  const std::size_t n = expect_array();
  if (n < min_size || n > max_size)
    fail(min_size == max_size ? "must hold " + std::to_string(min_size) + " numbers, got " + std::to_string(n)
                              : "must hold " + std::to_string(min_size) + " to " + std::to_string(max_size) +
                                    " numbers, got " + std::to_string(n));
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(item(i).number());
  return out;
}

double JsonNode::angle(const std::string& key, double fallback) {
  constexpr double kDeg = M_PI / 180.0;
  const bool rad = has(key), deg = has(key + "_deg");
  if (rad && deg) throw InvalidInput(path_ + " gives both " + key + " and " + key + "_deg");
  if (deg) return child(key + "_deg").number() * kDeg;
  used_.insert(key + "_deg");
  return number(key, fallback);
}

void JsonNode::finish() const {
  for (auto it = value_.begin(); it != value_.end(); ++it)
    if (!used_.count(it.key())) {
      asked_.insert(used_.begin(), used_.end());
      throw InvalidInput(join(it.key()) + " is not a known key" + detail::did_you_mean(it.key(), asked_));
    }
}

}  // namespace hhpso::detail
