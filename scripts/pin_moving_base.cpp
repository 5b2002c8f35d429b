// Pinocchio baseline of the moving-base control tick (issue 13, "Performance"): the two-arm
// pair on a free-floating base (robots/space_ur5: two UR5 on a 300 kg platform, zero gravity),
// written as a Pinocchio user would today. The model is one pinocchio::Model: a free-flyer root
// joint carrying the [base] body (mass, inertia about its CM = the base frame origin, from
// pair.toml), each arm's URDF appended with pinocchio::appendModel at its base_pose in the base
// frame (so each arm's base_link is lumped into the platform, as SPEC.md section 6 says). Every
// number comes from the pair.toml given on the command line (gravity, [base], [[arm]] urdf,
// tip_link, base_pose, grasp, [object], [distribution]); nothing about the pair is hard-coded.
//
// The timed tick is the moving-base extension of the fixed baseline's "tick via rnea (smart)"
// (../shared/anchors/pinocchio-baseline/pin_tick.cpp; SPEC.md section 3, "equivalent inverse-
// dynamics form"): inputs q (base pose + 12 joints), v (base twist + 12 rates) satisfying the
// closure, the commanded object acceleration xdd (tau_p) and internal wrench eps (tau_f); output
// the joint torques tau (12) that realise them with the base unactuated (f_b = 0, free-floating;
// S eq. 42-49 reach the same tau). Per tick:
//   1. forwardKinematics(q, v, 0); crba(q, WORLD) (mass matrix, 18 x 18, and the joint Jacobians);
//      nonLinearEffects(q, v) (bias, 18): three passes over the floating tree.
//   2. per tip: frame placement, frame Jacobian (6 x 18: base columns + the arm's), classical
//      acceleration at q_ddot = 0, base acceleration = 0 (base twist included), LOCAL_WORLD_ALIGNED;
//      r_i = R_tip,i grasp_i.xyz.
//   3. the object: nu = sum c_i L_i^-T t_i (object twist), Y = Lambda xdd + [-m g; w x K w],
//      f_c = Phi Y + Psi eps (weighted / no-squeeze distribution), the tips' required classical
//      accelerations L_i^T xdd + [(w x r_i) x w; 0].
//   4. the closed chain with the base rows: J_q,i qdd_i = e_i - J_b,i a_b (e_i = required minus
//      bias) gives qdd_i = g_i - G_i a_b; the base rows of M a + nle + J^T f_c = [0; tau] give the
//      6 x 6 system (M_bb - sum M_bq,i G_i) a_b = -nle_b - sum J_b,i^T f_ci - sum M_bq,i g_i;
//      then tau_i = M_q,i b a_b + M_q,i q,i qdd_i + nle_q,i + J_q,i^T f_ci.
// The base acceleration a_b is Pinocchio's free-flyer one (spatial, base axes); tau does not
// depend on that choice.
//
// Method as pin_tick's: 256 random states (joints uniform in [-2, 2] rad, random base pose and
// twist, joint rates made closure-consistent), mean of 200000 calls after 20000 warm-up calls, best
// of 5 batches. Output lines `<name> <value> ns` (read by `coopdyn bench --table --pinocchio`),
// then the checks (lines not ending in "ns"):
//   - the lumped platform (mass, CM, inertia about the CM) against the hand computation of
//     codegen/tests/frontend_base.rs;
//   - the model: with the base at rest and zero base acceleration the tree's RNEA joint torques
//     equal the fixed-base arms' (each arm a separate model mounted at the base pose, gravity on);
//   - the tick: forward dynamics by ABA (no CRBA, none of the tick's algebra) with tau and the
//     object's wrenches on the tips as external forces gives back the tick's accelerations, the
//     base unactuated, and the tips' commanded classical accelerations;
//   - the limit of a very heavy base at rest: the tick's tau approaches the fixed-base
//     inverse-dynamics form (per-arm RNEA + J^T f_c, pin_tick's "smart" tick) on the same mounts.
// Built and run by scripts/bench_table.sh (same flags as the anchor's build.sh):
//   pin_moving_base robots/space_ur5/pair.toml
#include <pinocchio/multibody.hpp>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/center-of-mass.hpp>
#include <pinocchio/algorithm/compute-all-terms.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <Eigen/SVD>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace pinocchio;
typedef Eigen::Matrix<double, 6, 6> M6;
typedef Eigen::Matrix<double, 6, 1> V6;
typedef Eigen::Matrix<double, 6, 7> M6x7;
typedef Eigen::Matrix<double, 6, Eigen::Dynamic> M6x;
typedef Eigen::Matrix3d M3;
typedef Eigen::Vector3d V3;
typedef Eigen::VectorXd VX;

