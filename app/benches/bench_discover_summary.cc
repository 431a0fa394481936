// discover.csv rows and the summary table of `robocal bench discover`
// (docs/discovery.md "Bench").
#include "bench_discover_summary.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include "robocal/file_io.h"

namespace robocal::cli {
namespace {

// The columns of discover.csv, in order. Files of earlier versions lack the
// last ones (kOptionalColumns); the reader takes columns by name.
const std::vector<std::string>& Columns() {
  static const std::vector<std::string> columns = {
      "run", "type", "lambda", "truth", "named", "unexplained", "detected", "top1", "all_named",
      "wrong_name", "failed", "rms_holdout_baseline_px", "rms_holdout_final_px",
      "rms_holdout_oracle_px", "gap_closure", "seconds", "discover_seconds", "discover_cpu_seconds",
      "truth_q", "truth_T", "truth_p_holm", "truth_separability", "truth_in_range",
      "first_decision", "stop_reason", "message", "truth_nearest", "truth_nearest_correlation"};
  return columns;
}
constexpr size_t kOptionalColumns = 2;

std::string Join(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : "+") + item;
  return text.empty() ? "-" : text;
}

std::vector<std::string> Split(const std::string& joined) {
  std::vector<std::string> items;
  if (joined == "-" || joined.empty()) return items;
  std::stringstream list(joined);
  for (std::string item; std::getline(list, item, '+');) items.push_back(item);
  return items;
}

std::string Quoted(const std::string& text) {
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '\n' || c == '\r') c = ' ';  // one run, one line
    quoted += c;
    if (c == '"') quoted += '"';
  }
  return quoted + "\"";
}

// Splits one CSV line into fields (RFC 4180 quoting, no newlines inside fields).
std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

bool ParseNumber(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return end != nullptr && *end == '\0';
}

// The run of one CSV line (fields by column name, `column` from the
// header); false when a numeric field is not a number.
bool ParseRow(const std::vector<std::string>& f, const std::map<std::string, size_t>& column,
              RunResult* run) {
  bool ok = true;
  const auto text = [&](const std::string& name) -> std::string {
    const auto it = column.find(name);
    return it == column.end() ? std::string() : f[it->second];
  };
  const auto number = [&](const std::string& name) {
    double value = std::nan("");
    if (column.count(name)) ok &= ParseNumber(text(name), &value);
    return value;
  };
  const auto flag = [&](const std::string& name) { return number(name) != 0; };
  run->index = static_cast<int>(number("run"));
  run->type = text("type");
  run->lambda = number("lambda");
  run->truth = Split(text("truth"));
  run->named = Split(text("named"));
  run->unexplained = Split(text("unexplained"));
  run->detected = flag("detected");
  run->top1 = flag("top1");
  run->all_named = flag("all_named");
  run->wrong_name = flag("wrong_name");
  run->failed = flag("failed");
  run->rms_base = number("rms_holdout_baseline_px");
  run->rms_final = number("rms_holdout_final_px");
  run->rms_oracle = number("rms_holdout_oracle_px");
  run->closure = number("gap_closure");
  run->seconds = number("seconds");
  run->discover_seconds = number("discover_seconds");
  run->discover_cpu_seconds = number("discover_cpu_seconds");
  run->truth_record.q = static_cast<int>(number("truth_q"));
  run->truth_record.T = number("truth_T");
  run->truth_record.p_holm = number("truth_p_holm");
  run->truth_record.separability = number("truth_separability");
  run->truth_record.in_range = flag("truth_in_range");
  run->truth_record.present = std::isfinite(run->truth_record.T);
  run->first_decision = text("first_decision");
  run->stop_reason = text("stop_reason");
  run->message = text("message");
  run->truth_record.nearest = text("truth_nearest");
  if (column.count("truth_nearest_correlation")) {
    run->truth_record.nearest_correlation = number("truth_nearest_correlation");
  }
  return ok;
}

// log P(X = j) for X ~ Binomial(n, p), 0 < p < 1.
double LogBinomialPmf(int j, int n, double p) {
  return std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0) +
         j * std::log(p) + (n - j) * std::log1p(-p);
}

// P(X <= k) for X ~ Binomial(n, p).
double BinomialCdf(int k, int n, double p) {
  if (k < 0) return 0.0;
  if (k >= n || p <= 0.0) return 1.0;
  if (p >= 1.0) return 0.0;
  double sum = 0.0;
  for (int j = 0; j <= k; ++j) sum += std::exp(LogBinomialPmf(j, n, p));
  return std::min(1.0, sum);
}

