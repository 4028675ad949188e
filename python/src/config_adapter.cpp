#include <filesystem>

#include "binding.hpp"
#include "config/config.hpp"

namespace huauv::py_binding {

namespace {
bool looks_like_path(const std::string& s) {
  if (s.find('\n') != std::string::npos) return false;
  const auto ends = [&](const char* suffix) {
    const std::string x(suffix);
    return s.size() >= x.size() && s.compare(s.size() - x.size(), x.size(), x) == 0;
  };
  return ends(".yaml") || ends(".yml") || std::filesystem::is_regular_file(s);
}
}  // namespace

PyConfig load_experiment(const py::object& config, const std::vector<ConfigOverride>& overrides) {
  if (py::isinstance<py::dict>(config)) {
    // JSON is YAML, and json.dumps writes floats round-trip exactly; numpy scalars and arrays
    // go through tolist().
    const py::cpp_function plain([](py::object o) -> py::object {
      if (py::hasattr(o, "tolist")) return o.attr("tolist")();
      throw py::type_error("config dict: " + std::string(py::str(py::type::of(o).attr("__name__"))) +
                           " is not a YAML value");
    });
    const std::string text =
        py::module_::import("json").attr("dumps")(config, py::arg("default") = plain).cast<std::string>();
    return {parse_config(text, "<dict>", ".", overrides), "<dict>"};
  }
  std::string s;
  bool path = false;
  if (py::hasattr(config, "__fspath__")) {
    s = py::module_::import("os").attr("fspath")(config).cast<std::string>();
    path = true;
  } else if (py::isinstance<py::str>(config)) {
    s = config.cast<std::string>();
    if (s == "default" || s == "quick") return {resolve_config(s, overrides).cfg, "<" + s + ">"};
    path = looks_like_path(s);
  } else {
    throw py::type_error("config must be a path, a YAML string or a dict, not " +
                         std::string(py::str(py::type::of(config).attr("__name__"))));
  }
  if (path) return {resolve_config(s, overrides).cfg, s};
  return {parse_config(s, "<string>", ".", overrides), "<string>"};
}

}  // namespace huauv::py_binding
