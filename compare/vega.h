#pragma once
// Vega-Lite on the pages: a plot is a <div class="vl"> holding its spec as
// JSON; the page's script (compare/web/report.js) draws every such div with
// vega-embed when the page loads. The library is inlined into the page's
// head, so a page opens offline and fetches nothing.

#include <string>
#include <vector>

namespace octoarm::compare {

// The <script> elements of every page: Vega, Vega-Lite, vega-embed, report.js.
std::string PageScripts();

// "vega 5.30.0, vega-lite 5.21.0, vega-embed 6.26.0": the versions inlined,
// read from compare/web/package-lock.json at configure time.
std::string PlotLibraryVersions();

// A plot container for a Vega-Lite spec (JSON text). `renderer` is "svg" or
// "canvas" (many marks, e.g. a colour map, draw faster on a canvas).
std::string VegaLiteDiv(const std::string& spec_json, const std::string& renderer = "svg");

// JSON text safe inside a <script> element: "</" would end the element
// early, "<\/" is the same JSON string.
std::string ScriptSafe(const std::string& json);

// JSON text of numbers; a value that is not finite is null (Vega-Lite skips it).
std::string JsonNumbers(const std::vector<double>& values);
// A JSON string literal of `text`.
std::string JsonString(const std::string& text);

}  // namespace octoarm::compare
