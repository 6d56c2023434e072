// A serial chain of n revolute joints as a DH table (the format a user writes), for the scale
// tests and benchmarks: consecutive axes at right angles (alpha alternating +-90 deg), links of
// 0.9 m / n, 2 kg spread over them as solid cylinders of 2 cm radius, so that whatever n the arm
// reaches about 0.9 m from its shoulder (0.3 m above the base) and weighs the same.
#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace jb::test {

inline std::string snake_dh_table(int n) {
  std::string out =
      "# a generated chain of " + std::to_string(n) +
      " revolute joints (tests/support/snake_chain.hpp)\n"
      "joint,type,theta,d,a,alpha,mass,com_x,com_y,com_z,ixx,ixy,ixz,iyy,iyz,izz,lower,upper,"
      "velocity,effort\n";
  const double length = 0.9 / n, mass = 2.0 / n, r = 0.02;
  const double axial = mass * r * r / 2.0;                              // about the link (x)
  const double across = mass * (3.0 * r * r + length * length) / 12.0;  // about y and z
  char row[400];
  for (int i = 0; i < n; ++i) {
    std::snprintf(row, sizeof row,
                  "j%d,revolute,0,%.17g,%.17g,%.17g,%.17g,%.17g,0,0,%.17g,0,0,%.17g,0,%.17g,-3.0,"
                  "3.0,10.0,100.0\n",
                  i + 1, i == 0 ? 0.3 : 0.0, length,
                  i % 2 == 0 ? 1.5707963267948966 : -1.5707963267948966, mass, -length / 2.0, axial,
                  across, across);
    out += row;
  }
  return out;
}

/// The table written to a file of its own in the temporary directory.
inline std::filesystem::path write_snake_dh_table(int n) {
  const auto path =
      std::filesystem::temp_directory_path() / ("jb_snake_" + std::to_string(n) + ".csv");
  std::ofstream(path) << snake_dh_table(n);
  return path;
}

}  // namespace jb::test
