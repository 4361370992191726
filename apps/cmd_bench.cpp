// rlrepro bench: throughput benchmarks (not tests: nothing here asserts a speed). This file owns
// the `bench` parent command and `bench nn`; other files add `bench <name>` under parent "bench".
//
// bench nn: MLP forward+backward against a plain Eigen GEMM sequence of exactly the same shapes,
// measured interleaved in the same run (best of several rounds, so load from other processes on a
// shared machine hurts both sides alike), single-threaded.
#include <chrono>
#include <cstdio>
#include <functional>
#include <iostream>
#include <vector>

#include <malloc.h>

#include <Eigen/Core>

#include "command_registry.hpp"
#include "core/cpu_cache.hpp"
#include "core/error.hpp"
#include "nn/init.hpp"
#include "nn/sequential.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// Seconds per call of fn: calls it in chunks of at least `chunk_seconds`, returns the fastest chunk.
double seconds_per_call(const std::function<void()>& fn, double chunk_seconds) {
  fn();  // warm-up
  long calls = 1;
  for (;;) {  // find a call count that fills a chunk
    const auto t0 = Clock::now();
    for (long i = 0; i < calls; ++i) fn();
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (s >= chunk_seconds) return s / double(calls);
    calls = s > 0 ? std::max(calls + 1, long(double(calls) * chunk_seconds / s * 1.1)) : calls * 10;
  }
}

double gemm_gflops(int n, double chunk_seconds, int rounds) {
  const Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, n), b = Eigen::MatrixXf::Random(n, n);
  Eigen::MatrixXf c(n, n);
  double best = 1e30;
  for (int r = 0; r < rounds; ++r) best = std::min(best, seconds_per_call([&] { c.noalias() = a * b; }, chunk_seconds));
  return 2.0 * n * n * n / best / 1e9;
}

struct MlpFigures {
  double mlp_s = 1e30, gemm_s = 1e30, flops = 0;
  int batch = 0;
};

// FLOPs counted (both sides): forward W x per layer, dW += dy x^T per layer, dx = W^T dy for every
// layer but the first (its input gradient is not needed in an update).
MlpFigures bench_mlp(int input, const std::vector<int>& hidden, int output, int batch, double chunk_seconds, int rounds) {
  using namespace rlrepro::nn;
  Sequential<float> net = make_mlp<float>(input, hidden, output);
  rlrepro::Rng rng(0);
  init_pytorch_default(net, rng);
  auto ws = net.make_workspace(batch);
  const Eigen::MatrixXf x = Eigen::MatrixXf::Random(input, batch);
  const Eigen::MatrixXf dy = Eigen::MatrixXf::Random(output, batch) * 1e-3f;

  // The same products on plain matrices: weights, activations, activation gradients, weight grads.
  std::vector<int> dims = {input};
  dims.insert(dims.end(), hidden.begin(), hidden.end());
  dims.push_back(output);
  const size_t L = dims.size() - 1;
  std::vector<Eigen::MatrixXf> w(L), dw(L), act(L + 1), grad(L + 1);
  MlpFigures f;
  f.batch = batch;
  for (size_t l = 0; l < L; ++l) {
    w[l] = Eigen::MatrixXf::Random(dims[l + 1], dims[l]) * 0.05f;
    dw[l] = Eigen::MatrixXf::Zero(dims[l + 1], dims[l]);
    f.flops += 2.0 * dims[l] * dims[l + 1] * batch * (l == 0 ? 2 : 3);
  }
  for (size_t l = 0; l <= L; ++l) {
    act[l] = Eigen::MatrixXf::Random(dims[l], batch);
    grad[l] = Eigen::MatrixXf::Random(dims[l], batch) * 1e-3f;
  }
  auto mlp_step = [&] {
    net.forward(x, ws);
    net.backward(ws, dy);
  };
  auto gemm_step = [&] {
    for (size_t l = 0; l < L; ++l) act[l + 1].noalias() = w[l] * act[l];
    for (size_t l = L; l-- > 0;) {
      dw[l].noalias() += grad[l + 1] * act[l].transpose();
      if (l > 0) grad[l].noalias() = w[l].transpose() * grad[l + 1];
    }
  };
  for (int r = 0; r < rounds; ++r) {
    net.zero_grad();
    f.mlp_s = std::min(f.mlp_s, seconds_per_call(mlp_step, chunk_seconds));
    f.gemm_s = std::min(f.gemm_s, seconds_per_call(gemm_step, chunk_seconds));
  }
  return f;
}

