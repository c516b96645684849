// Reading JSON input with errors that name the file, the field (as a JSON pointer), what was
// expected and what was found. Used by every loader (problems, suites).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

namespace rrb {

// Text safe to show on one terminal line: newlines, tabs and other control characters (an escape
// sequence, say) as \n, \t, \xNN.
std::string printable(const std::string& text);

// Bad input. what() is one line: "FILE: POINTER: expected X, found Y", every part printable(); the
// parts come from files other people wrote.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string pointer, std::string expected, std::string found);
  const std::string& file() const { return file_; }
  const std::string& pointer() const { return pointer_; }

 private:
  std::string file_, pointer_;
};

// Bounds on what a read file may be: its size, and how deep its arrays and objects nest (nesting
// deeper than this overflows the stack of whatever walks the document recursively).
inline constexpr std::uintmax_t kMaxInputBytes = 256ull << 20;
inline constexpr std::size_t kMaxJsonDepth = 64;

// The bytes of an input file: at most kMaxInputBytes of a regular file. Anything else (a FIFO, a
// device, a folder) or a larger file is refused before it is read, so /dev/zero or a pipe cannot
// hang or exhaust memory. Throws InputError naming the file.
std::string read_input_file(const std::string& file);

// Reads a whole file as JSON. A missing, unreadable or malformed file is an InputError, and so is a
// file that is not a regular file, is larger than kMaxInputBytes, nests deeper than kMaxJsonDepth,
// holds a NUL byte, bytes after the document, or an object with a key twice.
nlohmann::json read_json_file(const std::string& file);
// The same checks on a text already in memory; `file` names it in errors.
nlohmann::json parse_json_text(const std::string& text, const std::string& file);

// A view of one JSON value with its location, for reading with checked types.
class JsonField {
 public:
  JsonField(const nlohmann::json& value, std::string file, std::string pointer = "");

  const nlohmann::json& json() const { return *value_; }
  const std::string& file() const { return file_; }
  const std::string& pointer() const { return pointer_; }

  bool has(const char* key) const;
  JsonField at(const char* key) const;                   // required member of an object
  std::optional<JsonField> find(const char* key) const;  // optional member
  JsonField at(std::size_t index) const;                 // element of an array
  std::size_t size() const;                              // array length (the value must be an array)
  // Rejects members other than `allowed`, so a misspelt field is not silently ignored.
  void only_keys(std::initializer_list<const char*> allowed) const;

  double number() const;        // finite number
  double positive() const;      // finite, > 0
  double non_negative() const;  // finite, >= 0
  int integer(int min, int max) const;
  bool boolean() const;
  std::string string() const;
  // Array of finite numbers; `length` < 0 accepts any non-empty length.
  Eigen::VectorXd vector(int length = -1) const;
  std::vector<double> numbers() const;  // non-empty array of finite numbers

  [[noreturn]] void fail(const std::string& expected) const;  // "found" is the value itself
  [[noreturn]] void fail(const std::string& expected, const std::string& found) const;

 private:
  const nlohmann::json* value_;
  std::string file_, pointer_;
};

// Short description of a JSON value for error messages ("the string \"abc\"", "an array of 2").
std::string describe_json(const nlohmann::json& v);

}  // namespace rrb
