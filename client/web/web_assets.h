// The web map's page (client/web/*.html, *.js, *.css), compiled into `fleetslam` at build time by
// cmake/embed_files.cmake: `fleetslam web` serves it without any file beside the binary.
#pragma once

#include <string_view>
#include <vector>

namespace fleetslam::web {

struct WebAsset {
  std::string_view path;          // "/index.html"
  std::string_view content_type;  // "text/html; charset=utf-8"
  std::string_view body;
};

// Every embedded file (generated source).
const std::vector<WebAsset>& WebAssets();
// The asset served at `path` ("/" is "/index.html"), or nullptr.
const WebAsset* FindWebAsset(std::string_view path);

}  // namespace fleetslam::web
