#include "output.hpp"

#include <cstdlib>
#include <fstream>
#include <functional>
#include <string_view>

namespace legd::scenario {
namespace {

// A CSV column: name, unit of the value written, printf format, and how plots show it.
struct Column {
  std::string_view name;
  std::string_view unit;
  const char* format;
  double plot_scale;
  std::string_view plot_unit;
  std::function<double(const Sample&)> get;
  bool plot_log = false;  // plotted on a log scale (values spanning decades: the QP cost)
};

const std::vector<Column>& columns() {
  static const std::vector<Column> c = [] {
    std::vector<Column> v;
    auto add = [&](std::string_view n, std::string_view u, const char* f, double scale, std::string_view pu,
                   std::function<double(const Sample&)> g) {
      v.push_back({n, u, f, scale, pu, std::move(g)});
    };
    add("t", "s", "%.4f", 1, "s", [](const Sample& s) { return s.t; });
    add("px", "m", "%.6f", 1, "m", [](const Sample& s) { return s.p.x(); });
    add("py", "m", "%.6f", 1, "m", [](const Sample& s) { return s.p.y(); });
    add("pz", "m", "%.6f", 1, "m", [](const Sample& s) { return s.p.z(); });
    add("x_G", "m", "%.6f", 1, "m", [](const Sample& s) { return s.p_G.x(); });
    add("y_G", "m", "%.6f", 1, "m", [](const Sample& s) { return s.p_G.y(); });
    add("z_G", "m", "%.6f", 1, "m", [](const Sample& s) { return s.p_G.z(); });
    add("yaw", "rad", "%.6f", 1, "rad", [](const Sample& s) { return s.yaw; });
    add("yaw_cmd", "rad", "%.6f", 1, "rad", [](const Sample& s) { return s.yaw_cmd; });
    for (std::size_t i = 0; i < 3; ++i) {
      static const char* names[3] = {"e_x", "e_y", "e_z"};
      add(names[i], "m", "%.6e", 1e3, "mm", [i](const Sample& s) { return s.e_p[i]; });
    }
    for (std::size_t i = 0; i < 3; ++i) {
      static const char* names[3] = {"eo_x", "eo_y", "eo_z"};
      add(names[i], "rad", "%.6e", 180.0 / 3.14159265358979323846, "deg", [i](const Sample& s) { return s.e_o[i]; });
    }
    for (std::size_t i = 0; i < 6; ++i) {
      static const char* names[6] = {"fhat_x", "fhat_y", "fhat_z", "fhat_rx", "fhat_ry", "fhat_rz"};
      add(names[i], i < 3 ? "N" : "Nm", "%.4f", 1, i < 3 ? "N" : "Nm", [i](const Sample& s) { return s.fhat[i]; });
    }
    add("qp_status", "", "%.0f", 1, "", [](const Sample& s) { return s.qp_status; });
    add("update_status", "", "%.0f", 1, "", [](const Sample& s) { return s.update_status; });
    add("qp_cost", "", "%.6e", 1, "", [](const Sample& s) { return s.qp_cost; });
    v.back().plot_log = true;
    add("qp_iterations", "", "%.0f", 1, "", [](const Sample& s) { return s.qp_iterations; });
    // The QP's active set (bit 5 f + r foot rows, 20 + j torque bounds) and the plugin's own
    // status word, as integers (docs/controller.md has impedance_qp's bits).
    add("qp_active", "", "%.0f", 1, "", [](const Sample& s) { return static_cast<double>(s.qp_active); });
    add("plugin_status", "", "%.0f", 1, "", [](const Sample& s) { return s.plugin_status; });
    for (std::size_t f = 0; f < 4; ++f) {
      static const char* plan[4] = {"plan_LF", "plan_RF", "plan_LH", "plan_RH"};
      static const char* touch[4] = {"touch_LF", "touch_RF", "touch_LH", "touch_RH"};
      static const char* meas[4] = {"measured_LF", "measured_RF", "measured_LH", "measured_RH"};
      static const char* slip[4] = {"slip_LF", "slip_RF", "slip_LH", "slip_RH"};
      add(plan[f], "", "%.0f", 1, "", [f](const Sample& s) { return s.planned[f]; });
      add(touch[f], "", "%.0f", 1, "", [f](const Sample& s) { return s.touch[f]; });
      add(meas[f], "", "%.0f", 1, "", [f](const Sample& s) { return s.measured[f]; });
      add(slip[f], "m/s", "%.5f", 1e3, "mm/s", [f](const Sample& s) { return s.slip[f].norm(); });
    }
    for (std::size_t f = 0; f < 4; ++f) {
      static const char* names[4][3] = {{"foot_LF_x", "foot_LF_y", "foot_LF_z"},
                                        {"foot_RF_x", "foot_RF_y", "foot_RF_z"},
                                        {"foot_LH_x", "foot_LH_y", "foot_LH_z"},
                                        {"foot_RH_x", "foot_RH_y", "foot_RH_z"}};
      for (int i = 0; i < 3; ++i)
        add(names[f][i], "m", "%.6f", 1, "m", [f, i](const Sample& s) { return s.p_foot[f][i]; });
    }
    for (std::size_t i = 0; i < 3; ++i) {
      static const char* names[3] = {"vx", "vy", "vz"};
      add(names[i], "m/s", "%.5f", 1, "m/s", [i](const Sample& s) { return s.v[static_cast<Eigen::Index>(i)]; });
    }
    add("omega_z", "rad/s", "%.5f", 1, "rad/s", [](const Sample& s) { return s.omega_z; });
    add("walk", "", "%.0f", 1, "", [](const Sample& s) { return s.walk; });
    add("vx_cmd", "m/s", "%.4f", 1, "m/s", [](const Sample& s) { return s.cmd_vx; });
    add("vy_cmd", "m/s", "%.4f", 1, "m/s", [](const Sample& s) { return s.cmd_vy; });
    add("yaw_rate_cmd", "rad/s", "%.4f", 1, "rad/s", [](const Sample& s) { return s.cmd_yaw; });
    add("compensation", "", "%.0f", 1, "", [](const Sample& s) { return s.compensation; });
    add("payload_kg", "kg", "%.2f", 1, "kg", [](const Sample& s) { return s.payload; });
    for (std::size_t i = 0; i < 3; ++i) {
      static const char* names[3] = {"push_fx", "push_fy", "push_fz"};
      add(names[i], "N", "%.2f", 1, "N", [i](const Sample& s) { return s.push[static_cast<Eigen::Index>(i)]; });
    }
    add("fallen", "", "%.0f", 1, "", [](const Sample& s) { return s.fallen; });
    add("unknown_weight", "N", "%.3f", 1, "N", [](const Sample& s) { return s.unknown_weight; });
    for (std::size_t i = 0; i < 3; ++i) {
      static const char* names[3] = {"est_px", "est_py", "est_pz"};
      add(names[i], "m", "%.6f", 1, "m", [i](const Sample& s) { return s.p_est[static_cast<Eigen::Index>(i)]; });
    }
    for (std::size_t i = 0; i < 3; ++i) {
      static const char* names[3] = {"est_vx", "est_vy", "est_vz"};
      add(names[i], "m/s", "%.5f", 1, "m/s", [i](const Sample& s) { return s.v_est[static_cast<Eigen::Index>(i)]; });
    }
    return v;
  }();
  return c;
}

const Column* find_column(std::string_view name) {
  for (const Column& c : columns())
    if (c.name == name) return &c;
  return nullptr;
}

bool have_gnuplot(std::FILE* log) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) return true;
  std::fprintf(log, "note: gnuplot not found, no PNG written (install gnuplot-nox, tools/install-deps.sh)\n");
  return false;
}

