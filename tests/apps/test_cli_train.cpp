// `fbsched train td|de` and `fbsched slices` end to end: outputs and their formats, checkpoint/resume, MPI
// ranks against threads, and one-line errors without output files.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_run.hpp"
#include "common/files.hpp"
#include "common/scratch.hpp"
#include "fbsched/io/config.hpp"

namespace {

using fbsched::test::run;

std::string tmp(const std::string& name) {
  const std::string p = fbsched::test::scratch(name);
  std::filesystem::remove(p);
  return p;
}

using fbsched::test::slurp;

// The history CSV written beside an output fragment (removed first, like the fragment).
std::string history_of(const std::string& yaml) {
  return yaml.substr(0, yaml.size() - 5) + "_history.csv";
}
std::string out_path(const std::string& name) {
  const std::string p = tmp(name);
  std::filesystem::remove(history_of(p));
  return p;
}

int lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

// One-night episodes and a tiny population: the commands' mechanics, not the optimum.
const std::string kDe = "train de --objective U2 --nights 1 --pop 6 --no-holdout --quiet";

TEST(CliTrain, TdWritesThetaFragmentAndCurve) {
  const std::string out = tmp("td_theta.yaml"), curve = tmp("td_theta_curve.csv");
  const auto r = run("train td --decisions 300 --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("paper       (8.18"), std::string::npos);
  const std::string c = slurp(curve);
  EXPECT_EQ(lines(c), 301);
  EXPECT_EQ(c.rfind("decision,alpha,td_error,reward,theta1,theta2,theta3,theta4,theta5,theta6\n", 0), 0u);
  // The fragment is a valid configuration with the learned theta.
  const fbsched::io::Config cfg = fbsched::io::Config::from_file(out);
  const std::vector<double> theta = cfg["scheduler"].numbers("theta", 6);
  EXPECT_NE(theta, (std::vector<double>{5, 5, 5, 5, 5, 5}));
  // Deterministic.
  const std::string first = slurp(out);
  ASSERT_EQ(run("train td --decisions 300 --out " + out).status, 0);
  EXPECT_EQ(slurp(out), first);
}

TEST(CliTrain, DeCheckpointResumeEqualsUninterrupted) {
  const std::string whole = out_path("de_whole.yaml"), part = out_path("de_part.yaml"), ck = tmp("de.ckpt");
  ASSERT_EQ(run(kDe + " --generations 3 --out " + whole).status, 0);
  auto r = run(kDe + " --generations 1 --checkpoint " + ck + " --out " + part);
  ASSERT_EQ(r.status, 0) << r.out;
  ASSERT_TRUE(std::filesystem::exists(ck));
  r = run(kDe + " --generations 3 --checkpoint " + ck + " --out " + part);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(slurp(part), slurp(whole));
  EXPECT_EQ(slurp(history_of(part)), slurp(history_of(whole)));
  const std::string h = slurp(history_of(whole));
  EXPECT_EQ(lines(h), 5);  // header + generations 0..3
  EXPECT_EQ(h.rfind("generation,evaluations,best,mean,diversity,reseeded,theta1,", 0), 0u);
  const fbsched::io::Config cfg = fbsched::io::Config::from_file(whole);
  EXPECT_EQ(cfg["scheduler"].numbers("theta", 6)[0], 1.0);  // theta1 fixed
}

TEST(CliTrain, MpiRanksEqualThreads) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "mpirun not found: MPI test skipped";
  const std::string threaded = out_path("de_threads.yaml"), ranks = out_path("de_ranks.yaml");
  auto r = run(kDe + " --generations 2 --threads 2 --out " + threaded);
  ASSERT_EQ(r.status, 0) << r.out;
  // As root Open MPI needs --allow-run-as-root; two ranks on two cores may need --oversubscribe.
  const std::string cmd = "mpirun --allow-run-as-root --oversubscribe -np 2 " + std::string(FBSCHED_CLI) +
                          " " + kDe + " --generations 2 --threads 1 --out " + ranks + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(slurp(ranks), slurp(threaded));
  EXPECT_EQ(slurp(history_of(ranks)), slurp(history_of(threaded)));
}

TEST(CliTrain, DeReportsProgressAndHeldOut) {
  const std::string out = out_path("de_progress.yaml");
  const auto r = run("train de --objective U2 --nights 1 --pop 5 --generations 1 --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("generation 1/1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("diversity"), std::string::npos);
  EXPECT_NE(r.out.find("held-out    U2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("per second"), std::string::npos);
}

TEST(CliTrain, ErrorsAreOneLineAndWriteNothing) {
  const std::string out = out_path("de_bad.yaml");
  auto r = run("train de --objective U9 --nights 1 --pop 5 --generations 1 --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(lines(r.out), 1) << r.out;
  EXPECT_NE(r.out.find("unknown objective 'U9'"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(history_of(out)));
  r = run("train de --nights 1 --pop 5 --generations 1 --out /no/such/dir/x.yaml");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("does not exist"), std::string::npos) << r.out;
  const std::string ck = tmp("bad.ckpt");
  std::ofstream(ck) << "not json";
  r = run(kDe + " --generations 1 --checkpoint " + ck + " --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("corrupt"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliSlices, CsvAndPlot) {
  const std::string out = tmp("slice.csv"), png = fbsched::test::scratch("slice.png");
  std::filesystem::remove(png);
  const auto r = run("slices --objective U2 --param 2 --range 0:10:5 --hours 1 --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string c = slurp(out);
  EXPECT_EQ(lines(c), 6);
  EXPECT_EQ(c.rfind("theta2,U2,visits\n", 0), 0u) << c;
  std::istringstream in(c);
  std::string line;
  std::getline(in, line);
  double expect_x = 0.0;
  while (std::getline(in, line)) {
    double x = 0, y = 0;
    long v = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%ld", &x, &y, &v), 3) << line;
    EXPECT_DOUBLE_EQ(x, expect_x);
    // U2 counts visits; a visit takes at least its 30 s exposure, 2 s readout and 1 s shutter (REFERENCE.md
    // section 4), so one hour holds at most 109, and a working scheduler fills most of it.
    EXPECT_GT(y, 40.0);
    EXPECT_LE(y, 3600.0 / 33.0);
    EXPECT_EQ(y, static_cast<double>(v));
    expect_x += 2.5;
  }
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 2000u);
}

TEST(CliSlices, BadArguments) {
  const std::string out = tmp("slice_bad.csv");
  auto r = run("slices --param 2 --range 0:10 --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("LO:HI:N"), std::string::npos) << r.out;
  r = run("slices --param 9 --range 0:10:3 --out " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("--param 9"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace

namespace {

// Issue 28: adding a basis function (with its theta) needs no edit of train.td.theta0, whose empty default is
// the paper's mid-range start, 5 for each basis function.
TEST(CliTrainTd, AnExtraBasisFunctionNeedsNoTheta0) {
  const std::string cfg = fbsched::test::write_temp(
      "bf7.yaml",
      "scheduler:\n  basis_functions: [slew, revisit, footprint, band_deficit, quality, meridian, coverage]\n"
      "  theta: [1.0, 11.0, 0.2, 8.0, 0.967337, 0.5, 0.1]\n");
  const auto r = fbsched::test::run("--config " + cfg + " simulate --nights 1 --quiet --out " +
                                    fbsched::test::scratch("bf7.db"));
  EXPECT_EQ(r.status, 0) << r.out;
  const auto d = fbsched::test::run("--config " + cfg + " config --dump");
  ASSERT_EQ(d.status, 0) << d.out;
  EXPECT_NE(d.out.find("theta0: []"), std::string::npos);
}

}  // namespace
