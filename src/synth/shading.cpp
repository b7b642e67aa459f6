#include "plumbline/synth/shading.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace plumbline {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;

constexpr std::uint64_t kHashX = 0x9E3779B185EBCA87ull, kHashY = 0xC2B2AE3D27D4EB4Full,
                        kHashZ = 0x165667B19E3779F9ull;

// The hash's finaliser, of the three coordinates' products xor-ed -> [0, 1).
float HashMix(std::uint64_t h) {
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  return static_cast<float>(h >> 40) / static_cast<float>(1ull << 24);
}

// Integer hash -> [0, 1); stable across platforms.
float Hash(std::int64_t x, std::int64_t y, std::int64_t z = 0) {
  return HashMix(static_cast<std::uint64_t>(x) * kHashX ^ static_cast<std::uint64_t>(y) * kHashY ^
                 static_cast<std::uint64_t>(z) * kHashZ);
}

// Smooth value noise in 2D, in [0, 1). The four corners' hashes share their products:
// (x + 1) * K = x * K + K in wrapping unsigned arithmetic, so the values are Hash's exactly.
float ValueNoise(double x, double y, int salt) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double tx = x - fx, ty = y - fy;
  const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
  const std::uint64_t x0 = static_cast<std::uint64_t>(ix) * kHashX, x1 = x0 + kHashX;
  const std::uint64_t y0 = static_cast<std::uint64_t>(iy) * kHashY, y1 = y0 + kHashY;
  const std::uint64_t z = static_cast<std::uint64_t>(static_cast<std::int64_t>(salt)) * kHashZ;
  const float a = HashMix(x0 ^ y0 ^ z), b = HashMix(x1 ^ y0 ^ z), c = HashMix(x0 ^ y1 ^ z),
              d = HashMix(x1 ^ y1 ^ z);
  return static_cast<float>((a + (b - a) * sx) * (1 - sy) + (c + (d - c) * sx) * sy);
}

float Fbm(double x, double y, int salt, int octaves = 4) {
  float sum = 0, amp = 0.5f, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * ValueNoise(x, y, salt + 31 * o);
    norm += amp;
    x *= 2.03;
    y *= 2.03;
    amp *= 0.5f;
  }
  return sum / norm;
}

// Two in-surface coordinates: horizontal along the face and height, so that textures stay
// upright and continuous on walls of any orientation.
Eigen::Vector2d SurfaceUv(const Vector3d& p, const Vector3d& n) {
  if (std::abs(n.y()) > 0.7) return {p.x(), p.z()};
  const Vector3d along = Vector3d::UnitY().cross(n).normalized();
  return {p.dot(along), p.y()};
}

float Lighting(const Vector3d& n, const Vector3d& sun) {
  return 0.42f + 0.58f * static_cast<float>(std::max(0.0, n.dot(sun)));
}

// The sky before exposure (glass reflects it, and is exposed once).
Vector3f Sky(const Vector3d& dir) {
  const float t = static_cast<float>(std::clamp(dir.y(), -1.0, 1.0) * 0.5 + 0.5);
  return Vector3f(0.75f, 0.82f, 0.9f) * (1 - t) + Vector3f(0.35f, 0.55f, 0.85f) * t;
}

Vector3f Brick(const Eigen::Vector2d& uv, int salt) {
  const double bw = 0.225, bh = 0.075;  // brick + mortar module, metres
  const double row = std::floor(uv.y() / bh);
  const double shift = (static_cast<std::int64_t>(row) & 1) ? 0.5 * bw : 0.0;
  const double col = std::floor((uv.x() + shift) / bw);
  const double lx = uv.x() + shift - col * bw, ly = uv.y() - row * bh;
  const double mortar = 0.011;
  const float grain = Fbm(uv.x() * 60, uv.y() * 60, 7 + salt, 3);
  if (lx < mortar || ly < mortar) return Vector3f(0.62f, 0.6f, 0.56f) * (0.85f + 0.3f * grain);
  const float tone = Hash(static_cast<std::int64_t>(col), static_cast<std::int64_t>(row), 3 + salt);
  const Vector3f base(0.55f + 0.2f * tone, 0.25f + 0.1f * tone, 0.17f + 0.06f * tone);
  return base * (0.8f + 0.4f * grain);
}

