#include "sweep.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>

#include "legd/config/yaml_reader.hpp"
#include "output.hpp"
#include "report.hpp"

namespace legd::scenario {
namespace {

namespace fs = std::filesystem;
using config::MapReader;
using config::Value;

std::string fmt(double v, const char* f = "%g") {
  char buf[48];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// ---- key paths: `commands[1].vx` -------------------------------------------------------

struct Step {
  std::string key;  // a map key, or empty for a list index
  long index = -1;
};

// Empty on a syntax error.
std::vector<Step> parse_path(const std::string& path) {
  std::vector<Step> steps;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) return {};
      const std::string digits = path.substr(i + 1, close - i - 1);
      if (digits.find_first_not_of("0123456789") != std::string::npos) return {};
      steps.push_back({"", std::stol(digits)});
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
      continue;
    }
    const std::size_t end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (key.empty()) return {};
    steps.push_back({key, -1});
    i = end == std::string::npos ? path.size() : end;
    if (i < path.size() && path[i] == '.') {
      ++i;
      if (i == path.size()) return {};
    }
  }
  return steps;
}

// Puts `value` at `steps` in `root`: every map and list on the way must exist; the last
// key of a map may be new (the loader then checks it). Returns the problem, or "".
std::string set_path(YAML::Node root, const std::vector<Step>& steps, const YAML::Node& value) {
  YAML::Node node;
  node.reset(root);
  std::string at;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const Step& s = steps[k];
    const bool last = k + 1 == steps.size();
    if (s.index >= 0) {
      if (!node.IsSequence()) return (at.empty() ? "the file" : at) + " is not a list";
      if (static_cast<std::size_t>(s.index) >= node.size())
        return at + " has " + std::to_string(node.size()) + " items, no [" + std::to_string(s.index) + "]";
      if (last) {
        node[static_cast<std::size_t>(s.index)] = value;
        return {};
      }
      YAML::Node next = node[static_cast<std::size_t>(s.index)];
      node.reset(next);
      at += "[" + std::to_string(s.index) + "]";
    } else {
      if (!node.IsMap()) return (at.empty() ? "the file" : at) + " is not a map";
      const YAML::Node& const_node = node;
      if (last) {
        node[s.key] = value;
        return {};
      }
      if (!const_node[s.key]) return (at.empty() ? "the file" : at) + " has no key '" + s.key + "'";
      YAML::Node next = node[s.key];
      node.reset(next);
      at = config::child_path(at, s.key);
    }
  }
  return "empty key path";
}

