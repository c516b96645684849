#include "problems/io/json_input.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

namespace rrb {

std::string printable(const std::string& text) {
  std::string r;
  for (unsigned char c : text) {
    if (c == '\n')
      r += "\\n";
    else if (c == '\r')
      r += "\\r";
    else if (c == '\t')
      r += "\\t";
    else if (c < 0x20 || c == 0x7f) {
      static const char* hex = "0123456789abcdef";
      r += "\\x";
      r += hex[c >> 4];
      r += hex[c & 15];
    } else {
      r += static_cast<char>(c);
    }
  }
  return r;
}

InputError::InputError(std::string file, std::string pointer, std::string expected, std::string found)
    : std::runtime_error(printable(file) + ": " + (pointer.empty() ? std::string("(document)") : printable(pointer)) +
                         ": expected " + printable(expected) + ", found " + printable(found)),
      file_(std::move(file)),
      pointer_(std::move(pointer)) {}

namespace {

// The deepest nesting of arrays and objects in a JSON text (brackets inside strings not counted).
std::size_t nesting_depth(const std::string& text) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (char c : text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

}  // namespace

nlohmann::json parse_json_text(const std::string& text, const std::string& file) {
  if (text.find('\0') != std::string::npos)
    throw InputError(file, "", "a JSON text", "a NUL byte at offset " + std::to_string(text.find('\0')));
  if (const std::size_t d = nesting_depth(text); d > kMaxJsonDepth)
    throw InputError(file, "", "JSON nested at most " + std::to_string(kMaxJsonDepth) + " levels deep",
                     std::to_string(d) + " levels");
  // Duplicate keys: the parser keeps the last silently, which can drop a whole list; refuse them.
  // The callback sees each key with its depth; one set of keys per open object.
  std::vector<std::set<std::string>> keys;
  std::string duplicate;
  const auto check = [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    if (event == E::object_start)
      keys.emplace_back();
    else if (event == E::object_end && !keys.empty())
      keys.pop_back();
    else if (event == E::key && !keys.empty() && !keys.back().insert(parsed.get<std::string>()).second &&
             duplicate.empty())
      duplicate = parsed.get<std::string>();
    (void)depth;
    return true;
  };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text, check);
  } catch (const nlohmann::json::parse_error& e) {
    // The parser's reason names the line and column where it stopped.
    std::string why = e.what();
    if (const auto p = why.find("parse error"); p != std::string::npos) why = why.substr(p);
    throw InputError(file, "", "valid JSON", why);
  } catch (const nlohmann::json::exception& e) {
    // A number too large for a double (1e999) and the like.
    std::string why = e.what();
    if (const auto p = why.find("] "); p != std::string::npos) why = why.substr(p + 2);
    throw InputError(file, "", "valid JSON with finite numbers", why);
  }
  if (!duplicate.empty())
    throw InputError(file, "", "each key once in an object", "the key \"" + duplicate + "\" twice");
  return j;
}

std::string read_input_file(const std::string& file) {
  struct stat st {};
  if (stat(file.c_str(), &st) != 0)
    throw InputError(file, "", "a readable file", std::string("none (") + std::strerror(errno) + ")");
  if (!S_ISREG(st.st_mode))
    throw InputError(file, "", "a regular file",
                     S_ISDIR(st.st_mode) ? "a folder" : "a special file (device, FIFO or socket)");
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxInputBytes)
    throw InputError(file, "", "a file of at most " + std::to_string(kMaxInputBytes >> 20) + " MiB",
                     std::to_string(static_cast<std::uintmax_t>(st.st_size) >> 20) + " MiB");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "", "a readable file", "none (cannot open it)");
  std::string text;
  text.resize(static_cast<std::size_t>(st.st_size));
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw InputError(file, "", "a readable file", "a read error");
  return text;
}

nlohmann::json read_json_file(const std::string& file) { return parse_json_text(read_input_file(file), file); }