void run_gnuplot(const std::filesystem::path& gp, const std::filesystem::path& png, std::FILE* log) {
  const std::string cmd = "gnuplot '" + gp.string() + "'";
  if (std::system(cmd.c_str()) != 0)
    std::fprintf(log, "note: gnuplot failed, no PNG (%s)\n", cmd.c_str());
  else
    std::fprintf(log, "plot: %s\n", png.string().c_str());
}

// `u 1:(\$N*scale)` of a column, and its label with the plot unit.
std::string using_of(const Column& c) {
  const int n = csv_column(c.name);
  char buf[64];
  if (c.plot_log)
    std::snprintf(buf, sizeof buf, "u 1:($%d+1e-6)", n);  // zero cost: at the floor, not dropped
  else if (c.plot_scale == 1.0)
    std::snprintf(buf, sizeof buf, "u 1:%d", n);
  else
    std::snprintf(buf, sizeof buf, "u 1:($%d*%g)", n, c.plot_scale);
  return buf;
}

}  // namespace

int csv_column(std::string_view name) {
  const auto& c = columns();
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i].name == name) return static_cast<int>(i) + 1;
  return 0;
}

void write_csv(const std::filesystem::path& file, std::span<const Sample> samples) {
  std::ofstream o(file);
  const auto& cols = columns();
  for (std::size_t i = 0; i < cols.size(); ++i) o << (i ? "," : "") << cols[i].name;
  o << '\n';
  char buf[64];
  for (const Sample& s : samples) {
    for (std::size_t i = 0; i < cols.size(); ++i) {
      std::snprintf(buf, sizeof buf, cols[i].format, cols[i].get(s));
      o << (i ? "," : "") << buf;
    }
    o << '\n';
  }
}

