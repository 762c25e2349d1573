// The scope's page: one HTML document and its script, compiled into obsctl, plus Debian's
// Chart.js read from where libjs-chart.js installs it. The live server links the scripts;
// the offline HTML inlines them with the run's data.
#pragma once

#include <string>

namespace obsctl::scope {

inline constexpr const char* kChartJsPath = "/usr/share/javascript/chart.js/chart.min.js";

// Throws std::runtime_error naming the file and the package when it cannot be read.
std::string readChartJs(const std::string& path = kChartJsPath);

const std::string& pageHtml();  // with the <!--OBSCTL_SCRIPTS--> placeholder
const std::string& scopeJs();

// The page as the server sends it: the scripts by URL.
std::string livePage();
// The page with `scripts` (complete <script> elements) in place of the placeholder.
std::string pageWithScripts(const std::string& scripts);

}  // namespace obsctl::scope
