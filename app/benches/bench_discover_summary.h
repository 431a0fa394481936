// The per-run record of `robocal bench discover` (docs/discovery.md "Bench"),
// its CSV row (one line per finished run, appended and flushed as the run
// ends, so a stopped bench keeps every finished run) and the summary table,
// computed from the records of a whole or a partial CSV
// (`robocal bench discover --summarize OUT/discover.csv`).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "robocal/status.h"

namespace robocal::cli {

// What the first iteration said about the (first) true candidate: why a miss was a miss.
struct TruthRecord {
  bool present = false;
  int q = 0;
  double T = std::nan(""), p_holm = std::nan(""), separability = std::nan("");
  bool in_range = false;
  // Its most correlated other named candidate and the canonical correlation
  // of their projected signatures (CandidateResult::nearest).
  std::string nearest;
  double nearest_correlation = std::nan("");
};

struct RunResult {
  int index = 0;                   // run r, seed = --seed + r
  std::string type;                // null | single | double | outside | absorbed
  double lambda = 0.0;
  std::vector<std::string> truth;  // candidate names (or unexplained.<variable>)
  std::vector<std::string> named;
  std::vector<std::string> unexplained;
  bool detected = false, top1 = false, all_named = false, wrong_name = false;
  bool failed = false;
  std::string message;
  double rms_base = 0, rms_final = 0, rms_oracle = 0, closure = std::nan("");
  double seconds = 0;
  double discover_seconds = 0, discover_cpu_seconds = 0;  // DiscoverOnDataset alone
  TruthRecord truth_record;
  std::string first_decision, stop_reason;
};

// The header line of discover.csv (with its newline).
std::string BenchDiscoverCsvHeader();
// One CSV line (with its newline) for a finished run. Text fields are quoted,
// quotes inside doubled (RFC 4180); lists are joined with '+', "-" if empty.
std::string BenchDiscoverCsvRow(const RunResult& run);

// Reads a discover.csv written by the bench, whole or cut off by a stop;
// columns by name (files without the newest columns are read too).
// A last line without its newline, or any line with the wrong number of
// fields, is skipped and counted in `skipped_lines` (a stopped run may leave
// half a line). Errors name the file: cannot read, or a header that is not
// the bench's.
struct BenchDiscoverCsv {
  std::vector<RunResult> runs;  // in file order (finishing order, not run index)
  int skipped_lines = 0;
};
StatusOr<BenchDiscoverCsv> ReadBenchDiscoverCsv(const std::string& path);

// 95 % Clopper-Pearson interval of a binomial share k of n: [lower, upper]
// with P(X >= k | lower) = 0.025 and P(X <= k | upper) = 0.025 (lower = 0 for
// k = 0, upper = 1 for k = n). n = 0 gives [0, 1].
struct ShareInterval {
  double lower = 0.0, upper = 1.0;
};
ShareInterval ClopperPearson95(int k, int n);

// Prints the bench's summary table to stdout: failed runs, the null-data
// false-name rate, per (case, lambda) detection / naming / closure rows, the
// outside and absorbed rows, each rate with its 95 % Clopper-Pearson
// interval, and the time of discover alone per run.
void PrintBenchDiscoverSummary(const std::vector<RunResult>& runs);

}  // namespace robocal::cli
