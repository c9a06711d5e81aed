// Unit tests of cell/control: parameters, the guarded move (paper 2.3.1), active compliance
// with a fixed compliance frame (paper 2.3.2), the free move, the task supervisor and the
// strategy factory. Measurements are written by hand or by a one-line contact model; time
// is the measurement's `time` field.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <ostream>

#include "cell/control/active_compliance.hpp"
#include "cell/control/guarded.hpp"
#include "cell/control/move.hpp"
#include "cell/control/parameters.hpp"
#include "cell/control/strategy.hpp"
#include "cell/control/task_supervisor.hpp"
#include "unit_support.hpp"

namespace cell::control {

// Readable enums in failure messages (found by ADL, so outside the unnamed namespace).
inline void PrintTo(Outcome o, std::ostream* os) {
  *os << (o == Outcome::running ? "running" : o == Outcome::succeeded ? "succeeded" : "failed");
}
inline void PrintTo(CommandKind k, std::ostream* os) {
  *os << (k == CommandKind::twist ? "twist" : k == CommandKind::pose ? "pose" : "stop");
}

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::string parameter_error(const std::function<void()>& f) { return test::error_of<ParameterError>(f); }

Measurement at(double time, const Eigen::Vector3d& force, double z = 0.10) {
  Measurement m;
  m.time = time;
  m.force = force;
  m.pose = Pose(0.5, 0.0, z, 0.0);
  m.target = m.pose;
  return m;
}

// ---------------------------------------------------------------------------------------
// Parameters

const ParameterSpecs& test_specs() {
  static const ParameterSpecs s = {
      {"speed", "m/s", 0.001, 0.1, 0.01, false, "approach speed"},
      {"force", "N", 1.0, 500.0, 100.0, false, "stop force"},
      {"seat_z", "m", -1.0, 1.0, kNotGiven, true, "seat height"},
      {"goal", "m", -1.0, 1.0, kNotGiven, false, "goal height"},
  };
  return s;
}

TEST(Parameters, DefaultsFromTheSpecs) {
  const Parameters p = Parameters::resolve(test_specs(), {}, {{"goal", 0.2}}, "task 1 (test)");
  EXPECT_DOUBLE_EQ(p.get("speed"), 0.01);
  EXPECT_DOUBLE_EQ(p.get("force"), 100.0);
  EXPECT_DOUBLE_EQ(p.get("goal"), 0.2);
  EXPECT_FALSE(p.given("seat_z"));
  EXPECT_TRUE(p.given("speed"));
  // a strategy reading a parameter it did not declare is a bug, named
  try {
    p.get("nonexistent");
    ADD_FAILURE() << "an undeclared parameter was read";
  } catch (const std::logic_error& e) {
    EXPECT_CONTAINS(e.what(), "'nonexistent'");
  }
}

TEST(Parameters, ConfigurationOverridesDefaultsAndRequestOverridesBoth) {
  const NamedValues config = {{"speed", 0.02}, {"force", 80.0}};
  Parameters p = Parameters::resolve(test_specs(), config, {{"goal", 0.2}}, "task 1");
  EXPECT_DOUBLE_EQ(p.get("speed"), 0.02);
  EXPECT_DOUBLE_EQ(p.get("force"), 80.0);
  p = Parameters::resolve(test_specs(), config, {{"goal", 0.2}, {"speed", 0.05}, {"seat_z", 0.04}}, "task 1");
  EXPECT_DOUBLE_EQ(p.get("speed"), 0.05);
  EXPECT_DOUBLE_EQ(p.get("force"), 80.0);
  EXPECT_TRUE(p.given("seat_z"));
  EXPECT_DOUBLE_EQ(p.get("seat_z"), 0.04);
  // the bounds themselves are allowed
  p = Parameters::resolve(test_specs(), {}, {{"goal", -1.0}, {"speed", 0.1}, {"force", 1.0}}, "task 1");
  EXPECT_DOUBLE_EQ(p.get("speed"), 0.1);
}

TEST(Parameters, AFormerNameIsReadAsTheParameterItNames) {
  // active compliance's lateral gain was gain_xy; configuration files in the wild use it
  const ParameterSpecs& specs = strategy_parameters("active-compliance");
  const ParameterSpec* gain = find_parameter(specs, "gain_xy");
  ASSERT_NE(gain, nullptr);
  EXPECT_EQ(gain->name, "gain");
  const Parameters p = Parameters::resolve(specs, {{"gain_xy", 0.003}}, {}, "task 1 (active-compliance)");
  EXPECT_DOUBLE_EQ(p.get("gain"), 0.003);
  const Parameters q = Parameters::resolve(specs, {{"gain_xy", 0.003}}, {{"gain", 0.001}}, "task 1");
  EXPECT_DOUBLE_EQ(q.get("gain"), 0.001) << "the request overrides the configuration, whichever name each used";
}

TEST(StrategyRegistry, EachStrategyIsMadeFromItsDeclaredParametersOnly) {
  // every parameter a strategy reads is one it declares: a misspelt read is a logic_error here,
  // not a surprise at a task's start
  ASSERT_EQ(strategy_registry().size(), strategy_names().size());
  for (const auto& info : strategy_registry()) {
    SCOPED_TRACE(info.name);
    EXPECT_GT(std::string(info.summary).size(), 10u);
    NamedValues required;
    for (const auto& spec : info.parameters())
      if (!spec.optional && std::isnan(spec.fallback))
        required.emplace_back(spec.name, spec.lo + 0.6 * (spec.hi - spec.lo));
    try {
      const auto s = make_strategy(info.name, {}, required, "registry test");
      EXPECT_EQ(std::string(s->name()), info.name);
    } catch (const ParameterError& e) {
      // follow has no reference trajectory here; that is the only refusal expected
      EXPECT_EQ(std::string(info.name), "follow") << e.what();
    } catch (const std::logic_error& e) {
      ADD_FAILURE() << e.what();
    }
  }
  const std::string msg = parameter_error([] { make_strategy("c-surfase", {}, {}, "task 1"); });
  for (const auto& name : strategy_names()) EXPECT_CONTAINS(msg, name);
}

TEST(Parameters, UnknownNameIsRejectedListingTheAllowedOnes) {
  std::string msg = parameter_error([] {
    Parameters::resolve(test_specs(), {}, {{"goal", 0.2}, {"sped", 0.02}}, "task 7 (test)");
  });
  EXPECT_CONTAINS(msg, "task 7 (test)");
  EXPECT_CONTAINS(msg, "'sped'");
  EXPECT_CONTAINS(msg, "speed [0.001, 0.1] m/s, force [1, 500] N, seat_z [-1, 1] m, goal [-1, 1] m");
  // in the configuration's defaults, too
  msg = parameter_error([] { Parameters::resolve(test_specs(), {{"forse", 1.0}}, {{"goal", 0.2}}, "task 7"); });
  EXPECT_CONTAINS(msg, "'forse'");
  EXPECT_CONTAINS(msg, "configuration");
  EXPECT_CONTAINS(msg, "speed [0.001, 0.1] m/s, force [1, 500] N, seat_z [-1, 1] m, goal [-1, 1] m");
}

TEST(Parameters, OutOfRangeIsRejectedNamingTheParameterAndRange) {
  for (double bad : {600.0, 0.5, -100.0}) {
    SCOPED_TRACE(bad);
    std::string msg = parameter_error([&] {
      Parameters::resolve(test_specs(), {}, {{"goal", 0.2}, {"force", bad}}, "task 2");
    });
    EXPECT_CONTAINS(msg, "task 2");
    EXPECT_CONTAINS(msg, "'force'");
    EXPECT_CONTAINS(msg, "[1, 500] N");
    EXPECT_CONTAINS(msg, "out of range");
  }
  std::string msg = parameter_error([] {
    Parameters::resolve(test_specs(), {{"speed", 0.5}}, {{"goal", 0.2}}, "task 2");
  });
  EXPECT_CONTAINS(msg, "'speed'");
  EXPECT_CONTAINS(msg, "[0.001, 0.1] m/s");
}

TEST(Parameters, NonFiniteIsRejectedNamingTheParameterAndRange) {
  for (double bad : {kNan, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    SCOPED_TRACE(bad);
    std::string msg = parameter_error([&] {
      Parameters::resolve(test_specs(), {}, {{"goal", 0.2}, {"speed", bad}}, "task 3");
    });
    EXPECT_CONTAINS(msg, "task 3");
    EXPECT_CONTAINS(msg, "'speed'");
    EXPECT_CONTAINS(msg, "not finite");
    EXPECT_CONTAINS(msg, "[0.001, 0.1] m/s");
  }
  // a NaN does not count as "not given" for an optional parameter either
  std::string msg = parameter_error([] {
    Parameters::resolve(test_specs(), {}, {{"goal", 0.2}, {"seat_z", kNan}}, "task 3");
  });
  EXPECT_CONTAINS(msg, "'seat_z'");
}

TEST(Parameters, RequiredMissingIsRejected) {
  std::string msg = parameter_error([] { Parameters::resolve(test_specs(), {}, {}, "task 4 (test)"); });
  EXPECT_CONTAINS(msg, "task 4 (test)");
  EXPECT_CONTAINS(msg, "'goal'");
  EXPECT_CONTAINS(msg, "required");
  // given by the configuration is enough
  EXPECT_NO_THROW(Parameters::resolve(test_specs(), {{"goal", 0.3}}, {}, "task 4"));
}

TEST(Parameters, CheckValidatesConfigurationDefaults) {
  EXPECT_NO_THROW(Parameters::check(test_specs(), {{"speed", 0.02}}, "cell.yaml: force.strategies.test"));
  std::string msg = parameter_error([] {
    Parameters::check(test_specs(), {{"speed", 2.0}}, "cell.yaml: force.strategies.test");
  });
  EXPECT_CONTAINS(msg, "cell.yaml: force.strategies.test");
  EXPECT_CONTAINS(msg, "'speed'");
  EXPECT_CONTAINS(msg, "[0.001, 0.1]");
  EXPECT_THROW(Parameters::check(test_specs(), {{"nope", 2.0}}, "ctx"), ParameterError);
}

// ---------------------------------------------------------------------------------------
// Guarded move

TEST(GuardedLaw, VelocityAlongTheAxisAtSpeed) {
  GuardedLaw law;
  law.axis = Eigen::Vector3d(0, 0, -1);
  law.speed = 0.02;
  EXPECT_EQ(law.velocity(), Eigen::Vector4d(0, 0, -0.02, 0));
  law.axis = Eigen::Vector3d(0.6, 0, -0.8);
  const Eigen::Vector4d v = law.velocity();
  EXPECT_NEAR(v(0), 0.012, 1e-15);
  EXPECT_NEAR(v(1), 0.0, 1e-15);
  EXPECT_NEAR(v(2), -0.016, 1e-15);
  EXPECT_EQ(v(3), 0.0);
}

TEST(GuardedLaw, StopsWhenTheOpposingForceReachesTheThreshold) {
  GuardedLaw law;  // down, 100 N
  EXPECT_FALSE(law.reached(Eigen::Vector3d(0, 0, 99.9)));
  EXPECT_TRUE(law.reached(Eigen::Vector3d(0, 0, 100.0)));
  EXPECT_TRUE(law.reached(Eigen::Vector3d(0, 0, 150.0)));
  EXPECT_DOUBLE_EQ(law.opposing_force(Eigen::Vector3d(0, 0, 42)), 42.0);
  // lateral forces and a pull do not count
  EXPECT_FALSE(law.reached(Eigen::Vector3d(300, -300, 0)));
  EXPECT_FALSE(law.reached(Eigen::Vector3d(0, 0, -200)));
  // along an inclined axis, only the component along -axis counts
  law.axis = Eigen::Vector3d(0.6, 0, -0.8);
  EXPECT_NEAR(law.opposing_force(Eigen::Vector3d(-60, 0, 80)), 100.0, 1e-12);
  EXPECT_TRUE(law.reached(Eigen::Vector3d(-60, 0, 80)));
  EXPECT_FALSE(law.reached(Eigen::Vector3d(0, 0, 100)));  // only 80 N along the axis
}

std::unique_ptr<Strategy> guarded(const NamedValues& request) {
  return make_strategy("guarded", {}, request, "task (guarded)");
}

TEST(GuardedStrategy, CommandsTheNormalisedAxisAtSpeed) {
  auto s = guarded({{"axis_x", 0.5}, {"axis_y", 0.0}, {"axis_z", -0.5}, {"speed", 0.02}});
  EXPECT_STREQ(s->name(), "guarded");
  s->start(at(0, Eigen::Vector3d::Zero()));
  const StepResult r = s->step(at(0.001, Eigen::Vector3d::Zero()));
  EXPECT_EQ(r.outcome, Outcome::running);
  EXPECT_EQ(r.command.kind, CommandKind::twist);
  EXPECT_NEAR(r.command.twist(0), 0.02 * std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(r.command.twist(1), 0.0, 1e-15);
  EXPECT_NEAR(r.command.twist(2), -0.02 * std::sqrt(0.5), 1e-15);
  EXPECT_EQ(r.command.twist(3), 0.0);
  EXPECT_NEAR(r.command.twist.head<3>().norm(), 0.02, 1e-15);
}

TEST(GuardedStrategy, ZeroAxisIsRejected) {
  std::string msg = parameter_error([] { guarded({{"axis_x", 0.0}, {"axis_y", 0.0}, {"axis_z", 0.0}}); });
  EXPECT_CONTAINS(msg, "axis");
}

TEST(GuardedStrategy, SucceedsWhenTheForceIsReachedAtTheSeat) {
  auto s = guarded({{"seat_z", 0.04}, {"seat_tolerance", 0.0015}, {"force", 100.0}});
  s->start(at(0, Eigen::Vector3d::Zero(), 0.10));
  EXPECT_EQ(s->step(at(0.1, Eigen::Vector3d(0, 0, 99.0), 0.0401)).outcome, Outcome::running);
  for (double z : {0.0401, 0.0386, 0.0414}) {
    SCOPED_TRACE(z);
    auto t = guarded({{"seat_z", 0.04}, {"seat_tolerance", 0.0015}, {"force", 100.0}});
    t->start(at(0, Eigen::Vector3d::Zero(), 0.10));
    const StepResult r = t->step(at(0.2, Eigen::Vector3d(2, -1, 101.0), z));
    EXPECT_EQ(r.outcome, Outcome::succeeded) << r.reason;
    EXPECT_EQ(r.command.kind, CommandKind::stop);
    EXPECT_FALSE(r.reason.empty());
  }
}

TEST(GuardedStrategy, FailsJammedWhenTheForceIsReachedAboveTheSeat) {
  auto s = guarded({{"seat_z", 0.04}, {"seat_tolerance", 0.0015}, {"force", 100.0}});
  s->start(at(0, Eigen::Vector3d::Zero(), 0.10));
  const StepResult r = s->step(at(0.2, Eigen::Vector3d(0, 0, 100.0), 0.0416));
  EXPECT_EQ(r.outcome, Outcome::failed);
  EXPECT_EQ(r.command.kind, CommandKind::stop);
  EXPECT_CONTAINS(r.reason, "jammed");
}

TEST(GuardedStrategy, WithoutSeatReachingTheForceIsSuccess) {
  auto s = guarded({});
  s->start(at(0, Eigen::Vector3d::Zero(), 0.10));
  const StepResult r = s->step(at(0.2, Eigen::Vector3d(0, 0, 100.0), 0.07));
  EXPECT_EQ(r.outcome, Outcome::succeeded);
  EXPECT_EQ(r.command.kind, CommandKind::stop);
}

TEST(GuardedStrategy, FailsAfterMaxTravelWithoutForce) {
  auto s = guarded({{"seat_z", 0.04}, {"max_travel", 0.05}});
  s->start(at(0, Eigen::Vector3d::Zero(), 0.10));
  StepResult r = s->step(at(1.0, Eigen::Vector3d(0, 0, 5.0), 0.0501));
  EXPECT_EQ(r.outcome, Outcome::running);
  EXPECT_EQ(r.command.kind, CommandKind::twist);
  r = s->step(at(1.1, Eigen::Vector3d(0, 0, 5.0), 0.0499));
  EXPECT_EQ(r.outcome, Outcome::failed);
  EXPECT_EQ(r.command.kind, CommandKind::stop);
  EXPECT_CONTAINS(r.reason, "max_travel");
  // travel is measured from start(), along the axis: a lateral drift does not count
  auto t = guarded({{"max_travel", 0.05}});
  Measurement m0 = at(0, Eigen::Vector3d::Zero(), 0.30);
  t->start(m0);
  Measurement m = at(1.0, Eigen::Vector3d::Zero(), 0.26);
  m.pose(0) += 0.2;
  EXPECT_EQ(t->step(m).outcome, Outcome::running);
}

// Closed loop with a one-line contact model: a stiff surface at `surface_z`.
StepResult run_guarded_against(double surface_z, double* stop_z) {
  auto s = guarded({{"seat_z", 0.04}, {"seat_tolerance", 0.0015}, {"speed", 0.01}, {"force", 100.0}});
  const double dt = 0.001, k = 2e5;  // [s], [N/m]
  Measurement m = at(0, Eigen::Vector3d::Zero(), 0.06);
  s->start(m);
  for (int i = 1; i < 10000; ++i) {
    m.time = i * dt;
    m.force = Eigen::Vector3d(0, 0, m.pose(2) < surface_z ? k * (surface_z - m.pose(2)) : 0.0);
    StepResult r = s->step(m);
    if (r.outcome != Outcome::running) {
      *stop_z = m.pose(2);
      return r;
    }
    EXPECT_EQ(r.command.kind, CommandKind::twist);
    m.pose.head<3>() += r.command.twist.head<3>() * dt;
  }
  ADD_FAILURE() << "the guarded move never ended";
  return {};
}

TEST(GuardedStrategy, ClosedLoopSeatsOrJams) {
  double z = 0;
  StepResult r = run_guarded_against(0.0403, &z);
  EXPECT_EQ(r.outcome, Outcome::succeeded) << r.reason;
  EXPECT_NEAR(z, 0.0403 - 100.0 / 2e5, 1e-5 + 1e-12);
  r = run_guarded_against(0.0500, &z);
  EXPECT_EQ(r.outcome, Outcome::failed);
  EXPECT_CONTAINS(r.reason, "jammed");
}

// ---------------------------------------------------------------------------------------
// Active compliance

TEST(ActiveComplianceLaw, IsProportionalToTheForceError) {
  ActiveComplianceLaw law;
  law.desired = Eigen::Vector3d(0, 0, 100);
  law.gain = Eigen::Vector3d(2e-3, 2e-3, 1e-4);
  law.max_speed = 0.01;
  // v = K (F - Fd), hand-computed
  const Eigen::Vector4d v = law.velocity(Eigen::Vector3d(3, -2, 80));
  EXPECT_NEAR(v(0), 2e-3 * 3, 1e-15);
  EXPECT_NEAR(v(1), 2e-3 * -2, 1e-15);
  EXPECT_NEAR(v(2), 1e-4 * (80 - 100), 1e-15);
  EXPECT_EQ(v(3), 0.0);
  // at the desired force nothing moves
  EXPECT_LT(law.velocity(Eigen::Vector3d(0, 0, 100)).norm(), 1e-15);
  // pushing harder than desired backs off (up)
  EXPECT_NEAR(law.velocity(Eigen::Vector3d(0, 0, 130))(2), 3e-3, 1e-15);
}

TEST(ActiveComplianceLaw, SaturatesEachAxisAtMaxSpeed) {
  ActiveComplianceLaw law;
  law.desired = Eigen::Vector3d(0, 0, 100);
  law.gain = Eigen::Vector3d(2e-3, 2e-3, 1e-4);
  law.max_speed = 0.004;
  const Eigen::Vector4d v = law.velocity(Eigen::Vector3d(10, -10, 300));
  EXPECT_DOUBLE_EQ(v(0), 0.004);
  EXPECT_DOUBLE_EQ(v(1), -0.004);
  EXPECT_DOUBLE_EQ(v(2), 0.004);
  EXPECT_NEAR(law.velocity(Eigen::Vector3d(1, 0, 100))(0), 0.002, 1e-15);  // below: not clamped
}

TEST(ActiveComplianceLaw, FreeSpaceMovesDownAtMinOfGainTimesForceAndMaxSpeed) {
  ActiveComplianceLaw law;
  law.desired = Eigen::Vector3d(0, 0, 100);
  law.max_speed = 0.01;
  law.gain = Eigen::Vector3d(2e-3, 2e-3, 5e-5);  // kz * Fd = 5 mm/s < vmax
  EXPECT_NEAR(law.velocity(Eigen::Vector3d::Zero())(2), -0.005, 1e-15);
  law.gain(2) = 3e-4;  // kz * Fd = 30 mm/s > vmax
  EXPECT_DOUBLE_EQ(law.velocity(Eigen::Vector3d::Zero())(2), -0.01);
  EXPECT_EQ(law.velocity(Eigen::Vector3d::Zero()).head<2>(), Eigen::Vector2d::Zero());
}

TEST(ActiveComplianceLaw, LateralReactionMovesAwayFromTheObstacle) {
  ActiveComplianceLaw law;
  // an obstacle on the -x side pushes the tool towards +x: the tool moves +x
  EXPECT_GT(law.velocity(Eigen::Vector3d(5, 0, 100))(0), 0.0);
  EXPECT_LT(law.velocity(Eigen::Vector3d(-5, 0, 100))(0), 0.0);
  EXPECT_GT(law.velocity(Eigen::Vector3d(0, 5, 100))(1), 0.0);
  EXPECT_LT(law.velocity(Eigen::Vector3d(0, -5, 100))(1), 0.0);
}

std::unique_ptr<Strategy> compliance(const NamedValues& request = {}) {
  NamedValues r = {{"seat_z", 0.04},          {"seat_tolerance", 0.0015}, {"force_z", 100.0},
                   {"force_tolerance", 10.0}, {"settle_time", 0.2},       {"stall_time", 2.0}};
  r.insert(r.end(), request.begin(), request.end());
  return make_strategy("active-compliance", {}, r, "task (active-compliance)");
}

TEST(ActiveComplianceStrategy, CommandsTheLawWhileRunning) {
  auto s = compliance({{"gain", 2e-3}, {"gain_z", 5e-5}, {"max_speed", 0.01}});
  EXPECT_STREQ(s->name(), "active-compliance");
  s->start(at(0, Eigen::Vector3d::Zero()));
  const StepResult r = s->step(at(0.001, Eigen::Vector3d(2, -1, 0), 0.10));
  EXPECT_EQ(r.outcome, Outcome::running);
  EXPECT_EQ(r.command.kind, CommandKind::twist);
  EXPECT_NEAR(r.command.twist(0), 4e-3, 1e-15);
  EXPECT_NEAR(r.command.twist(1), -2e-3, 1e-15);
  EXPECT_NEAR(r.command.twist(2), -5e-3, 1e-15);
}

TEST(ActiveComplianceStrategy, SucceedsOnlyAfterSettleTimeInTheBandAndSeated) {
  auto s = compliance();
  s->start(at(0, Eigen::Vector3d::Zero(), 0.0405));
  const Eigen::Vector3d f(0.5, -0.3, 95.0);
  for (double t : {0.0, 0.05, 0.1, 0.19}) {
    StepResult r = s->step(at(t, f, 0.0405));
    EXPECT_EQ(r.outcome, Outcome::running) << "t = " << t;
    EXPECT_EQ(r.command.kind, CommandKind::twist);
  }
  const StepResult r = s->step(at(0.2, f, 0.0405));
  EXPECT_EQ(r.outcome, Outcome::succeeded);
  EXPECT_EQ(r.command.kind, CommandKind::stop);
  EXPECT_CONTAINS(r.reason, "assembled");
}

TEST(ActiveComplianceStrategy, LeavingTheBandRestartsTheSettleTime) {
  auto s = compliance();
  s->start(at(0, Eigen::Vector3d::Zero(), 0.04));
  EXPECT_EQ(s->step(at(0.00, Eigen::Vector3d(0, 0, 100), 0.04)).outcome, Outcome::running);
  EXPECT_EQ(s->step(at(0.15, Eigen::Vector3d(0, 0, 100), 0.04)).outcome, Outcome::running);
  EXPECT_EQ(s->step(at(0.16, Eigen::Vector3d(0, 0, 111), 0.04)).outcome, Outcome::running);  // out
  EXPECT_EQ(s->step(at(0.17, Eigen::Vector3d(0, 0, 100), 0.04)).outcome, Outcome::running);
  EXPECT_EQ(s->step(at(0.36, Eigen::Vector3d(0, 0, 100), 0.04)).outcome, Outcome::running);
  EXPECT_EQ(s->step(at(0.38, Eigen::Vector3d(0, 0, 100), 0.04)).outcome, Outcome::succeeded);
}

TEST(ActiveComplianceStrategy, FailsJammedAfterStallTimeInTheBandAboveTheSeat) {
  auto s = compliance();
  s->start(at(0, Eigen::Vector3d::Zero(), 0.05));
  for (double t = 0.0; t < 1.995; t += 0.05) {
    StepResult r = s->step(at(t, Eigen::Vector3d(0, 0, 100), 0.05));
    ASSERT_EQ(r.outcome, Outcome::running) << "t = " << t;
  }
  const StepResult r = s->step(at(2.0, Eigen::Vector3d(0, 0, 100), 0.05));
  EXPECT_EQ(r.outcome, Outcome::failed);
  EXPECT_EQ(r.command.kind, CommandKind::stop);
  EXPECT_CONTAINS(r.reason, "jammed");
}

TEST(ActiveComplianceStrategy, OutOfTheBandAboveTheSeatKeepsRunning) {
  auto s = compliance();
  s->start(at(0, Eigen::Vector3d::Zero(), 0.05));
  for (double t = 0.0; t < 10.0; t += 0.5)
    EXPECT_EQ(s->step(at(t, Eigen::Vector3d(0, 0, 50), 0.05)).outcome, Outcome::running) << t;
}

// The settle time counts time in the band *and seated* (header: "time in the band (and
// seated) that ends the task"). A plug pushed at the desired force against the pins
// (in the band, above the seat) that then snaps onto the seat has not settled yet.
TEST(ActiveComplianceStrategy, SettleTimeStartsWhenSeatedNotWhenTheForceEnteredTheBand) {
  auto s = compliance();
  s->start(at(0, Eigen::Vector3d::Zero(), 0.05));
  for (double t = 0.0; t < 1.0; t += 0.1)
    ASSERT_EQ(s->step(at(t, Eigen::Vector3d(0, 0, 100), 0.05)).outcome, Outcome::running) << t;
  // snaps onto the seat at t = 1.0, still in the band
  StepResult r = s->step(at(1.0, Eigen::Vector3d(0, 0, 100), 0.0405));
  EXPECT_EQ(r.outcome, Outcome::running) << "succeeded the instant it reached the seat: " << r.reason;
  r = s->step(at(1.15, Eigen::Vector3d(0, 0, 100), 0.0405));
  EXPECT_EQ(r.outcome, Outcome::running) << r.reason;
  r = s->step(at(1.25, Eigen::Vector3d(0, 0, 100), 0.0405));
  EXPECT_EQ(r.outcome, Outcome::succeeded) << r.reason;
}

// ---------------------------------------------------------------------------------------
// Move

std::unique_ptr<Strategy> move_to(const Pose& goal, const NamedValues& extra = {}) {
  NamedValues r = {{"x", goal(0)}, {"y", goal(1)}, {"z", goal(2)}, {"theta", goal(3)}};
  r.insert(r.end(), extra.begin(), extra.end());
  return make_strategy("move", {}, r, "task (move)");
}

TEST(MoveStrategy, StreamsPoseCommandsWithTheSpeeds) {
  const Pose goal(0.5, 0.1, 0.15, 0.3);
  auto s = move_to(goal, {{"speed", 0.1}, {"angular_speed", 1.5}});
  EXPECT_STREQ(s->name(), "move");
  s->start(at(0, Eigen::Vector3d::Zero()));
  for (int i = 0; i < 3; ++i) {
    const StepResult r = s->step(at(0.001 * i, Eigen::Vector3d(1, 0, 0), 0.10));
    EXPECT_EQ(r.outcome, Outcome::running);
    EXPECT_EQ(r.command.kind, CommandKind::pose);
    EXPECT_EQ(r.command.pose, goal);
    EXPECT_DOUBLE_EQ(r.command.linear_speed, 0.1);
    EXPECT_DOUBLE_EQ(r.command.angular_speed, 1.5);
  }
}

TEST(MoveStrategy, SucceedsWithinTolerance) {
  const Pose goal(0.5, 0.0, 0.10, 0.0);
  auto s = move_to(goal, {{"tolerance", 2e-4}, {"angular_tolerance", 2e-3}});
  s->start(at(0, Eigen::Vector3d::Zero()));
  Measurement m = at(0.5, Eigen::Vector3d::Zero(), 0.10);
  m.pose(0) += 3e-4;  // outside the position tolerance
  EXPECT_EQ(s->step(m).outcome, Outcome::running);
  m.pose(0) = 0.5 + 1e-4;
  m.pose(3) = 3e-3;  // outside the angular tolerance
  EXPECT_EQ(s->step(m).outcome, Outcome::running);
  m.pose(3) = 1e-3 + 2 * M_PI;  // the same angle a turn away counts as reached
  const StepResult r = s->step(m);
  EXPECT_EQ(r.outcome, Outcome::succeeded);
  EXPECT_EQ(r.command.kind, CommandKind::stop);
}

TEST(MoveStrategy, FailsOnContactForce) {
  auto s = move_to(Pose(0.5, 0.0, 0.0, 0.0), {{"contact_force", 20.0}});
  s->start(at(0, Eigen::Vector3d::Zero()));
  EXPECT_EQ(s->step(at(0.1, Eigen::Vector3d(12, 0, 15), 0.10)).outcome, Outcome::running);  // 19.2 N
  const StepResult r = s->step(at(0.2, Eigen::Vector3d(12, 0, 17), 0.10));                  // 20.8 N
  EXPECT_EQ(r.outcome, Outcome::failed);
  EXPECT_EQ(r.command.kind, CommandKind::stop);
  EXPECT_CONTAINS(r.reason, "contact");
}

TEST(MoveStrategy, GoalIsRequired) {
  std::string msg = parameter_error([] {
    make_strategy("move", {}, {{"x", 0.5}, {"y", 0.0}, {"z", 0.1}}, "task 9 (move)");
  });
  EXPECT_CONTAINS(msg, "task 9 (move)");
  EXPECT_CONTAINS(msg, "'theta'");
  EXPECT_CONTAINS(msg, "required");
}

// ---------------------------------------------------------------------------------------
// Task supervisor

// Records calls; returns `outcome` with a twist command.
class FakeStrategy : public Strategy {
 public:
  explicit FakeStrategy(int* calls, Outcome outcome = Outcome::running) : calls_(calls), outcome_(outcome) {}
  const char* name() const override { return "fake"; }
  void start(const Measurement&) override { ++starts; }
  StepResult step(const Measurement&) override {
    ++*calls_;
    StepResult r;
    r.outcome = outcome_;
    r.command = Command::velocity(Eigen::Vector4d(0, 0, -0.01, 0));
    if (outcome_ != Outcome::running) r.reason = "fake done";
    return r;
  }
  int starts = 0;

 private:
  int* calls_;
  Outcome outcome_;
};

SafetyLimits limits() {
  SafetyLimits l;
  l.force_limit = 200.0;
  l.torque_limit = 20.0;
  l.timeout = 60.0;
  return l;
}

Measurement wrench_at(double time, const Eigen::Vector3d& f, const Eigen::Vector3d& m = Eigen::Vector3d::Zero()) {
  Measurement x = at(time, f);
  x.torque = m;
  return x;
}

TEST(TaskSupervisor, PassesTheStrategyThroughWithinTheLimits) {
  int calls = 0;
  TaskSupervisor sup(std::make_unique<FakeStrategy>(&calls), limits());
  sup.start(wrench_at(0, Eigen::Vector3d::Zero()));
  const StepResult r = sup.step(wrench_at(0.001, Eigen::Vector3d(0, 0, 199.9), Eigen::Vector3d(19.9, 0, 0)));
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(r.outcome, Outcome::running);
  EXPECT_EQ(r.command.kind, CommandKind::twist);
  EXPECT_FALSE(sup.finished());
  EXPECT_STREQ(sup.strategy().name(), "fake");
}

TEST(TaskSupervisor, ForceLimitOnAnyAxisAbortsNamingTheAxis) {
  const char* names[] = {"Fx", "Fy", "Fz"};
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      SCOPED_TRACE(std::string(names[axis]) + (sign > 0 ? " +" : " -"));
      int calls = 0;
      TaskSupervisor sup(std::make_unique<FakeStrategy>(&calls), limits());
      sup.start(wrench_at(0, Eigen::Vector3d::Zero()));
      Eigen::Vector3d f(10, 10, 10);
      f(axis) = sign * 200.5;
      const StepResult r = sup.step(wrench_at(0.5, f));
      EXPECT_EQ(r.outcome, Outcome::failed);
      EXPECT_EQ(r.command.kind, CommandKind::stop);
      EXPECT_CONTAINS(r.reason, "force limit");
      EXPECT_CONTAINS(r.reason, names[axis]);
      EXPECT_EQ(calls, 0) << "the strategy ran although the limit tripped";
      EXPECT_TRUE(sup.finished());
    }
  }
}

TEST(TaskSupervisor, AnAbsurdForceIsNamedInFewDigits) {
  int calls = 0;
  TaskSupervisor sup(std::make_unique<FakeStrategy>(&calls), limits());
  sup.start(wrench_at(0, Eigen::Vector3d::Zero()));
  const StepResult r = sup.step(wrench_at(0.5, Eigen::Vector3d(0, 0, 1e300)));
  EXPECT_EQ(r.outcome, Outcome::failed);
  EXPECT_CONTAINS(r.reason, "|Fz| = 1e+300 N > 200.0 N; robot stopped");
}

TEST(TaskSupervisor, TorqueLimitAbortsNamingTheAxis) {
  int calls = 0;
  TaskSupervisor sup(std::make_unique<FakeStrategy>(&calls), limits());
  sup.start(wrench_at(0, Eigen::Vector3d::Zero()));
  const StepResult r = sup.step(wrench_at(0.5, Eigen::Vector3d(0, 0, 50), Eigen::Vector3d(1, 2, -20.5)));
  EXPECT_EQ(r.outcome, Outcome::failed);
  EXPECT_EQ(r.command.kind, CommandKind::stop);
  EXPECT_CONTAINS(r.reason, "torque limit");
  EXPECT_CONTAINS(r.reason, "Mz");
  EXPECT_EQ(calls, 0);
}

TEST(TaskSupervisor, NonFiniteWrenchAborts) {
  int calls = 0;
  TaskSupervisor sup(std::make_unique<FakeStrategy>(&calls), limits());
  sup.start(wrench_at(0, Eigen::Vector3d::Zero()));
  const StepResult r = sup.step(wrench_at(0.5, Eigen::Vector3d(0, kNan, 0)));
  EXPECT_EQ(r.outcome, Outcome::failed);
  EXPECT_EQ(r.command.kind, CommandKind::stop);
  EXPECT_EQ(calls, 0);
}

TEST(TaskSupervisor, TimeoutFails) {
  int calls = 0;
  TaskSupervisor sup(std::make_unique<FakeStrategy>(&calls), limits());
  sup.start(wrench_at(0, Eigen::Vector3d::Zero()));
  EXPECT_EQ(sup.step(wrench_at(59.999, Eigen::Vector3d::Zero())).outcome, Outcome::running);
  EXPECT_EQ(sup.step(wrench_at(60.0, Eigen::Vector3d::Zero())).outcome, Outcome::running);
  const StepResult r = sup.step(wrench_at(60.001, Eigen::Vector3d::Zero()));
  EXPECT_EQ(r.outcome, Outcome::failed);
  EXPECT_EQ(r.command.kind, CommandKind::stop);
  EXPECT_CONTAINS(r.reason, "timeout");
  EXPECT_EQ(calls, 2);
}

TEST(TaskSupervisor, StrategyIsNotCalledAfterTheLimitTrips) {
  int calls = 0;
  TaskSupervisor sup(std::make_unique<FakeStrategy>(&calls), limits());
  sup.start(wrench_at(0, Eigen::Vector3d::Zero()));
  sup.step(wrench_at(0.1, Eigen::Vector3d::Zero()));
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(sup.step(wrench_at(0.2, Eigen::Vector3d(0, 0, 300))).outcome, Outcome::failed);
  for (int i = 0; i < 5; ++i) {
    const StepResult r = sup.step(wrench_at(0.3 + i, Eigen::Vector3d::Zero()));
    EXPECT_NE(r.outcome, Outcome::running);
    EXPECT_EQ(r.command.kind, CommandKind::stop);
  }
  EXPECT_EQ(calls, 1);
}

TEST(TaskSupervisor, StrategyIsNotCalledAfterItEnded) {
  int calls = 0;
  TaskSupervisor sup(std::make_unique<FakeStrategy>(&calls, Outcome::succeeded), limits());
  sup.start(wrench_at(0, Eigen::Vector3d::Zero()));
  EXPECT_EQ(sup.step(wrench_at(0.1, Eigen::Vector3d::Zero())).outcome, Outcome::succeeded);
  EXPECT_TRUE(sup.finished());
  sup.step(wrench_at(0.2, Eigen::Vector3d::Zero()));
  EXPECT_EQ(calls, 1);
}

TEST(TaskSupervisor, TracksPeakForcesAndTorquesPerAxis) {
  int calls = 0;
  TaskSupervisor sup(std::make_unique<FakeStrategy>(&calls), limits());
  sup.start(wrench_at(0, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.1, 0, 0)));
  sup.step(wrench_at(0.1, Eigen::Vector3d(10, -50, 3), Eigen::Vector3d(-2, 0.5, 0)));
  sup.step(wrench_at(0.2, Eigen::Vector3d(-20, 5, 7), Eigen::Vector3d(1, -3, 0.25)));
  sup.step(wrench_at(0.3, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0)));
  EXPECT_EQ(sup.peak_force(), Eigen::Vector3d(20, 50, 7));
  EXPECT_EQ(sup.peak_torque(), Eigen::Vector3d(2, 3, 0.25));
  // the sample that trips the limit is part of the peaks
  sup.step(wrench_at(0.4, Eigen::Vector3d(0, 0, -250)));
  EXPECT_EQ(sup.peak_force(), Eigen::Vector3d(20, 50, 250));
}

