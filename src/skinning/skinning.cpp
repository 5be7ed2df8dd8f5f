// Dual-quaternion and linear blend skinning (docs/rendering.md, "Skinning").
//
// Dual-quaternion skinning follows Kavan, Collins, Žára and O'Sullivan,
// "Skinning with dual quaternions" (I3D 2007): each body's motion is a unit
// dual quaternion (r, d) with d = ½ (0, t) ⊗ r; a vertex blends them
// linearly, with every quaternion flipped into the hemisphere of the first
// (antipodality, §4 of the paper), normalises by |r| and applies the rigid
// motion. Normals use the blended rotation.
//
// Speed: the vertices are stored as structure of arrays and split into runs
// that share their influencing bodies, so within a run the body motions are
// loop constants and the loop body is straight-line arithmetic that the
// compiler vectorises (`omp simd`, this file is built with -fopenmp-simd).
// On x86-64 the loops are compiled for AVX2 and AVX-512 as well and picked at
// run time (GCC target_clones), since the default build targets baseline
// x86-64.

#include "handshape/skinning/skinning.h"

#include "handshape/core/assert.h"

#include <algorithm>
#include <cmath>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define HANDSHAPE_SKIN_CLONES \
  __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#else
#define HANDSHAPE_SKIN_CLONES
#endif

#if defined(__GNUC__)
#define HANDSHAPE_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define HANDSHAPE_ALWAYS_INLINE inline
#endif

namespace handshape {
namespace {

// One body's motion as a dual quaternion (rw, rx, ry, rz | dw, dx, dy, dz)
// and as a 3x4 matrix (row-major), single precision.
struct Motion {
  float r[4];
  float d[4];
  float m[12];
};

struct Streams {
  const float* px;
  const float* py;
  const float* pz;
  const float* nx;
  const float* ny;
  const float* nz;
  const float* w[4];
  float* ox;
  float* oy;
  float* oz;
  float* onx;
  float* ony;
  float* onz;
};

Motion motionOf(const BodyMotion& b) {
  Motion m{};
  const Eigen::Vector4f& q = b.rotation_wxyz;
  const Eigen::Vector3f& t = b.translation;
  for (int i = 0; i < 4; ++i) m.r[i] = q[i];
  // d = ½ (0, t) ⊗ r.
  m.d[0] = -0.5f * (t.x() * q[1] + t.y() * q[2] + t.z() * q[3]);
  m.d[1] = 0.5f * (t.x() * q[0] + t.y() * q[3] - t.z() * q[2]);
  m.d[2] = 0.5f * (-t.x() * q[3] + t.y() * q[0] + t.z() * q[1]);
  m.d[3] = 0.5f * (t.x() * q[2] - t.y() * q[1] + t.z() * q[0]);
  const Eigen::Matrix3f r = Eigen::Quaternionf(q[0], q[1], q[2], q[3]).toRotationMatrix();
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) m.m[row * 4 + col] = r(row, col);
    m.m[row * 4 + 3] = t[row];
  }
  return m;
}

template <int K>
HANDSHAPE_ALWAYS_INLINE void dualQuaternionRun(const Streams& s, std::uint32_t begin,
                                               std::uint32_t end, const Motion* motion) {
  // Loop constants: the K motions, flipped into the first one's hemisphere.
  constexpr std::size_t kN = K;
  float r[kN][4], d[kN][4];
  for (int k = 0; k < K; ++k) {
    float dot = 0;
    for (int c = 0; c < 4; ++c) dot += motion[k].r[c] * motion[0].r[c];
    const float sign = dot < 0 ? -1.0f : 1.0f;
    for (int c = 0; c < 4; ++c) {
      r[k][c] = sign * motion[k].r[c];
      d[k][c] = sign * motion[k].d[c];
    }
  }
  const float* __restrict px = s.px;
  const float* __restrict py = s.py;
  const float* __restrict pz = s.pz;
  const float* __restrict nx = s.nx;
  const float* __restrict ny = s.ny;
  const float* __restrict nz = s.nz;
  float* __restrict ox = s.ox;
  float* __restrict oy = s.oy;
  float* __restrict oz = s.oz;
  float* __restrict onx = s.onx;
  float* __restrict ony = s.ony;
  float* __restrict onz = s.onz;
  const float* __restrict w0 = s.w[0];
  const float* __restrict w1 = s.w[1];
  const float* __restrict w2 = s.w[2];
  const float* __restrict w3 = s.w[3];
#pragma omp simd
  for (std::uint32_t i = begin; i < end; ++i) {
    const float w[4] = {w0[i], K > 1 ? w1[i] : 0.0f, K > 2 ? w2[i] : 0.0f, K > 3 ? w3[i] : 0.0f};
    float aw = 0, ax = 0, ay = 0, az = 0, bw = 0, bx = 0, by = 0, bz = 0;
    for (int k = 0; k < K; ++k) {
      aw += w[k] * r[k][0];
      ax += w[k] * r[k][1];
      ay += w[k] * r[k][2];
      az += w[k] * r[k][3];
      bw += w[k] * d[k][0];
      bx += w[k] * d[k][1];
      by += w[k] * d[k][2];
      bz += w[k] * d[k][3];
    }
    const float n2 = aw * aw + ax * ax + ay * ay + az * az;
    const float inv = 1.0f / n2;
    const float ww = aw * aw - (ax * ax + ay * ay + az * az);
    // Rotation of p by the unnormalised quaternion a, divided by |a|²:
    // (w² - v·v) p + 2 (v·p) v + 2 w (v × p).
    const float p0 = px[i], p1 = py[i], p2 = pz[i];
    const float vp = 2 * (ax * p0 + ay * p1 + az * p2);
    const float rp0 = ww * p0 + vp * ax + 2 * aw * (ay * p2 - az * p1);
    const float rp1 = ww * p1 + vp * ay + 2 * aw * (az * p0 - ax * p2);
    const float rp2 = ww * p2 + vp * az + 2 * aw * (ax * p1 - ay * p0);
    // Translation 2 (a_w b_v - b_w a_v + a_v × b_v), divided by |a|².
    const float t0 = 2 * (aw * bx - bw * ax + (ay * bz - az * by));
    const float t1 = 2 * (aw * by - bw * ay + (az * bx - ax * bz));
    const float t2 = 2 * (aw * bz - bw * az + (ax * by - ay * bx));
    ox[i] = (rp0 + t0) * inv;
    oy[i] = (rp1 + t1) * inv;
    oz[i] = (rp2 + t2) * inv;
    const float q0 = nx[i], q1 = ny[i], q2 = nz[i];
    const float vq = 2 * (ax * q0 + ay * q1 + az * q2);
    onx[i] = (ww * q0 + vq * ax + 2 * aw * (ay * q2 - az * q1)) * inv;
    ony[i] = (ww * q1 + vq * ay + 2 * aw * (az * q0 - ax * q2)) * inv;
    onz[i] = (ww * q2 + vq * az + 2 * aw * (ax * q1 - ay * q0)) * inv;
  }
}

