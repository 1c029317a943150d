// A long fit's progress: identify reports every solver iteration and stage, and FitProgressLines
// turns that into at most one self-contained line every interval, none on a short fit.

#include "identification/fit_progress.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "identification/friction_identification.h"
#include "identification/log_generator.h"
#include "stobench/plants/pendulum.h"

namespace stobench {
namespace {

/// What was written to a temporary file.
std::string contents(std::FILE* f) {
  std::rewind(f);
  std::string text;
  for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) text += static_cast<char>(c);
  return text;
}

TEST(FitProgressLines, AtMostOneLineAnIntervalAndNoneBeforeTheFirst) {
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  double now = 0.0;
  FitProgressLines lines(out, 5.0, [&now] { return now; });
  const FitProgress p{
      .joint = 0, .law = "coulomb_viscous", .stage = "simulation_error, pass 1", .iteration = 3, .samples = 1600};
  // Reports at every iteration, as identify makes them: a line at 5 s, the next 5 s after that
  // line (not after the last report), none in between.
  for (double t : {0.5, 3.0, 4.99}) {
    now = t;
    lines(p);
  }
  EXPECT_EQ(contents(out), "");  // a fit shorter than the interval prints nothing
  for (double t : {5.0, 6.0, 9.9, 10.2, 10.3}) {
    now = t;
    lines(p);
  }
  EXPECT_EQ(lines.lines_written(), 2);
  EXPECT_EQ(contents(out),
            "stobench identify: progress: 5.0 s elapsed; joint 0, coulomb_viscous, simulation_error, pass 1, "
            "iteration 3; 1600 samples\n"
            "stobench identify: progress: 10.2 s elapsed; joint 0, coulomb_viscous, simulation_error, pass 1, "
            "iteration 3; 1600 samples\n");
  std::fclose(out);
  // A stage that is not a solve has no iteration.
  EXPECT_EQ(FitProgressLines::line(
                {.joint = 1, .law = "stribeck", .stage = "covariance", .iteration = -1, .samples = 42}, 61.25),
            "stobench identify: progress: 61.2 s elapsed; joint 1, stribeck, covariance; 42 samples");
}

TEST(FitProgress, IdentifyReportsEveryIterationOfEverySolveAndEachStage) {
  // The paper's pendulum, 2 s at 1 ms, plain least squares (one shooting pass).
  const GeneratedLog g = generate_log(Pendulum::paper(), schroeder_multisine<1>(1.0, 0.25, 6),
                                      {.delta = 1e-3, .duration = 2.0, .truth = {}}, {});
  IdentificationOptions o;
  o.fit_gravity = true;
  o.inertia = 0.1;
  o.loss = RobustLoss::kNone;
  std::vector<FitProgress> reports;
  o.progress = [&reports](const FitProgress& p) { reports.push_back(p); };
  const JointIdentification id = identify(g.log, o).joints[0];
  // Each solve: its iterations 0 (the start) .. the last, in order, as its FitStage counts them.
  std::map<std::string, std::vector<int>> iterations;
  std::vector<std::string> other_stages;
  for (const FitProgress& p : reports) {
    EXPECT_EQ(p.joint, 0);
    EXPECT_EQ(p.law, "coulomb_viscous");
    EXPECT_GT(p.samples, 0);
    EXPECT_LE(p.samples, g.log.samples());
    if (p.iteration >= 0) {
      iterations[p.stage].push_back(p.iteration);
    } else {
      other_stages.push_back(p.stage);
    }
  }
  ASSERT_EQ(iterations.size(), id.stages.size());
  for (const FitStage& s : id.stages) {
    const std::vector<int>& seen = iterations[s.name];
    ASSERT_FALSE(seen.empty()) << s.name;
    EXPECT_EQ(seen.front(), 0) << s.name;
    EXPECT_EQ(seen.back(), s.iterations) << s.name;
  }
  EXPECT_EQ(other_stages, (std::vector<std::string>{"covariance", "f+ and gains"}));
  // The shooting fit uses the sliding segments' samples only.
  for (const FitProgress& p : reports) {
    if (p.stage.rfind("simulation_error", 0) == 0) {
      EXPECT_EQ(p.samples, id.position_residuals.count);
    }
  }
}

}  // namespace
}  // namespace stobench
