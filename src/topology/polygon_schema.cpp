#include "topology/polygon_schema.h"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <stdexcept>

namespace topomap::topology {
namespace {

std::size_t position(const Word& w, int letter) {
  const auto it = std::find(w.begin(), w.end(), letter);
  if (it == w.end()) throw std::logic_error("polygon_schema: letter " + std::to_string(letter) + " not in the word");
  return static_cast<std::size_t>(it - w.begin());
}

// The handle blocks x y x^-1 y^-1 starting at position i of the cyclic word, if any.
bool block_at(const Word& w, std::size_t i) {
  const std::size_t n = w.size();
  const int x = w[i % n], y = w[(i + 1) % n];
  return std::abs(x) != std::abs(y) && w[(i + 2) % n] == -x && w[(i + 3) % n] == -y;
}

}  // namespace

bool is_one_vertex_orientable(const Word& w) {
  if (w.empty() || w.size() % 4 != 0) return false;
  std::map<int, std::pair<int, int>> count;  // letter -> (forwards, backwards)
  for (int x : w) {
    if (x == 0) return false;
    auto& c = count[std::abs(x)];
    ++(x > 0 ? c.first : c.second);
  }
  for (const auto& [letter, c] : count)
    if (c.first != 1 || c.second != 1) return false;
  return true;
}

bool is_canonical(const Word& w) {
  const std::size_t n = w.size();
  if (n == 0 || n % 4 != 0 || !is_one_vertex_orientable(w)) return false;
  for (std::size_t r = 0; r < 4; ++r) {  // blocks start at a multiple of 4 from some rotation
    bool ok = true;
    for (std::size_t i = r; i < r + n && ok; i += 4) ok = block_at(w, i);
    if (ok) return true;
  }
  return false;
}

std::string to_string(const Word& w) {
  std::string s;
  for (int x : w) s += (s.empty() ? "" : " ") + std::to_string(x);
  return s;
}

Word cut_paste(const Word& w, const CutPasteMove& m) {
  const std::size_t n = w.size();
  if (m.from >= n || m.to >= n || m.from == m.to) throw std::invalid_argument("cut_paste: bad corners");
  // P: sides from corner `from` to corner `to`, closed by the diagonal backwards; Q: the rest,
  // closed by the diagonal forwards.
  Word p, q;
  for (std::size_t k = m.from; k != m.to; k = (k + 1) % n) p.push_back(w[k]);
  for (std::size_t k = m.to; k != m.from; k = (k + 1) % n) q.push_back(w[k]);
  p.push_back(-m.created);
  q.push_back(m.created);
  // Glue along `paste`: it sits in one piece and its inverse in the other.
  const bool in_p = std::find(p.begin(), p.end(), m.paste) != p.end();
  Word& a = in_p ? p : q;
  Word& b = in_p ? q : p;
  const std::size_t ia = position(a, m.paste), ib = position(b, -m.paste);
  Word out(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(ia));
  for (std::size_t k = 1; k < b.size(); ++k) out.push_back(b[(ib + k) % b.size()]);
  out.insert(out.end(), a.begin() + static_cast<std::ptrdiff_t>(ia) + 1, a.end());
  return out;
}

bool same_cyclic_word(const Word& a, const Word& b) {
  if (a.size() != b.size()) return false;
  if (a.empty()) return true;
  const std::size_t n = a.size();
  for (std::size_t r = 0; r < n; ++r) {  // a == b rotated left by r
    bool same = true;
    for (std::size_t i = 0; i < n && same; ++i) same = a[i] == b[(i + r) % n];
    if (same) return true;
  }
  return false;
}

bool first_handle_move(const Word& w, int created, CutPasteMove& move, int& x) {
  if (is_canonical(w)) return false;
  const std::size_t m = w.size();
  auto in_block = [&](std::size_t i) {
    for (std::size_t s = 0; s < 4; ++s)
      if (block_at(w, (i + m - s) % m)) return true;
    return false;
  };
  std::size_t ix = m;
  for (std::size_t i = 0; i < m && ix == m; ++i)
    if (!in_block(i)) ix = i;
  if (ix == m) throw std::logic_error("normalize: no letter to normalize in " + to_string(w));
  x = w[ix];
  const std::size_t jx = position(w, -x);
  auto between = [&](std::size_t a, std::size_t b, std::size_t k) {  // k strictly inside a..b, cyclic
    return a < b ? (k > a && k < b) : (k > a || k < b);
  };
  int y = 0;
  for (std::size_t k = (ix + 1) % m; k != jx && y == 0; k = (k + 1) % m)
    if (!between(ix, jx, position(w, -w[k]))) y = w[k];
  if (y == 0) throw std::logic_error("normalize: letter " + std::to_string(x) + " is linked with none in " + to_string(w));
  move = {ix, (jx + 1) % m, y, created};
  return true;
}

CutPasteMove second_handle_move(const Word& w, int x, int d, int created) {
  return {(position(w, d) + 1) % w.size(), position(w, x), -x, created};
}

Normalization normalize(const Word& input) {
  if (!is_one_vertex_orientable(input)) throw std::invalid_argument("normalize: not a one-vertex orientable schema");
  const int n = static_cast<int>(input.size() / 2);
  for (int x : input)
    if (std::abs(x) > n) throw std::invalid_argument("normalize: letters must be 1..n");
  Normalization out;
  out.word = input;
  out.classes.assign(n + 1, std::vector<long>(n, 0));
  for (int k = 1; k <= n; ++k) out.classes[k][k - 1] = 1;
  int next_letter = n + 1;
  // A diagonal's class: the sum of the sides it cuts off.
  auto apply = [&](const CutPasteMove& mv) {
    const Word& w = out.word;
    std::vector<long> c(n, 0);
    for (std::size_t k = mv.from; k != mv.to; k = (k + 1) % w.size()) {
      const auto& cl = out.classes[std::abs(w[k])];
      for (int t = 0; t < n; ++t) c[t] += w[k] > 0 ? cl[t] : -cl[t];
    }
    out.classes.resize(std::max<std::size_t>(out.classes.size(), mv.created + 1));
    out.classes[mv.created] = c;
    out.word = cut_paste(out.word, mv);
    out.moves.push_back(mv);
  };
  CutPasteMove m1;
  int x = 0;
  for (std::size_t guard = 0; guard <= input.size(); ++guard) {
    if (!first_handle_move(out.word, next_letter, m1, x)) break;
    const int d = next_letter++;
    apply(m1);
    apply(second_handle_move(out.word, x, d, next_letter++));
  }
  if (!is_canonical(out.word)) throw std::logic_error("normalize: did not reach a canonical word: " + to_string(out.word));
  // Read off the handles.
  const std::size_t m = out.word.size();
  std::size_t r = 0;
  while (true) {
    bool ok = true;
    for (std::size_t i = r; i < r + m && ok; i += 4) ok = block_at(out.word, i);
    if (ok) break;
    ++r;
  }
  for (std::size_t i = r; i < r + m; i += 4) out.handles.push_back({out.word[i % m], out.word[(i + 1) % m]});
  return out;
}

}  // namespace topomap::topology