template <int K>
HANDSHAPE_ALWAYS_INLINE void linearBlendRun(const Streams& s, std::uint32_t begin,
                                            std::uint32_t end, const Motion* motion) {
  constexpr std::size_t kN = K;
  float m[kN][12];
  for (int k = 0; k < K; ++k)
    for (int c = 0; c < 12; ++c) m[k][c] = motion[k].m[c];
  const float* __restrict px = s.px;
  const float* __restrict py = s.py;
  const float* __restrict pz = s.pz;
  const float* __restrict nx = s.nx;
  const float* __restrict ny = s.ny;
  const float* __restrict nz = s.nz;
  float* __restrict ox = s.ox;
  float* __restrict oy = s.oy;
  float* __restrict oz = s.oz;
  float* __restrict onx = s.onx;
  float* __restrict ony = s.ony;
  float* __restrict onz = s.onz;
  const float* __restrict w0 = s.w[0];
  const float* __restrict w1 = s.w[1];
  const float* __restrict w2 = s.w[2];
  const float* __restrict w3 = s.w[3];
#pragma omp simd
  for (std::uint32_t i = begin; i < end; ++i) {
    const float w[4] = {w0[i], K > 1 ? w1[i] : 0.0f, K > 2 ? w2[i] : 0.0f, K > 3 ? w3[i] : 0.0f};
    float b[12] = {};
    for (int k = 0; k < K; ++k)
      for (int c = 0; c < 12; ++c) b[c] += w[k] * m[k][c];
    const float p0 = px[i], p1 = py[i], p2 = pz[i];
    ox[i] = b[0] * p0 + b[1] * p1 + b[2] * p2 + b[3];
    oy[i] = b[4] * p0 + b[5] * p1 + b[6] * p2 + b[7];
    oz[i] = b[8] * p0 + b[9] * p1 + b[10] * p2 + b[11];
    // Blended matrices are not rotations: normals use the blended 3x3 and are
    // renormalised (the inverse transpose differs only where the blend
    // shears, i.e. exactly where LBS is already wrong).
    const float q0 = nx[i], q1 = ny[i], q2 = nz[i];
    const float n0 = b[0] * q0 + b[1] * q1 + b[2] * q2;
    const float n1 = b[4] * q0 + b[5] * q1 + b[6] * q2;
    const float n2 = b[8] * q0 + b[9] * q1 + b[10] * q2;
    const float inv = 1.0f / std::sqrt(n0 * n0 + n1 * n1 + n2 * n2);
    onx[i] = n0 * inv;
    ony[i] = n1 * inv;
    onz[i] = n2 * inv;
  }
}

HANDSHAPE_SKIN_CLONES
void skinRun(const Streams& s, std::uint32_t begin, std::uint32_t end, int count,
             const Motion* motion, bool dual_quaternion) {
  if (dual_quaternion) {
    switch (count) {
      case 1:
        dualQuaternionRun<1>(s, begin, end, motion);
        return;
      case 2:
        dualQuaternionRun<2>(s, begin, end, motion);
        return;
      case 3:
        dualQuaternionRun<3>(s, begin, end, motion);
        return;
      default:
        dualQuaternionRun<4>(s, begin, end, motion);
        return;
    }
  }
  switch (count) {
    case 1:
      linearBlendRun<1>(s, begin, end, motion);
      return;
    case 2:
      linearBlendRun<2>(s, begin, end, motion);
      return;
    case 3:
      linearBlendRun<3>(s, begin, end, motion);
      return;
    default:
      linearBlendRun<4>(s, begin, end, motion);
      return;
  }
}

}  // namespace

