#include "ncs_compensation/loop/input_consistent.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace ncs {

namespace {
constexpr int64_t kEmpty = std::numeric_limits<int64_t>::min();

size_t slotOf(int64_t t, int horizon) {
  const int64_t size = horizon + 1;
  return static_cast<size_t>(((t % size) + size) % size);
}
}  // namespace

InputConsistentCorrection::InputConsistentCorrection(ConsistentModel model, int horizon)
    : model_(std::move(model)), horizon_(horizon) {
  const int n = model_.stateSize(), q = model_.inputSize();
  if (horizon < 0 || n == 0 || q == 0 || model_.A.cols() != n || model_.B.rows() != n ||
      model_.K.rows() != q || model_.K.cols() != n) {
    throw std::invalid_argument(
        "InputConsistentCorrection: A " + std::to_string(model_.A.rows()) + "x" +
        std::to_string(model_.A.cols()) + ", B " + std::to_string(model_.B.rows()) + "x" +
        std::to_string(model_.B.cols()) + ", K " + std::to_string(model_.K.rows()) + "x" +
        std::to_string(model_.K.cols()) + ", H " + std::to_string(horizon) +
        " do not form a model");
  }
  slot_k_.assign(static_cast<size_t>(horizon + 1), kEmpty);
  slot_u_.assign(static_cast<size_t>(horizon + 1), Eigen::VectorXd::Zero(q));
  d_ = next_ = Eigen::VectorXd::Zero(n);
  du_ = Eigen::VectorXd::Zero(q);
}

const Eigen::VectorXd* InputConsistentCorrection::applied(int64_t t) const {
  const size_t i = slotOf(t, horizon_);
  return slot_k_[i] == t ? &slot_u_[i] : nullptr;
}

Eigen::VectorXd InputConsistentCorrection::control(const Eigen::MatrixXd& u_packet, int64_t s,
                                                   int64_t k, uint64_t* unknown_inputs) const {
  // Only the difference of the two predictions is integrated: it stays exactly zero while the
  // applied inputs are the packet's, so the mode then reproduces the paper's compensation bit for
  // bit instead of to rounding. The work vectors are members: no allocation on the actuator's
  // real-time thread beyond the returned value.
  d_.setZero();
  for (int64_t t = s; t < k; ++t) {
    const Eigen::VectorXd* u_real = applied(t);
    next_.noalias() = model_.A * d_;
    if (u_real == nullptr) {
      if (unknown_inputs != nullptr) ++*unknown_inputs;
    } else {
      du_ = *u_real - u_packet.col(t - s);
      next_.noalias() += model_.B * du_;
    }
    d_.swap(next_);
  }
  Eigen::VectorXd u = u_packet.col(k - s);
  u.noalias() -= model_.K * d_;
  return u;
}

void InputConsistentCorrection::record(int64_t k, const Eigen::VectorXd& u) {
  const size_t i = slotOf(k, horizon_);
  slot_k_[i] = k;
  slot_u_[i] = u;
}

void InputConsistentCorrection::reset() {
  std::fill(slot_k_.begin(), slot_k_.end(), kEmpty);
}

}  // namespace ncs
