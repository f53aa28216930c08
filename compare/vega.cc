#include "compare/vega.h"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "compare/web_assets.h"

namespace octoarm::compare {

std::string PageScripts() {
  std::string html;
  for (const WebAsset& asset : WebAssets()) html += "<script>" + std::string(asset.text) + "</script>\n";
  return html;
}

std::string PlotLibraryVersions() { return OCTOARM_PLOT_LIBRARY_VERSIONS; }

std::string ScriptSafe(const std::string& json) {
  std::string safe;
  safe.reserve(json.size());
  for (std::size_t i = 0; i < json.size(); ++i) {
    safe += json[i];
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') safe += '\\';
  }
  return safe;
}

std::string VegaLiteDiv(const std::string& spec_json, const std::string& renderer) {
  return "<div class=\"vl\" data-renderer=\"" + renderer + "\"><script type=\"application/json\">" +
         ScriptSafe(spec_json) + "</script></div>";
}

std::string JsonNumbers(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ',';
    out += std::isfinite(values[i]) ? fmt::format("{:.5g}", values[i]) : "null";
  }
  return out + "]";
}

std::string JsonString(const std::string& text) {
  // Invalid UTF-8 (a file name) becomes U+FFFD instead of an exception.
  return nlohmann::json(text).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace octoarm::compare
