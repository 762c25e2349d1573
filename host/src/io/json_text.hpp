// A JSON document from the text of a file the user gave: bad syntax, and a number past
// the double range (1e400), are bad input naming the file.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <string>

namespace obsctl::io {

nlohmann::json parseJsonText(const std::string& text, const std::string& path);

// A matrix as a JSON array of its rows, the layout of every matrix obsctl writes.
nlohmann::json matrixRows(const Eigen::MatrixXd& m);

}  // namespace obsctl::io