std::string describe_json(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::boolean:
      return std::string("the boolean ") + (v.get<bool>() ? "true" : "false");
    case nlohmann::json::value_t::string: {
      std::string s = v.get<std::string>();
      if (s.size() > 40) s = s.substr(0, 40) + "...";
      return "the string \"" + s + "\"";
    }
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float:
      return "the number " + v.dump();
    case nlohmann::json::value_t::array:
      return "an array of " + std::to_string(v.size());
    case nlohmann::json::value_t::object:
      return "an object";
    default:
      return "a value of another type";
  }
}

JsonField::JsonField(const nlohmann::json& value, std::string file, std::string pointer)
    : value_(&value), file_(std::move(file)), pointer_(std::move(pointer)) {}

namespace {
// JSON pointer escaping (RFC 6901).
std::string escape(const std::string& key) {
  std::string r;
  for (char ch : key) {
    if (ch == '~')
      r += "~0";
    else if (ch == '/')
      r += "~1";
    else
      r += ch;
  }
  return r;
}
}  // namespace

bool JsonField::has(const char* key) const { return value_->is_object() && value_->contains(key); }

JsonField JsonField::at(const char* key) const {
  if (!value_->is_object()) fail("an object");
  const auto it = value_->find(key);
  if (it == value_->end()) throw InputError(file_, pointer_ + "/" + escape(key), "this required field", "nothing");
  return {*it, file_, pointer_ + "/" + escape(key)};
}

std::optional<JsonField> JsonField::find(const char* key) const {
  if (!value_->is_object()) fail("an object");
  if (!value_->contains(key)) return std::nullopt;
  return at(key);
}

JsonField JsonField::at(std::size_t index) const {
  if (!value_->is_array()) fail("an array");
  if (index >= value_->size())
    throw InputError(file_, pointer_ + "/" + std::to_string(index), "an element", "the array too short");
  return {(*value_)[index], file_, pointer_ + "/" + std::to_string(index)};
}

std::size_t JsonField::size() const {
  if (!value_->is_array()) fail("an array");
  return value_->size();
}

void JsonField::only_keys(std::initializer_list<const char*> allowed) const {
  if (!value_->is_object()) fail("an object");
  for (const auto& [key, v] : value_->items()) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw InputError(file_, pointer_ + "/" + escape(key), "one of the fields " + list, "an unknown field");
    }
  }
}

double JsonField::number() const {
  if (!value_->is_number()) fail("a number");
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail("a finite number");
  return v;
}

double JsonField::positive() const {
  const double v = number();
  if (!(v > 0.0)) fail("a positive number");
  return v;
}

double JsonField::non_negative() const {
  const double v = number();
  if (!(v >= 0.0)) fail("a number >= 0");
  return v;
}

int JsonField::integer(int min, int max) const {
  if (!value_->is_number_integer() && !value_->is_number_unsigned())
    fail("an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  const auto v = value_->get<long long>();
  if (v < min || v > max) fail("an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return static_cast<int>(v);
}

bool JsonField::boolean() const {
  if (!value_->is_boolean()) fail("true or false");
  return value_->get<bool>();
}

std::string JsonField::string() const {
  if (!value_->is_string()) fail("a string");
  return value_->get<std::string>();
}

std::vector<double> JsonField::numbers() const {
  if (!value_->is_array() || value_->empty()) fail("a non-empty array of numbers");
  std::vector<double> r;
  for (std::size_t i = 0; i < value_->size(); ++i) r.push_back(at(i).number());
  return r;
}

Eigen::VectorXd JsonField::vector(int length) const {
  if (length >= 0 && (!value_->is_array() || static_cast<int>(value_->size()) != length))
    fail("an array of " + std::to_string(length) + " numbers");
  const std::vector<double> v = numbers();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

void JsonField::fail(const std::string& expected) const { fail(expected, describe_json(*value_)); }

void JsonField::fail(const std::string& expected, const std::string& found) const {
  throw InputError(file_, pointer_, expected, found);
}

}  // namespace rrb
