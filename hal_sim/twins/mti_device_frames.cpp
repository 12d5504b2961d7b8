#include "hal_sim/twins/mti_device_frames.hpp"

#include <cmath>

namespace robot::sim {

namespace {
using M3 = double[3][3];

void mul(const M3 a, const M3 b, M3 out) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
}
void apply(const M3 m, const double v[3], double out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
}
void from_quaternion(const double xyzw[4], M3 r) {
  const double n = std::sqrt(xyzw[0] * xyzw[0] + xyzw[1] * xyzw[1] + xyzw[2] * xyzw[2] + xyzw[3] * xyzw[3]);
  const double x = xyzw[0] / n, y = xyzw[1] / n, z = xyzw[2] / n, w = xyzw[3] / n;
  r[0][0] = 1 - 2 * (y * y + z * z), r[0][1] = 2 * (x * y - w * z), r[0][2] = 2 * (x * z + w * y);
  r[1][0] = 2 * (x * y + w * z), r[1][1] = 1 - 2 * (x * x + z * z), r[1][2] = 2 * (y * z - w * x);
  r[2][0] = 2 * (x * z - w * y), r[2][1] = 2 * (y * z + w * x), r[2][2] = 1 - 2 * (x * x + y * y);
}
// Shepperd's method: the largest of the four candidates keeps the division well-conditioned.
void to_quaternion(const M3 r, double wxyz[4]) {
  const double t = r[0][0] + r[1][1] + r[2][2];
  double w, x, y, z;
  if (t > r[0][0] && t > r[1][1] && t > r[2][2]) {
    const double s = 2 * std::sqrt(1 + t);
    w = s / 4, x = (r[2][1] - r[1][2]) / s, y = (r[0][2] - r[2][0]) / s, z = (r[1][0] - r[0][1]) / s;
  } else if (r[0][0] > r[1][1] && r[0][0] > r[2][2]) {
    const double s = 2 * std::sqrt(1 + r[0][0] - r[1][1] - r[2][2]);
    w = (r[2][1] - r[1][2]) / s, x = s / 4, y = (r[0][1] + r[1][0]) / s, z = (r[0][2] + r[2][0]) / s;
  } else if (r[1][1] > r[2][2]) {
    const double s = 2 * std::sqrt(1 + r[1][1] - r[0][0] - r[2][2]);
    w = (r[0][2] - r[2][0]) / s, x = (r[0][1] + r[1][0]) / s, y = s / 4, z = (r[1][2] + r[2][1]) / s;
  } else {
    const double s = 2 * std::sqrt(1 + r[2][2] - r[0][0] - r[1][1]);
    w = (r[1][0] - r[0][1]) / s, x = (r[0][2] + r[2][0]) / s, y = (r[1][2] + r[2][1]) / s, z = s / 4;
  }
  const double sign = w < 0 ? -1 : 1;
  wxyz[0] = sign * w, wxyz[1] = sign * x, wxyz[2] = sign * y, wxyz[3] = sign * z;
}

// Earth: ENU coordinates -> the device's earth coordinates.
constexpr M3 kEnuToEnu = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
constexpr M3 kEnuToNwu = {{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}};  // north = y, west = -x, up = z
constexpr M3 kEnuToNed = {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}};  // north = y, east = x, down = -z
// Body: REP-103 (forward, left, up) -> the device's body axes.
constexpr M3 kFluToFlu = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
constexpr M3 kFluToFrd = {{1, 0, 0}, {0, -1, 0}, {0, 0, -1}};

// A magnetic field as in Europe: north and down, no east component (ENU, a.u.).
constexpr double kEarthFieldEnu[3] = {0.0, 0.45, -0.85};
constexpr double kRadToDeg = 57.295779513082320876798;
}  // namespace

MtiDeviceMotion to_device_frame(const hal::ImuSample& s, MtiFrame frame) {
  const auto& earth = frame == MtiFrame::Enu ? kEnuToEnu : frame == MtiFrame::Nwu ? kEnuToNwu : kEnuToNed;
  const auto& body = frame == MtiFrame::Ned ? kFluToFrd : kFluToFlu;
  MtiDeviceMotion m{};
  M3 r_enu_flu, tmp, body_t;
  from_quaternion(s.orientation_xyzw, r_enu_flu);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) body_t[i][j] = body[j][i];
  // R_device = E * R_enu_flu * B^T: body-device coordinates -> FLU -> ENU -> earth-device.
  mul(earth, r_enu_flu, tmp);
  mul(tmp, body_t, m.rotation);
  to_quaternion(m.rotation, m.quaternion_wxyz);
  apply(body, s.rate_of_turn_radps, m.rate_of_turn);
  apply(body, s.acceleration_mps2, m.acceleration);
  // The field is fixed in the earth: in the body it is R_enu_flu^T * field, then into body axes.
  double field_flu[3];
  for (int i = 0; i < 3; ++i)
    field_flu[i] = r_enu_flu[0][i] * kEarthFieldEnu[0] + r_enu_flu[1][i] * kEarthFieldEnu[1] + r_enu_flu[2][i] * kEarthFieldEnu[2];
  apply(body, field_flu, m.magnetic);
  const auto& r = m.rotation;
  m.euler_deg[0] = std::atan2(r[2][1], r[2][2]) * kRadToDeg;
  m.euler_deg[1] = -std::asin(std::fmax(-1.0, std::fmin(1.0, r[2][0]))) * kRadToDeg;
  m.euler_deg[2] = std::atan2(r[1][0], r[0][0]) * kRadToDeg;
  return m;
}

}  // namespace robot::sim
