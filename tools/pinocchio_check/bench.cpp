// Pinocchio's RNEA, CRBA, ABA and generalized gravity timed in C++ (no Python binding in the
// way) on the models of Exoforge's dynamics bench, at the bench's state (see bench.py). The
// models are the ones Pinocchio's Python URDF parser builds from bench_models/*.urdf, with the
// bench's gravity, exported as numbers by `bench.py --export-models DIR` (the pip wheel ships
// neither urdfdom's headers for the C++ parser nor Pinocchio's model serialisation) and rebuilt
// here joint by joint with the same joint types (RX/RY/RZ or unaligned revolute), placements
// and inertias.
// Build and run: tools/pinocchio_check/bench_cpp.sh. Prints the median ns per call over
// REPEAT batches of NUMBER calls; with PIN_BENCH_VALUES set it also prints τ at the bench state
// (to compare with bench.py --values: the rebuilt model is the parsed one).
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace {

volatile double sink = 0.0;

pinocchio::Model load(const std::string& path) {
  std::ifstream in(path);
  pinocchio::Model model;
  Eigen::Vector3d g;
  int n = 0;
  in >> g[0] >> g[1] >> g[2] >> n;
  model.gravity.linear(g);
  for (int j = 0; j < n; ++j) {
    std::string kind;
    double parent;
    Eigen::Vector3d axis, p, lever;
    Eigen::Matrix3d r, inertia;
    double mass;
    in >> kind >> parent >> axis[0] >> axis[1] >> axis[2];
    for (int k = 0; k < 9; ++k) in >> r(k / 3, k % 3);
    in >> p[0] >> p[1] >> p[2] >> mass >> lever[0] >> lever[1] >> lever[2];
    for (int k = 0; k < 9; ++k) in >> inertia(k / 3, k % 3);
    if (!in) {
      std::fprintf(stderr, "%s: malformed joint %d\n", path.c_str(), j + 1);
      std::exit(2);
    }
    const pinocchio::SE3 placement(r, p);
    const std::string name = "j" + std::to_string(j);
    const auto parent_id = static_cast<pinocchio::JointIndex>(parent);
    pinocchio::JointIndex id;
    if (kind == "RX") {
      id = model.addJoint(parent_id, pinocchio::JointModelRX(), placement, name);
    } else if (kind == "RY") {
      id = model.addJoint(parent_id, pinocchio::JointModelRY(), placement, name);
    } else if (kind == "RZ") {
      id = model.addJoint(parent_id, pinocchio::JointModelRZ(), placement, name);
    } else {
      id = model.addJoint(parent_id, pinocchio::JointModelRevoluteUnaligned(axis), placement, name);
    }
    model.appendBodyToJoint(id, pinocchio::Inertia(mass, lever, inertia));
  }
  return model;
}

template <class F> double median_ns(F f, long number, int repeat) {
  std::vector<double> t;
  for (long k = 0; k < number / 10 + 1; ++k) f();
  for (int r = 0; r < repeat; ++r) {
    auto start = std::chrono::steady_clock::now();
    for (long k = 0; k < number; ++k) f();
    auto end = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::nano>(end - start).count() / number);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MODELS_DIR [NUMBER] [REPEAT]\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const long number = argc > 2 ? std::atol(argv[2]) : 1000000;
  const int repeat = argc > 3 ? std::atoi(argv[3]) : 7;
  const char* cases[] = {"leg3", "chain7"};
  std::printf("Pinocchio %s (C++, header templates, -O3, %s), median of %d x %ld calls, ns per call\n",
              PINOCCHIO_VERSION, BENCH_MARCH, repeat, number);
  std::printf("model   algorithm  pin_cpp_ns\n");
  for (const char* name : cases) {
    const pinocchio::Model model = load(dir + "/" + name + ".txt");
    pinocchio::Data data(model);
    Eigen::VectorXd q(model.nq), v(model.nv), a(model.nv);
    for (int i = 0; i < model.nq; ++i) {
      q[i] = 0.3 + 0.1 * i;
      v[i] = -1.0 + 0.4 * i;
      a[i] = 2.0 - 0.7 * i;
    }
    auto report = [&](const char* algorithm, double ns) {
      std::printf("%-7s %-9s %11.1f\n", name, algorithm, ns);
    };
    report("rnea", median_ns([&] { sink = pinocchio::rnea(model, data, q, v, a)[0]; }, number, repeat));
    report("crba", median_ns([&] { sink = pinocchio::crba(model, data, q)(0, 0); }, number, repeat));
    report("gravity", median_ns(
        [&] { sink = pinocchio::computeGeneralizedGravity(model, data, q)[0]; }, number, repeat));
    if (std::getenv("PIN_BENCH_VALUES")) {
      std::printf("# tau %s\n", name);
      for (int i = 0; i < model.nv; ++i) std::printf("#  %.17g\n", pinocchio::rnea(model, data, q, v, a)[i]);
    }
    report("aba", median_ns([&] { sink = pinocchio::aba(model, data, q, v, a)[0]; }, number, repeat));
  }
  return 0;
}
