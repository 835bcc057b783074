// legd::dynamics vs MuJoCo 2.2.2 on config/robot/anymal_b.urdf (floating base), one run.
// Each pair times like with like (see docs/results.md, "Dynamics"); both sides cycle
// through the same 64 random states. MuJoCo runs on two models of the same URDF:
//   mujoco        fixed links kept as bodies (fusestatic="false", what anymal_b.urdf's
//                 <mujoco> tag says): the feet and the IMU are bodies, 19 with the world
//   mujoco_fused  the same with fusestatic="true": fixed links fused into their parents, as
//                 legd::dynamics does (13 moving bodies + the world), so both sides
//                 propagate the same number of bodies; a foot is then a point of its shank
//                 (its Jacobian by mj_jac at that point, its drift from the shank's
//                 acceleration and velocity).
// Every frame the pairs need (the feet, the base) is looked up by name in each MuJoCo
// model, directly or through the body it is fused into; the program refuses to run if one
// is missing (it would otherwise time body -1). After Google Benchmark's own output it
// prints, last, the medians and ratios as FIGURE lines.
//
// Usage: bench_dynamics [URDF] [google-benchmark flags]; default repetitions 15.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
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

/// One MuJoCo model of the URDF with the states mapped into its qpos/qvel layout.
struct MjSide {
  const char* prefix = "mujoco";
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::vector<std::vector<double>> qpos, qvel, qacc, qfrc;  // the same physical states as ours
  std::vector<int> foot_bodies;            // the MuJoCo body that carries each foot
  std::vector<Eigen::Vector3d> foot_offset;  // the foot in that body's frame (zero if it is the foot)
  int base_body = -1;
  std::vector<double> jacp, jacr, res_nv;
};

struct Fixture {
  dyn::Model model;
  std::unique_ptr<dyn::Data> data;
  std::unique_ptr<dyn::WholeBodyTerms> terms;
  std::vector<Eigen::VectorXd> q, v, a, tau;  // ours
  std::vector<int> foot_frames;
  int base_frame = -1;
  dyn::Matrix6Xd J6;
  MjSide mj, fused;
};

std::unique_ptr<Fixture> fixture;
Fixture* fx = nullptr;

[[noreturn]] void refuse(const std::string& why) {
  std::fprintf(stderr, "bench_dynamics: %s\n", why.c_str());
  std::exit(1);
}

/// The URDF text with the <compiler fusestatic> of its <mujoco> tag set to `fuse` (a tag is
/// added if it has none), in a temporary file loaded like the tests load it (full precision).
mjModel* load_mujoco(const std::string& path, const std::string& root, bool fuse) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string xml = ss.str();
  const std::string from = fuse ? "fusestatic=\"false\"" : "fusestatic=\"true\"";
  const std::string to = fuse ? "fusestatic=\"true\"" : "fusestatic=\"false\"";
  if (xml.find("fusestatic=") == std::string::npos) {
    const std::size_t at = legd::dynamics::test::after_robot_tag(xml);
    if (at == std::string::npos) refuse(path + ": no <robot> element");
    xml.insert(at, "\n  <mujoco><compiler discardvisual=\"true\" " + from + "/></mujoco>\n");
  }
  for (std::size_t at = xml.find(from); at != std::string::npos; at = xml.find(from, at)) xml.replace(at, from.size(), to);
  const auto tmp = std::filesystem::temp_directory_path() /
                   ("legd_bench_dyn_" + std::to_string(::getpid()) + (fuse ? "_fused" : "") + ".urdf");
  { std::ofstream(tmp) << xml; }
  mjModel* m = nullptr;
  try {
    m = legd::dynamics::test::load_urdf_into_mujoco(tmp.string(), root);
  } catch (const std::exception& e) {
    std::filesystem::remove(tmp);
    refuse(e.what());
  }
  std::filesystem::remove(tmp);
  return m;
}

int frame_or_refuse(const dyn::Model& model, const std::string& name) {
  try {
    return model.frame_id(name);
  } catch (const std::exception& e) {
    refuse(std::string("frame ") + name + " is not in our model: " + e.what());
  }
}

void set_mj(MjSide& mj, int s) {
  std::copy(mj.qpos[s].begin(), mj.qpos[s].end(), mj.d->qpos);
  std::copy(mj.qvel[s].begin(), mj.qvel[s].end(), mj.d->qvel);
}

/// World position of foot f of side mj after mj_kinematics.
Eigen::Vector3d foot_point(const MjSide& mj, std::size_t f) {
  const int b = mj.foot_bodies[f];
  const Eigen::Map<const Eigen::Vector3d> p(mj.d->xpos + 3 * b);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(mj.d->xmat + 9 * b);
  return p + R * mj.foot_offset[f];
}

