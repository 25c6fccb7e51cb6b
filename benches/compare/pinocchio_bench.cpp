// Pinocchio (C++) timings of the planar 6-DOF iCub, for benches/compare/run.sh.
//
// Builds the same tree as py/tests/test_pinocchio.py from the lumped links that
// `compare-export` wrote (model.txt): joints 1-4 revolute about +y at the distal
// end of their parent link, the swing hip at the hip rotated by pi about y with
// axis -y, the swing knee with axis -y; CoM at (com_perp, 0, com_along) in each
// link frame, Iyy = the planar inertia; gravity (0, 0, -g); armature.
//
// Checks CRBA against our M(q) and ABA against our forward dynamics at the
// state of check.txt, then times crba, aba, rnea, nonLinearEffects and the ABA
// derivatives on the 256 states of states.txt (the states our criterion
// benches use), cycling through them. Prints one line per algorithm:
//   <name> <median ns> <min ns>
// over 31 batches of 200 000 calls each (medians of batch means).
//
// usage: pinocchio_bench DIR

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

using namespace pinocchio;
using Vec = Eigen::VectorXd;

struct LinkRow {
  double mass, length, along, perp, inertia, armature;
};

static std::vector<double> read_numbers(const std::string &path) {
  std::ifstream f(path);
  if (!f) {
    std::fprintf(stderr, "cannot read %s\n", path.c_str());
    std::exit(2);
  }
  std::vector<double> v;
  double x;
  while (f >> x) v.push_back(x);
  return v;
}

static Model build(const std::string &dir) {
  std::vector<double> n = read_numbers(dir + "/model.txt");
  double g = n[0];
  LinkRow l[6];
  for (int i = 0; i < 6; ++i) {
    const double *r = &n[1 + 6 * i];
    l[i] = {r[0], r[1], r[2], r[3], r[4], r[5]};
  }
  Model m;
  m.gravity.linear(Eigen::Vector3d(0, 0, -g));
  auto along = [](double len) { return SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, len)); };
  Eigen::Matrix3d ry_pi;
  ry_pi << -1, 0, 0, 0, 1, 0, 0, 0, -1;  // rotation by pi about +y
  SE3 rot_pi(ry_pi, Eigen::Vector3d::Zero());
  Eigen::Vector3d minus_y(0, -1, 0);
  JointIndex parents[6] = {0, 1, 2, 3, 3, 5};
  SE3 place[6] = {SE3::Identity(), along(l[0].length), along(l[1].length), along(l[2].length), rot_pi,
                  along(l[4].length)};
  const char *names[6] = {"stance_ankle", "stance_knee", "stance_hip", "trunk", "swing_hip", "swing_knee"};
  for (int i = 0; i < 6; ++i) {
    JointIndex jid;
    if (i < 4)
      jid = m.addJoint(parents[i], JointModelRY(), place[i], names[i]);
    else
      jid = m.addJoint(parents[i], JointModelRevoluteUnaligned(minus_y), place[i], names[i]);
    double iyy = l[i].inertia;
    Eigen::Matrix3d I = Eigen::Vector3d(iyy + 0.01, iyy, iyy + 0.02).asDiagonal();
    m.appendBodyToJoint(jid, Inertia(l[i].mass, Eigen::Vector3d(l[i].perp, 0, l[i].along), I), SE3::Identity());
    m.armature[i] = l[i].armature;
  }
  return m;
}

template <class F>
static void time_it(const char *name, F f) {
  const int batches = 31, n = 200000;
  for (int i = 0; i < n / 4; ++i) f(i);  // warm-up
  std::vector<double> per;
  for (int b = 0; b < batches; ++b) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) f(i);
    auto t1 = std::chrono::steady_clock::now();
    per.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / n);
  }
  std::sort(per.begin(), per.end());
  std::printf("%s %.2f %.2f\n", name, per[batches / 2], per[0]);
  std::fflush(stdout);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: pinocchio_bench DIR\n");
    return 2;
  }
  std::string dir = argv[1];
  Model model = build(dir);
  Data data(model);

  // Sanity: M and q̈ at the check state against ours.
  std::vector<double> c = read_numbers(dir + "/check.txt");
  Vec q = Eigen::Map<Vec>(&c[0], 6), v = Eigen::Map<Vec>(&c[6], 6), tau = Eigen::Map<Vec>(&c[12], 6);
  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> m_ours = Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(&c[18]);
  Vec qdd_ours = Eigen::Map<Vec>(&c[54], 6);
  crba(model, data, q);
  data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
  double dm = (data.M - m_ours).cwiseAbs().maxCoeff();
  aba(model, data, q, v, tau);
  double da = (data.ddq - qdd_ours).cwiseAbs().maxCoeff();
  std::printf("check max|M_pin - M_ours| %.3e max|aba - fd_ours| %.3e\n", dm, da);
  if (!(dm < 1e-9 && da < 1e-7)) {
    std::fprintf(stderr, "pinocchio model disagrees with ours\n");
    return 1;
  }

  std::vector<double> s = read_numbers(dir + "/states.txt");
  const int ns = (int)s.size() / 18;
  std::vector<Vec> Q(ns), V(ns), T(ns);
  for (int k = 0; k < ns; ++k) {
    Q[k] = Eigen::Map<Vec>(&s[18 * k], 6);
    V[k] = Eigen::Map<Vec>(&s[18 * k + 6], 6);
    T[k] = Eigen::Map<Vec>(&s[18 * k + 12], 6);
  }
  volatile double sink = 0;
  time_it("crba", [&](int i) {
    int k = i & 255;
    crba(model, data, Q[k]);
    sink = data.M(0, 0);
  });
  time_it("aba", [&](int i) {
    int k = i & 255;
    aba(model, data, Q[k], V[k], T[k]);
    sink = data.ddq[0];
  });
  time_it("rnea", [&](int i) {
    int k = i & 255;
    rnea(model, data, Q[k], V[k], T[k]);
    sink = data.tau[0];
  });
  time_it("nle", [&](int i) {
    int k = i & 255;
    nonLinearEffects(model, data, Q[k], V[k]);
    sink = data.nle[0];
  });
  time_it("aba_derivatives", [&](int i) {
    int k = i & 255;
    computeABADerivatives(model, data, Q[k], V[k], T[k]);
    sink = data.ddq_dq(0, 0);
  });
  (void)sink;
  return 0;
}
