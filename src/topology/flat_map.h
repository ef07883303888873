#pragma once
// A small open-addressing hash map (linear probing, power-of-two capacity, no erase) from keys
// to 32-bit values: one cache line per lookup, for the searches' hot state tables, where the
// node-based std::unordered_map walked chains. Internal to topology/.
#include <cstdint>
#include <utility>
#include <vector>

namespace topomap::topology::internal {

template <class Key, class Hash>
class FlatMap {
 public:
  FlatMap() : slots_(1u << 12) {}
  // The value stored for key, inserting `value` if absent; second: whether it was inserted.
  std::pair<std::uint32_t, bool> emplace(const Key& k, std::uint32_t value) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    std::size_t i = Hash()(k) & (slots_.size() - 1);
    while (slots_[i].value != kEmpty) {
      if (slots_[i].key == k) return {slots_[i].value, false};
      i = (i + 1) & (slots_.size() - 1);
    }
    slots_[i] = {k, value};
    ++size_;
    return {value, true};
  }

 private:
  static constexpr std::uint32_t kEmpty = 0xffffffffu;
  struct Slot {
    Key key{};
    std::uint32_t value = kEmpty;
  };
  void grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    size_ = 0;
    for (const Slot& s : old)
      if (s.value != kEmpty) emplace(s.key, s.value);
  }
  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

// A mixing hash for 64-bit keys.
struct Mix64 {
  std::size_t operator()(std::uint64_t x) const noexcept {
    x *= 0x9E3779B97F4A7C15ull;
    return static_cast<std::size_t>(x ^ (x >> 29));
  }
};

}  // namespace topomap::topology::internal
