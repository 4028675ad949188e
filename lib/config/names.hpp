// The names of the config's enums as configs, files and messages write them: the one home of
// the method <-> name conversions (the table is config/schema.hpp's kMethods).
#pragma once
#include <optional>
#include <string>

#include "config/params.hpp"

namespace huauv {

const char* method_name(Method m);  // "lee", "ddpg", "sac", "td3"; "?" for no method
// The method a name stands for, or nothing for a name that is no method.
std::optional<Method> method_from_name(const std::string& name);
// As tables label a method: "LEE", "DDPG", "SAC", "TD3".
std::string method_label(Method m);
const char* medium_profile_name(MediumProfile p);

}  // namespace huauv
