// The spatial model allocates nothing once its workspace exists: every function of
// spatial_chain.hpp, on the Panda, is called with the C allocator and operator new counted (as in
// test_allocations.cpp: Eigen's dynamic matrices allocate through malloc, so malloc is replaced,
// forwarding to glibc's __libc_* entry points). Under a sanitizer, which owns the allocator, the
// counting is compiled out and the test only runs the calls.
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>

#include "spatial_arms.hpp"

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || __has_feature(thread_sanitizer)
#define RRB_COUNT_ALLOCATIONS 0
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RRB_COUNT_ALLOCATIONS 0
#endif
#ifndef RRB_COUNT_ALLOCATIONS
#define RRB_COUNT_ALLOCATIONS 1
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_calls{0};
void note() {
  if (g_counting.load(std::memory_order_relaxed)) g_calls.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if RRB_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t);
void __libc_free(void*);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t n) noexcept {
  note();
  return __libc_malloc(n);
}
void free(void* p) noexcept { __libc_free(p); }
void* calloc(std::size_t k, std::size_t n) noexcept {
  note();
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  note();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t align, std::size_t n) noexcept {
  note();
  return __libc_memalign(align, n);
}
int posix_memalign(void** out, std::size_t align, std::size_t n) noexcept {
  note();
  void* p = __libc_memalign(align, n);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
}

namespace {
void* counted_new(std::size_t n, std::size_t align = 0) {
  note();
  if (n == 0) n = 1;
  void* p = align > alignof(std::max_align_t) ? __libc_memalign(align, n) : __libc_malloc(n);
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return counted_new(n); }
void* operator new[](std::size_t n) { return counted_new(n); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_new(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_new(n, static_cast<std::size_t>(a)); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
#endif

namespace {

TEST(SpatialAllocations, NoCallAllocatesOnceTheWorkspaceExists) {
  const rrb::SpatialChain c = rrb::testing::load_arm(rrb::testing::kPanda);
  const int n = c.dof();
  rrb::SpatialWorkspace ws(c);
  rrb::SpatialStage st(n);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, -1.0, 1.2), qd = Eigen::VectorXd::LinSpaced(n, 0.5, -0.7);
  Eigen::VectorXd tau(n);
  Eigen::MatrixXd M(n, n);
  rrb::Matrix6Xd J(6, n);
  rrb::Vector6d a;
  Eigen::Vector3d x;
  Eigen::Matrix3d R;
  double sink = 0.0;
  g_calls = 0;
  g_counting = true;
  rrb::tip_pose(c, q, ws, x, R);
  rrb::spatial_jacobian(c, q, ws, J, &x, &R);
  a = rrb::jacobian_dot_times_qd(c, q, qd, ws);
  rrb::jacobian_with_dot(c, q, qd, ws, J, a);
  rrb::mass_matrix(c, q, ws, M);
  rrb::inverse_dynamics(c, q, qd, qd, ws, tau);
  rrb::bias_forces(c, q, qd, ws, tau);
  sink += rrb::kinetic_energy(c, q, qd, ws) + rrb::potential_energy(c, q, ws);
  rrb::evaluate_stage(c, q, qd, ws, st);
  g_counting = false;
  EXPECT_EQ(g_calls.load(), 0) << "allocations";
#if RRB_COUNT_ALLOCATIONS
  // The counter does see an allocation.
  g_counting = true;
  const Eigen::VectorXd copy = 2.0 * q;
  g_counting = false;
  EXPECT_GT(g_calls.load(), 0);
  sink += copy[0];
#endif
  EXPECT_TRUE(std::isfinite(sink + st.M(0, 0) + tau[0] + M(0, 0) + J(0, 0) + a[0]));
}

}  // namespace
