#include "exact/precise_laplacian.h"

#include <mpfr.h>

#include <algorithm>
#include <deque>
#include <stdexcept>

namespace topomap::exact {
namespace {

// A dense n x n lower triangle of MPFR numbers, freed on destruction.
class Dense {
 public:
  Dense(std::size_t n, int bits) : a_(n * (n + 1) / 2) {
    for (mpfr_t& x : a_) {
      mpfr_init2(x, bits);
      mpfr_set_zero(x, 1);
    }
  }
  ~Dense() {
    for (mpfr_t& x : a_) mpfr_clear(x);
  }
  Dense(const Dense&) = delete;
  Dense& operator=(const Dense&) = delete;
  mpfr_t& at(std::size_t i, std::size_t j) { return i >= j ? a_[i * (i + 1) / 2 + j] : a_[j * (j + 1) / 2 + i]; }

 private:
  std::vector<mpfr_t> a_;
};

struct Scalars {
  explicit Scalars(std::size_t n, int bits) : v(n) {
    for (mpfr_t& x : v) {
      mpfr_init2(x, bits);
      mpfr_set_zero(x, 1);
    }
  }
  ~Scalars() {
    for (mpfr_t& x : v) mpfr_clear(x);
  }
  Scalars(const Scalars&) = delete;
  Scalars& operator=(const Scalars&) = delete;
  std::vector<mpfr_t> v;
};

}  // namespace

std::vector<Point2> solve_laplacian_precisely(const LaplacianProblem& p, int bits) {
  const std::size_t n = p.unknowns.size();
  if (p.knowns.size() != n) throw std::invalid_argument("solve_laplacian_precisely: rows disagree");
  // Breadth-first order from the rows with known neighbours: a banded profile.
  std::vector<std::uint32_t> order, position(n, UINT32_MAX);
  std::deque<std::uint32_t> queue;
  for (std::uint32_t i = 0; i < n; ++i)
    if (!p.knowns[i].empty()) {
      position[i] = 0;
      queue.push_back(i);
    }
  for (std::uint32_t seed = 0; order.size() < n; ++seed) {
    if (queue.empty()) {
      while (position[seed] != UINT32_MAX) ++seed;
      position[seed] = 0;
      queue.push_back(seed);
    }
    while (!queue.empty()) {
      const std::uint32_t i = queue.front();
      queue.pop_front();
      position[i] = static_cast<std::uint32_t>(order.size());
      order.push_back(i);
      for (const auto& u : p.unknowns[i])
        if (position[u.index] == UINT32_MAX) {
          position[u.index] = 0;
          queue.push_back(u.index);
        }
    }
  }
  // Reverse: the rows far from the known values are eliminated first.
  std::reverse(order.begin(), order.end());
  for (std::size_t k = 0; k < n; ++k) position[order[k]] = static_cast<std::uint32_t>(k);

  Dense a(n, bits);
  Scalars bx(n, bits), by(n, bits);
  mpfr_t t, w;
  mpfr_init2(t, bits);
  mpfr_init2(w, bits);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = position[i];
    for (const auto& u : p.unknowns[i]) {
      mpfr_add_d(a.at(r, r), a.at(r, r), u.weight, MPFR_RNDN);
      if (position[u.index] < r) mpfr_set_d(a.at(r, position[u.index]), -u.weight, MPFR_RNDN);
    }
    for (const auto& k : p.knowns[i]) {
      mpfr_add_d(a.at(r, r), a.at(r, r), k.weight, MPFR_RNDN);
      mpfr_set_d(w, k.weight, MPFR_RNDN);
      mpfr_mul_d(t, w, k.value.x, MPFR_RNDN);
      mpfr_add(bx.v[r], bx.v[r], t, MPFR_RNDN);
      mpfr_mul_d(t, w, k.value.y, MPFR_RNDN);
      mpfr_add(by.v[r], by.v[r], t, MPFR_RNDN);
    }
  }
  // LDL^T in place: column k holds L(:, k) below the diagonal, D(k) on it.
  std::vector<std::size_t> nonzero;
  for (std::size_t k = 0; k < n; ++k) {
    if (mpfr_sgn(a.at(k, k)) <= 0) {
      mpfr_clear(t);
      mpfr_clear(w);
      throw std::runtime_error("solve_laplacian_precisely: the system is not positive definite");
    }
    nonzero.clear();
    for (std::size_t i = k + 1; i < n; ++i)
      if (!mpfr_zero_p(a.at(i, k))) nonzero.push_back(i);
    // A(i, j) -= A(i, k) A(j, k) / D(k) for i >= j > k, then L(i, k) = A(i, k) / D(k).
    for (std::size_t x = 0; x < nonzero.size(); ++x) {
      const std::size_t i = nonzero[x];
      mpfr_div(w, a.at(i, k), a.at(k, k), MPFR_RNDN);
      for (std::size_t y = 0; y <= x; ++y) {
        const std::size_t j = nonzero[y];
        mpfr_mul(t, w, a.at(j, k), MPFR_RNDN);
        mpfr_sub(a.at(i, j), a.at(i, j), t, MPFR_RNDN);
      }
    }
    for (std::size_t i : nonzero) mpfr_div(a.at(i, k), a.at(i, k), a.at(k, k), MPFR_RNDN);
  }
  // Solve L D L^T x = b for both coordinates.
  for (Scalars* b : {&bx, &by}) {
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t i = k + 1; i < n; ++i)
        if (!mpfr_zero_p(a.at(i, k))) {
          mpfr_mul(t, a.at(i, k), b->v[k], MPFR_RNDN);
          mpfr_sub(b->v[i], b->v[i], t, MPFR_RNDN);
        }
    for (std::size_t k = 0; k < n; ++k) mpfr_div(b->v[k], b->v[k], a.at(k, k), MPFR_RNDN);
    for (std::size_t k = n; k-- > 0;)
      for (std::size_t i = k + 1; i < n; ++i)
        if (!mpfr_zero_p(a.at(i, k))) {
          mpfr_mul(t, a.at(i, k), b->v[i], MPFR_RNDN);
          mpfr_sub(b->v[k], b->v[k], t, MPFR_RNDN);
        }
  }
  std::vector<Point2> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = {mpfr_get_d(bx.v[position[i]], MPFR_RNDN), mpfr_get_d(by.v[position[i]], MPFR_RNDN)};
  mpfr_clear(t);
  mpfr_clear(w);
  return x;
}

}  // namespace topomap::exact
