#pragma once
// A closed torus written as an OFF file for the tests that run the command on small generated
// inputs (quick under the sanitizers too): an nu x nv grid of angles (u, v) = (2 pi i / nu,
// 2 pi j / nv), vertex i * nv + j placed where `point` puts it, each cell cut into two triangles.
#include <array>
#include <filesystem>
#include <fstream>
#include <functional>

// Outside namespace topomap: test_cli names its command runner topomap().
namespace test_support {

inline void write_grid_torus(const std::filesystem::path& file, int nu, int nv,
                             const std::function<std::array<double, 3>(double u, double v)>& point) {
  std::ofstream out(file);
  out.precision(17);
  out << "OFF\n" << nu * nv << ' ' << 2 * nu * nv << " 0\n";
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const std::array<double, 3> p = point(2 * pi * i / nu, 2 * pi * j / nv);
      out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
    }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const int a = i * nv + j, b = ((i + 1) % nu) * nv + j, c = ((i + 1) % nu) * nv + (j + 1) % nv, d = i * nv + (j + 1) % nv;
      out << "3 " << a << ' ' << b << ' ' << c << "\n3 " << a << ' ' << c << ' ' << d << '\n';
    }
}

}  // namespace test_support
