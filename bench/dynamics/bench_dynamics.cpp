// legd::dynamics vs MuJoCo 2.2.2 on config/robot/anymal_b.urdf (floating base), one run.
// Each pair times like with like (see docs/results.md, "Dynamics"); both sides cycle
// through the same 64 random states. After Google Benchmark's own output the program
// prints, last, the medians and ratios as FIGURE lines.
//
// Usage: bench_dynamics [URDF] [google-benchmark flags]; default repetitions 15.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "legd/dynamics/dynamics.hpp"
#include "legd/dynamics/jacobians.hpp"
#include "legd/dynamics/kinematics.hpp"
#include "legd/dynamics/urdf.hpp"
#include "legd/dynamics/whole_body.hpp"
#include "mujoco_reference.hpp"  // tests/dynamics: the MuJoCo loader the tests use

namespace {

namespace dyn = legd::dynamics;

constexpr int kStates = 64;
const char* const kFeet[] = {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"};

struct Fixture {
  dyn::Model model;
  std::unique_ptr<dyn::Data> data;
  std::unique_ptr<dyn::WholeBodyTerms> terms;
  std::vector<Eigen::VectorXd> q, v, a, tau;      // ours
  std::vector<std::vector<double>> qpos, qvel, qacc, qfrc;  // MuJoCo's (same physical states)
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::vector<int> foot_frames, foot_bodies;
  int base_frame = -1, base_body = -1;
  dyn::Matrix6Xd J6;
  std::vector<double> jacp, jacr, res_nv;
};

std::unique_ptr<Fixture> fixture;
Fixture* fx = nullptr;

mjModel* load_mujoco(const std::string& path, const std::string& root) {
  try {
    return legd::dynamics::test::load_urdf_into_mujoco(path, root);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return nullptr;
  }
}

void set_mj(int s) {
  std::copy(fx->qpos[s].begin(), fx->qpos[s].end(), fx->d->qpos);
  std::copy(fx->qvel[s].begin(), fx->qvel[s].end(), fx->d->qvel);
}

void setup(const std::string& path) {
  fixture = std::make_unique<Fixture>();
  fx = fixture.get();
  fx->model = dyn::model_from_urdf_file(path);
  const dyn::Model& model = fx->model;
  fx->data = std::make_unique<dyn::Data>(model);
  fx->m = load_mujoco(path, model.body_names[0]);
  if (fx->m == nullptr) std::exit(1);
  fx->m->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_CONTACT;
  fx->d = mj_makeData(fx->m);
  for (const char* f : kFeet) {
    fx->foot_frames.push_back(model.frame_id(f));
    fx->foot_bodies.push_back(mj_name2id(fx->m, mjOBJ_BODY, f));
  }
  fx->base_frame = model.frame_id(model.body_names[0]);
  fx->base_body = mj_name2id(fx->m, mjOBJ_BODY, model.body_names[0].c_str());
  fx->terms = std::make_unique<dyn::WholeBodyTerms>(model, fx->foot_frames, fx->base_frame);
  fx->J6 = dyn::Matrix6Xd::Zero(6, model.nv);
  fx->jacp.assign(static_cast<std::size_t>(3 * model.nv), 0.0);
  fx->jacr.assign(static_cast<std::size_t>(3 * model.nv), 0.0);
  fx->res_nv.assign(static_cast<std::size_t>(model.nv), 0.0);
  // joint maps (by name) and random states
  std::vector<int> dof(static_cast<std::size_t>(model.nv)), qadr(static_cast<std::size_t>(model.nq));
  for (int i = 0; i < model.nbodies; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const bool free = model.joint_type[ui] == dyn::JointType::kFree;
    const int j = mj_name2id(fx->m, mjOBJ_JOINT, free ? legd::dynamics::test::kFreeJointName : model.joint_names[ui].c_str());
    for (int k = 0; k < (free ? 6 : 1); ++k) dof[static_cast<std::size_t>(model.v_index[ui] + k)] = fx->m->jnt_dofadr[j] + k;
    for (int k = 0; k < (free ? 7 : 1); ++k) qadr[static_cast<std::size_t>(model.q_index[ui] + k)] = fx->m->jnt_qposadr[j] + k;
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int s = 0; s < kStates; ++s) {
    Eigen::VectorXd q(model.nq), v(model.nv), a(model.nv), tau(model.nv);
    for (int i = 0; i < model.nq; ++i) q[i] = 3.0 * u(rng);
    q.segment<4>(3) = Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized();
    for (int i = 0; i < model.nv; ++i) {
      v[i] = 2.0 * u(rng);
      a[i] = 5.0 * u(rng);
      tau[i] = 20.0 * u(rng);
    }
    std::vector<double> qpos(static_cast<std::size_t>(model.nq)), qvel(static_cast<std::size_t>(model.nv)),
        qacc(static_cast<std::size_t>(model.nv)), qfrc(static_cast<std::size_t>(model.nv));
    for (int i = 0; i < model.nq; ++i) qpos[static_cast<std::size_t>(qadr[static_cast<std::size_t>(i)])] = q[i];
    // MuJoCo's free-joint velocity is [world linear; body angular]: map ours through R_WB.
    const Eigen::Matrix3d R = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).toRotationMatrix();
    Eigen::VectorXd vm = v;
    vm.head<3>() = R * v.head<3>();
    for (int i = 0; i < model.nv; ++i) {
      const auto k = static_cast<std::size_t>(dof[static_cast<std::size_t>(i)]);
      qvel[k] = vm[i];
      qacc[k] = a[i];
      qfrc[k] = tau[i];
    }
    fx->q.push_back(q);
    fx->v.push_back(v);
    fx->a.push_back(a);
    fx->tau.push_back(tau);
    fx->qpos.push_back(qpos);
    fx->qvel.push_back(qvel);
    fx->qacc.push_back(qacc);
    fx->qfrc.push_back(qfrc);
  }
}

// ---------------------------------------------------------------- pairs
// fk: poses of all bodies and frames from q.
void ours_fk(benchmark::State& st) {
  int s = 0;
  for (auto _ : st) {
    dyn::forward_kinematics(fx->model, *fx->data, fx->q[s]);
    benchmark::DoNotOptimize(fx->data->p_WF.data());
    s = (s + 1) % kStates;
  }
}
void mj_fk(benchmark::State& st) {
  int s = 0;
  for (auto _ : st) {
    set_mj(s);
    mj_kinematics(fx->m, fx->d);
    benchmark::DoNotOptimize(fx->d->xpos);
    s = (s + 1) % kStates;
  }
}

// crba: M given the position stage (ours: world inertias + CRBA after fk; MuJoCo: mj_crb
// after mj_kinematics + mj_comPos, which has already made the world inertias).
// (The "given" stage is computed once for one state before the loop: these calls only read
// it, and pausing the timer per iteration would cost more than the calls themselves.)
void ours_crba(benchmark::State& st) {
  dyn::forward_kinematics(fx->model, *fx->data, fx->q[0]);
  for (auto _ : st) {
    dyn::crba(fx->model, *fx->data);
    benchmark::DoNotOptimize(fx->data->M.data());
    benchmark::ClobberMemory();
  }
}
void mj_crba(benchmark::State& st) {
  set_mj(0);
  mj_kinematics(fx->m, fx->d);
  mj_comPos(fx->m, fx->d);
  for (auto _ : st) {
    mj_crb(fx->m, fx->d);
    benchmark::DoNotOptimize(fx->d->qM);
    benchmark::ClobberMemory();
  }
}

// mass_matrix: M from q.
void ours_mass_matrix(benchmark::State& st) {
  int s = 0;
  for (auto _ : st) {
    dyn::mass_matrix(fx->model, *fx->data, fx->q[s]);
    benchmark::DoNotOptimize(fx->data->M.data());
    s = (s + 1) % kStates;
  }
}
void mj_mass_matrix(benchmark::State& st) {
  int s = 0;
  for (auto _ : st) {
    set_mj(s);
    mj_kinematics(fx->m, fx->d);
    mj_comPos(fx->m, fx->d);
    mj_crb(fx->m, fx->d);
    benchmark::DoNotOptimize(fx->d->qM);
    s = (s + 1) % kStates;
  }
}

// nle: h = C v + g from (q, v).
void ours_nle(benchmark::State& st) {
  int s = 0;
  for (auto _ : st) {
    dyn::nonlinear_effects(fx->model, *fx->data, fx->q[s], fx->v[s]);
    benchmark::DoNotOptimize(fx->data->h.data());
    s = (s + 1) % kStates;
  }
}
void mj_nle(benchmark::State& st) {
  int s = 0;
  for (auto _ : st) {
    set_mj(s);
    mj_kinematics(fx->m, fx->d);
    mj_comPos(fx->m, fx->d);
    mj_comVel(fx->m, fx->d);
    mj_rne(fx->m, fx->d, 0, fx->d->qfrc_bias);
    benchmark::DoNotOptimize(fx->d->qfrc_bias);
    s = (s + 1) % kStates;
  }
}

// rnea: tau = M a + h from (q, v, a).
void ours_rnea(benchmark::State& st) {
  int s = 0;
  for (auto _ : st) {
    dyn::rnea(fx->model, *fx->data, fx->q[s], fx->v[s], fx->a[s]);
    benchmark::DoNotOptimize(fx->data->tau.data());
    s = (s + 1) % kStates;
  }
}
void mj_rnea(benchmark::State& st) {
  int s = 0;
  for (auto _ : st) {
    set_mj(s);
    std::copy(fx->qacc[s].begin(), fx->qacc[s].end(), fx->d->qacc);
    mj_kinematics(fx->m, fx->d);
    mj_comPos(fx->m, fx->d);
    mj_comVel(fx->m, fx->d);
    mj_rne(fx->m, fx->d, 1, fx->res_nv.data());
    benchmark::DoNotOptimize(fx->res_nv.data());
    s = (s + 1) % kStates;
  }
}

// aba: forward dynamics vdot from (q, v, tau). MuJoCo's unconstrained pipeline: position
// stage, CRB, factorisation, velocity stage, bias forces, then M^-1 (tau - bias).
void ours_aba(benchmark::State& st) {
  int s = 0;
  for (auto _ : st) {
    dyn::aba(fx->model, *fx->data, fx->q[s], fx->v[s], fx->tau[s]);
    benchmark::DoNotOptimize(fx->data->ddq.data());
    s = (s + 1) % kStates;
  }
}
void mj_aba(benchmark::State& st) {
  int s = 0;
  mjModel* m = fx->m;
  mjData* d = fx->d;
  for (auto _ : st) {
    set_mj(s);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_crb(m, d);
    mj_factorM(m, d);
    mj_comVel(m, d);
    mj_rne(m, d, 0, d->qfrc_bias);
    mju_sub(d->qacc, fx->qfrc[s].data(), d->qfrc_bias, m->nv);
    mj_solveM(m, d, d->qacc, d->qacc, 1);
    benchmark::DoNotOptimize(d->qacc);
    s = (s + 1) % kStates;
  }
}

// jacobians: the four foot Jacobians and the base Jacobian (6 x nv, world-aligned), given
// the position stage (ours: fk; MuJoCo: mj_kinematics + mj_comPos, which mj_jac needs).
void ours_jacobians(benchmark::State& st) {
  dyn::forward_kinematics(fx->model, *fx->data, fx->q[0]);
  for (auto _ : st) {
    for (int f : fx->foot_frames) {
      dyn::frame_jacobian(fx->model, *fx->data, f, dyn::ReferenceFrame::kWorldAligned, fx->J6);
      benchmark::DoNotOptimize(fx->J6.data());
    }
    dyn::frame_jacobian(fx->model, *fx->data, fx->base_frame, dyn::ReferenceFrame::kWorldAligned, fx->J6);
    benchmark::DoNotOptimize(fx->J6.data());
    benchmark::ClobberMemory();
  }
}
void mj_jacobians(benchmark::State& st) {
  set_mj(0);
  mj_kinematics(fx->m, fx->d);
  mj_comPos(fx->m, fx->d);
  for (auto _ : st) {
    for (int b : fx->foot_bodies) {
      mj_jac(fx->m, fx->d, fx->jacp.data(), fx->jacr.data(), fx->d->xpos + 3 * b, b);
      benchmark::DoNotOptimize(fx->jacp.data());
    }
    mj_jacBody(fx->m, fx->d, fx->jacp.data(), fx->jacr.data(), fx->base_body);
    benchmark::DoNotOptimize(fx->jacp.data());
    benchmark::ClobberMemory();
  }
}

// factor_solve: factorise M and solve one right-hand side, given M.
// (both copy the 18-entry right-hand side in each iteration)
void ours_factor_solve(benchmark::State& st) {
  Eigen::VectorXd x(fx->model.nv);
  dyn::mass_matrix(fx->model, *fx->data, fx->q[0]);
  for (auto _ : st) {
    x = fx->tau[0];
    dyn::factorize_mass_matrix(fx->model, *fx->data);
    dyn::solve_mass_matrix(fx->model, *fx->data, x);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
}
void mj_factor_solve(benchmark::State& st) {
  set_mj(0);
  mj_kinematics(fx->m, fx->d);
  mj_comPos(fx->m, fx->d);
  mj_crb(fx->m, fx->d);
  for (auto _ : st) {
    std::copy(fx->qfrc[0].begin(), fx->qfrc[0].end(), fx->res_nv.begin());
    mj_factorM(fx->m, fx->d);
    mj_solveM(fx->m, fx->d, fx->res_nv.data(), fx->res_nv.data(), 1);
    benchmark::DoNotOptimize(fx->res_nv.data());
    benchmark::ClobberMemory();
  }
}

// per_tick_bundle: kinematics, M, h, four foot Jacobians with their drift terms, and the base
// Jacobian with its drift, from (q, v). MuJoCo: position and velocity stages, mj_crb, mj_rne,
// 4 x mj_jac + mj_jacBody, and the drifts from mj_rnePostConstraint at qacc = 0 followed by
// mj_objectAcceleration for the five bodies (2.2.2 has no mj_jacDot).
void ours_bundle(benchmark::State& st) {
  int s = 0;
  for (auto _ : st) {
    dyn::compute_whole_body_terms(fx->model, *fx->data, fx->q[s], fx->v[s], *fx->terms);
    benchmark::DoNotOptimize(fx->terms->J_contact[0].data());
    benchmark::DoNotOptimize(fx->data->M.data());
    s = (s + 1) % kStates;
  }
}
void mj_bundle(benchmark::State& st) {
  int s = 0;
  mjModel* m = fx->m;
  mjData* d = fx->d;
  double acc[6];
  for (auto _ : st) {
    set_mj(s);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_crb(m, d);
    mj_comVel(m, d);
    mj_rne(m, d, 0, d->qfrc_bias);
    for (int b : fx->foot_bodies) {
      mj_jac(m, d, fx->jacp.data(), fx->jacr.data(), d->xpos + 3 * b, b);
      benchmark::DoNotOptimize(fx->jacp.data());
    }
    mj_jacBody(m, d, fx->jacp.data(), fx->jacr.data(), fx->base_body);
    mju_zero(d->qacc, m->nv);
    mj_rnePostConstraint(m, d);
    for (int b : fx->foot_bodies) {
      mj_objectAcceleration(m, d, mjOBJ_XBODY, b, acc, 0);
      benchmark::DoNotOptimize(acc);
    }
    mj_objectAcceleration(m, d, mjOBJ_XBODY, fx->base_body, acc, 0);
    benchmark::DoNotOptimize(acc);
    s = (s + 1) % kStates;
  }
}

// ---------------------------------------------------------------- reporting
struct Pair {
  const char* name;
  void (*ours)(benchmark::State&);
  void (*theirs)(benchmark::State&);
};
const Pair kPairs[] = {
    {"fk", ours_fk, mj_fk},
    {"crba", ours_crba, mj_crba},
    {"mass_matrix", ours_mass_matrix, mj_mass_matrix},
    {"nle", ours_nle, mj_nle},
    {"rnea", ours_rnea, mj_rnea},
    {"aba", ours_aba, mj_aba},
    {"jacobians", ours_jacobians, mj_jacobians},
    {"factor_solve", ours_factor_solve, mj_factor_solve},
    {"per_tick_bundle", ours_bundle, mj_bundle},
};

class MedianCollector : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
        // CPU time: on a shared, loaded VM wall time also counts other tenants' slices.
        medians[r.run_name.function_name] = r.GetAdjustedCPUTime();  // microseconds
        wall_medians[r.run_name.function_name] = r.GetAdjustedRealTime();
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> medians, wall_medians;
};

}  // namespace