// The p in (0, 1) where the monotone f(p) crosses `target` (bisection).
template <typename Function>
double Crossing(const Function& f, double target, bool increasing) {
  double low = 0.0, high = 1.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (low + high);
    if ((f(mid) < target) == increasing) {
      low = mid;
    } else {
      high = mid;
    }
  }
  return 0.5 * (low + high);
}

// "k of n = x.x % [lo-hi %]".
std::string Rate(int k, int n) {
  if (n == 0) return "0 of 0";
  const ShareInterval ci = ClopperPearson95(k, n);
  char text[96];
  std::snprintf(text, sizeof(text), "%d of %d = %.1f %% [%.1f-%.1f %%]", k, n, 100.0 * k / n,
                100.0 * ci.lower, 100.0 * ci.upper);
  return text;
}

double Median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

}  // namespace

std::string BenchDiscoverCsvHeader() {
  std::string header;
  for (const std::string& column : Columns()) header += (header.empty() ? "" : ",") + column;
  return header + "\n";
}

std::string BenchDiscoverCsvRow(const RunResult& run) {
  std::ostringstream csv;
  csv << std::setprecision(10);
  csv << run.index << "," << run.type << "," << run.lambda << "," << Join(run.truth) << ","
      << Join(run.named) << "," << Join(run.unexplained) << "," << run.detected << "," << run.top1
      << "," << run.all_named << "," << run.wrong_name << "," << run.failed << "," << run.rms_base
      << "," << run.rms_final << "," << run.rms_oracle << "," << run.closure << "," << run.seconds
      << "," << run.discover_seconds << "," << run.discover_cpu_seconds << ","
      << run.truth_record.q << "," << run.truth_record.T << "," << run.truth_record.p_holm << ","
      << run.truth_record.separability << "," << run.truth_record.in_range << ","
      << Quoted(run.first_decision) << "," << Quoted(run.stop_reason) << "," << Quoted(run.message)
      << "," << run.truth_record.nearest << "," << run.truth_record.nearest_correlation << "\n";
  return csv.str();
}

StatusOr<BenchDiscoverCsv> ReadBenchDiscoverCsv(const std::string& path) {
  StatusOr<std::string> text = ReadTextFile(path);
  if (!text.ok()) return text.status();
  BenchDiscoverCsv csv;
  std::stringstream lines(*text);
  std::string line;
  std::getline(lines, line);
  const std::vector<std::string> header = Fields(line);
  std::map<std::string, size_t> column;
  for (size_t k = 0; k < header.size(); ++k) column[header[k]] = k;
  for (size_t k = 0; k + kOptionalColumns < Columns().size(); ++k) {
    if (!column.count(Columns()[k])) {
      return Status::Error(path + ": line 1: expected the header of a bench discover CSV, "
                                  "with the column \"" + Columns()[k] + "\"");
    }
  }
  const bool complete_last_line = !text->empty() && text->back() == '\n';
  while (std::getline(lines, line)) {
    const bool last = lines.peek() == std::char_traits<char>::eof();
    if (line.empty()) continue;
    RunResult run;
    const std::vector<std::string> fields = Fields(line);
    if ((last && !complete_last_line) || fields.size() != header.size() ||
        !ParseRow(fields, column, &run)) {
      ++csv.skipped_lines;
      continue;
    }
    csv.runs.push_back(run);
  }
  return csv;
}

ShareInterval ClopperPearson95(int k, int n) {
  ShareInterval ci;
  if (n <= 0) return ci;
  constexpr double kTail = 0.025;
  // P(X >= k | p) = 1 - P(X <= k - 1 | p) rises with p.
  if (k > 0) {
    ci.lower = Crossing([&](double p) { return 1.0 - BinomialCdf(k - 1, n, p); }, kTail, true);
  }
  // P(X <= k | p) falls with p.
  if (k < n) ci.upper = Crossing([&](double p) { return BinomialCdf(k, n, p); }, kTail, false);
  return ci;
}