std::array<BodyMotion, kBodyCount> bodyMotions(const HandPose& bind, const HandPose& pose) {
  std::array<BodyMotion, kBodyCount> out{};
  for (std::size_t b = 0; b < kBodyCount; ++b) {
    const Transform& B = bind.bodies[b];
    const Transform& P = pose.bodies[b];
    const Mat3 r = P.rotation * B.rotation.transpose();
    const Vec3 t = P.translation - r * B.translation;
    Quat q(r);
    q.normalize();
    if (q.w() < 0) q.coeffs() *= -1.0;
    out[b].rotation_wxyz = Eigen::Vector4f(static_cast<float>(q.w()), static_cast<float>(q.x()),
                                           static_cast<float>(q.y()), static_cast<float>(q.z()));
    out[b].translation = t.cast<float>();
  }
  return out;
}

Skinner::Skinner(const SkinnedMesh& mesh, const HandPose& bind)
    : count_(mesh.vertexCount()), bind_(bind) {
  HANDSHAPE_ASSERT(mesh.normals.size() == count_ && mesh.joints.size() == count_ &&
                       mesh.weights.size() == count_,
                   "SkinnedMesh arrays must all have one entry per vertex");
  for (auto& v : position_) v.resize(count_);
  for (auto& v : normal_) v.resize(count_);
  for (auto& v : weight_) v.assign(count_, 0.0f);

  Run current{};
  bool open = false;
  for (std::size_t i = 0; i < count_; ++i) {
    for (int c = 0; c < 3; ++c) {
      position_[static_cast<std::size_t>(c)][i] = mesh.positions[i][c];
      normal_[static_cast<std::size_t>(c)][i] = mesh.normals[i][c];
    }
    // Canonical influences: non-zero weights, ordered by body.
    std::array<std::pair<std::uint8_t, float>, 4> inf{};
    int n = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      HANDSHAPE_ASSERT(mesh.joints[i][k] < kBodyCount, "joint index must be a Body (< 16)");
      if (mesh.weights[i][k] > 0)
        inf[static_cast<std::size_t>(n++)] = {mesh.joints[i][k], mesh.weights[i][k]};
    }
    HANDSHAPE_ASSERT(n > 0, "every vertex needs a positive weight");
    // Insertion sort by body (n <= 4; std::sort here trips GCC 12's
    // -Warray-bounds false positive under the sanitizers).
    for (int a = 1; a < n; ++a)
      for (int b = a; b > 0 && inf[static_cast<std::size_t>(b)].first <
                                   inf[static_cast<std::size_t>(b - 1)].first;
           --b)
        std::swap(inf[static_cast<std::size_t>(b)], inf[static_cast<std::size_t>(b - 1)]);
    std::array<std::uint8_t, 4> bodies{};
    for (int k = 0; k < n; ++k) {
      bodies[static_cast<std::size_t>(k)] = inf[static_cast<std::size_t>(k)].first;
      weight_[static_cast<std::size_t>(k)][i] = inf[static_cast<std::size_t>(k)].second;
    }
    const auto index32 = static_cast<std::uint32_t>(i);
    if (open && current.count == n && current.bodies == bodies) {
      current.end = index32 + 1;
    } else {
      if (open) runs_.push_back(current);
      current = Run{index32, index32 + 1, static_cast<std::uint8_t>(n), bodies};
      open = true;
    }
  }
  if (open) runs_.push_back(current);
}

void Skinner::skin(const HandPose& pose, SkinnedVertices& out, SkinningMethod method) const {
  for (auto& v : out.position) v.resize(count_);
  for (auto& v : out.normal) v.resize(count_);
  const std::array<BodyMotion, kBodyCount> motions = bodyMotions(bind_, pose);
  std::array<Motion, kBodyCount> motion{};
  for (std::size_t b = 0; b < kBodyCount; ++b) motion[b] = motionOf(motions[b]);

  const Streams s{position_[0].data(),
                  position_[1].data(),
                  position_[2].data(),
                  normal_[0].data(),
                  normal_[1].data(),
                  normal_[2].data(),
                  {weight_[0].data(), weight_[1].data(), weight_[2].data(), weight_[3].data()},
                  out.position[0].data(),
                  out.position[1].data(),
                  out.position[2].data(),
                  out.normal[0].data(),
                  out.normal[1].data(),
                  out.normal[2].data()};
  const bool dq = method == SkinningMethod::DualQuaternion;
  for (const Run& run : runs_) {
    std::array<Motion, 4> m{};
    for (std::size_t k = 0; k < run.count; ++k) m[k] = motion[run.bodies[k]];
    skinRun(s, run.begin, run.end, run.count, m.data(), dq);
  }
}

}  // namespace handshape