// ---------------------------------------------------------------------------------------
// Factory

// The list of strategies grows (c-surface, hybrid ...): these tests hold for any list that
// contains the three of phase 1.
std::string all_names() {
  std::string out;
  for (const auto& n : strategy_names()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

TEST(MakeStrategy, KnowsThePhaseOneStrategies) {
  for (const char* n : {"move", "guarded", "active-compliance"})
    EXPECT_NE(std::find(strategy_names().begin(), strategy_names().end(), n), strategy_names().end()) << n;
  for (const auto& n : strategy_names()) EXPECT_FALSE(strategy_parameters(n).empty()) << n;
  EXPECT_STREQ(make_strategy("guarded", {}, {}, "t")->name(), "guarded");
  EXPECT_STREQ(make_strategy("active-compliance", {}, {}, "t")->name(), "active-compliance");
  EXPECT_STREQ(move_to(Pose(0.5, 0, 0.1, 0))->name(), "move");
}

TEST(MakeStrategy, UnknownNameListsTheAllowedNames) {
  std::string msg = parameter_error([] { make_strategy("gaurded", {}, {}, "task 5"); });
  EXPECT_CONTAINS(msg, "'gaurded'");
  EXPECT_CONTAINS(msg, "allowed: " + all_names());
  EXPECT_CONTAINS(msg, "move, guarded, active-compliance");
  msg = parameter_error([] { strategy_parameters("spiral"); });
  EXPECT_CONTAINS(msg, "'spiral'");
  EXPECT_CONTAINS(msg, "allowed: " + all_names());
}

TEST(MakeStrategy, BadParameterNamesTheContextAndParameter) {
  std::string msg = parameter_error([] { make_strategy("guarded", {}, {{"speed", 1.0}}, "task 6 (guarded)"); });
  EXPECT_CONTAINS(msg, "task 6 (guarded)");
  EXPECT_CONTAINS(msg, "'speed'");
  EXPECT_CONTAINS(msg, "[0.0001, 0.1] m/s");
}

}  // namespace
}  // namespace cell::control
