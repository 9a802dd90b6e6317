// A control cycle of the cart-pole controller allocates nothing (issue 5): operator new is counted
// in this binary, and the cycles after the first (which builds the estimate) must not call it.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>

#include "dyadic/control/graph_controller.hpp"
#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/sim/run.hpp"

namespace {
std::atomic<long> g_news{0};
}

// The replacements below allocate with malloc, so free is the matching release; GCC cannot see
// that through the inlined operator new and warns.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return ::operator new(n); }
// The nothrow forms too (std::stable_sort's buffer uses them): every new and delete of this binary
// then pairs malloc with free, also under AddressSanitizer.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_news;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return ::operator new(n, t); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

TEST(Allocation, AControlCycleAllocatesNothing) {
  using namespace dyadic;
  const sim::Scenario sc = control::load_scenario_file(std::string(DYADIC_EXAMPLES_DIR) + "/cartpole/cases/case3.yaml");
  auto c = sim::make_controller(sc);
  sim::Measurement y;
  y.q = {1.0, -1.5}, y.qdot = {0.0, 0.0};
  std::vector<double> u(1);
  c->step(0.0, y, u);  // warm-up
  auto& gc = dynamic_cast<control::GraphController&>(*c);
  gc.reset();
  const long before = g_news.load();
  c->step(0.0, y, u);  // first cycle after reset: the estimate is built from the measurement
  for (int k = 1; k <= 200; ++k) {
    // A swinging pole, and the cart pushed into the stop (the boundary test and the forward solve
    // for clipped inputs run too: case 3 demands far beyond +-20 N).
    y.q = {4.0 + 0.01 * k, -1.5 + 0.05 * k}, y.qdot = {1.0, 3.0};
    c->step(0.01 * k, y, u);
  }
  EXPECT_EQ(g_news.load() - before, 0);
  EXPECT_TRUE(std::isfinite(u[0]));
}



// walk_0.5 on the native plant at its start, its sensors and its controller.
struct Walk05 {
  dyadic::sim::Scenario sc =
      dyadic::control::load_scenario_file(std::string(DYADIC_EXAMPLES_DIR) + "/biped/cases/walk_0.5.yaml");
  std::unique_ptr<dyadic::sim::Plant> plant = dyadic::sim::make_plant("native", sc);
  dyadic::sim::Sensors sensors{sc.model, sc.measurement};
  std::unique_ptr<dyadic::sim::Controller> c = dyadic::sim::make_controller(sc);
  std::vector<double> u = std::vector<double>(sc.model.actuators.size());
  Walk05() {
    plant->reset(dyadic::sim::initial_state(sc), 0.0);
    sensors.reset(plant->state());
  }
};

TEST(Allocation, ABipedControlCycleAllocatesNothing) {
  using namespace dyadic;
  Walk05 w;
  auto& c = w.c;
  auto& u = w.u;
  sim::Measurement y = w.sensors.measure(0.0, w.plant->state(), w.plant->dof_held());
  c->step(0.0, y, u);  // warm-up
  dynamic_cast<control::GraphController&>(*c).reset();
  const long before = g_news.load();
  c->step(0.0, y, u);  // first cycle after reset: the estimate is built and closed over the loops
  for (int k = 1; k <= 100; ++k) {
    // Joints moving and the contacts switching (a foot lifting and landing): every node's branches.
    for (size_t i = 0; i < y.q.size(); ++i) y.qdot[i] = 0.2 * std::sin(0.1 * k + static_cast<double>(i));
    y.contact[0] = y.contact[1] = (k / 20) % 2 == 0;
    c->step(0.01 * k, y, u);
  }
  EXPECT_EQ(g_news.load() - before, 0);
  for (double x : u) EXPECT_TRUE(std::isfinite(x));
}

// The closed loop of walk_0.5's first step (the window bench_biped replays): the dynamical
// constraints hold force floors and cap friction there (re-solves in their second workspace, the
// capped joint rows refilled alone), which the synthetic measurements above need not reach.
TEST(Allocation, ABipedClosedLoopStepAllocatesNothing) {
  using namespace dyadic;
  Walk05 w;
  const sim::Scenario& sc = w.sc;
  auto& plant = w.plant;
  auto& sensors = w.sensors;
  auto& c = w.c;
  auto& u = w.u;
  long in_cycles = 0;
  for (int k = 0; k < 80; ++k) {
    const double t = k * sc.sampling_period;
    const sim::Measurement y = sensors.measure(t, plant->state(), plant->dof_held());
    const long before = g_news.load();
    c->step(t, y, u);
    if (k > 0) in_cycles += g_news.load() - before;  // the first cycle builds the estimate
    plant->set_input(u);
    plant->advance(t + sc.sampling_period);
  }
  EXPECT_EQ(in_cycles, 0);
  for (double x : u) EXPECT_TRUE(std::isfinite(x));
}

TEST(Allocation, ASimbiconCycleAllocatesNothing) {
  using namespace dyadic;
  const sim::Scenario sc = control::load_scenario_file(std::string(DYADIC_EXAMPLES_DIR) + "/biped/cases/simbicon.yaml");
  const model::State st = sim::initial_state(sc);
  sim::Sensors sensors(sc.model, sc.measurement);
  sensors.reset(st);
  sim::Measurement y = sensors.measure(0.0, st, {});
  auto c = sim::make_controller(sc);
  std::vector<double> u(sc.model.actuators.size());
  c->step(0.0, y, u);  // warm-up
  const long before = g_news.load();
  for (int k = 1; k <= 2000; ++k) {
    // Joints moving and the swing foot's switches turning on and off: every state of the machine.
    for (size_t i = 0; i < y.q.size(); ++i) y.qdot[i] = 0.2 * std::sin(0.1 * k + static_cast<double>(i));
    y.contact[0] = y.contact[1] = y.contact[2] = y.contact[3] = (k / 150) % 2 == 0;
    c->step(0.001 * k, y, u);
  }
  EXPECT_EQ(g_news.load() - before, 0);
  for (double x : u) EXPECT_TRUE(std::isfinite(x));
}

}  // namespace
