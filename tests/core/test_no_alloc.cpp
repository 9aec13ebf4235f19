// A control step makes no heap allocation (design note 9). Every allocation of the
// process is counted: in a plain build by interposing glibc's malloc family (Eigen
// allocates with std::malloc, operator new ends in malloc too, so one counter sees both);
// under AddressSanitizer, which owns malloc and operator new, by the sanitizer's own
// allocation hook (__sanitizer_install_malloc_and_free_hooks), which every allocation of
// its allocator runs, new included. Either way initTestCase first checks that the counter
// sees a malloc and a new, so a zero below is a count, never an unarmed counter. While the
// counter is armed each allocation prints a backtrace (symbolise with addr2line), which
// names the line that allocated.
#include <QtTest>

#include <array>
#include <atomic>
#include <cstdlib>
#include <execinfo.h>
#include <unistd.h>

#include "core/control/controller.h"
#include "core/control/path.h"
#include "core/io/scene_io.h"
#include "core/sim/simulation.h"

#if defined(__has_feature)
#if __has_feature(address_sanitizer)  // clang spells it this way
#define DAL_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(DAL_ASAN)
#define DAL_INTERPOSE_MALLOC 0  // ASan owns malloc: count through its allocation hook instead
#include <sanitizer/allocator_interface.h>
#else
#define DAL_INTERPOSE_MALLOC 1
#endif

namespace {
std::atomic<long> g_allocs{0};
std::atomic<bool> g_armed{false};
bool g_trace = true;  // backtraces off for the counter's self-check
thread_local bool g_in_hook = false;

void noteAllocation() {
  if (!g_armed.load(std::memory_order_relaxed) || g_in_hook) return;
  g_in_hook = true;
  ++g_allocs;
  if (g_trace && g_allocs <= 5) {  // backtrace_symbols_fd does not allocate
    void* frames[32];
    const int k = backtrace(frames, 32);
    static const char msg[] = "--- heap allocation inside Controller::step:\n";
    (void)!write(2, msg, sizeof msg - 1);
    backtrace_symbols_fd(frames, k, 2);
  }
  g_in_hook = false;
}
#if !DAL_INTERPOSE_MALLOC
// Called by the sanitizer's allocator for every allocation (malloc family and new alike).
void sanitizerMallocHook(const volatile void*, size_t) { noteAllocation(); }
void sanitizerFreeHook(const volatile void*) {}
#endif
}  // namespace

#if DAL_INTERPOSE_MALLOC
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void __libc_free(void*);

void* malloc(size_t n) {
  noteAllocation();
  return __libc_malloc(n);
}
void* calloc(size_t a, size_t b) {
  noteAllocation();
  return __libc_calloc(a, b);
}
void* realloc(void* p, size_t n) {
  noteAllocation();
  return __libc_realloc(p, n);
}
void* aligned_alloc(size_t al, size_t n) {
  noteAllocation();
  return __libc_memalign(al, n);
}
int posix_memalign(void** p, size_t al, size_t n) {
  noteAllocation();
  *p = __libc_memalign(al, n);
  return *p ? 0 : ENOMEM;
}
void* memalign(size_t al, size_t n) {
  noteAllocation();
  return __libc_memalign(al, n);
}
void free(void* p) { __libc_free(p); }
}
#endif

using namespace dal;

namespace {
// Runs `steps` closed-loop Controller::step calls (Euler, world synced, faults applied as
// Simulation does) after one warm-up step; returns the allocations counted inside step.
long allocationsInSteps(const std::string& file, double t_start, int steps) {
  const Scene scene = loadScene(std::string(DAL_SCENES_DIR) + "/" + file).scene;
  Simulation sim(scene);  // owns the World and the fault bounds
  VecN q = sim.q();
  Controller ctl(scene, q.data());
  World world(scene);
  StepReport rep;
  long total = 0;
  for (int k = 0; k <= steps; ++k) {
    const double t = t_start + k * scene.dt;
    VecN lower, upper;
    std::array<bool, kMaxDof> faulty;
    sim.faultBounds(t, lower, upper, faulty);
    ControlInput in;
    in.t = t;
    in.q = q.data();
    in.lower = &lower;
    in.upper = &upper;
    in.faulty = &faulty;
    in.world = &world;
    if (const TaskSpec* abs = scene.findTask(TaskType::Absolute))
      evaluatePath(abs->path, t, in.p_Ad, in.v_Ad);
    const long before = g_allocs.load();
    g_armed = k > 0;  // step 0 is the warm-up
    ctl.step(in, rep);
    g_armed = false;
    total += g_allocs.load() - before;
    q += rep.dq * scene.dt;
    std::array<ChainData, 2> ch;
    for (int a = 0; a < static_cast<int>(scene.arms.size()); ++a)
      forwardKinematics(scene.arms[a].model, scene.arms[a].base, q.data() + (a ? scene.arms[0].model.dof() : 0),
                        ch[a]);
    world.syncArms(ch.data(), static_cast<int>(scene.arms.size()));
  }
  return total;
}
}  // namespace

class TestNoAlloc : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    void* f[2];
    backtrace(f, 2);  // first call loads libgcc (allocates); do it before arming
#if !DAL_INTERPOSE_MALLOC
    QVERIFY2(__sanitizer_install_malloc_and_free_hooks(sanitizerMallocHook, sanitizerFreeHook) > 0,
             "the sanitizer refused the allocation hook: nothing would be counted");
#endif
    // The counter must see allocations at all, or a zero below would prove nothing.
    g_trace = false;
    g_armed = true;
    const long before = g_allocs.load();
    void* volatile p = std::malloc(64);
    std::free(p);
    int* volatile v = new int[16];
    delete[] v;
    g_armed = false;
    g_trace = true;
    QCOMPARE(g_allocs.load() - before, 2L);
    g_allocs = 0;
  }

  void planarPinvWithObstacle() {
    QCOMPARE(allocationsInSteps("obstacle_wheelchair.json", 0.0, 100), 0L);
  }

  void planarSnsAfterFault() {
    // The fault hits A1 at 5 s: start just after it so the SNS saturates and scales.
    QCOMPARE(allocationsInSteps("fault_tolerance_fast_q1_80_t5.json", 5.0, 100), 0L);
  }
};

QTEST_APPLESS_MAIN(TestNoAlloc)
#include "test_no_alloc.moc"
