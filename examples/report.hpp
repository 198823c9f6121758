// Shared by the example programs: plots through gnuplot, and the fitting examples' table and JSON.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace spool::examples {

/// Writes `script` to `path` and runs gnuplot on it. Returns true if a plot was made.
inline bool plot(const std::string& path, const std::string& script) {
  std::ofstream(path) << script;
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) return false;
  return std::system(("gnuplot '" + path + "'").c_str()) == 0;
}

/// Writes columns of equal length as CSV with a header line. Returns false if the file cannot be written.
inline bool write_csv(const std::string& path, const std::string& header, const std::vector<const std::vector<double>*>& columns) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  std::fprintf(f, "%s\n", header.c_str());
  const std::size_t n = columns.empty() ? 0 : columns.front()->size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < columns.size(); ++j)
      std::fprintf(f, j + 1 < columns.size() ? "%.9g," : "%.9g\n", (*columns[j])[i]);
  return std::fclose(f) == 0;
}

/// A JSON number: finite values as %.10g, anything else as null.
inline std::string json_number(double v) {
  if (!(v == v) || v > 1.7e308 || v < -1.7e308) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// One fitted model: its name, parameters and relative errors (3.1), as fractions.
struct FitRow {
  std::string model;
  std::vector<std::pair<std::string, double>> parameters;
  double mean, max;
};

/// The --json output of the fitting examples: one object, per model its parameters and errors.
inline void print_json(const std::string& map_path, const std::vector<FitRow>& rows) {
  std::printf("{\"map\": \"%s\", \"models\": {", map_path.c_str());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::printf("%s\"%s\": {\"parameters\": {", i ? ", " : "", rows[i].model.c_str());
    for (std::size_t k = 0; k < rows[i].parameters.size(); ++k)
      std::printf("%s\"%s\": %s", k ? ", " : "", rows[i].parameters[k].first.c_str(),
                  json_number(rows[i].parameters[k].second).c_str());
    std::printf("}, \"mean_rel_error\": %s, \"max_rel_error\": %s}", json_number(rows[i].mean).c_str(),
                json_number(rows[i].max).c_str());
  }
  std::printf("}}\n");
}

/// Parses `PROGRAM MAP [--json] [--OPTION VALUE] [--out DIR]`; returns false on a bad command line.
struct FitArguments {
  std::string path, out_dir = ".";
  bool json = false;
  double value;  ///< the one numeric option of the program
};

inline bool parse_fit_arguments(int argc, char** argv, const std::string& option, FitArguments& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--json") a.json = true;
    else if (s == option && i + 1 < argc) a.value = std::atof(argv[++i]);
    else if (s == "--out" && i + 1 < argc) a.out_dir = argv[++i];
    else if (a.path.empty()) a.path = s;
    else return false;
  }
  return !a.path.empty();
}

}  // namespace spool::examples