// The MinAtar DQN net (10x10x4 -> conv 3x3x16 -> 128 -> 6): samples/s of forward+backward, for
// budget planning (no GEMM baseline: im2col and layout shuffles are part of its cost).
double bench_minatar_net(int batch, double chunk_seconds, int rounds) {
  using namespace rlrepro::nn;
  Sequential<float> net =
      make_conv_net<float>({.in_channels = 4, .in_height = 10, .in_width = 10, .out_channels = 16, .kernel = 3}, {128}, 6);
  rlrepro::Rng rng(0);
  init_pytorch_default(net, rng);
  auto ws = net.make_workspace(batch);
  const Eigen::MatrixXf x = Eigen::MatrixXf::Random(net.input_dim(), batch);
  const Eigen::MatrixXf dy = Eigen::MatrixXf::Random(6, batch);
  double best = 1e30;
  for (int r = 0; r < rounds; ++r)
    best = std::min(best, seconds_per_call([&] { net.forward(x, ws); net.backward(ws, dy); }, chunk_seconds));
  return batch / best;
}

void print_figures(const char* name, const MlpFigures& f) {
  std::printf("%-26s batch %3d: %10.0f samples/s  %7.1f GFLOP/s | same-shape GEMM sequence %7.1f GFLOP/s | ratio %.3f\n",
              name, f.batch, f.batch / f.mlp_s, f.flops / f.mlp_s / 1e9, f.flops / f.gemm_s / 1e9, f.gemm_s / f.mlp_s);
}

rlrepro::cli::CommandRegistrar bench_parent("", 50, [](CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Throughput benchmarks (print figures; assert nothing)");
  bench->require_subcommand(1);
});

rlrepro::cli::CommandRegistrar bench_nn("bench", 0, [](CLI::App& bench) {
  auto* cmd = bench.add_subcommand("nn", "MLP forward+backward vs plain Eigen GEMM of the same shapes, single-threaded");
  auto chunk = std::make_shared<double>(0.2);
  auto rounds = std::make_shared<int>(5);
  cmd->add_option("--chunk-seconds", *chunk, "Length of one timed chunk")->check(CLI::PositiveNumber);
  cmd->add_option("--rounds", *rounds, "Timed chunks per figure; the fastest counts")->check(CLI::PositiveNumber);
  cmd->callback([chunk, rounds] {
    Eigen::setNbThreads(1);
    const rlrepro::CacheConfig cfg = rlrepro::configure_eigen_caches();
    std::printf("caches: L1 %ld B, L2 %ld B, L3 reported %ld B, L3 given to Eigen %ld B (%s)\n", cfg.l1, cfg.l2,
                cfg.l3_detected, cfg.l3_used, cfg.reason.c_str());

    // Before/after of the cache fix on the 256^3 float GEMM. In Eigen 3.4 the single-threaded
    // blocking ignores the L3 size, so these two agree; the slowdown the fix addresses is the heap
    // path of the packing buffers, shown on 1024^3 (blocks above the 1 MiB stack limit).
    Eigen::setCpuCacheSizes(cfg.l1, cfg.l2, cfg.l3_detected);
    const double before256 = gemm_gflops(256, *chunk, *rounds);
    Eigen::setCpuCacheSizes(cfg.l1, cfg.l2, cfg.l3_used);
    const double after256 = gemm_gflops(256, *chunk, *rounds);
    std::printf("GEMM 256^3 float: %.1f GFLOP/s with Eigen's detected caches, %.1f GFLOP/s after the fix\n", before256,
                after256);
    const int static_default = 128 * 1024;  // glibc's documented static defaults of both thresholds
    mallopt(M_MMAP_THRESHOLD, static_default);
    mallopt(M_TRIM_THRESHOLD, static_default);
    const double heap_before = gemm_gflops(1024, *chunk, 2);
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 64 * 1024 * 1024);
    const double heap_after = gemm_gflops(1024, *chunk, 2);
    std::printf("GEMM 1024^3 float (packing on the heap): %.1f GFLOP/s with glibc thresholds at 128 KiB, %.1f GFLOP/s "
                "with the raised thresholds\n", heap_before, heap_after);

    const MlpFigures big = bench_mlp(17, {256, 256}, 6, 256, *chunk, *rounds);
    const MlpFigures small = bench_mlp(17, {64, 64}, 6, 100, *chunk, *rounds);
    print_figures("MLP 17-256-256-6 fwd+bwd", big);
    print_figures("MLP 17-64-64-6 fwd+bwd", small);
    std::printf("MinAtar conv net fwd+bwd   batch  32: %10.0f samples/s\n", bench_minatar_net(32, *chunk, *rounds));
    std::printf("mlp256_gflops=%.2f gemm256_gflops=%.2f ratio256=%.3f mlp64_gflops=%.2f gemm64_gflops=%.2f ratio64=%.3f\n",
                big.flops / big.mlp_s / 1e9, big.flops / big.gemm_s / 1e9, big.gemm_s / big.mlp_s,
                small.flops / small.mlp_s / 1e9, small.flops / small.gemm_s / 1e9, small.gemm_s / small.mlp_s);
  });
});

}  // namespace
