#pragma once
// Trajectory rows in the columns of `gale run --csv`: t,body,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz
// (t in s; x, y, z the centre of mass in m; q the body's orientation (w, x, y, z); v the COM
// velocity in m/s and w the angular velocity in rad/s, all world frame), each number %.17g so that
// it reads back to the same double.

#include <cstdio>

#include "gale/core/math.h"

namespace examples {

inline void writeTrajectoryHeader(std::FILE* out) {
  std::fputs("t,body,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz\n", out);
}

inline void writeTrajectoryRow(std::FILE* out, double t, const char* body, const gale::Vec3& com,
                               const gale::Quat& q, const gale::Vec3& v, const gale::Vec3& w) {
  std::fprintf(out,
               "%.17g,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
               "%.17g\n",
               t, body, com.x(), com.y(), com.z(), q.w(), q.x(), q.y(), q.z(), v.x(), v.y(), v.z(),
               w.x(), w.y(), w.z());
}

}  // namespace examples
