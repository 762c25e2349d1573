#include "campaign/merge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace obsctl::campaign {
namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string percent(long k, long n) { return n == 0 ? "-" : fmt("%.1f %%", 100.0 * static_cast<double>(k) / static_cast<double>(n)); }

// A bin edge that is zero up to rounding prints as 0, not -0.
double clean(double v) { return std::fabs(v) < 1e-9 ? 0.0 : v; }

struct Bin {
  double lo = 0.0, hi = 0.0;
  long runs = 0, converged = 0;
  std::vector<double> times;  // to the band, of the converged runs
  std::string median() const {
    if (times.empty()) return "-";
    std::vector<double> t = times;
    std::sort(t.begin(), t.end());
    return fmt("%.3f", t[t.size() / 2]);
  }
};

// count equal bins over [lo, hi]; a value outside goes to the nearest end bin.
std::vector<Bin> binsOf(double lo, double hi, int count) {
  std::vector<Bin> b(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    b[static_cast<std::size_t>(i)].lo = lo + (hi - lo) * i / count;
    b[static_cast<std::size_t>(i)].hi = lo + (hi - lo) * (i + 1) / count;
  }
  return b;
}

void add(std::vector<Bin>& bins, double lo, double hi, double v, const Record& r) {
  const int count = static_cast<int>(bins.size());
  int i = hi > lo ? static_cast<int>(std::floor((v - lo) / (hi - lo) * count)) : 0;
  i = std::clamp(i, 0, count - 1);
  Bin& b = bins[static_cast<std::size_t>(i)];
  ++b.runs;
  if (r.converged) ++b.converged;
  if (r.timeToBand) b.times.push_back(*r.timeToBand);
}

std::string binTable(const std::string& what, const std::vector<Bin>& bins, double scale, const char* unit) {
  std::string s = "| " + what + " | runs | converged | rate | median time to band [s] |\n| --- | ---: | ---: | ---: | ---: |\n";
  for (const Bin& b : bins)
    s += "| " + fmt("%+.1f", clean(b.lo * scale)) + " .. " + fmt("%+.1f", clean(b.hi * scale)) + unit + " | " + std::to_string(b.runs) +
         " | " + std::to_string(b.converged) + " | " + percent(b.converged, b.runs) + " | " + b.median() + " |\n";
  return s;
}

std::string binData(const std::vector<Bin>& bins, double scale) {
  std::string s = "# centre,rate_percent,runs,median_time_to_band_s\n";
  for (const Bin& b : bins) {
    if (b.runs == 0) continue;
    s += fmt("%.6g", 0.5 * (b.lo + b.hi) * scale) + "," +
         fmt("%.6g", 100.0 * static_cast<double>(b.converged) / static_cast<double>(b.runs)) + "," + std::to_string(b.runs) +
         "," + (b.times.empty() ? std::string("NaN") : b.median()) + "\n";
  }
  return s;
}

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// One curve pair of a plot: the data file, its name, and whether any of its runs reached
// the band (gnuplot refuses a plot whose y2 values are all undefined).
struct Series {
  std::string data, name;
  bool timed = false;
};

bool anyTimes(const std::vector<Bin>& bins) {
  return std::any_of(bins.begin(), bins.end(), [](const Bin& b) { return !b.times.empty(); });
}

std::string plotScript(const std::string& terminal, const std::string& png, const std::string& title, const std::string& xlabel,
                       const std::vector<Series>& series) {
  std::string s = "# Written by obsctl campaign --merge; run in this folder: gnuplot -e \"set output '" + png + "'\" " +
                  png.substr(0, png.size() - 4) + ".gp\n";
  s += "set terminal " + terminal + " size 900,520 noenhanced\nset datafile separator ','\nset grid\n"
       "set key bottom left box opaque\nset yrange [0:105]\nset ylabel 'converged [%] (solid)'\n";
  if (std::any_of(series.begin(), series.end(), [](const Series& c) { return c.timed; }))
    s += "set y2range [0:*]\nset y2tics\nset ytics nomirror\nset y2label 'median time to the band [s] (dashed)'\n";
  s += "set title " + quoted(title) + "\nset xlabel " + quoted(xlabel) + "\nplot ";
  for (std::size_t i = 0; i < series.size(); ++i) {
    const std::string colour = "lc " + std::to_string(i + 1);
    const Series& c = series[i];
    s += std::string(i ? ", \\\n     " : "") + quoted(c.data) + " using 1:2 with linespoints lw 2 pt 7 " + colour + " title " +
         quoted(c.name + (c.timed ? ": converged" : ": converged (no run reached the band)"));
    if (c.timed)
      s += ", \\\n     " + quoted(c.data) + " using 1:4 axes x1y2 with linespoints lw 1.5 dt 2 pt 6 " + colour + " title " +
           quoted(c.name + ": time to band");
  }
  return s + "\n";
}

double startSize(const Record& r) { return r.in.x0.cwiseAbs().maxCoeff(); }