void plot_run(const std::filesystem::path& csv, const std::filesystem::path& png, const std::string& title,
              std::FILE* log) {
  if (!have_gnuplot(log)) return;
  const auto gp = std::filesystem::path(png).replace_extension(".gp");
  std::string f = "'";  // (built in steps: GCC 12's -Wrestrict misfires on "'" + s + "'")
  f += csv.string();
  f += '\'';
  auto line = [&](std::string_view name, std::string_view label) {
    return using_of(*find_column(name)) + " w l t '" + std::string(label) + "'";
  };
  {
    std::ofstream o(gp);
    o << "set terminal pngcairo size 1200,1250 noenhanced\n"
      << "set output '" << png.string() << "'\n"
      << "set datafile separator ','\n"
      << "set grid\nset xlabel 't [s]'\n"
      << "set multiplot layout 5,1 title '" << title << "'\n"
      << "set ylabel 'mm'\nplot " << f << ' ' << line("e_z", "e_z") << ", '' " << line("e_x", "e_x") << ", '' "
      << line("e_y", "e_y") << "\n"
      << "set ylabel 'N'\nplot " << f << ' ' << line("fhat_z", "F_hat_z") << ", '' " << line("fhat_x", "F_hat_x")
      << ", '' " << line("fhat_y", "F_hat_y") << ", '' " << line("push_fx", "push f_x") << ", '' "
      << line("push_fy", "push f_y") << ", '' " << line("push_fz", "push f_z") << "\n"
      << "set ylabel 'm/s, m'\nplot " << f << ' ' << line("vx", "v_x") << ", '' " << line("vx_cmd", "v_x cmd")
      << ", '' " << line("vy", "v_y") << ", '' " << line("vy_cmd", "v_y cmd") << ", '' " << line("px", "x") << "\n"
      << "set ylabel 'QP cost (+1e-6, log)'\nset logscale y\nset format y '%g'\nplot " << f << ' '
      << line("qp_cost", "qp_cost") << "\nunset logscale y\nset format y '% h'\n"
      << "set ylabel 'contact (planned; true dotted)'\nset yrange [-0.5:8]\nplot " << f;
    const char* feet[4] = {"LF", "RF", "LH", "RH"};
    for (int i = 0; i < 4; ++i) {
      o << (i ? ", ''" : "") << " u 1:($" << csv_column(std::string("plan_") + feet[i]) << "+" << 2 * i
        << ") w l t 'plan " << feet[i] << "', '' u 1:($" << csv_column(std::string("touch_") + feet[i]) << "*0.8+"
        << 2 * i << ") w l dt 3 t 'true " << feet[i] << "'";
    }
    o << "\nunset multiplot\n";
  }
  run_gnuplot(gp, png, log);
}

void plot_overlay(std::span<const PlotSeries> series, std::span<const std::string> signals,
                  const std::filesystem::path& png, const std::string& title, std::FILE* log) {
  if (series.empty() || signals.empty() || !have_gnuplot(log)) return;
  const auto gp = std::filesystem::path(png).replace_extension(".gp");
  {
    std::ofstream o(gp);
    o << "set terminal pngcairo size 1200," << 300 * signals.size() + 100 << " noenhanced\n"
      << "set output '" << png.string() << "'\n"
      << "set datafile separator ','\n"
      << "set grid\nset xlabel 't [s]'\nset key outside right\n"
      << "set multiplot layout " << signals.size() << ",1 title '" << title << "'\n";
    for (const std::string& name : signals) {
      const Column* c = find_column(name);
      if (c == nullptr) continue;
      o << (c->plot_log ? "set logscale y\nset format y '%g'\n" : "unset logscale y\nset format y '% h'\n")
        << "set ylabel '" << c->name
        << (c->plot_unit.empty() ? "" : " [" + std::string(c->plot_unit) + "]") << (c->plot_log ? " (+1e-6, log)" : "")
        << "'\nplot ";
      for (std::size_t i = 0; i < series.size(); ++i) {
        o << (i ? ", " : "") << "'" << series[i].csv.string() << "' " << using_of(*c) << " w l t '" << series[i].label
          << "'";
      }
      o << '\n';
    }
    o << "unset multiplot\n";
  }
  run_gnuplot(gp, png, log);
}

bool is_csv_column(std::string_view name) { return find_column(name) != nullptr; }

}  // namespace legd::scenario