void PrintBenchDiscoverSummary(const std::vector<RunResult>& results) {
  int failed = 0;
  for (const RunResult& run : results) failed += run.failed;
  std::printf("runs: %zu finished, %d failed (left out below)\n", results.size(), failed);
  const auto count = [&](const std::string& type, auto&& predicate) {
    int n = 0, k = 0;
    for (const RunResult& run : results) {
      if (run.failed || run.type != type) continue;
      ++n;
      k += predicate(run) ? 1 : 0;
    }
    return std::pair<int, int>(k, n);
  };
  const auto [null_fp, null_runs] = count("null", [](const RunResult& r) { return r.wrong_name; });
  if (null_runs > 0) std::printf("null data: a false effect named in %s\n", Rate(null_fp, null_runs).c_str());
  for (const std::string type : {"single", "double"}) {
    std::set<double> bands;  // the bands this type was run at
    for (const RunResult& run : results) {
      if (!run.failed && run.type == type) bands.insert(run.lambda);
    }
    int all_detected = 0, all_top1 = 0;
    for (double lambda : bands) {
      int n = 0, detected = 0, top1 = 0, all_named = 0, closed = 0, near_oracle = 0;
      int with_gap = 0;  // detected runs whose oracle predicts the held-out captures better
      std::vector<double> closures, ratios;
      for (const RunResult& run : results) {
        if (run.failed || run.type != type || run.lambda != lambda) continue;
        ++n;
        detected += run.detected;
        top1 += run.top1;
        all_named += run.all_named;
        if (run.detected && std::isfinite(run.closure)) closures.push_back(run.closure);
        if (run.detected && run.rms_oracle > 0) ratios.push_back(run.rms_final / run.rms_oracle);
        // Of the detected runs: the gap closed to 0.9, the held-out RMS within 5 % of the oracle's.
        if (run.detected) {
          with_gap += std::isfinite(run.closure);
          closed += std::isfinite(run.closure) && run.closure >= 0.9;
          near_oracle += run.rms_oracle > 0 && run.rms_final <= 1.05 * run.rms_oracle;
        }
      }
      if (n == 0) continue;
      all_detected += detected;
      all_top1 += top1;
      std::printf("%s, lambda %.0f (%d runs):\n", type.c_str(), lambda, n);
      std::printf("  detected (a name given)          %s\n", Rate(detected, n).c_str());
      std::printf("  top-1 right (or its class) | det %s\n", Rate(top1, detected).c_str());
      std::printf("  all true effects named           %s\n", Rate(all_named, n).c_str());
      // Closure is undefined when the oracle does not beat the baseline on the
      // held-out captures (the effect is below their noise there).
      std::printf("  gap closure >= 0.9 | det, gap>0  %s (median %.3f; %d detected without a "
                  "held-out gap)\n",
                  Rate(closed, with_gap).c_str(), Median(closures), detected - with_gap);
      std::printf("  final <= 1.05 x oracle RMS | det %s (median ratio %.4f, max %.4f)\n",
                  Rate(near_oracle, detected).c_str(), Median(ratios),
                  ratios.empty() ? std::nan("") : *std::max_element(ratios.begin(), ratios.end()));
    }
    if (bands.size() > 1) {
      std::printf("%s, all bands: top-1 right (or its class) of detected %s\n", type.c_str(),
                  Rate(all_top1, all_detected).c_str());
    }
  }
  const auto [outside_right, outside] = count("outside", [](const RunResult& r) { return r.top1; });
  const auto [outside_wrong, outside_n] = count("outside", [](const RunResult& r) { return r.wrong_name; });
  (void)outside_n;
  if (outside > 0) {
    std::printf("outside the library: unexplained.<right variable> in %s\n",
                Rate(outside_right, outside).c_str());
    std::printf("outside the library: a name given in %s\n", Rate(outside_wrong, outside).c_str());
  }
  const auto [absorbed_right, absorbed] = count("absorbed", [](const RunResult& r) { return r.top1; });
  if (absorbed > 0) {
    std::printf("absorbed by the model's own parameters: no name in %s\n",
                Rate(absorbed_right, absorbed).c_str());
  }
  std::vector<double> walls, cpus;
  for (const RunResult& run : results) {
    if (run.failed) continue;
    walls.push_back(run.discover_seconds);
    cpus.push_back(run.discover_cpu_seconds);
  }
  if (!walls.empty()) {
    std::printf("discover alone (split, baseline, loop; per run, 1 thread): median %.2f s wall "
                "(max %.2f), median %.2f s CPU (max %.2f)\n",
                Median(walls), *std::max_element(walls.begin(), walls.end()), Median(cpus),
                *std::max_element(cpus.begin(), cpus.end()));
  }
}

}  // namespace robocal::cli