std::string label_of(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// An axis's points: values: [...] or range: {from, step, count}, optional labels.
struct PointKeys {
  std::optional<Value> values, range, labels;
};

PointKeys read_point_keys(MapReader& m, const std::string& prefix) {
  return {m.optional(prefix + "values"), m.optional(prefix + "range"), m.optional(prefix + "labels")};
}

// False when neither values nor range is given.
bool make_points(const PointKeys& k, const std::string& prefix, Axis& axis, std::vector<std::string>& labels) {
  if (k.values && k.range) k.range->fail("give " + prefix + "values or " + prefix + "range, not both");
  if (!k.values && !k.range) {
    if (k.labels) k.labels->fail(prefix + "labels without " + prefix + "values");
    return false;
  }
  axis.values.clear();
  labels.clear();
  if (k.values) {
    if (k.values->list_size() == 0) k.values->fail("an axis needs at least one value");
    k.values->read_list([&](const Value& v) {
      if (axis.paths.size() > 1 && (!v.node().IsSequence() || v.node().size() != axis.paths.size()))
        v.fail("this axis sets " + std::to_string(axis.paths.size()) + " keys: each value is a list of as many");
      axis.values.push_back(v.node());
      labels.push_back(label_of(v.node()));
    });
  } else {
    if (axis.paths.size() > 1) k.range->fail("a range sets one key; use values for several");
    double from = 0.0, step = 0.0;
    long count = 0;
    k.range->read_map([&](MapReader& r) {
      from = r.required("from").as_double(-1e9, 1e9);
      step = r.required("step").as_double(-1e9, 1e9);
      count = static_cast<long>(r.required("count").as_int(1, 100000));
    });
    for (long i = 0; i < count; ++i) {
      const double x = from + static_cast<double>(i) * step;
      axis.values.emplace_back(x);
      labels.push_back(fmt(x));
    }
  }
  if (k.labels) {
    if (k.labels->list_size() != axis.values.size())
      k.labels->fail("needs one label per value (" + std::to_string(axis.values.size()) + ")");
    labels.clear();
    k.labels->read_list([&](const Value& v) { labels.push_back(v.as_string()); });
  }
  return true;
}

SweepSpec read_spec(const Value& v, bool short_run) {
  SweepSpec spec;
  v.read_map([&](MapReader& m) {
    const Value grid = m.required("grid");
    if (grid.list_size() == 0) grid.fail("a sweep needs at least one axis");
    grid.read_list([&](const Value& a) {
      Axis axis;
      std::optional<Value> set;
      PointKeys full, brief;
      a.read_map([&](MapReader& am) {
        axis.name = am.required("name").as_string();
        set.emplace(am.required("set"));
        full = read_point_keys(am, "");
        brief = read_point_keys(am, "short_");
      });
      axis.line = set->line();
      axis.column = set->column();
      if (set->node().IsSequence()) {
        set->read_list([&](const Value& p) { axis.paths.push_back(p.as_string()); });
      } else {
        axis.paths.push_back(set->as_string());
      }
      for (const auto& p : axis.paths) {
        if (parse_path(p).empty()) set->fail("'" + p + "' is not a key path (e.g. commands[1].vx)");
        if (p.rfind("sweep", 0) == 0) set->fail("a sweep cannot set its own keys");
      }
      std::vector<std::string> labels, short_labels;
      if (!make_points(full, "", axis, labels)) a.fail("an axis needs values or range");
      Axis short_axis = axis;
      const bool has_short = make_points(brief, "short_", short_axis, short_labels);
      if (short_run && has_short) {
        axis = short_axis;
        labels = short_labels;
      }
      axis.labels = labels;
      for (const auto& other : spec.grid)
        if (other.name == axis.name) a.fail("axis '" + axis.name + "' is defined twice");
      spec.grid.push_back(axis);
      std::size_t cases = 1;  // <= kMaxSweepCases before each product: no overflow
      for (const auto& g : spec.grid) cases *= g.values.size();
      if (cases > kMaxSweepCases)
        a.fail("the grid has " + std::to_string(cases) + " cases with this axis, more than " +
               std::to_string(kMaxSweepCases) + " (a sweep reads every case before it runs one)");
    });
    if (auto x = m.optional("min_pass_rate")) spec.min_pass_rate = x->as_double(0.0, 100.0);
    if (auto x = m.optional("case_csv")) spec.case_csv = x->as_choice({"none", "failing", "all"});
    if (auto x = m.optional("figure")) {
      x->read_list([&](const Value& s) {
        const std::string name = s.as_string();
        if (!is_csv_column(name)) s.fail("'" + name + "' is not a CSV column (docs/scenarios.md)");
        spec.figure.push_back(name);
      });
      spec.case_csv = "all";  // the figure reads every case's CSV
    }
  });
  return spec;
}

// ---- running ---------------------------------------------------------------------------

struct Running {
  pid_t pid;
  std::size_t index;
  std::chrono::steady_clock::time_point start;
};

std::string csv_field(std::string s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The worker: one case, its log on stdout, its outcome in `result`.
[[noreturn]] void work(const Case& c, const SweepOptions& opt, const fs::path& log, const fs::path& result,
                       const fs::path& csv, const std::string& case_csv) {
  if (std::FILE* f = std::freopen(log.c_str(), "w", stdout); f == nullptr) _exit(3);
  (void)dup2(fileno(stdout), fileno(stderr));
  Outcome o;
  int status = 0;
  try {
    RunOptions ro = opt.run;
    ro.log = stdout;
    std::printf("case %d: %s\n", c.index, c.label.c_str());
    const RunResult r = run(c.scenario, ro);
    o = evaluate(c.scenario, r);
    if (case_csv == "all" || (case_csv == "failing" && !o.pass)) {
      write_csv(csv, r.samples);
      std::printf("csv: %s\n", csv.c_str());
    }
    print_outcome(stdout, c.scenario, o, c.scenario.name + " case " + std::to_string(c.index));
  } catch (const std::exception& e) {
    o = {};
    o.error = true;
    o.error_text = e.what();
    std::printf("ERROR %s\n", e.what());
    status = 2;
  }
  write_outcome(result, o);
  std::fflush(stdout);
  _exit(status);
}

}  // namespace

std::optional<Sweep> load_sweep(const fs::path& file, const fs::path& source_root, bool short_run) {
  const Value root = config::parse_yaml_file(file);
  if (!root.node().IsMap() || !root.node()["sweep"]) return std::nullopt;
  Sweep sweep;
  sweep.spec =
      read_spec(Value(std::make_shared<const std::string>(root.file()), root.node()["sweep"], "sweep"), short_run);
  // Every combination, the first axis slowest.
  std::vector<std::size_t> at(sweep.spec.grid.size(), 0);
  for (int index = 1;; ++index) {
    Value doc = config::parse_yaml_file(file);  // a fresh tree (with positions) per case
    YAML::Node node = doc.node();
    node.remove("sweep");
    Case c;
    c.index = index;
    for (std::size_t a = 0; a < sweep.spec.grid.size(); ++a) {
      const Axis& axis = sweep.spec.grid[a];
      const YAML::Node& v = axis.values[at[a]];
      for (std::size_t p = 0; p < axis.paths.size(); ++p) {
        const YAML::Node item = axis.paths.size() == 1 ? v : v[p];
        if (const std::string problem = set_path(node, parse_path(axis.paths[p]), item); !problem.empty())
          throw config::ConfigError(root.file(), axis.line, axis.column, "sweep.grid[" + std::to_string(a) + "].set",
                                    "'" + axis.paths[p] + "': " + problem);
      }
      c.values.push_back(axis.labels[at[a]]);
      c.label += (c.label.empty() ? "" : " ") + axis.name + "=" + axis.labels[at[a]];
    }
    c.scenario = parse_scenario(doc, source_root);
    sweep.name = c.scenario.name;
    sweep.cases.push_back(std::move(c));
    std::size_t a = sweep.spec.grid.size();
    while (a-- > 0) {
      if (++at[a] < sweep.spec.grid[a].values.size()) break;
      at[a] = 0;
    }
    if (a == static_cast<std::size_t>(-1)) break;
  }
  return sweep;
}

int run_sweep(const Sweep& sw, const SweepOptions& opt) {
  const std::string tag = sw.name + (opt.run.short_run ? "_short" : "");
  const fs::path dir = fs::absolute(opt.out / (tag + "_cases"));
  fs::create_directories(dir);
  const std::size_t n = sw.cases.size();
  std::printf(
      "sweep %s: %zu cases (%s), %d job%s, plugin %s; case logs in %s\n", tag.c_str(), n,
      [&] {
        std::string axes;
        for (const auto& a : sw.spec.grid)
          axes += (axes.empty() ? "" : " x ") + a.name + " " + std::to_string(a.values.size());
        return axes;
      }()
          .c_str(),
      opt.jobs, opt.jobs == 1 ? "" : "s", opt.run.plugin.c_str(), dir.c_str());
  std::fflush(stdout);

  auto file_of = [&](std::size_t i, const char* ext) {
    char name[32];
    std::snprintf(name, sizeof name, "case_%04zu%s", i + 1, ext);
    return dir / name;
  };
  std::vector<Outcome> outcomes(n);
  std::vector<Running> running;
  std::size_t next = 0, done = 0;
  auto reap = [&] {
    int status = 0;
    const pid_t pid = ::wait(&status);
    if (pid < 0) {
      if (errno == EINTR) return;
      throw std::runtime_error(std::string("waiting for a sweep worker: ") + std::strerror(errno));
    }
    for (std::size_t k = 0; k < running.size(); ++k) {
      if (running[k].pid != pid) continue;
      const std::size_t i = running[k].index;
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - running[k].start).count();
      Outcome o = read_outcome(file_of(i, ".result"));
      if (WIFSIGNALED(status)) {
        o = {};
        o.error = true;
        o.error_text = "the worker died of signal " + std::to_string(WTERMSIG(status)) +
                       " (log: " + file_of(i, ".log").string() + ")";
      }
      ++done;
      const Case& c = sw.cases[i];
      std::string what = o.error ? "ERROR " + o.error_text : o.pass ? "PASS" : "FAIL";
      if (!o.error && !o.pass && !o.verdict.failures.empty()) what += ": " + o.verdict.failures.front();
      std::printf("[%zu/%zu] case %d %s: %s (%.1f s)\n", done, n, c.index, c.label.c_str(), what.c_str(), seconds);
      std::fflush(stdout);
      outcomes[i] = std::move(o);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
      return;
    }
  };
  while (done < n) {
    while (next < n && running.size() < static_cast<std::size_t>(std::max(1, opt.jobs))) {
      std::fflush(nullptr);
      const pid_t pid = ::fork();
      if (pid < 0) throw std::runtime_error("fork failed");
      if (pid == 0)
        work(sw.cases[next], opt, file_of(next, ".log"), file_of(next, ".result"), file_of(next, ".csv"),
             sw.spec.case_csv);
      running.push_back({pid, next, std::chrono::steady_clock::now()});
      ++next;
    }
    reap();
  }

  // The summary CSV: one row per case, its axis values, verdict and every metric.
  const fs::path summary = fs::absolute(opt.out / (tag + "_summary.csv"));
  {
    std::ofstream o(summary);
    o << "case,label";
    for (const auto& a : sw.spec.grid) o << "," << csv_field(a.name);
    o << ",pass,stopped_at";
    for (const auto& m : sw.cases.front().scenario.metrics) o << "," << csv_field(m.name);
    o << ",failures,diagnosis\n";
    for (std::size_t i = 0; i < n; ++i) {
      const Case& c = sw.cases[i];
      const Outcome& r = outcomes[i];
      o << c.index << "," << csv_field(c.label);
      for (const auto& v : c.values) o << "," << csv_field(v);
      o << "," << (r.error ? "error" : r.pass ? "1" : "0") << "," << r.stopped_at;
      for (const auto& m : c.scenario.metrics) {
        std::string cell;
        for (const auto& f : r.figures)
          if (f.name == m.name) cell = f.figure.ok() ? fmt(f.figure.value, "%.6g") : "n/a";
        o << "," << cell;
      }
      std::string failures;
      for (const auto& f : r.verdict.failures) failures += (failures.empty() ? "" : "; ") + f;
      o << "," << csv_field(r.error ? r.error_text : failures) << "," << csv_field(r.diagnosis) << "\n";
    }
  }
  if (!sw.spec.figure.empty()) {
    std::vector<PlotSeries> series;
    for (std::size_t i = 0; i < n; ++i)
      if (!outcomes[i].error) series.push_back({sw.cases[i].label, file_of(i, ".csv")});
    plot_overlay(series, sw.spec.figure, fs::absolute(opt.out / (tag + ".png")), tag, stdout);
  }

  std::size_t passed = 0, errors = 0;
  for (const auto& r : outcomes) {
    passed += (!r.error && r.pass) ? 1 : 0;
    errors += r.error ? 1 : 0;
  }
  const double rate = 100.0 * static_cast<double>(passed) / static_cast<double>(n);
  std::printf("summary: %s\n", summary.c_str());
  if (passed < n) std::printf("failing cases (%zu of %zu):\n", n - passed, n);
  for (std::size_t i = 0; i < n; ++i) {
    const Outcome& r = outcomes[i];
    if (!r.error && r.pass) continue;
    const Case& c = sw.cases[i];
    std::printf("  case %d %s:\n", c.index, c.label.c_str());
    if (r.error) std::printf("    ERROR %s\n", r.error_text.c_str());
    for (const auto& f : r.verdict.failures) std::printf("    FAIL %s\n", f.c_str());
    if (!r.diagnosis.empty()) std::printf("    why: %s\n", r.diagnosis.c_str());
  }
  std::printf("FIGURE %s.pass_rate %.4g %%\n", sw.name.c_str(), rate);
  std::printf("FIGURE %s.cases %zu count\n", sw.name.c_str(), n);
  std::printf("FIGURE %s.passed %zu count\n", sw.name.c_str(), passed);
  const bool pass = errors == 0 && rate >= sw.spec.min_pass_rate - 1e-9;
  std::printf("%s %s (pass rate %.4g %%, needs %.4g %%)\n",
              errors ? "ERROR"
              : pass ? "PASS"
                     : "FAIL",
              tag.c_str(), rate, sw.spec.min_pass_rate);
  return pass ? 0 : 1;  // docs/cli.md: a case in error is a failure (1), as a low pass rate
}

}  // namespace legd::scenario
