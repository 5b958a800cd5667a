#include "dqn/learner.h"

#include "common/check.h"

namespace ra::dqn {

Learner::Learner(const DqnConfig& config, Rng& init_rng)
    : config_(config),
      online_(config.LayerSizes()),
      target_(config.LayerSizes()),
      adam_(online_.ParamCount(),
            AdamConfig{.lr = static_cast<float>(config.lr),
                       .beta1 = static_cast<float>(config.adam_beta1),
                       .beta2 = static_cast<float>(config.adam_beta2),
                       .eps = static_cast<float>(config.adam_eps)}),
      grad_(online_.ParamCount(), 0.0f),
      targets_(static_cast<std::size_t>(config.batch_size), 0.0f) {
  online_.InitUniform(init_rng);
  online_.BlendInto(target_, 1.0f);
  online_ws_.Resize(online_, config.batch_size);
  target_ws_.Resize(target_, config.batch_size);
  if (config.double_dqn) next_ws_.Resize(online_, config.batch_size);
  act_ws_.Resize(online_);
}

UpdateStats Learner::Update(const ReplayBatch& batch) {
  const int n = batch.size();
  RA_CHECK_EQ(n, config_.batch_size);
  const auto gamma = static_cast<float>(config_.gamma);
  const auto delta = static_cast<float>(config_.huber_delta);

  // Targets from the target network (no gradient flows through them).
  target_ws_.input() = batch.next_obs;
  Forward(target_, target_ws_);
  const FloatMatrix& q_next = target_ws_.output();
  MapVector y = Map(targets_);
  if (config_.double_dqn) {
    next_ws_.input() = batch.next_obs;
    Forward(online_, next_ws_);
    const FloatMatrix& q_online_next = next_ws_.output();
    for (int j = 0; j < n; ++j) {
      const int a = ArgMax(q_online_next.col(j), q_online_next.rows());
      y[j] = q_next(a, j);
    }
  } else {
    y = q_next.map().colwise().maxCoeff().transpose();
  }
  y = Map(batch.rewards) + gamma * Map(batch.not_terminal).cwiseProduct(y);

  // Online Q(s, a) and the loss gradient, nonzero only in each column's taken action.
  online_ws_.input() = batch.obs;
  Forward(online_, online_ws_);
  const FloatMatrix& q = online_ws_.output();
  FloatMatrix& dq = online_ws_.grad.back();
  dq.map().setZero();
  UpdateStats stats;
  double loss = 0, sum_q = 0;
  const float inv_n = 1.0f / static_cast<float>(n);
  for (int j = 0; j < n; ++j) {
    const int a = batch.actions[static_cast<std::size_t>(j)];
    const float td = q(a, j) - y[j];
    loss += Huber(td, delta);
    sum_q += q(a, j);
    dq(a, j) = HuberGrad(td, delta) * inv_n;
  }
  stats.loss = static_cast<float>(loss / n);
  stats.mean_q = static_cast<float>(sum_q / n);

  std::span<float> grad(grad_);
  Backward(online_, online_ws_, grad);
  stats.grad_norm = ClipGradNorm(grad, static_cast<float>(config_.max_grad_norm));
  adam_.Step(online_.params(), grad);
  return stats;
}

void Learner::Sync() { online_.BlendInto(target_, static_cast<float>(config_.tau)); }

int Learner::Greedy(std::span<const float> obs) {
  const std::span<const float> q = ForwardOne(online_, obs, act_ws_);
  return ArgMax(q.data(), static_cast<int>(q.size()));
}

}  // namespace ra::dqn
