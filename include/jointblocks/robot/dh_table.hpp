// A robot as a table of standard DH parameters (eq. (2) of the paper), one row per joint, in a
// CSV file a person can edit:
//
//   # comment lines start with '#'
//   joint,type,theta,d,a,alpha,mass,com_x,com_y,com_z,ixx,ixy,ixz,iyy,iyz,izz,lower,upper,velocity,effort
//   q1,revolute,0,0.4,0.4,0,4.0,-0.2,0,0,0.004,0,0,0.055,0,0.055,-2.9,2.9,6,100
//
// Angles in radians, lengths in metres, masses in kg, inertias in kg m^2 about the centre of
// mass in the DH frame F_i of the link; `com_*` in F_i. Limits may be `inf`/`-inf`.
#pragma once

#include <string>

#include "jointblocks/robot/chain.hpp"

namespace jb {

/// Loads a DH table; errors name the file, line and column.
Result<Chain> load_dh_table(const std::string& path);
Result<Chain> parse_dh_table(const std::string& text, const std::string& where);

/// Loads a robot by file name: `.urdf` through load_urdf_chain (with base/tip), `.csv` as a DH
/// table.
Result<Chain> load_robot(const std::string& path, const std::string& base_link = {},
                         const std::string& tip_link = {});

}  // namespace jb