Vector3f Concrete(const Eigen::Vector2d& uv, int salt) {
  const float n = Fbm(uv.x() * 3.0, uv.y() * 3.0, 11 + salt, 5);
  const float fine = ValueNoise(uv.x() * 90, uv.y() * 90, 13 + salt);
  float v = 0.55f + 0.25f * n + 0.08f * fine;
  // Formwork tie holes on a 0.6 m grid: small dark dots, good corners for a detector.
  const double gx = uv.x() / 0.6 - std::floor(uv.x() / 0.6),
               gy = uv.y() / 0.6 - std::floor(uv.y() / 0.6);
  if (std::abs(gx - 0.5) < 0.035 && std::abs(gy - 0.5) < 0.035) v *= 0.35f;
  return {v, v * 0.98f, v * 0.95f};
}

Vector3f Frame(const Eigen::Vector2d& uv, int salt) {
  const float n = ValueNoise(uv.x() * 40, uv.y() * 40, 17 + salt);
  return Vector3f(0.86f, 0.87f, 0.88f) * (0.95f + 0.05f * n);
}

Vector3f Glass(const Vector3d& p, const Vector3d& n, const Vector3d& view, int salt) {
  // Dark interior plus a reflection of the sky: depends on the view, as real glass does.
  const Vector3d r = view - 2 * view.dot(n) * n;
  const Vector3f sky = Sky(r);
  const Eigen::Vector2d uv = SurfaceUv(p, n);
  const float interior = 0.08f + 0.06f * Fbm(uv.x() * 2, uv.y() * 2, 23 + salt, 3);
  const float fresnel = 0.25f + 0.5f * static_cast<float>(std::pow(1 - std::abs(view.dot(n)), 3));
  return Vector3f(interior, interior * 1.1f, interior * 1.25f) * (1 - fresnel) + sky * fresnel;
}

Vector3f Ground(const Eigen::Vector2d& uv, int salt) {
  const float n = Fbm(uv.x() * 0.8, uv.y() * 0.8, 29 + salt, 4);
  const float fine = ValueNoise(uv.x() * 25, uv.y() * 25, 31 + salt);
  const float v = 0.3f + 0.15f * n + 0.1f * fine;
  // Paving joints every 1.2 m.
  const double jx = uv.x() / 1.2 - std::floor(uv.x() / 1.2),
               jy = uv.y() / 1.2 - std::floor(uv.y() / 1.2);
  const float joint = (jx < 0.012 || jy < 0.012) ? 0.6f : 1.0f;
  return Vector3f(v, v * 0.97f, v * 0.9f) * joint;
}

}  // namespace

Vector3f ShadeSky(const Vector3d& dir, const SceneLight& light) {
  return Sky(dir) * light.exposure;
}

Vector3f ShadeSurface(SynthMaterial m, const Vector3d& p, const Vector3d& n, const Vector3d& view,
                      const SceneLight& light) {
  const Eigen::Vector2d uv = SurfaceUv(p, n);
  // Another building's surfaces: other noise streams (a salt of 0 is every site before issue 17).
  const int salt = 1000 * light.texture_salt;
  Vector3f albedo;
  switch (m) {
    case SynthMaterial::kBrick:
      albedo = Brick(uv, salt);
      break;
    case SynthMaterial::kConcrete:
      albedo = Concrete(uv, salt);
      break;
    case SynthMaterial::kFrame:
      albedo = Frame(uv, salt);
      break;
    case SynthMaterial::kGlass:
      return Glass(p, n, view, salt) * light.exposure;
    case SynthMaterial::kGround:
      albedo = Ground(uv, salt);
      break;
    default:
      albedo = Vector3f(1, 0, 1);
  }
  return albedo * (Lighting(n, light.sun) * light.exposure);
}

}  // namespace plumbline