void setup_side(MjSide& mj, const char* prefix, const std::string& path, bool fuse) {
  const dyn::Model& model = fx->model;
  mj.prefix = prefix;
  mj.m = load_mujoco(path, model.body_names[0], fuse);
  mj.m->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_CONTACT;
  mj.d = mj_makeData(mj.m);
  // Each foot: its own body if MuJoCo kept it, else the body it was fused into (ours: the
  // frame's body, whose frame is the same link frame in both), at the frame's offset.
  for (const char* f : kFeet) {
    const dyn::Frame& fr = model.frames[static_cast<std::size_t>(frame_or_refuse(model, f))];
    int b = mj_name2id(mj.m, mjOBJ_BODY, f);
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    if (b < 0 && fuse && fr.body >= 0) {
      b = mj_name2id(mj.m, mjOBJ_BODY, model.body_names[static_cast<std::size_t>(fr.body)].c_str());
      offset = fr.p_BF;
    }
    if (b < 0)
      refuse(std::string("frame ") + f + " is not a body of the " + prefix + " model (nor the body it is fused into)");
    mj.foot_bodies.push_back(b);
    mj.foot_offset.push_back(offset);
  }
  mj.base_body = mj_name2id(mj.m, mjOBJ_BODY, model.body_names[0].c_str());
  if (mj.base_body < 0) refuse("the base " + model.body_names[0] + " is not a body of the " + prefix + " model");
  mj.jacp.assign(static_cast<std::size_t>(3 * model.nv), 0.0);
  mj.jacr.assign(static_cast<std::size_t>(3 * model.nv), 0.0);
  mj.res_nv.assign(static_cast<std::size_t>(model.nv), 0.0);
  // joint maps (by name)
  std::vector<int> dof(static_cast<std::size_t>(model.nv)), qadr(static_cast<std::size_t>(model.nq));
  for (int i = 0; i < model.nbodies; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const bool free = model.joint_type[ui] == dyn::JointType::kFree;
    const int j = mj_name2id(mj.m, mjOBJ_JOINT, free ? legd::dynamics::test::kFreeJointName : model.joint_names[ui].c_str());
    if (j < 0) refuse("joint " + model.joint_names[ui] + " is not in the " + prefix + " model");
    for (int k = 0; k < (free ? 6 : 1); ++k) dof[static_cast<std::size_t>(model.v_index[ui] + k)] = mj.m->jnt_dofadr[j] + k;
    for (int k = 0; k < (free ? 7 : 1); ++k) qadr[static_cast<std::size_t>(model.q_index[ui] + k)] = mj.m->jnt_qposadr[j] + k;
  }
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd& q = fx->q[static_cast<std::size_t>(s)];
    const Eigen::VectorXd& v = fx->v[static_cast<std::size_t>(s)];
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
      qacc[k] = fx->a[static_cast<std::size_t>(s)][i];
      qfrc[k] = fx->tau[static_cast<std::size_t>(s)][i];
    }
    mj.qpos.push_back(qpos);
    mj.qvel.push_back(qvel);
    mj.qacc.push_back(qacc);
    mj.qfrc.push_back(qfrc);
  }
}