static M3 skew(const V3& v) {
  M3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// ---- the subset of TOML that pair.toml uses: tables, arrays of tables, `key = value` with
// numbers, strings, one-line arrays of numbers and one-line inline tables of those.
struct Toml {
  std::map<std::string, std::string> kv;  // "base.mass", "arm.1.base_pose.xyz", ...
  std::string dir;                        // the file's folder (URDF paths are relative to it)

  static std::string trim(const std::string& s) {
    const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
    return a == std::string::npos ? "" : s.substr(a, b - a + 1);
  }
  static std::string strip_comment(const std::string& s) {
    bool in_str = false;
    for (size_t i = 0; i < s.size(); ++i) {
      if (s[i] == '"') in_str = !in_str;
      if (s[i] == '#' && !in_str) return s.substr(0, i);
    }
    return s;
  }
  // Splits "a = 1, b = [1, 2]" at the commas outside brackets.
  static std::vector<std::string> split_top(const std::string& s) {
    std::vector<std::string> out;
    int depth = 0;
    size_t start = 0;
    for (size_t i = 0; i < s.size(); ++i) {
      if (s[i] == '[' || s[i] == '{') depth++;
      if (s[i] == ']' || s[i] == '}') depth--;
      if (s[i] == ',' && depth == 0) {
        out.push_back(trim(s.substr(start, i - start)));
        start = i + 1;
      }
    }
    if (!trim(s.substr(start)).empty()) out.push_back(trim(s.substr(start)));
    return out;
  }
  void put(const std::string& key, const std::string& value, int line) {
    if (!value.empty() && value[0] == '{') {
      if (value.back() != '}') fail(line, "inline table not closed on its line");
      for (const std::string& item : split_top(value.substr(1, value.size() - 2))) {
        const size_t eq = item.find('=');
        if (eq == std::string::npos) fail(line, "expected 'key = value' in an inline table");
        put(key + "." + trim(item.substr(0, eq)), trim(item.substr(eq + 1)), line);
      }
      return;
    }
    if (!value.empty() && value[0] == '[' && value.back() != ']')
      fail(line, "array not closed on its line (multi-line arrays are not read here)");
    kv[key] = value;
  }
  [[noreturn]] static void fail(int line, const std::string& msg) {
    throw std::runtime_error("pair.toml line " + std::to_string(line) + ": " + msg);
  }
  explicit Toml(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path);
    const size_t slash = path.find_last_of('/');
    dir = slash == std::string::npos ? "." : path.substr(0, slash);
    std::map<std::string, int> counts;
    std::string prefix, raw;
    int line = 0;
    while (std::getline(in, raw)) {
      ++line;
      const std::string s = trim(strip_comment(raw));
      if (s.empty()) continue;
      if (s.rfind("[[", 0) == 0) {
        const std::string name = trim(s.substr(2, s.find("]]") - 2));
        prefix = name + "." + std::to_string(counts[name]++) + ".";
      } else if (s[0] == '[') {
        prefix = trim(s.substr(1, s.find(']') - 1)) + ".";
      } else {
        const size_t eq = s.find('=');
        if (eq == std::string::npos) fail(line, "expected 'key = value'");
        put(prefix + trim(s.substr(0, eq)), trim(s.substr(eq + 1)), line);
      }
    }
    for (const auto& c : counts) kv[c.first + ".count"] = std::to_string(c.second);
  }
  bool has(const std::string& k) const { return kv.count(k) != 0; }
  const std::string& raw(const std::string& k) const {
    auto it = kv.find(k);
    if (it == kv.end()) throw std::runtime_error("pair.toml: missing '" + k + "'");
    return it->second;
  }
  double num(const std::string& k) const { return std::stod(raw(k)); }
  double num(const std::string& k, double dflt) const { return has(k) ? num(k) : dflt; }
  std::string str(const std::string& k) const {
    const std::string& v = raw(k);
    if (v.size() < 2 || v.front() != '"' || v.back() != '"')
      throw std::runtime_error("pair.toml: '" + k + "' is not a string");
    return v.substr(1, v.size() - 2);
  }
  std::vector<double> vec(const std::string& k) const {
    const std::string& v = raw(k);
    std::vector<double> out;
    for (const std::string& x : split_top(v.substr(1, v.size() - 2))) out.push_back(std::stod(x));
    return out;
  }
  V3 v3(const std::string& k) const {
    const std::vector<double> x = vec(k);
    if (x.size() != 3) throw std::runtime_error("pair.toml: '" + k + "' needs 3 entries");
    return V3(x[0], x[1], x[2]);
  }
  // `{ xyz = [..], rpy = [..] }`, URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
  SE3 pose(const std::string& k) const {
    const V3 xyz = has(k + ".xyz") ? v3(k + ".xyz") : V3::Zero();
    const V3 rpy = has(k + ".rpy") ? v3(k + ".rpy") : V3::Zero();
    const M3 R = (Eigen::AngleAxisd(rpy.z(), V3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), V3::UnitY()) *
                  Eigen::AngleAxisd(rpy.x(), V3::UnitX()))
                     .toRotationMatrix();
    return SE3(R, xyz);
  }
  M3 inertia(const std::string& k) const {
    M3 I;
    const double ixy = num(k + ".ixy", 0), ixz = num(k + ".ixz", 0), iyz = num(k + ".iyz", 0);
    I << num(k + ".ixx"), ixy, ixz, ixy, num(k + ".iyy"), iyz, ixz, iyz, num(k + ".izz");
    return I;
  }
};

