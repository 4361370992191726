// Per-run metrics from curve.csv, each against a hand computation on a small curve.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "replicate/curve.hpp"

namespace rp = rlrepro::replicate;

namespace {
// Four evaluations at 0, 100, 200, 300 steps; q_mean is NaN before the first update.
const char* kCurve =
    "env_step,eval_return_mean,eval_return_std,q_mean,critic_loss\n"
    "0,-10,1,nan,nan\n"
    "100,20,1,5,4\n"
    "200,50,1,7,2\n"
    "300,40,1,9,6\n";

double metric(const std::string& name, int k = 2, std::optional<double> threshold = std::nullopt,
              const std::string& column = "") {
  rp::MetricSpec m;
  m.metric = name;
  m.final_k = k;
  m.threshold = threshold;
  m.column = column;
  m.total_steps = 300;
  return rp::run_metric(rp::parse_curve_csv(kCurve, "curve.csv"), m);
}
}  // namespace

TEST(Metrics, ParsesColumnsAndNaN) {
  const rp::Curve c = rp::parse_curve_csv(kCurve, "curve.csv");
  EXPECT_EQ(c.rows(), 4u);
  EXPECT_TRUE(std::isnan(c.column("q_mean")[0]));
  EXPECT_EQ(c.column("eval_return_mean")[2], 50.0);
  EXPECT_THROW(c.column("nope"), rlrepro::Error);
  EXPECT_THROW(rp::parse_curve_csv("a,b\n1\n", "x.csv"), rlrepro::Error);
}

TEST(Metrics, FinalReturnIsTheMeanOfTheLastK) {
  EXPECT_DOUBLE_EQ(metric("final_return", 2), (50.0 + 40.0) / 2);
  EXPECT_DOUBLE_EQ(metric("final_return", 3), (20.0 + 50.0 + 40.0) / 3);
  EXPECT_DOUBLE_EQ(metric("final_return", 10), (-10.0 + 20.0 + 50.0 + 40.0) / 4);  // fewer rows than k
}

TEST(Metrics, AreaUnderCurveIsTheTrapezoidOverSteps) {
  // (-10+20)/2*100 + (20+50)/2*100 + (50+40)/2*100 = 500 + 3500 + 4500, over 300 steps.
  EXPECT_DOUBLE_EQ(metric("auc"), 8500.0 / 300.0);
}

TEST(Metrics, StepsToThresholdAndCensoring) {
  EXPECT_DOUBLE_EQ(metric("steps_to_threshold", 2, 45.0), 200.0);
  EXPECT_DOUBLE_EQ(metric("steps_to_threshold", 2, 20.0), 100.0);
  EXPECT_DOUBLE_EQ(metric("steps_to_threshold", 2, 1000.0), 300.0);  // never reached: total steps
}

TEST(Metrics, MaxReturnAndDiagnostics) {
  EXPECT_DOUBLE_EQ(metric("max_return"), 50.0);
  EXPECT_DOUBLE_EQ(metric("mean_q", 2, std::nullopt, "q_mean"), 7.0);  // (5+7+9)/3, step 0 left out
  // Sample variance of 4, 2, 6: mean 4, squares 0+4+4 over n-1 = 2.
  EXPECT_DOUBLE_EQ(metric("loss_variance", 2, std::nullopt, "critic_loss"), 4.0);
  EXPECT_DOUBLE_EQ(metric("diagnostic:q_mean", 2), 8.0);
  EXPECT_THROW(metric("diagnostic:alpha", 2), rlrepro::Error);
}

TEST(Metrics, ReturnJitterIsTheMeanAbsoluteChangeOverTheSecondHalf) {
  // Half of 300 steps is 150: the evaluations at 200 and 300 and the one before them (100), so the
  // changes 20 -> 50 -> 40, by hand (|30| + |-10|) / 2 = 20; the first half's -10 -> 20 is left out.
  EXPECT_DOUBLE_EQ(metric("return_jitter"), 20.0);
  const char* flat = "env_step,eval_return_mean\n0,5\n100,5\n";
  rp::MetricSpec m;
  m.metric = "return_jitter";
  m.total_steps = 100;
  EXPECT_DOUBLE_EQ(rp::run_metric(rp::parse_curve_csv(flat, "flat.csv"), m), 0.0);
  const char* single = "env_step,eval_return_mean\n0,5\n";
  m.total_steps = 0;
  EXPECT_THROW(rp::run_metric(rp::parse_curve_csv(single, "one.csv"), m), rlrepro::Error);
}
