// specs/paper_claims.toml: the paper's statements, quoted with where it makes them. These
// are the only numbers in the report that obsctl does not compute, and the report marks
// them as the paper's.
#pragma once

#include <string>
#include <vector>

namespace obsctl::report {

struct Quote {
  std::string where;  // "Section IV, Table I"
  std::string text;   // the paper's words
};

struct PaperFigure {
  int number = 0;
  Quote quote;
  double f0 = 0.0, f1 = 0.0;  // Hz
  double amplitude = 0.0;     // relative to the signal
  bool onF = false;
  int state = 0;              // 1-based
  std::string scenario;       // the obsctl scenario that redraws it
};

struct PaperClaims {
  std::string path;
  std::string source;     // the citation
  std::string gainsPath;  // the published K and L, resolved against the claims file's folder
  Quote example, vertices, gains, theorem1, sharedParameter, cost, costValues, costBound, schur26, objective;
  double gamma = 0.0;
  std::vector<double> x0, xhat0, g22;
  double Q = 0.0, R = 0.0, S = 0.0;  // scalar multiples as the paper states them
  Quote table1;
  std::string table1Output, table1Legend;
  std::vector<double> table1Gamma;
  std::vector<std::string> table1Proposed, table1Method13;  // "C" or "D", one per gamma
  std::vector<PaperFigure> figures;
};

// Throws InputError naming the file, the field and the reason.
PaperClaims loadPaperClaims(const std::string& path);

}  // namespace obsctl::report
