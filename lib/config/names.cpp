#include "config/names.hpp"

#include <cctype>

#include "config/schema.hpp"

namespace huauv {

const char* method_name(Method m) {
  for (const auto& [name, val] : config_detail::kMethods.names)
    if (val == m) return name;
  return "?";
}

std::optional<Method> method_from_name(const std::string& name) {
  for (const auto& [n, val] : config_detail::kMethods.names)
    if (name == n) return val;
  return std::nullopt;
}

std::string method_label(Method m) {
  std::string s = method_name(m);
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

const char* medium_profile_name(MediumProfile p) {
  for (const auto& [name, val] : config_detail::kProfiles.names)
    if (val == p) return name;
  return "?";
}

}  // namespace huauv