struct ArmSpec {
  std::string urdf, base_link, tip;
  SE3 mount;   // base_link in the base body frame
  SE3 grasp;   // object CM frame in the tip frame
};

// The arm's URDF as a Pinocchio model, every joint and frame name prefixed (two arms may share
// one URDF file; appendModel refuses clashing names).
static Model arm_model(const ArmSpec& a, const std::string& prefix) {
  Model m;
  pinocchio::urdf::buildModel(a.urdf, m);
  if (!m.existFrame(a.base_link) || m.frames[m.getFrameId(a.base_link)].parentJoint != 0 ||
      !m.frames[m.getFrameId(a.base_link)].placement.isIdentity())
    throw std::runtime_error(a.urdf + ": base_link '" + a.base_link + "' is not the URDF root");
  if (!m.existFrame(a.tip)) throw std::runtime_error(a.urdf + ": no frame '" + a.tip + "'");
  for (size_t j = 1; j < m.names.size(); ++j) m.names[j] = prefix + m.names[j];
  for (size_t f = 1; f < m.frames.size(); ++f) m.frames[f].name = prefix + m.frames[f].name;
  return m;
}

// The floating tree: free-flyer "base" joint with the [base] body, the arms appended at their
// mounts. Each arm's base_link (fixed to the arm model's universe) is lumped into the platform.
static Model floating_tree(double mass, const M3& inertia, const std::vector<ArmSpec>& arms,
                           const V3& g) {
  Model tree;
  const JointIndex jb = tree.addJoint(0, JointModelFreeFlyer(), SE3::Identity(), "base");
  tree.appendBodyToJoint(jb, Inertia(mass, V3::Zero(), inertia));
  tree.addBodyFrame("base_body", jb, SE3::Identity(), (int)tree.addJointFrame(jb));
  for (size_t k = 0; k < arms.size(); ++k) {
    const Model arm = arm_model(arms[k], "arm" + std::to_string(k + 1) + "/");
    Model out;
    appendModel(tree, arm, tree.getFrameId("base_body"), arms[k].mount, out);
    tree = out;
  }
  tree.gravity.linear(g);
  return tree;
}

// One arm alone, welded to the world at `oMmount` (for the checks).
static Model fixed_arm(const ArmSpec& a, const SE3& oMmount, const V3& g) {
  Model out;
  appendModel(Model(), arm_model(a, "a/"), 0, oMmount, out);
  out.gravity.linear(g);
  return out;
}

static int run(int argc, char** argv);

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pin_moving_base: %s\n", e.what());
    return 1;
  }
}

