// A 1 kHz-style loop over a CSV of samples: the super-twisting observer on a joint model the user
// writes, the estimate fed to a PD controller. Reads t,y,u rows (after '#' comments and a header
// line, as stobench writes logs) and prints
// t,q_hat,qdot_hat,command per sample.
//   observe_log LOG.csv INERTIA VISCOUS GRAVITY OFFSET ALPHA LAMBDA DELTA
// The model J q̈ = u − (g sin q + offset) − b q̇ is the nominal model stobench's bench builds for a
// friction joint (the Coulomb part left to the observer's f+), in the same order of operations,
// so the estimates agree with the bench's to the last bit: its sine is the bench models' own
// (estimators/portable_trig.h, which needs nothing but the standard library), not the C library's, whose
// last bit depends on the machine.
#include <stobench/estimators/portable_trig.h>
#include <stobench/estimators/super_twisting_observer.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

struct JointModel {
  static constexpr int kDim = 1;
  double inertia, viscous, gravity, offset;

  template <typename T>
  stobench::Vec<1, T> acceleration(double /*t*/, const stobench::Vec<1, T>& q, const stobench::Vec<1, T>& qdot,
                                   const stobench::Vec<1, T>& u) const {
    T force = u[0];
    force -= T(gravity) * stobench::portable_sin(q[0]) + T(offset);
    force -= T(viscous) * qdot[0];
    return stobench::Vec<1, T>(force / T(inertia));
  }
};

int main(int argc, char** argv) {
  if (argc != 9) {
    std::cerr << "usage: observe_log LOG.csv INERTIA VISCOUS GRAVITY OFFSET ALPHA LAMBDA DELTA\n";
    return 2;
  }
  std::ifstream log(argv[1]);
  if (!log) {
    std::cerr << "observe_log: cannot read " << argv[1] << "\n";
    return 1;
  }
  const auto number = [&](int i) { return std::strtod(argv[i], nullptr); };
  const JointModel model{number(2), number(3), number(4), number(5)};
  stobench::SuperTwistingObserver<JointModel> observer(
      model, {stobench::Vec<1>(number(6)), stobench::Vec<1>(number(7))}, number(8));
  observer.reset({});
  std::string line;
  bool header = true;
  std::printf("t,q_hat,qdot_hat,command\n");
  while (std::getline(log, line)) {
    if (line.empty() || line[0] == '#') continue;  // the log's provenance comments
    if (header) {                                  // "t [s],q [rad],u [N m]"
      header = false;
      continue;
    }
    std::istringstream row(line);
    double t = 0, y = 0, u = 0;
    char comma = 0;
    if (!(row >> t >> comma >> y >> comma >> u)) {
      std::cerr << "observe_log: bad row: " << line << "\n";
      return 1;
    }
    // The control loop: measure, estimate, command, then hold the input until the next sample.
    const stobench::Estimate<1>& x = observer.update(t, stobench::Vec<1>(y));
    const double command = -20.0 * x.q[0] - 2.0 * x.qdot[0];  // a PD law on the estimate
    observer.propagate(stobench::Vec<1>(u));                  // the input the log recorded
    std::printf("%.17g,%.17g,%.17g,%.17g\n", t, x.q[0], x.qdot[0], command);
  }
  return 0;
}
