#include "report.hpp"

#include <fstream>
#include <sstream>

namespace legd::scenario {
namespace {

// Tabs and newlines inside a field would break the record format.
std::string clean(std::string s) {
  for (char& c : s)
    if (c == '\t' || c == '\n') c = ' ';
  return s;
}

const char* state_name(Figure::State s) {
  switch (s) {
    case Figure::State::kOk:
      return "ok";
    case Figure::State::kNotApplicable:
      return "na";
    case Figure::State::kUnavailable:
      return "unavailable";
    case Figure::State::kError:
      return "error";
  }
  return "error";
}

}  // namespace

Outcome evaluate(const Scenario& scenario, const RunResult& run) {
  Outcome o;
  o.stopped_at = run.context.stopped_at;
  o.figures = figures_of(scenario, run);
  o.verdict = judge(scenario, o.figures, run.context.short_run);
  // A metric the scenario cannot compute (a window without samples) fails the run,
  // criterion or not; one the plugin cannot provide fails only its criteria.
  for (const auto& f : o.figures) {
    if (f.figure.state == Figure::State::kError) {
      const std::string text = f.name + ": cannot be computed: " + f.figure.note;
      bool listed = false;
      for (const auto& x : o.verdict.failures) listed = listed || x == text;
      if (!listed) o.verdict.failures.push_back(text);
      o.verdict.pass = false;
    }
  }
  o.diagnosis = diagnose(run.samples);
  o.pass = o.verdict.pass;
  return o;
}

void print_outcome(std::FILE* out, const Scenario& sc, const Outcome& o, const std::string& tag) {
  if (o.error) {
    std::fprintf(out, "ERROR %s: %s\n", tag.c_str(), o.error_text.c_str());
    return;
  }
  for (const auto& f : o.verdict.failures) std::fprintf(out, "FAIL %s\n", f.c_str());
  for (const auto& n : o.verdict.notes) std::fprintf(out, "note: %s\n", n.c_str());
  if (!o.diagnosis.empty()) std::fprintf(out, "why: %s\n", o.diagnosis.c_str());
  for (const auto& [name, f] : o.figures) {
    if (f.ok()) {
      std::fprintf(out, "FIGURE %s.%s %.4g %s\n", sc.name.c_str(), name.c_str(), f.value, f.unit.c_str());
    } else if (f.state == Figure::State::kNotApplicable) {
      std::fprintf(out, "note: %s.%s n/a: %s\n", sc.name.c_str(), name.c_str(), f.note.c_str());
    } else if (f.state == Figure::State::kUnavailable) {
      bool said = false;  // by a failed criterion
      for (const auto& x : o.verdict.failures) said = said || x.rfind(name + ":", 0) == 0;
      if (!said) std::fprintf(out, "note: %s.%s not available: %s\n", sc.name.c_str(), name.c_str(), f.note.c_str());
    }
  }
  std::fprintf(out, "%s %s\n", o.pass ? "PASS" : "FAIL", tag.c_str());
}

void write_outcome(const std::filesystem::path& file, const Outcome& o) {
  std::ofstream out(file);
  out << "pass\t" << (o.pass ? 1 : 0) << "\n";
  if (o.error) out << "error\t" << clean(o.error_text) << "\n";
  out.precision(17);
  out << "stopped_at\t" << o.stopped_at << "\n";
  if (!o.diagnosis.empty()) out << "diagnosis\t" << clean(o.diagnosis) << "\n";
  for (const auto& [name, f] : o.figures) {
    out << "figure\t" << name << "\t" << state_name(f.state) << "\t" << f.value << "\t" << f.unit << "\t"
        << clean(f.note) << "\n";
  }
  for (const auto& f : o.verdict.failures) out << "failure\t" << clean(f) << "\n";
  for (const auto& n : o.verdict.notes) out << "note\t" << clean(n) << "\n";
}

Outcome read_outcome(const std::filesystem::path& file) {
  Outcome o;
  std::ifstream in(file);
  if (!in) {
    o.error = true;
    o.error_text = "no result from the worker (" + file.string() + ")";
    return o;
  }
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string part; std::getline(ss, part, '\t');) f.push_back(part);
    if (f.empty()) continue;
    const std::string& kind = f[0];
    auto at = [&](std::size_t i) { return i < f.size() ? f[i] : std::string(); };
    if (kind == "pass") o.pass = at(1) == "1";
    if (kind == "error") o.error = true, o.error_text = at(1);
    if (kind == "stopped_at") o.stopped_at = std::stod(at(1));
    if (kind == "diagnosis") o.diagnosis = at(1);
    if (kind == "failure") o.verdict.failures.push_back(at(1));
    if (kind == "note") o.verdict.notes.push_back(at(1));
    if (kind == "figure") {
      NamedFigure nf;
      nf.name = at(1);
      const std::string state = at(2);
      nf.figure.state = state == "ok"            ? Figure::State::kOk
                        : state == "na"          ? Figure::State::kNotApplicable
                        : state == "unavailable" ? Figure::State::kUnavailable
                                                 : Figure::State::kError;
      nf.figure.value = at(3).empty() ? 0.0 : std::stod(at(3));
      nf.figure.unit = at(4);
      nf.figure.note = at(5);
      o.figures.push_back(nf);
    }
  }
  o.verdict.pass = o.pass;
  return o;
}

}  // namespace legd::scenario