// Worst first: not converged before converged, then the slower into the band, then the
// larger final |x| against |x(0)| (a NaN counts as the largest), then the run index.
bool worse(const Record& a, const Record& b) {
  if (a.converged != b.converged) return !a.converged;
  if (a.timeToBand && b.timeToBand && *a.timeToBand != *b.timeToBand) return *a.timeToBand > *b.timeToBand;
  const auto ratio = [](const Record& r) {
    const double v = r.finalX / std::max(r.in.x0.norm(), 1e-300);
    return std::isnan(v) ? HUGE_VAL : v;
  };
  const double ra = ratio(a), rb = ratio(b);
  if (ra != rb) return ra > rb;
  return a.in.index < b.in.index;
}

}  // namespace

MergeOutput mergeRecords(const Campaign& c, const std::vector<Record>& records, const std::string& replayCampaign,
                         const std::string& terminal, const Certificate& cert, const std::map<std::string, bool>& onF) {
  const auto yesNo = [](std::optional<bool> v) { return v ? (*v ? "yes" : "no") : "-"; };
  const auto inside = [&](const Record& r) { return cert.startInside(r.in.x0, r.in.xhat0); };
  const auto certifiedNoise = [&](const Record& r) {
    const auto it = onF.find(r.in.scenario);
    return cert.amplitudeCertified(r.in.amplitude, it != onF.end() && it->second);
  };
  MergeOutput out;
  out.runs = static_cast<long>(records.size());
  for (const Record& r : records) out.converged += r.converged ? 1 : 0;
  const int n = records.empty() ? 0 : static_cast<int>(records.front().in.x0.size());

  std::ostringstream md;
  md << "# Campaign " << std::filesystem::path(c.path).filename().string() << "\n\n";
  md << "Written by `obsctl campaign --merge` from the run records alone: the same records give the same bytes,\n"
        "however the runs were split. Campaign sha256 `" << c.sha256 << "`.\n\n";
  md << "| | |\n| --- | --- |\n";
  md << "| spec | `" << std::filesystem::path(c.specPath).filename().string() << "` |\n";
  if (c.backend == "simavr")
    md << "| backend | simavr (the firmware under simavr, its plant the run's, compiled in as [plant.true]) |\n";
  else
    md << "| backend | " << c.backend << " (the firmware's observer and controller step; the plant an Euler step in double) |\n";
  md << "| runs | " << c.runs << " of " << fmt("%g", c.seconds) << " s, seed " << c.seed << " |\n";
  md << "| converged | " << out.converged << " of " << out.runs << " (" << percent(out.converged, out.runs)
     << "): |x| within " << fmt("%g", 100.0 * c.band) << " % of |x(0)| from some time to the end |\n";
  long saturated = 0;
  std::uint32_t most = 0;
  for (const Record& r : records) {
    if (r.saturations > 0) ++saturated;
    most = std::max(most, r.saturations);
  }
  if (c.backend == "simavr") {
    long late = 0;
    std::uint32_t worstLate = 0;
    for (const Record& r : records) {
      if (r.overruns > 0) ++late;
      worstLate = std::max(worstLate, r.overruns);
    }
    md << "| overruns | " << late << " runs had a tick overrun (STATUS), at most " << worstLate << " in a run |\n";
  }
  if (c.backend == "fixed")
    md << "| fixed-step saturations | " << saturated << " runs saturated a state update (the formats are the design firmware's), at most "
       << most << " updates in a run |\n";
  md << "\n";

  md << "## Beside the certificate\n\n"
        "What the design's certificate proves for its Euler loop at rate_hz (gains.json): the starts of the\n"
        "proven region V(x0, x0 - xhat0) <= c ("
     << (cert.global ? "every start: the spec has no box, its bounds hold everywhere"
                     : cert.P ? "c = " + fmt("%.6g", cert.c) : std::string("not known"))
     << ") and the noise amplitudes certified (on y: " << (cert.amplitudeY ? fmt("%.4g", *cert.amplitudeY) : std::string("not known"))
     << ", on y and f: " << (cert.amplitudeYF ? fmt("%.4g", *cert.amplitudeYF) : std::string("not known"))
     << ").\nThey are claims about the design model: a run whose plant is mismatched is beyond them whatever its\n"
        "start and amplitude."
     << (cert.note.empty() ? std::string() : " " + cert.note + ".") << "\n\n";
  md << "| start in the proven region | amplitude certified | runs | converged | rate |\n| --- | --- | ---: | ---: | ---: |\n";
  for (const char* in : {"yes", "no", "-"})
    for (const char* amp : {"yes", "no", "-"}) {
      long runs = 0, conv = 0;
      for (const Record& r : records) {
        if (std::string(yesNo(inside(r))) != in || std::string(yesNo(certifiedNoise(r))) != amp) continue;
        ++runs;
        if (r.converged) ++conv;
      }
      if (runs > 0)
        md << "| " << in << " | " << amp << " | " << runs << " | " << conv << " | " << percent(conv, runs) << " |\n";
    }
  md << "\n";

  md << "## By scenario\n\n| scenario | runs | converged | rate | median time to band | largest peak abs(u) |\n| --- | ---: | ---: | ---: | ---: | ---: |\n";
  for (const std::string& s : c.scenarios) {
    long runs = 0, conv = 0;
    double peak = 0.0;
    std::vector<double> times;
    for (const Record& r : records) {
      if (r.in.scenario != s) continue;
      ++runs;
      if (r.converged) ++conv;
      if (r.timeToBand) times.push_back(*r.timeToBand);
      if (!(r.peakU <= peak)) peak = r.peakU;
    }
    std::sort(times.begin(), times.end());
    md << "| " << s << " | " << runs << " | " << conv << " | " << percent(conv, runs) << " | "
       << (times.empty() ? std::string("-") : fmt("%.3f s", times[times.size() / 2])) << " | " << fmt("%.4g", peak) << " |\n";
  }
  md << "\n";

  std::vector<Series> mismatchSeries;
  for (std::size_t k = 0; k < c.mismatch.size(); ++k) {
    const Mismatch& m = c.mismatch[k];
    const double lo = m.relative.lo(), hi = m.relative.hi();
    std::vector<Bin> bins = binsOf(lo, hi, m.bins);
    for (const Record& r : records) add(bins, lo, hi, r.in.mismatch[k], r);
    std::string what = m.parameter.empty() ? "entries of A" : "parameter " + m.parameter;
    md << "## By " << m.name << " (" << what << ", plant value relative to the design)\n\n"
       << binTable(m.name + " mismatch", bins, 100.0, " %") << "\n";
    const std::string data = "convergence_" + m.name + ".csv";
    out.plotFiles.emplace_back(data, binData(bins, 100.0));
    mismatchSeries.push_back({data, m.name, anyTimes(bins)});
  }
  if (!mismatchSeries.empty()) {
    out.plotFiles.emplace_back("convergence_mismatch.gp",
                               plotScript(terminal, "convergence_mismatch.png", "Convergence against plant mismatch (" + std::to_string(out.runs) + " runs)",
                                          "plant value relative to the design [%]", mismatchSeries));
    out.plots.push_back("convergence_mismatch");
  }
  if (c.x0.drawn && n > 0) {
    double top = 0.0;
    for (const Distribution& d : c.x0.perState) top = std::max({top, std::fabs(d.lo()), std::fabs(d.hi())});
    std::vector<Bin> bins = binsOf(0.0, top, c.startBins);
    for (const Record& r : records) add(bins, 0.0, top, startSize(r), r);
    md << "## By start size (largest abs(x0_i))\n\n" << binTable("max abs(x0_i)", bins, 1.0, "") << "\n";
    out.plotFiles.emplace_back("convergence_start.csv", binData(bins, 1.0));
    out.plotFiles.emplace_back("convergence_start.gp",
                               plotScript(terminal, "convergence_start.png", "Convergence against the start (" + std::to_string(out.runs) + " runs)",
                                          "largest abs(x0_i)", {{"convergence_start.csv", "all scenarios", anyTimes(bins)}}));
    out.plots.push_back("convergence_start");
  }

  std::vector<Record> sorted = records;
  std::sort(sorted.begin(), sorted.end(), worse);
  const std::size_t worst = std::min<std::size_t>(10, sorted.size());
  md << "## The " << worst << " worst runs\n\nNot converged first, then the slowest into the band. Each replays alone.\n\n";
  md << "| run | scenario | amplitude |";
  for (const Mismatch& m : c.mismatch) md << " " << m.name << " |";
  md << " abs(x0) | in region | amplitude certified | converged | time to band | final abs(x) | final abs(e) | peak abs(u) | cost | "
        "saturations | overruns | replay |\n| ---: | --- | ---: |";
  for (std::size_t k = 0; k < c.mismatch.size(); ++k) md << " ---: |";
  md << " ---: | --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n";
  for (std::size_t i = 0; i < worst; ++i) {
    const Record& r = sorted[i];
    md << "| " << r.in.index << " | " << r.in.scenario << " | " << fmt("%.3g", r.in.amplitude) << " |";
    for (double d : r.in.mismatch) md << " " << fmt("%+.1f %%", 100.0 * d) << " |";
    md << " " << fmt("%.3g", r.in.x0.norm()) << " | " << yesNo(inside(r)) << " | " << yesNo(certifiedNoise(r)) << " | "
       << (r.converged ? "yes" : "no") << " | "
       << (r.timeToBand ? fmt("%.3f s", *r.timeToBand) : std::string("-")) << " | " << fmt("%.3g", r.finalX) << " | "
       << fmt("%.3g", r.finalE) << " | " << fmt("%.3g", r.peakU) << " | " << fmt("%.4g", r.cost) << " | " << r.saturations
       << " | " << r.overruns << " | `obsctl campaign " << replayCampaign << " --run " << r.in.index << " --csv run-" << r.in.index << ".csv` |\n";
  }
  md << "\n";
  for (const std::string& p : out.plots) md << "![" << p << "](" << p << ".png)\n";
  out.markdown = md.str();

  std::string csv;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const std::string rec = formatRecord(c, records[i]);
    const std::size_t nl = rec.find('\n');
    if (i == 0) csv += rec.substr(0, nl + 1);
    csv += rec.substr(nl + 1);
  }
  out.csv = csv;
  return out;
}

}  // namespace obsctl::campaign