void setup(const std::string& path) {
  fixture = std::make_unique<Fixture>();
  fx = fixture.get();
  fx->model = dyn::model_from_urdf_file(path);
  const dyn::Model& model = fx->model;
  fx->data = std::make_unique<dyn::Data>(model);
  for (const char* f : kFeet) fx->foot_frames.push_back(frame_or_refuse(model, f));
  fx->base_frame = model.frame_id(model.body_names[0]);
  fx->terms = std::make_unique<dyn::WholeBodyTerms>(model, fx->foot_frames, fx->base_frame);
  fx->J6 = dyn::Matrix6Xd::Zero(6, model.nv);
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
    fx->q.push_back(q);
    fx->v.push_back(v);
    fx->a.push_back(a);
    fx->tau.push_back(tau);
  }
  setup_side(fx->mj, "mujoco", path, false);
  setup_side(fx->fused, "mujoco_fused", path, true);
  if (fx->fused.m->nbody != model.nbodies + 1)
    refuse("the fused MuJoCo model has " + std::to_string(fx->fused.m->nbody) + " bodies, ours " +
           std::to_string(model.nbodies) + " + the world");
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
void mj_fk(benchmark::State& st, MjSide* mj) {
  int s = 0;
  for (auto _ : st) {
    set_mj(*mj, s);
    mj_kinematics(mj->m, mj->d);
    benchmark::DoNotOptimize(mj->d->xpos);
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
void mj_crba(benchmark::State& st, MjSide* mj) {
  set_mj(*mj, 0);
  mj_kinematics(mj->m, mj->d);
  mj_comPos(mj->m, mj->d);
  for (auto _ : st) {
    mj_crb(mj->m, mj->d);
    benchmark::DoNotOptimize(mj->d->qM);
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
void mj_mass_matrix(benchmark::State& st, MjSide* mj) {
  int s = 0;
  for (auto _ : st) {
    set_mj(*mj, s);
    mj_kinematics(mj->m, mj->d);
    mj_comPos(mj->m, mj->d);
    mj_crb(mj->m, mj->d);
    benchmark::DoNotOptimize(mj->d->qM);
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
void mj_nle(benchmark::State& st, MjSide* mj) {
  int s = 0;
  for (auto _ : st) {
    set_mj(*mj, s);
    mj_kinematics(mj->m, mj->d);
    mj_comPos(mj->m, mj->d);
    mj_comVel(mj->m, mj->d);
    mj_rne(mj->m, mj->d, 0, mj->d->qfrc_bias);
    benchmark::DoNotOptimize(mj->d->qfrc_bias);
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
void mj_rnea(benchmark::State& st, MjSide* mj) {
  int s = 0;
  for (auto _ : st) {
    set_mj(*mj, s);
    std::copy(mj->qacc[s].begin(), mj->qacc[s].end(), mj->d->qacc);
    mj_kinematics(mj->m, mj->d);
    mj_comPos(mj->m, mj->d);
    mj_comVel(mj->m, mj->d);
    mj_rne(mj->m, mj->d, 1, mj->res_nv.data());
    benchmark::DoNotOptimize(mj->res_nv.data());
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
void mj_aba(benchmark::State& st, MjSide* mj) {
  int s = 0;
  mjModel* m = mj->m;
  mjData* d = mj->d;
  for (auto _ : st) {
    set_mj(*mj, s);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_crb(m, d);
    mj_factorM(m, d);
    mj_comVel(m, d);
    mj_rne(m, d, 0, d->qfrc_bias);
    mju_sub(d->qacc, mj->qfrc[s].data(), d->qfrc_bias, m->nv);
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
void mj_jacobians(benchmark::State& st, MjSide* mj) {
  set_mj(*mj, 0);
  mj_kinematics(mj->m, mj->d);
  mj_comPos(mj->m, mj->d);
  for (auto _ : st) {
    for (std::size_t f = 0; f < mj->foot_bodies.size(); ++f) {
      const Eigen::Vector3d p = foot_point(*mj, f);
      mj_jac(mj->m, mj->d, mj->jacp.data(), mj->jacr.data(), p.data(), mj->foot_bodies[f]);
      benchmark::DoNotOptimize(mj->jacp.data());
    }
    mj_jacBody(mj->m, mj->d, mj->jacp.data(), mj->jacr.data(), mj->base_body);
    benchmark::DoNotOptimize(mj->jacp.data());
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
void mj_factor_solve(benchmark::State& st, MjSide* mj) {
  set_mj(*mj, 0);
  mj_kinematics(mj->m, mj->d);
  mj_comPos(mj->m, mj->d);
  mj_crb(mj->m, mj->d);
  for (auto _ : st) {
    std::copy(mj->qfrc[0].begin(), mj->qfrc[0].end(), mj->res_nv.begin());
    mj_factorM(mj->m, mj->d);
    mj_solveM(mj->m, mj->d, mj->res_nv.data(), mj->res_nv.data(), 1);
    benchmark::DoNotOptimize(mj->res_nv.data());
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
void mj_bundle(benchmark::State& st, MjSide* mj) {
  int s = 0;
  mjModel* m = mj->m;
  mjData* d = mj->d;
  double acc[6];
  for (auto _ : st) {
    set_mj(*mj, s);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_crb(m, d);
    mj_comVel(m, d);
    mj_rne(m, d, 0, d->qfrc_bias);
    for (std::size_t f = 0; f < mj->foot_bodies.size(); ++f) {
      const Eigen::Vector3d p = foot_point(*mj, f);
      mj_jac(m, d, mj->jacp.data(), mj->jacr.data(), p.data(), mj->foot_bodies[f]);
      benchmark::DoNotOptimize(mj->jacp.data());
    }
    mj_jacBody(m, d, mj->jacp.data(), mj->jacr.data(), mj->base_body);
    mju_zero(d->qacc, m->nv);
    mj_rnePostConstraint(m, d);
    for (std::size_t f = 0; f < mj->foot_bodies.size(); ++f) {
      const int b = mj->foot_bodies[f];
      mj_objectAcceleration(m, d, mjOBJ_XBODY, b, acc, 0);
      if (!mj->foot_offset[f].isZero()) {
        // A foot fused into its shank: the point's acceleration a + alpha x r + w x (w x r).
        double vel[6];
        mj_objectVelocity(m, d, mjOBJ_XBODY, b, vel, 0);
        const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->xmat + 9 * b);
        const Eigen::Vector3d r = R * mj->foot_offset[f];
        const Eigen::Map<const Eigen::Vector3d> w(vel), alpha(acc);
        Eigen::Map<Eigen::Vector3d> lin(acc + 3);
        lin += alpha.cross(r) + w.cross(w.cross(r));
      }
      benchmark::DoNotOptimize(acc);
    }
    mj_objectAcceleration(m, d, mjOBJ_XBODY, mj->base_body, acc, 0);
    benchmark::DoNotOptimize(acc);
    s = (s + 1) % kStates;
  }
}

// ---------------------------------------------------------------- reporting
struct Pair {
  const char* name;
  void (*ours)(benchmark::State&);
  void (*theirs)(benchmark::State&, MjSide*);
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
  MjSide* const sides[2] = {&fx->mj, &fx->fused};
  for (const Pair& p : kPairs) {
    benchmark::RegisterBenchmark((std::string("ours/") + p.name).c_str(), p.ours)
        ->Unit(benchmark::kMicrosecond)->Repetitions(15)->ReportAggregatesOnly(true)->MinTime(0.05);
    for (MjSide* side : sides) {
      benchmark::RegisterBenchmark((std::string(side->prefix) + "/" + p.name).c_str(), p.theirs, side)
          ->Unit(benchmark::kMicrosecond)->Repetitions(15)->ReportAggregatesOnly(true)->MinTime(0.05);
    }
  }
  benchmark::Initialize(&argc, argv);
  MedianCollector reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\nmodel %s: nq %d nv %d, ours %d moving bodies; MuJoCo nbody (with the world) %d with fixed links kept, %d "
              "fused\n",
              path.c_str(), fx->model.nq, fx->model.nv, fx->model.nbodies, fx->mj.m->nbody, fx->fused.m->nbody);
  auto has = [&](const std::string& k) { return reporter.medians.count(k) > 0; };
  std::printf("wall-clock medians (include other tenants' time slices on a shared VM):\n");
  for (const Pair& p : kPairs) {
    const std::string o = std::string("ours/") + p.name, t = std::string("mujoco/") + p.name,
                      f = std::string("mujoco_fused/") + p.name;
    if (has(o) && has(t) && has(f))
      std::printf("  %-16s ours %.4f us, mujoco %.4f us, mujoco_fused %.4f us\n", p.name, reporter.wall_medians[o],
                  reporter.wall_medians[t], reporter.wall_medians[f]);
  }
  std::printf("CPU-time medians of %d repetitions:\n", 15);
  std::printf("FIGURE dynamics.bodies.ours %d count\n", fx->model.nbodies);
  std::printf("FIGURE dynamics.bodies.mujoco %d count\n", fx->mj.m->nbody - 1);
  std::printf("FIGURE dynamics.bodies.mujoco_fused %d count\n", fx->fused.m->nbody - 1);
  for (const Pair& p : kPairs) {
    for (const char* side : {"ours", "mujoco", "mujoco_fused"}) {
      const std::string k = std::string(side) + "/" + p.name;
      if (!has(k)) continue;
      if (std::string(side) == "ours") std::printf("FIGURE dynamics.%s.median %.4f us\n", p.name, reporter.medians[k]);
      else std::printf("FIGURE dynamics.%s_%s.median %.4f us\n", side, p.name, reporter.medians[k]);
    }
  }
  for (const char* side : {"mujoco", "mujoco_fused"}) {
    for (const Pair& p : kPairs) {
      const std::string o = std::string("ours/") + p.name, t = std::string(side) + "/" + p.name;
      if (has(o) && has(t))
        std::printf("FIGURE ratio_vs_%s.%s %.3f ratio\n", side, p.name, reporter.medians[o] / reporter.medians[t]);
    }
  }
  for (MjSide* side : sides) {
    mj_deleteData(side->d);
    mj_deleteModel(side->m);
  }
  benchmark::Shutdown();
  return 0;
}
