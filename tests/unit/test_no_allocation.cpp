// The 1 kHz loops do not allocate (issue 7, STYLE habit 5): this binary replaces the global
// operator new/delete with counting ones, warms each loop up, then asserts that many more
// cycles allocate nothing. Covered: motion::Servo (on_joint_state + on_command + cycle, in
// twist and in pose mode), sensing::WrenchPipeline::process, and control::TaskSupervisor::
// step running the guarded, active-compliance and c-surface strategies on synthetic
// measurements while the task runs (writing the reason when a task ends may allocate, and
// is not counted). Drivers and DDS are out of scope.
//
// With CELL_ALLOC_TRACE=1 in the environment, every counted allocation prints a backtrace
// to stderr (resolve the addresses with addr2line -e unit_no_allocation).

#include <execinfo.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <new>

#include "cell/control/strategy.hpp"
#include "cell/control/task_supervisor.hpp"
#include "cell/motion/cycle_pacer.hpp"
#include "cell/motion/servo.hpp"
#include "cell/sensing/wrench_pipeline.hpp"

// ---------------------------------------------------------------------------------------
// counting allocator: counts only on the thread that opened a CountingScope

namespace {
thread_local bool t_counting = false;
thread_local bool t_in_trace = false;
thread_local uint64_t t_count = 0;
bool g_trace = std::getenv("CELL_ALLOC_TRACE") != nullptr;

void note_allocation() {
  if (!t_counting) return;
  ++t_count;
  if (g_trace && !t_in_trace) {
    t_in_trace = true;  // backtrace() may allocate on its first call
    void* frames[32];
    const int n = backtrace(frames, 32);
    static const char kHead[] = "allocation in a counted loop:\n";
    (void)!write(2, kHead, sizeof kHead - 1);
    backtrace_symbols_fd(frames, n, 2);
    t_in_trace = false;
  }
}

void* allocate(std::size_t n) {
  note_allocation();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}

void* allocate_aligned(std::size_t n, std::align_val_t a) {
  note_allocation();
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}

/// Counts the allocations made on this thread while it is alive.
class CountingScope {
 public:
  CountingScope() {
    t_count = 0;
    t_counting = true;
  }
  ~CountingScope() { t_counting = false; }
  uint64_t count() const { return t_count; }
};
}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note_allocation();
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  note_allocation();
  return std::malloc(n ? n : 1);
}
void* operator new(std::size_t n, std::align_val_t a) { return allocate_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return allocate_aligned(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace cell {
namespace {

constexpr int kWarmUp = 200;
constexpr int kCycles = 20000;
constexpr int64_t kMs = 1000000;

TEST(CountingAllocator, SeesAnAllocation) {
  // the harness itself: a vector's growth must be counted, or every test below is vacuous
  static std::vector<int>* volatile sink = nullptr;  // volatile: the pair cannot be elided
  uint64_t n = 0;
  {
    CountingScope scope;
    sink = new std::vector<int>(16);
    n = scope.count();
  }
  delete sink;
  EXPECT_EQ(n, 2u);
}

// ---------------------------------------------------------------------------------------
// motion::Servo

ScaraGeometry geometry() {
  ScaraGeometry g;  // the cell's arm (deploy/config/cell-sim.yaml)
  g.tool_length = 0.12;
  return g;
}

motion::ServoConfig servo_config() {
  motion::ServoConfig c;
  c.period = 0.001;
  c.workspace.x_min = 0.2;
  c.workspace.x_max = 0.79;
  c.workspace.y_min = -0.5;
  c.workspace.y_max = 0.5;
  c.workspace.z_min = 0.03;
  c.workspace.z_max = 0.25;
  return c;
}

// TCP above the pins at z = 0.10 m (initial_joints of deploy/config/cell-sim.yaml)
const Joints kStart(-0.6876696519, 1.6422857767, 0.22, -0.9546161248);

/// Runs `cycles` servo cycles against a perfect arm (it reports the last set-point), with
/// a new command every cycle made by `command(i)`. Returns the allocations counted from
/// cycle `kWarmUp` on.
template <class MakeCommand>
uint64_t servo_allocations(MakeCommand command, motion::Mode expected_mode) {
  ScaraKinematics kin(geometry());
  motion::Servo servo(kin, servo_config());
  Joints q = kStart, qd = Joints::Zero();
  int64_t now = kMs;
  auto one_cycle = [&](int i) {
    servo.on_joint_state(q, qd, now);
    servo.on_command(command(i), now);
    const motion::SetPoint sp = servo.cycle(now);
    if (sp.valid) {
      qd = (sp.q - q) / 0.001;
      q = sp.q;
    }
    now += kMs;
  };
  for (int i = 0; i < kWarmUp; ++i) one_cycle(i);
  uint64_t n = 0;
  {
    CountingScope scope;
    for (int i = kWarmUp; i < kWarmUp + kCycles; ++i) one_cycle(i);
    n = scope.count();
  }
  EXPECT_EQ(servo.mode(), expected_mode) << servo.reason();
  return n;
}

TEST(NoAllocation, ServoTwistMode) {
  const uint64_t n = servo_allocations(
      [](int i) {
        motion::ServoCommand c;
        c.kind = motion::CommandKind::twist;
        // back and forth along x and z: 0.5 s each way, stays inside the workspace
        const double s = (i / 500) % 2 == 0 ? 1.0 : -1.0;
        c.twist = Eigen::Vector4d(0.02 * s, 0.0, -0.01 * s, 0.1 * s);
        c.seq = static_cast<uint64_t>(i) + 1;
        c.answers_wrench_seq = static_cast<uint64_t>(i) + 1;
        return c;
      },
      motion::Mode::twist);
  EXPECT_EQ(n, 0u) << "Servo::on_joint_state/on_command/cycle allocated in twist mode";
}

TEST(NoAllocation, CyclePacer) {
  // cell-motion asks the pacer when to cycle on every arrival and tells it of every cycle
  motion::CyclePacerConfig config;
  motion::CyclePacer pacer(config, 0);
  int64_t now = 0;
  uint64_t n = 0;
  {
    CountingScope scope;
    for (int i = 0; i < kCycles; ++i) {
      const int64_t arrival = i % 7 == 3 ? -1 : now + 250000 + (i % 5) * 40000;  // some slots without one
      now = arrival >= 0 ? std::max(pacer.due_ns(arrival), arrival) : pacer.closes_ns();
      if (arrival >= 0) pacer.command_applied(arrival);
      pacer.cycle_done(now);
    }
    n = scope.count();
  }
  EXPECT_TRUE(pacer.locked());
  EXPECT_EQ(n, 0u) << "CyclePacer allocated";
}

TEST(NoAllocation, ServoPoseMode) {
  const uint64_t n = servo_allocations(
      [](int i) {
        motion::ServoCommand c;
        c.kind = motion::CommandKind::pose;
        // alternate between two targets 10 mm apart, switching every 0.4 s
        const bool a = (i / 400) % 2 == 0;
        c.pose = Pose(0.553 + (a ? 0.0 : 0.01), a ? 0.0 : 0.005, a ? 0.09 : 0.08, a ? 0.0 : 0.05);
        c.linear_speed = 0.05;
        c.angular_speed = 0.5;
        c.seq = static_cast<uint64_t>(i) + 1;
        return c;
      },
      motion::Mode::pose);
  EXPECT_EQ(n, 0u) << "Servo::on_joint_state/on_command/cycle allocated in pose mode";
}

// ---------------------------------------------------------------------------------------
// sensing::WrenchPipeline

TEST(NoAllocation, WrenchPipelineProcess) {
  sensing::PipelineConfig c;
  c.sensor_yaw = 3.0 * M_PI / 180.0;
  c.tare_samples = 200;
  sensing::WrenchPipeline pipeline(c);
  sensing::Reading raw;
  auto reading = [&raw](int i) {
    // offset + a slow push + a deterministic ripple
    const double push = 50.0 * (1.0 - std::cos(i * 1e-3));
    raw.force = Eigen::Vector3d(0.8 + 0.1 * std::sin(i * 0.7), -0.5 + 0.1 * std::cos(i * 0.3), 1.2 + push);
    raw.torque = Eigen::Vector3d(0.01, -0.02 + 1e-3 * std::sin(i * 0.1), 0.005);
    return raw;
  };
  for (int i = 0; i < c.tare_samples + kWarmUp; ++i) pipeline.process(reading(i));
  ASSERT_TRUE(pipeline.tared());
  uint64_t n = 0;
  {
    CountingScope scope;
    for (int i = 0; i < kCycles; ++i) {
      const sensing::Processed p = pipeline.process(reading(c.tare_samples + kWarmUp + i));
      if (!p.valid) break;
    }
    n = scope.count();
  }
  EXPECT_EQ(n, 0u) << "WrenchPipeline::process allocated";
}

// ---------------------------------------------------------------------------------------
// control::TaskSupervisor with the strategies

struct Scenario {
  const char* strategy;
  control::NamedValues request;
  /// The synthetic measurement of step i; `pose` is integrated from the commanded twist.
  control::Measurement (*measurement)(int i, const Pose& pose);
};

control::Measurement base_measurement(int i, const Pose& pose) {
  control::Measurement m;
  m.time = i * 1e-3;
  m.wrench_seq = static_cast<uint64_t>(i) + 1;
  m.pose = pose;
  m.target = pose;
  return m;
}

/// Runs the supervisor for kWarmUp + kCycles steps; returns the allocations counted after
/// the warm-up. Fails the test if the task ends meanwhile (the step that ends a task may
/// allocate its reason: counting stops before that step's result is looked at).
uint64_t supervisor_allocations(const Scenario& s) {
  control::SafetyLimits limits;  // 200 N, 20 N*m, 60 s
  control::TaskSupervisor supervisor(control::make_strategy(s.strategy, {}, s.request, s.strategy), limits);
  Pose pose(0.553, 0.0, 0.075, 0.0);
  supervisor.start(s.measurement(0, pose));
  int ended_at = 0;
  auto one_step = [&](int i) {
    const control::StepResult r = supervisor.step(s.measurement(i, pose));
    if (r.outcome != control::Outcome::running) ended_at = i;
    if (r.command.kind == control::CommandKind::twist) pose += r.command.twist * 1e-3;
  };
  for (int i = 1; i <= kWarmUp && ended_at == 0; ++i) one_step(i);
  uint64_t n = 0;
  {
    CountingScope scope;
    for (int i = kWarmUp + 1; i <= kWarmUp + kCycles && ended_at == 0; ++i) one_step(i);
    n = scope.count();
  }
  EXPECT_EQ(ended_at, 0) << s.strategy << " ended at step " << ended_at << "; the scenario must keep it running";
  return n;
}

TEST(NoAllocation, TaskSupervisorGuarded) {
  // free motion down with a light, varying contact force: below the 100 N stop force
  Scenario s{"guarded", {{"speed", 0.001}, {"max_travel", 0.5}}, [](int i, const Pose& pose) {
               control::Measurement m = base_measurement(i, pose);
               m.force = Eigen::Vector3d(0.3 * std::sin(i * 0.01), -0.2, 20.0 + 10.0 * std::sin(i * 0.003));
               m.torque = Eigen::Vector3d(0.01, 0.02 * std::cos(i * 0.01), 0.0);
               return m;
             }};
  EXPECT_EQ(supervisor_allocations(s), 0u) << "TaskSupervisor::step + guarded allocated while running";
}

TEST(NoAllocation, TaskSupervisorActiveCompliance) {
  // pressing on the pins: Fz regulated around 70..90 N, out of the 100 +- 10 N band, so the
  // settle and stall timers never end the task; lateral forces from the misalignment
  Scenario s{"active-compliance", {{"seat_z", 0.04}}, [](int i, const Pose& pose) {
               control::Measurement m = base_measurement(i, pose);
               m.force = Eigen::Vector3d(4.0 * std::sin(i * 0.002), -3.0, 80.0 + 8.0 * std::sin(i * 0.005));
               m.torque = Eigen::Vector3d(0.2, -0.1 * std::cos(i * 0.004), 0.01);
               return m;
             }};
  EXPECT_EQ(supervisor_allocations(s), 0u) << "TaskSupervisor::step + active-compliance allocated while running";
}

TEST(NoAllocation, TaskSupervisorCSurface) {
  // Phase 2 style: sliding along x in contact (|F| above contact_force, changing direction, so
  // N and T are recomputed every step), with torque about the grasp; progress along the goal
  // direction comes from integrating the commanded twist, so "no progress" never fires
  Scenario s{"c-surface", {{"stall_time", 120.0}, {"max_force", 60.0}}, [](int i, const Pose& pose) {
               control::Measurement m = base_measurement(i, pose);
               const double a = 0.5 * std::sin(i * 0.004);
               m.force = Eigen::Vector3d(-3.0 * std::cos(a), 3.0 * std::sin(a) + (i % 3000 < 1500 ? 0.0 : 1.5), 0.0);
               m.torque = Eigen::Vector3d(0.0, 0.0, 0.05 * std::sin(i * 0.002));
               if (i % 5000 < 700) m.force *= 0.1;  // contact lost now and then: free-space branch
               return m;
             }};
  EXPECT_EQ(supervisor_allocations(s), 0u) << "TaskSupervisor::step + c-surface allocated while running";
}

TEST(CountingAllocator, SeesTheReasonWrittenWhenATaskEnds) {
  // the same harness through the library: the step that ends a task writes its reason
  // (allowed); if this count were 0 the counting would not reach the library's code
  control::SafetyLimits limits;
  control::TaskSupervisor supervisor(control::make_strategy("active-compliance", {}, {{"settle_time", 0.0}}, "t"),
                                     limits);
  control::Measurement m = base_measurement(0, Pose(0.553, 0.0, 0.04, 0.0));
  m.force = Eigen::Vector3d(0.0, 0.0, 100.0);
  supervisor.start(m);
  uint64_t n = 0;
  control::Outcome outcome = control::Outcome::running;
  {
    CountingScope scope;
    m.time = 1e-3;
    outcome = supervisor.step(m).outcome;
    n = scope.count();
  }
  EXPECT_EQ(outcome, control::Outcome::succeeded);
  EXPECT_GT(n, 0u);
}

}  // namespace
}  // namespace cell