int main(int argc, char** argv) {
  std::string path = std::string(LEGD_SOURCE_DIR) + "/config/robot/anymal_b.urdf";
  if (argc > 1 && argv[1][0] != '-') {
    path = argv[1];
    for (int i = 1; i + 1 < argc; ++i) argv[i] = argv[i + 1];
    --argc;
  }
  setup(path);
  for (const Pair& p : kPairs) {
    for (int side = 0; side < 2; ++side) {
      const std::string name = std::string(side == 0 ? "ours/" : "mujoco/") + p.name;
      benchmark::RegisterBenchmark(name.c_str(), side == 0 ? p.ours : p.theirs)
          ->Unit(benchmark::kMicrosecond)
          ->Repetitions(15)
          ->ReportAggregatesOnly(true)
          ->MinTime(0.05);
    }
  }
  benchmark::Initialize(&argc, argv);
  MedianCollector reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\nmodel %s: nq %d nv %d bodies %d (MuJoCo nbody %d)\n", path.c_str(), fx->model.nq,
              fx->model.nv, fx->model.nbodies, fx->m->nbody);
  std::printf("wall-clock medians (include other tenants' time slices on a shared VM):\n");
  for (const Pair& p : kPairs) {
    const std::string o = std::string("ours/") + p.name, t = std::string("mujoco/") + p.name;
    if (reporter.wall_medians.count(o) && reporter.wall_medians.count(t)) {
      std::printf("  %-16s ours %.4f us, mujoco %.4f us\n", p.name, reporter.wall_medians[o], reporter.wall_medians[t]);
    }
  }
  std::printf("CPU-time medians of %d repetitions:\n", 15);
  for (const Pair& p : kPairs) {
    const std::string o = std::string("ours/") + p.name, t = std::string("mujoco/") + p.name;
    if (reporter.medians.count(o)) std::printf("FIGURE dynamics.%s.median %.4f us\n", p.name, reporter.medians[o]);
    if (reporter.medians.count(t)) std::printf("FIGURE dynamics.mujoco_%s.median %.4f us\n", p.name, reporter.medians[t]);
  }
  for (const Pair& p : kPairs) {
    const std::string o = std::string("ours/") + p.name, t = std::string("mujoco/") + p.name;
    if (reporter.medians.count(o) && reporter.medians.count(t)) {
      std::printf("FIGURE ratio_vs_mujoco.%s %.3f ratio\n", p.name, reporter.medians[o] / reporter.medians[t]);
    }
  }
  mj_deleteData(fx->d);
  mj_deleteModel(fx->m);
  benchmark::Shutdown();
  return 0;
}
