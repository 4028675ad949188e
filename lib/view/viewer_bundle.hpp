// The page's code: viewer/ bundled by esbuild at build time (viewer/build.mjs) and compiled in
// as the generated viewer_bundle.cpp, so that `huauv view` needs no node at run time.
#pragma once
#include <string_view>

namespace huauv::view {

// The bundled script; empty when the build had no node or no viewer/node_modules.
std::string_view viewer_bundle();
// Why viewer_bundle() is empty (e.g. "viewer/node_modules missing: run npm ci in viewer/").
const char* viewer_bundle_missing_reason();

}  // namespace huauv::view
