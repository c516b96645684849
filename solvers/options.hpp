// Options by name for a method's Options struct.
//
// A method's Options struct initialises every field where it is declared and lists its fields once
// in a static `declare(OptionBinder<Options>&)`; that one list gives parsing from "k=v" text, range
// checks with clear messages, the JSON record of every value (defaults included), and the
// documentation printed by `rrbench list`. Cross-field checks go in an optional
// `static std::string validate(const Options&)` that returns the reason for a bad combination.
#pragma once

#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace rrb {

// An option value was not acceptable: `expected` and `found` are for the user.
class OptionError : public std::runtime_error {
 public:
  OptionError(std::string option, std::string expected, std::string found);
  const std::string& option() const { return option_; }
  const std::string& expected() const { return expected_; }
  const std::string& found() const { return found_; }

 private:
  std::string option_, expected_, found_;
};

// Interval of accepted numbers; open or closed at each end.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;

  static Range any() { return {}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
  static Range open(double lo, double hi) { return {lo, hi, true, true}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range open_closed(double lo, double hi) { return {lo, hi, true, false}; }
  bool contains(double v) const;
  std::string describe() const;  // "(0, 1)", "> 0", "any"
};

// Documentation of one option, for `rrbench list` and the README.
struct OptionDoc {
  std::string name, type, default_value, accepted, doc;
};

using OptionText = std::map<std::string, std::string>;  // name -> value as written

// Name <-> value table of an enum-like option, in the order `rrbench list` shows the names.
template <class E>
using ChoiceTable = std::vector<std::pair<std::string, E>>;

// The name of `value` in `table` (every value of an option's enum must be in its table).
template <class E>
const std::string& choice_name(const ChoiceTable<E>& table, E value) {
  for (const auto& entry : table)
    if (entry.second == value) return entry.first;
  throw std::logic_error("an enum value missing from its option table");
}

// The value named `text` in `table`; an unknown name is an OptionError listing the valid ones.
template <class E>
E parse_choice(const ChoiceTable<E>& table, const std::string& text, const std::string& option,
               const std::string& accepted) {
  for (const auto& [name, value] : table)
    if (name == text) return value;
  throw OptionError(option, "one of " + accepted, text);
}

namespace detail {
// Whole-text numbers: "0.5x" or "" is an OptionError naming the option.
double parse_real_text(const std::string& name, const std::string& text, const std::string& range);
long long parse_integer_text(const std::string& name, const std::string& text, const std::string& accepted);
}  // namespace detail

template <class O>
class OptionBinder {
 public:
  void real(const char* name, double O::*field, const char* doc, Range range = Range::any()) {
    add(
        name, "real", range.describe(), doc,
        [field, range, n = std::string(name)](O& o, const std::string& text) {
          const double v = detail::parse_real_text(n, text, range.describe());
          if (!range.contains(v)) throw OptionError(n, "a number " + range.describe(), text);
          o.*field = v;
        },
        [field](const O& o) { return nlohmann::json(o.*field); });
  }
  void integer(const char* name, int O::*field, const char* doc, int lo, int hi) {
    const std::string accepted = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    add(
        name, "integer", accepted, doc,
        [field, lo, hi, accepted, n = std::string(name)](O& o, const std::string& text) {
          const long long v = detail::parse_integer_text(n, text, accepted);
          if (v < lo || v > hi) throw OptionError(n, "an integer in " + accepted, text);
          o.*field = static_cast<int>(v);
        },
        [field](const O& o) { return nlohmann::json(o.*field); });
  }
  void boolean(const char* name, bool O::*field, const char* doc) {
    add(
        name, "bool", "true or false", doc,
        [field, n = std::string(name)](O& o, const std::string& text) {
          if (text == "true" || text == "1")
            o.*field = true;
          else if (text == "false" || text == "0")
            o.*field = false;
          else
            throw OptionError(n, "true or false", text);
        },
        [field](const O& o) { return nlohmann::json(o.*field); });
  }
  // An enum field named by a table {{"name", E::value}, ...}: the text is matched once, at parse
  // time (an unknown name lists the valid ones), and the JSON record is the value's name.
  template <class E>
  requires std::is_enum_v<E>
  void choice(const char* name, E O::*field, const char* doc, ChoiceTable<E> table) {
    std::string accepted;
    for (const auto& [text, value] : table) accepted += (accepted.empty() ? "" : " | ") + text;
    add(
        name, "choice", accepted, doc,
        [field, table, accepted, n = std::string(name)](O& o, const std::string& text) {
          o.*field = parse_choice(table, text, n, accepted);
        },
        [field, table](const O& o) { return nlohmann::json(choice_name(table, o.*field)); });
  }
  // A string field with a fixed set of values (for a value that is itself a name, e.g. a method's).
  void choice(const char* name, std::string O::*field, const char* doc, std::vector<std::string> choices) {
    std::string accepted;
    for (const auto& c : choices) accepted += (accepted.empty() ? "" : " | ") + c;
    add(
        name, "choice", accepted, doc,
        [field, choices, accepted, n = std::string(name)](O& o, const std::string& text) {
          for (const auto& c : choices)
            if (c == text) {
              o.*field = text;
              return;
            }
          throw OptionError(n, "one of " + accepted, text);
        },
        [field](const O& o) { return nlohmann::json(o.*field); });
  }

  // Applies `text` over the defaults; unknown names and bad values throw OptionError.
  O parse(const OptionText& text) const {
    O o{};
    for (const auto& [name, value] : text) {
      const auto it = index_.find(name);
      if (it == index_.end()) throw OptionError(name, "one of the options " + names(), "an unknown option");
      entries_[it->second].set(o, value);
    }
    if constexpr (requires { O::validate(o); }) {
      if (std::string why = O::validate(o); !why.empty()) throw OptionError("(combination)", why, "otherwise");
    }
    return o;
  }
  nlohmann::json to_json(const O& o) const {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& e : entries_) j[e.doc.name] = e.get(o);
    return j;
  }
  std::vector<OptionDoc> docs() const {
    const O defaults{};
    std::vector<OptionDoc> d;
    for (const auto& e : entries_) {
      OptionDoc od = e.doc;
      od.default_value = e.get(defaults).dump();
      d.push_back(od);
    }
    return d;
  }

 private:
  struct Entry {
    OptionDoc doc;
    std::function<void(O&, const std::string&)> set;
    std::function<nlohmann::json(const O&)> get;
  };
  void add(const char* name, const char* type, std::string accepted, const char* doc,
           std::function<void(O&, const std::string&)> set, std::function<nlohmann::json(const O&)> get) {
    index_[name] = entries_.size();
    entries_.push_back({{name, type, "", std::move(accepted), doc}, std::move(set), std::move(get)});
  }
  std::string names() const {
    std::string s;
    for (const auto& e : entries_) s += (s.empty() ? "" : ", ") + e.doc.name;
    return s.empty() ? "(none)" : s;
  }
  std::vector<Entry> entries_;
  std::map<std::string, std::size_t> index_;
};

// Splits "name:k=v,k2=v2" into the name and its options; throws OptionError on a malformed item.
std::pair<std::string, OptionText> split_method_spec(const std::string& spec);

}  // namespace rrb