static int run(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PAIR.toml [--quick]\n", argv[0]);
    return 2;
  }
  const bool quick = argc > 2 && std::string(argv[2]) == "--quick";
  const Toml t(argv[1]);
  if (t.has("planar") && t.raw("planar") == "true") {
    std::fprintf(stderr, "%s: not covered: a planar pair (this is the spatial tick)\n", argv[1]);
    return 1;
  }
  const std::string kind = t.str("base.kind");
  if (kind != "free_floating") {
    std::fprintf(stderr, "%s: not covered: [base] kind '%s' (this is the free-floating tick)\n",
                 argv[1], kind.c_str());
    return 1;
  }
  const V3 g = t.has("gravity") ? t.v3("gravity") : V3(0, 0, -9.81);
  const double mb = t.num("base.mass");
  const M3 Ib = t.inertia("base.inertia");
  const int narms = std::stoi(t.raw("arm.count"));
  if (narms != 2) {
    std::fprintf(stderr, "%s: not covered: %d arms (this is the two-arm tick)\n", argv[1], narms);
    return 1;
  }
  std::vector<ArmSpec> spec(2);
  for (int k = 0; k < 2; ++k) {
    const std::string p = "arm." + std::to_string(k) + ".";
    spec[k].urdf = t.dir + "/" + t.str(p + "urdf");
    spec[k].base_link = t.str(p + "base_link");
    spec[k].tip = t.str(p + "tip_link");
    spec[k].mount = t.pose(p + "base_pose");  // absent: identity
    spec[k].grasp = t.pose(p + "grasp");
  }
  const double mc = t.num("object.mass");
  const M3 Kb = t.inertia("object.inertia");
  double c1 = 0.5, c2 = 0.5;  // no_squeeze (S eq. 23): weighted with c_i = 1/N
  const std::string dist = t.has("distribution.kind") ? t.str("distribution.kind") : "no_squeeze";
  if (dist == "weighted") {
    const std::vector<double> c = t.vec("distribution.c");
    c1 = c.at(0);
    c2 = c.at(1);
  } else if (dist != "no_squeeze") {
    std::fprintf(stderr, "%s: not covered: distribution '%s' (weighted / no_squeeze only)\n",
                 argv[1], dist.c_str());
    return 1;
  }

  Model m = floating_tree(mb, Ib, spec, g);
  Data d(m);
  if (m.nv != 18) {
    std::fprintf(stderr, "%s: not covered: nv = %d (two 6-joint arms on the free-flyer: 18)\n",
                 argv[1], m.nv);
    return 1;
  }
  FrameIndex tip[2];
  int off[2];
  V3 rl[2];
  for (int k = 0; k < 2; ++k) {
    tip[k] = m.getFrameId("arm" + std::to_string(k + 1) + "/" + spec[k].tip);
    const std::vector<JointIndex>& sup = m.supports[m.frames[tip[k]].parentJoint];
    if (sup.size() != 8 || sup[1] != 1) {
      std::fprintf(stderr, "%s: not covered: arm %d has not 6 joints from its base to its tip\n",
                   argv[1], k + 1);
      return 1;
    }
    off[k] = m.joints[sup[2]].idx_v();
    for (size_t j = 2; j < sup.size(); ++j)
      if (m.joints[sup[j]].idx_v() != off[k] + (int)j - 2 || m.joints[sup[j]].nv() != 1) {
        std::fprintf(stderr, "%s: not covered: arm %d's joints are not 1-dof and contiguous\n",
                     argv[1], k + 1);
        return 1;
      }
    rl[k] = spec[k].grasp.translation();
  }
  const M3 grasp1_R = spec[0].grasp.rotation();
  std::printf("# %s: free-flyer base + 2 x 6 joints (nq = %d, nv = %d), total mass %.4f kg, "
              "gravity (%g, %g, %g), object %.3g kg, c = (%g, %g)\n",
              argv[1], m.nq, m.nv, computeTotalMass(m), g.x(), g.y(), g.z(), mc, c1, c2);

  // ---- states: random base pose and twist, joints in [-2, 2] rad, rates closure-consistent:
  // t_i = J_b,i v_b + J_q,i qd_i = L_i^T nu for a random object twist nu.
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-1, 1);
  std::normal_distribution<double> N01(0, 1);
  const int S = 256;
  std::vector<VX> Q(S, VX(m.nq)), V(S, VX(m.nv));
  std::vector<V6> TP(S), TF(S);
  M6x Jt[2] = {M6x::Zero(6, m.nv), M6x::Zero(6, m.nv)};
  auto make_state = [&](VX& q, VX& v, double base_speed) {
    Eigen::Quaterniond quat(N01(rng), N01(rng), N01(rng), N01(rng));
    quat.normalize();
    q.head<3>() = V3(U(rng), U(rng), U(rng));
    q.segment<4>(3) = quat.coeffs();
    for (int k = 7; k < m.nq; ++k) q[k] = 2 * U(rng);
    v.setZero();
    for (int k = 0; k < 6; ++k) v[k] = base_speed * U(rng);
    V6 nu;
    for (int k = 0; k < 6; ++k) nu[k] = U(rng);
    computeJointJacobians(m, d, q);
    for (int i = 0; i < 2; ++i) {
      updateFramePlacement(m, d, tip[i]);
      Jt[i].setZero();
      getFrameJacobian(m, d, tip[i], LOCAL_WORLD_ALIGNED, Jt[i]);
      const V3 r = d.oMf[tip[i]].rotation() * rl[i];
      M6 Lt = M6::Identity();
      Lt.topRightCorner<3, 3>() = skew(r);  // L_i^T = [[I, S(r_i)], [0, I]]
      const V6 rhs = Lt * nu - Jt[i].leftCols<6>() * v.head<6>();
      v.segment<6>(off[i]) = Jt[i].middleCols<6>(off[i]).partialPivLu().solve(rhs);
    }
  };
  for (int s = 0; s < S; ++s) {
    make_state(Q[s], V[s], 1.0);
    for (int k = 0; k < 6; ++k) {
      TP[s][k] = U(rng);
      TF[s][k] = U(rng) * 10;
    }
  }
  // The states are random: [base] pose is only where the simulator starts (SPEC.md section 6).

  // ---- the tick (free-floating, inverse-dynamics form); results left in these for the checks.
  V6 fc[2], qdd[2], ab;
  Eigen::Matrix<double, 12, 1> tau;
  V6 req[2];  // required tip classical accelerations
  double sink = 0;
  const VX zero = VX::Zero(m.nv);
  // Steps 2-4 on whatever filled d.M (upper triangle), d.nle, d.J, d.oMi, d.v, d.a.
  auto closed_chain = [&](int s) {
    V6 tw[2], bias[2];
    V3 r[2];
    for (int i = 0; i < 2; ++i) {
      updateFramePlacement(m, d, tip[i]);
      Jt[i].setZero();
      getFrameJacobian(m, d, tip[i], LOCAL_WORLD_ALIGNED, Jt[i]);
      const Motion acc = getFrameClassicalAcceleration(m, d, tip[i], LOCAL_WORLD_ALIGNED);
      const Motion vel = getFrameVelocity(m, d, tip[i], LOCAL_WORLD_ALIGNED);
      bias[i] << acc.linear(), acc.angular();
      tw[i] << vel.linear(), vel.angular();
      r[i] = d.oMf[tip[i]].rotation() * rl[i];
    }
    M6 L1i = M6::Identity(), L2i = M6::Identity();
    L1i.bottomLeftCorner<3, 3>() = skew(r[0]);
    L2i.bottomLeftCorner<3, 3>() = skew(r[1]);
    const V6 nu = c1 * L1i.transpose() * tw[0] + c2 * L2i.transpose() * tw[1];
    const V3 w = nu.tail<3>();
    const V6& xdd = TP[s];
    const M3 Ro = d.oMf[tip[0]].rotation() * grasp1_R;
    const M3 Kc = Ro * Kb * Ro.transpose();
    V6 Y;
    Y.head<3>() = mc * xdd.head<3>() - mc * g;
    Y.tail<3>() = Kc * xdd.tail<3>() + w.cross(Kc * w);
    fc[0] = c1 * L1i * Y - L1i * TF[s];
    fc[1] = c2 * L2i * Y + L2i * TF[s];
    M6x7 G[2];  // [J_q,i^-1 J_b,i | J_q,i^-1 e_i]
    for (int i = 0; i < 2; ++i) {
      const V3 rd = w.cross(r[i]);
      req[i].head<3>() = xdd.head<3>() + skew(r[i]) * xdd.tail<3>() + skew(rd) * w;
      req[i].tail<3>() = xdd.tail<3>();
      M6x7 rhs;
      rhs.leftCols<6>() = Jt[i].leftCols<6>();
      rhs.col(6) = req[i] - bias[i];
      G[i] = Jt[i].middleCols<6>(off[i]).partialPivLu().solve(rhs);
    }
    const M6 Mbq0 = d.M.block<6, 6>(0, off[0]), Mbq1 = d.M.block<6, 6>(0, off[1]);
    M6 Sb = d.M.topLeftCorner<6, 6>().selfadjointView<Eigen::Upper>();
    Sb -= Mbq0 * G[0].leftCols<6>() + Mbq1 * G[1].leftCols<6>();
    const V6 rb = -d.nle.head<6>() - Jt[0].leftCols<6>().transpose() * fc[0] -
                  Jt[1].leftCols<6>().transpose() * fc[1] - Mbq0 * G[0].col(6) -
                  Mbq1 * G[1].col(6);
    ab = Sb.partialPivLu().solve(rb);
    for (int i = 0; i < 2; ++i) {
      const M6& Mbq = i == 0 ? Mbq0 : Mbq1;
      qdd[i] = G[i].col(6) - G[i].leftCols<6>() * ab;
      const M6 Mqq = d.M.block<6, 6>(off[i], off[i]).selfadjointView<Eigen::Upper>();
      tau.segment<6>(6 * i) = Mbq.transpose() * ab + Mqq * qdd[i] +
                              d.nle.segment<6>(off[i]) +
                              Jt[i].middleCols<6>(off[i]).transpose() * fc[i];
    }
    sink += tau.sum();
  };
  auto tick = [&](int s) {
    forwardKinematics(m, d, Q[s], V[s], zero);
    crba(m, d, Q[s], Convention::WORLD);
    nonLinearEffects(m, d, Q[s], V[s]);
    closed_chain(s);
  };
  auto tick_all_terms = [&](int s) {
    computeAllTerms(m, d, Q[s], V[s]);
    closed_chain(s);
  };
  auto crba_only = [&](int s) {
    crba(m, d, Q[s], Convention::WORLD);
    sink += d.M(0, 0);
  };
  auto nle_only = [&](int s) {
    nonLinearEffects(m, d, Q[s], V[s]);
    sink += d.nle(0);
  };
  auto kin_only = [&](int s) {
    forwardKinematics(m, d, Q[s], V[s], zero);
    computeJointJacobians(m, d);
    for (int i = 0; i < 2; ++i) {
      updateFramePlacement(m, d, tip[i]);
      Jt[i].setZero();
      getFrameJacobian(m, d, tip[i], LOCAL_WORLD_ALIGNED, Jt[i]);
      sink += getFrameClassicalAcceleration(m, d, tip[i], LOCAL_WORLD_ALIGNED).linear()[0];
    }
  };
  auto time = [&](const char* name, auto f) {
    const int Nc = quick ? 20000 : 200000;
    for (int k = 0; k < Nc / 10; k++) f(k % S);
    std::vector<double> batches;
    for (int rep = 0; rep < 5; rep++) {
      auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < Nc; k++) f(k % S);
      auto t1 = std::chrono::steady_clock::now();
      batches.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / Nc);
    }
    std::sort(batches.begin(), batches.end());
    std::printf("%-44s %9.1f ns\n", name, batches[0]);
    return batches[2];
  };
  std::vector<std::pair<const char*, double>> medians;
  medians.emplace_back("crba", time("crba (floating tree, WORLD)", crba_only));
  medians.emplace_back("nle", time("nle (floating tree)", nle_only));
  medians.emplace_back("kin", time("fk(q, v, 0) + tip J + classical acc x2", kin_only));
  medians.emplace_back("all", time("free-floating tick via computeAllTerms", tick_all_terms));
  medians.emplace_back("tick", time("free-floating tick (inverse-dynamics form)", tick));
  std::printf("# best of 5 batches above; medians of the 5:");
  for (auto& p : medians) std::printf(" %s %.1f", p.first, p.second);
  std::printf(" (ns)\n");

  // ---- checks
  int fails = 0;
  // Errors are relative: |a - b|_inf / max(1, scale). The states are the timing ring's (random
  // joints, some near singular: joint accelerations reach 1e4 rad/s^2 and torques 1e6 N m).
  auto rel = [](const VX& a, const VX& b, double scale) {
    return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, scale);
  };
  auto report = [&](const char* what, double err, double tol) {
    std::printf("check %-62s %.3e %s\n", what, err, err <= tol ? "ok" : "FAIL");
    if (!(err <= tol)) fails++;
  };
  // (a) the lumped platform: inertia of the base joint's body (the [base] body + both base_links).
  {
    const Inertia& Y = m.inertias[1];
    V3 lever_sum = V3::Zero();
    std::vector<Inertia> links;  // the URDF root links (base_link) in the base frame
    for (int k = 0; k < 2; ++k) {
      Model a;
      pinocchio::urdf::buildModel(spec[k].urdf, a);
      links.push_back(spec[k].mount.act(a.inertias[0]));
    }
    double mt = mb;
    for (auto& l : links) mt += l.mass();
    for (auto& l : links) lever_sum += l.mass() * l.lever();
    const V3 c = lever_sum / mt;
    auto shift = [](double mm, const V3& p) -> M3 {  // parallel axis
      return mm * (p.squaredNorm() * M3::Identity() - p * p.transpose());
    };
    M3 Ic = Ib + shift(mb, -c);  // about the lumped CM, by hand
    for (auto& l : links) Ic += l.inertia().matrix() + shift(l.mass(), l.lever() - c);
    std::printf("# lumped platform: %.4f kg (base_links %.4f kg), CM (%.6f, %.6f, %.6f) in the base "
                "frame, inertia about the CM diag (%.6f, %.6f, %.6f)\n",
                Y.mass(), mt - mb, Y.lever().x(), Y.lever().y(), Y.lever().z(),
                Y.inertia().matrix()(0, 0), Y.inertia().matrix()(1, 1),
                Y.inertia().matrix()(2, 2));
    report("lumped platform vs [base] body + base_links (mass, CM, inertia)",
           std::max({std::abs(Y.mass() - mt), (Y.lever() - c).cwiseAbs().maxCoeff(),
                     (Y.inertia().matrix() - Ic).cwiseAbs().maxCoeff()}),
           1e-9);
  }
  // (b) the tree against separate fixed-base arms: base at rest, base acceleration 0, gravity on.
  {
    const V3 gt(0, 0, -9.81);
    Model mg = m;
    mg.gravity.linear(gt);
    Data dg(mg);
    double err = 0;
    for (int s = 0; s < 32; ++s) {
      VX q = Q[s], v = V[s], a = VX::Zero(m.nv);
      v.head<6>().setZero();
      for (int k = 6; k < m.nv; ++k) a[k] = U(rng);
      rnea(mg, dg, q, v, a);
      const SE3 oMb(Eigen::Quaterniond(q.segment<4>(3)).toRotationMatrix(), q.head<3>());
      for (int i = 0; i < 2; ++i) {
        Model fa = fixed_arm(spec[i], oMb * spec[i].mount, gt);
        Data fd(fa);
        const VX qa = q.segment<6>(off[i] + 1), va = v.segment<6>(off[i]), aa = a.segment<6>(off[i]);
        rnea(fa, fd, qa, va, aa);
        const VX tt = dg.tau.segment<6>(off[i]);
        err = std::max(err, rel(fd.tau, tt, tt.cwiseAbs().maxCoeff()));
      }
    }
    report("tree RNEA (base at rest, a_b = 0, g = -9.81 z) vs fixed arms", err, 1e-12);
  }
  // (c) the tick against forward dynamics by ABA with the object's wrenches as external forces.
  {
    Data da(m);
    double e_acc = 0, e_tip = 0, e_all = 0, e_jac = 0, amax = 0;
    std::vector<Force> fext((size_t)m.njoints, Force::Zero());
    for (int s = 0; s < S; ++s) {
      tick(s);
      const V6 ab_t = ab, qdd0 = qdd[0], qdd1 = qdd[1], req0 = req[0], req1 = req[1];
      const Eigen::Matrix<double, 12, 1> tau_t = tau;
      const M6x J0 = Jt[0];
      // same numbers from computeAllTerms and from computeJointJacobians(q)
      tick_all_terms(s);
      e_all = std::max(e_all, rel(tau, tau_t, tau_t.cwiseAbs().maxCoeff()));
      computeJointJacobians(m, da, Q[s]);
      M6x Jc = M6x::Zero(6, m.nv);
      updateFramePlacement(m, da, tip[0]);
      getFrameJacobian(m, da, tip[0], LOCAL_WORLD_ALIGNED, Jc);
      e_jac = std::max(e_jac, (Jc - J0).cwiseAbs().maxCoeff());
      // ABA: [0; tau] and -f_ci at tip i (world-aligned at the tip origin), joint frames.
      forwardKinematics(m, da, Q[s]);
      for (auto& f : fext) f.setZero();
      for (int i = 0; i < 2; ++i) {
        updateFramePlacement(m, da, tip[i]);
        const Force f_tip(-fc[i].head<3>(), -fc[i].tail<3>());  // by the object on the arm
        const Force f_world = SE3(M3::Identity(), da.oMf[tip[i]].translation()).act(f_tip);
        const JointIndex j = m.frames[tip[i]].parentJoint;
        fext[j] += da.oMi[j].actInv(f_world);
      }
      VX u = VX::Zero(m.nv);
      u.segment<6>(off[0]) = tau_t.head<6>();
      u.segment<6>(off[1]) = tau_t.tail<6>();
      aba(m, da, Q[s], V[s], u, fext);
      const VX ddq = da.ddq;
      VX a_t(m.nv);
      a_t.head<6>() = ab_t;
      a_t.segment<6>(off[0]) = qdd0;
      a_t.segment<6>(off[1]) = qdd1;
      const double sa = a_t.cwiseAbs().maxCoeff();
      e_acc = std::max(e_acc, rel(ddq, a_t, sa));
      amax = std::max(amax, sa);
      forwardKinematics(m, da, Q[s], V[s], ddq);
      for (int i = 0; i < 2; ++i) {
        updateFramePlacement(m, da, tip[i]);
        const Motion acc = getFrameClassicalAcceleration(m, da, tip[i], LOCAL_WORLD_ALIGNED);
        V6 a6;
        a6 << acc.linear(), acc.angular();
        e_tip = std::max(e_tip, rel(a6, i == 0 ? req0 : req1, sa));
      }
    }
    std::printf("# %d states, largest |[a_b; qdd]| %.3g\n", S, amax);
    report("tick via computeAllTerms vs tick (tau)", e_all, 1e-12);
    report("crba(WORLD)'s data.J vs computeJointJacobians(q) (tip 1 Jacobian)", e_jac, 1e-12);
    report("ABA([0; tau], -f_c at the tips) vs the tick's [a_b; qdd]", e_acc, 1e-10);
    report("ABA's tip classical accelerations vs commanded (L_i^T xdd + ...)", e_tip, 1e-10);
  }
  // (d) a very heavy base at rest: tau -> the fixed-base inverse-dynamics form on the same mounts.
  {
    Model mh = floating_tree(1e12, 1e12 * M3::Identity(), spec, g);
    Data dh(mh);
    std::swap(m, mh);
    std::swap(d, dh);
    // The base's finite mass leaves a deviation of order m_arm / m_base, amplified by J_q^-1: the
    // comparison is on the ring's states away from singularities (sigma_min(J_q,i) >= 0.05).
    double err = 0, scale = 0;
    int used = 0;
    for (int s = 0; s < S && used < 32; ++s) {
      VX q = Q[s], v = V[s];
      v.head<6>().setZero();
      // closure with the base at rest
      computeJointJacobians(m, d, q);
      V6 nu;
      for (int k = 0; k < 6; ++k) nu[k] = U(rng);
      bool regular = true;
      for (int i = 0; i < 2; ++i) {
        updateFramePlacement(m, d, tip[i]);
        Jt[i].setZero();
        getFrameJacobian(m, d, tip[i], LOCAL_WORLD_ALIGNED, Jt[i]);
        const M6 Jq = Jt[i].middleCols<6>(off[i]);
        regular = regular && Eigen::JacobiSVD<M6>(Jq).singularValues()[5] >= 0.05;
      }
      if (!regular) continue;
      used++;
      for (int i = 0; i < 2; ++i) {
        M6 Lt = M6::Identity();
        Lt.topRightCorner<3, 3>() = skew(d.oMf[tip[i]].rotation() * rl[i]);
        v.segment<6>(off[i]) = Jt[i].middleCols<6>(off[i]).partialPivLu().solve(Lt * nu);
      }
      const VX qs = Q[s], vs = V[s];
      Q[s] = q;
      V[s] = v;
      tick(s);
      Q[s] = qs;
      V[s] = vs;
      // fixed-base form (pin_tick's "tick via rnea (smart)"), each arm its own welded model
      const SE3 oMb(Eigen::Quaterniond(q.segment<4>(3)).toRotationMatrix(), q.head<3>());
      V6 fx[2], tw[2];
      V3 r[2];
      std::vector<Model> fm;
      for (int i = 0; i < 2; ++i) fm.push_back(fixed_arm(spec[i], oMb * spec[i].mount, g));
      std::vector<Data> fd;
      for (int i = 0; i < 2; ++i) fd.emplace_back(fm[i]);
      M6x Ja[2] = {M6x::Zero(6, 6), M6x::Zero(6, 6)};
      V6 biasf[2];
      for (int i = 0; i < 2; ++i) {
        const FrameIndex ft = fm[i].getFrameId("a/" + spec[i].tip);
        const VX qa = q.segment<6>(off[i] + 1), va = v.segment<6>(off[i]);
        forwardKinematics(fm[i], fd[i], qa, va, VX::Zero(6));
        computeJointJacobians(fm[i], fd[i]);
        updateFramePlacement(fm[i], fd[i], ft);
        getFrameJacobian(fm[i], fd[i], ft, LOCAL_WORLD_ALIGNED, Ja[i]);
        const Motion acc = getFrameClassicalAcceleration(fm[i], fd[i], ft, LOCAL_WORLD_ALIGNED);
        biasf[i] << acc.linear(), acc.angular();
        tw[i] = Ja[i] * va;
        r[i] = fd[i].oMf[ft].rotation() * rl[i];
      }
      M6 L1i = M6::Identity(), L2i = M6::Identity();
      L1i.bottomLeftCorner<3, 3>() = skew(r[0]);
      L2i.bottomLeftCorner<3, 3>() = skew(r[1]);
      const V6 nu2 = c1 * L1i.transpose() * tw[0] + c2 * L2i.transpose() * tw[1];
      const V3 w = nu2.tail<3>();
      const V6& xdd = TP[s];
      const M3 Ro = fd[0].oMf[fm[0].getFrameId("a/" + spec[0].tip)].rotation() * grasp1_R;
      const M3 Kc = Ro * Kb * Ro.transpose();
      V6 Y;
      Y.head<3>() = mc * xdd.head<3>() - mc * g;
      Y.tail<3>() = Kc * xdd.tail<3>() + w.cross(Kc * w);
      fx[0] = c1 * L1i * Y - L1i * TF[s];
      fx[1] = c2 * L2i * Y + L2i * TF[s];
      for (int i = 0; i < 2; ++i) {
        const V3 rd = w.cross(r[i]);
        V6 rhs;
        rhs.head<3>() = xdd.head<3>() + skew(r[i]) * xdd.tail<3>() + skew(rd) * w;
        rhs.tail<3>() = xdd.tail<3>();
        const M6 Ji = Ja[i];
        const VX qdd_f = Ji.partialPivLu().solve(rhs - biasf[i]);
        const VX qa = q.segment<6>(off[i] + 1), va = v.segment<6>(off[i]);
        rnea(fm[i], fd[i], qa, va, qdd_f);
        const V6 tf = fd[i].tau + Ji.transpose() * fx[i];
        const VX ti = tau.segment<6>(6 * i);
        err = std::max(err, rel(ti, tf, tf.cwiseAbs().maxCoeff()));
        scale = std::max(scale, tf.cwiseAbs().maxCoeff());
      }
    }
    std::swap(m, mh);
    std::swap(d, dh);
    std::printf("# heavy-base check: %d states, largest |tau| %.3g N m\n", used, scale);
    report("1e12 kg base at rest: tick tau vs fixed-base ID form", err, 1e-9);
  }
  tick(0);
  std::printf("tau[0] sample %.9f sink %.6g\n", tau[0], sink);
  std::printf("%s\n", fails == 0 ? "all checks ok" : "SOME CHECKS FAILED");
  return fails == 0 ? 0 : 3;
}
