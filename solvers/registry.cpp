#include <algorithm>
#include <stdexcept>

#include "solvers/method.hpp"

namespace rrb {

std::string_view to_string(MethodFamily f) {
  switch (f) {
    case MethodFamily::paper:
      return "paper";
    case MethodFamily::hollerbach_suh:
      return "hollerbach-suh";
    case MethodFamily::optimisation:
      return "optimisation";
    case MethodFamily::other:
      return "other";
  }
  return "other";
}

UnknownMethodError::UnknownMethodError(std::string name, std::string known)
    : std::invalid_argument("unknown method \"" + name + "\" (known: " + known + ")"),
      name_(std::move(name)),
      known_(std::move(known)) {}

void MethodRegistry::add(MethodInfo info, Factory make) {
  if (contains(info.name)) throw std::logic_error("method registered twice: " + info.name);
  entries_.push_back({std::move(info), std::move(make)});
}

std::vector<MethodInfo> MethodRegistry::list() const {
  std::vector<MethodInfo> v;
  for (const auto& e : entries_) v.push_back(e.info);
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return v;
}

bool MethodRegistry::contains(const std::string& name) const {
  return std::any_of(entries_.begin(), entries_.end(), [&](const auto& e) { return e.info.name == name; });
}

MadeMethod MethodRegistry::make(const std::string& name, const OptionText& options) const {
  for (const auto& e : entries_)
    if (e.info.name == name) return e.make(options);
  std::string list;
  for (const auto& m : this->list()) list += (list.empty() ? "" : ", ") + m.name;
  throw UnknownMethodError(name, list);
}

MethodRegistry& method_registry() {
  static MethodRegistry r;  // constructed on first use, so registrations from any file are safe
  return r;
}

}  // namespace rrb
