#include "scope/page.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace obsctl::scope {

namespace assets {
extern const char* const k_scope_html;
extern const char* const k_scope_js;
}  // namespace assets

namespace {
constexpr const char* kPlaceholder = "<!--OBSCTL_SCRIPTS-->";
}

std::string readChartJs(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  if (in) text << in.rdbuf();
  if (!in || text.str().empty())
    throw std::runtime_error(path + ": cannot read Chart.js (Debian package libjs-chart.js; scripts/install-deps.sh installs it)");
  return text.str();
}

const std::string& pageHtml() {
  static const std::string html = assets::k_scope_html;
  return html;
}

const std::string& scopeJs() {
  static const std::string js = assets::k_scope_js;
  return js;
}

std::string pageWithScripts(const std::string& scripts) {
  std::string html = pageHtml();
  const auto at = html.find(kPlaceholder);
  if (at == std::string::npos) throw std::logic_error("scope.html has no script placeholder");
  html.replace(at, std::string(kPlaceholder).size(), scripts);
  return html;
}

std::string livePage() {
  return pageWithScripts("<script src=\"chart.js\"></script>\n<script src=\"scope.js\"></script>");
}

}  // namespace obsctl::scope
