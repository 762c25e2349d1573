#include "campaign/certificate.hpp"

#include <nlohmann/json.hpp>

#include "spec/input_error.hpp"
#include "util/atomic_file.hpp"

namespace obsctl::campaign {

using nlohmann::json;

std::optional<bool> Certificate::startInside(const Eigen::VectorXd& x0, const Eigen::VectorXd& xhat0) const {
  if (!certified || !regionKnown()) return std::nullopt;
  if (global) return true;
  Eigen::VectorXd z(2 * x0.size());
  z << x0, x0 - xhat0;
  return z.dot(*P * z) <= c;
}

std::optional<bool> Certificate::amplitudeCertified(double amplitude, bool onF) const {
  if (!certified) return std::nullopt;
  if (amplitude == 0.0) return true;
  const std::optional<double>& largest = onF ? amplitudeYF : amplitudeY;
  if (!largest) return std::nullopt;
  return amplitude <= *largest;
}

Certificate readCertificate(const std::string& gainsPath, const Spec& spec) {
  json doc;
  try {
    doc = json::parse(readFile(gainsPath));
  } catch (const std::exception& e) {
    throw InputError(gainsPath, "", std::string("cannot read the certificate's sections: ") + e.what());
  }
  Certificate out;
  const int n = spec.n();
  try {
    const json* sampled = doc.contains("sampled") ? &doc.at("sampled") : nullptr;
    out.certified = sampled != nullptr && sampled->value("firmware_rate_certified", false);
    if (!out.certified) {
      out.note = "the gains' Euler loop at rate_hz is not proven (gains.json \"sampled\"): nothing is certified";
      return out;
    }
    if (!spec.box) {
      out.global = true;
    } else if (doc.contains("proven_region") && doc.at("proven_region").at("discrete").value("proven", false)) {
      const json& level = doc.at("proven_region").at("discrete");
      const json& rows = level.at("P");
      Eigen::MatrixXd P(2 * n, 2 * n);
      if (rows.size() != static_cast<std::size_t>(2 * n)) throw InputError(gainsPath, "proven_region.discrete.P", "is not 2n x 2n");
      for (int r = 0; r < 2 * n; ++r) {
        if (rows.at(r).size() != static_cast<std::size_t>(2 * n))
          throw InputError(gainsPath, "proven_region.discrete.P", "is not 2n x 2n");
        for (int c = 0; c < 2 * n; ++c) P(r, c) = rows.at(r).at(c).get<double>();
      }
      out.P = P;
      out.c = level.at("c").get<double>();
    } else {
      out.note = "gains.json has no proven region of the Euler loop for this box spec";
    }
    if (doc.contains("noise") && doc.at("noise").contains("largest_amplitude")) {
      const json& a = doc.at("noise").at("largest_amplitude");
      out.amplitudeY = a.at("y").at("discrete").at("proven").get<double>();
      out.amplitudeYF = a.at("y_and_f").at("discrete").at("proven").get<double>();
    } else {
      out.note += std::string(out.note.empty() ? "" : "; ") + "gains.json has no noise verdicts (\"noise\")";
    }
  } catch (const json::exception& e) {
    throw InputError(gainsPath, "", std::string("malformed certificate section: ") + e.what());
  }
  return out;
}

}  // namespace obsctl::campaign
