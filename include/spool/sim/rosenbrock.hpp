// ROS2, the two-stage linearly implicit Rosenbrock method of Verwer, Spee, Blom and Hundsdorfer
// (SIAM J. Sci. Comput. 20(4), 1999), for stiff systems x' = f(x) with the input held over the
// step (zero-order hold):
//
//   (I - g h J) k1 = f(x)
//   (I - g h J) k2 = f(x + h k1) - 2 k1
//   x+ = x + 3/2 h k1 + 1/2 h k2,          g = 1 + 1/sqrt(2)
//
// It is L-stable and of order 2 for any matrix J (a W-method), so the Jacobian can be kept
// over several steps: it is refreshed by forward differences every `jacobian_interval` steps,
// and the inverse of I - g h J is reused in between (two matrix-vector products per step are
// quicker than two pairs of triangular solves, whose every row waits for the one before). Two
// evaluations of f per step, N more when the Jacobian is refreshed. Fixed-size Eigen types: no
// allocation.
//
// Why this scheme: docs/plant/engine.md ("Integration").
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>

#include <cmath>
#include <limits>

namespace spool::sim {

template <int N>
class Ros2 {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;

  /// `scale`: a typical magnitude of each state, for the difference quotients of the Jacobian.
  explicit Ros2(const Vector& scale, int jacobian_interval = 1) noexcept
      : scale_(scale.cwiseAbs()), interval_(jacobian_interval < 1 ? 1 : jacobian_interval) {}

  /// Advances x by h; f(x) -> Vector must not allocate.
  template <class F>
  void step(Vector& x, double h, const F& f) noexcept {
    step(x, h, f, f);
  }
  /// The same for an input that moves over the step: f_start at its start (the first stage and
  /// the Jacobian), f_end at its end (the second stage, at t + h). With the input's time
  /// dependence left out of J the scheme stays of order 2, being a W-method.
  template <class F0, class F1>
  void step(Vector& x, double h, const F0& f_start, const F1& f_end) noexcept {
    step(x, h, f_start, f_end, Vector::Zero());
  }
  /// ... and with `f_t`, the rate of change of f through the input (df/du du/dt), the term of
  /// non-autonomous Rosenbrock methods: (I - g h J) k1 = f + g h f_t, (I - g h J) k2 = ... - g h f_t.
  template <class F0, class F1>
  void step(Vector& x, double h, const F0& f_start, const F1& f_end, const Vector& f_t) noexcept {
    step_from(x, h, f_start(x), f_start, f_end, f_t);
  }
  /// ... with f0 = f_start(x) already evaluated by the caller (who needed it for its own terms).
  template <class F0, class F1>
  void step_from(Vector& x, double h, const Vector& f0, const F0& f_start, const F1& f_end,
                 const Vector& f_t) noexcept {
    const auto& f = f_start;
    if (countdown_ <= 0 || h != h_) {
      if (countdown_ <= 0) jacobian(x, f0, f);
      h_ = h;
      inverse_ = (Matrix::Identity() - gamma * h * J_).partialPivLu().inverse();
      countdown_ = interval_;
    }
    --countdown_;
    const Vector ght = gamma * h * f_t;
    const Vector k1 = inverse_.lazyProduct(f0 + ght);  // unrolled at fixed size, not a general GEMV
    const Vector k2 = inverse_.lazyProduct(f_end(x + h * k1) - 2.0 * k1 - ght);
    x += 1.5 * h * k1 + 0.5 * h * k2;
  }

  /// Forces a fresh Jacobian at the next step (after a jump in the input, for example).
  void refresh() noexcept { countdown_ = 0; }
  /// Whether the next step refreshes the Jacobian (a caller's own derivatives can follow it).
  [[nodiscard]] bool refresh_due() const noexcept { return countdown_ <= 0; }
  [[nodiscard]] const Matrix& jacobian() const noexcept { return J_; }

  static constexpr double gamma = 1.0 + 0.70710678118654752440;

 private:
  template <class F>
  void jacobian(const Vector& x, const Vector& f0, const F& f) noexcept {
    Vector xp = x;
    const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
    for (int j = 0; j < N; ++j) {
      const double dx = root_eps * std::max(std::abs(x[j]), scale_[j] > 0 ? scale_[j] : 1.0);
      xp[j] = x[j] + dx;
      J_.col(j) = (f(xp) - f0) / (xp[j] - x[j]);
      xp[j] = x[j];
    }
  }

  Vector scale_;
  int interval_;
  int countdown_ = 0;
  double h_ = 0.0;
  Matrix J_ = Matrix::Zero();
  Matrix inverse_ = Matrix::Identity();  // of I - g h J
};

}  // namespace spool::sim
