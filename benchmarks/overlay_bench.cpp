// Benchmark of the exact overlay: the fast walk-based implementation and the CGAL Arrangement_2
// reference side by side on the same inputs (Delaunay triangulations of random points in the
// unit square, n vertices per side). Each implementation, and the check that both meta-meshes
// agree, runs in its own forked child, so each peak memory is that run's own (a child starts
// from the parent's resident set, the inputs: reported as "input MB").
//
// Usage: overlay_bench [--sizes n1,n2,...] [--seed S] [--csv FILE] [--reference-max N]
// With no arguments it runs n = 25000 and ends with the one-line summary
//   overlay_bench: fast F s, reference R s, speedup S, memory ratio M, agree yes|no
// The reference is skipped above --reference-max vertices (default 200000: it needs about
// 20 kB per vertex).
#include "exact/overlay.h"
#include "exact/overlay_reference.h"
#include "support/planar_fixtures.h"

#include <malloc.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bench_util.h"
#include "mesh/allocator.h"

using namespace topomap;
using Clock = std::chrono::steady_clock;

namespace {

struct Measure {
  double seconds = -1, peak_mb = -1;
  std::size_t vertices = 0, edges = 0, faces = 0;
  bool ok = false;
  bool agree = false;  // for the comparison child
};

// Runs f in a child process (bench::in_child); returns its time, its peak resident memory and
// the overlay counts.
template <class F>
Measure in_child(F f, bool compare_child = false) {
  const auto r = bench::in_child([&] {
    Measure m;
    try {
      const auto t = Clock::now();
      if (compare_child) {
        m.agree = f().faces.size() == 1;  // the comparison returns a marker overlay
      } else {
        const exact::Overlay o = f();
        m.vertices = o.vertices.size();
        m.edges = o.edges.size();
        m.faces = o.faces.size();
      }
      m.seconds = std::chrono::duration<double>(Clock::now() - t).count();
      m.ok = true;
    } catch (const std::exception& e) {
      std::cerr << "overlay_bench: " << e.what() << '\n';
    }
    return m;
  });
  if (!r) return {};
  Measure m = r->first;
  m.peak_mb = r->second;
  return m;
}

std::vector<std::size_t> parse_sizes(const std::string& s) {
  std::vector<std::size_t> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(std::stoul(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  topomap::mesh::keep_freed_memory();
  std::vector<std::size_t> sizes{25000};
  std::uint32_t seed = 1;
  std::string csv = "overlay_bench.csv";
  std::size_t reference_max = 200000;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "overlay_bench: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--sizes") sizes = parse_sizes(value());
    else if (a == "--seed") seed = static_cast<std::uint32_t>(std::stoul(value()));
    else if (a == "--csv") csv = value();
    else if (a == "--reference-max") reference_max = std::stoul(value());
    else {
      std::cerr << "usage: overlay_bench [--sizes n1,n2,...] [--seed S] [--csv FILE] [--reference-max N]\n";
      return 2;
    }
  }
  std::ofstream out(csv);
  out << "n_per_side,implementation,seconds,peak_rss_mb,input_rss_mb,meta_vertices,meta_edges,meta_faces,agree\n";
  std::cout << "seed " << seed << "\n"
            << std::setw(9) << "n" << std::setw(11) << "impl" << std::setw(10) << "time s" << std::setw(10) << "peak MB"
            << std::setw(10) << "input MB" << std::setw(12) << "meta V" << std::setw(12) << "meta F" << std::setw(7)
            << "agree" << '\n';
  std::string summary;
  bool all_agree = true;
  for (std::size_t n : sizes) {
    const int boundary = static_cast<int>(std::max<std::size_t>(8, 4 * static_cast<std::size_t>(std::sqrt(double(n)))));
    const int interior = static_cast<int>(n) - boundary - 4;
    const auto a = fixtures::delaunay(fixtures::random_square_points(seed, interior, boundary, 0));
    const auto b = fixtures::delaunay(fixtures::random_square_points(seed + 1000, interior, boundary, 0));
    malloc_trim(0);  // children start from the parent's resident set: keep it to the inputs
    const Measure base = in_child([&] {  // the inputs alone, as each child sees them
      volatile double s = 0;
      for (const auto& p : a.points) s = s + p.x;
      for (const auto& p : b.points) s = s + p.y;
      return exact::Overlay{};
    });
    const Measure fast = in_child([&] { return exact::overlay(a, b); });
    const bool run_ref = n <= reference_max;
    const Measure ref = run_ref ? in_child([&] { return exact::overlay_reference(a, b); }) : Measure{};
    std::string agree = "n/a";
    if (run_ref && fast.ok && ref.ok) {  // compared in a child too, so the parent stays small
      const Measure cmp = in_child(
          [&] {
            const std::string diff = exact::compare_overlays(exact::overlay(a, b), exact::overlay_reference(a, b));
            if (!diff.empty()) std::cerr << "overlay_bench: n=" << n << ": " << diff << '\n';
            exact::Overlay marker;
            if (diff.empty()) marker.faces.resize(1);
            return marker;
          },
          true);
      agree = cmp.ok && cmp.agree ? "yes" : "no";
    }
    all_agree = all_agree && agree != "no" && fast.ok;
    for (const auto& [label, m] : {std::pair{"fast", fast}, std::pair{"reference", ref}}) {
      if (std::string(label) == "reference" && !run_ref) continue;
      std::cout << std::setw(9) << n << std::setw(11) << label << std::fixed << std::setprecision(3) << std::setw(10)
                << m.seconds << std::setprecision(1) << std::setw(10) << m.peak_mb << std::setw(10) << base.peak_mb
                << std::setw(12) << m.vertices << std::setw(12) << m.faces << std::setw(7) << agree << '\n'
                << std::defaultfloat;
      out << n << ',' << label << ',' << m.seconds << ',' << m.peak_mb << ',' << base.peak_mb << ',' << m.vertices
          << ',' << m.edges << ',' << m.faces << ',' << agree << '\n';
    }
    if (run_ref && fast.ok && ref.ok) {
      std::ostringstream s;
      s << std::setprecision(3) << "overlay_bench: fast " << fast.seconds << " s, reference " << ref.seconds
        << " s, speedup " << ref.seconds / fast.seconds << ", memory ratio " << fast.peak_mb / ref.peak_mb
        << ", agree " << agree;
      summary = s.str();
    }
  }
  std::cout << "wrote " << csv << '\n';
  if (!summary.empty()) std::cout << summary << '\n';
  return all_agree ? 0 : 1;
}
