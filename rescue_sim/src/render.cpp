// Column-based rendering of the colour and thermal cameras: walls from 2D ray casting, victims and fake evidence as
// upright elliptical sprites. Simple, but it has what the detectors look for: skin colour, face features, heat,
// motion between frames, and textured walls that give features to track.
#include <algorithm>
#include <array>
#include <cmath>

#include "rescue_sim/simulator.h"

namespace rescue_sim {
namespace {

struct Sprite {
  double x, y;            // m, map
  double z_center, w, h;  // m: centre height above ground, width, height
  uint8_t bgr[3];
  bool face;
  double temperature;  // deg C
  double dist = 0.0;
};

uint8_t thermalValue(double celsius) {  // 10..50 deg C -> 0..255
  return static_cast<uint8_t>(std::max(0.0, std::min(255.0, (celsius - 10.0) * 255.0 / 40.0)));
}

}  // namespace

static std::vector<Sprite> sprites(const Scenario& s, double t) {
  std::vector<Sprite> out;
  for (const VictimSpec& v : s.victims) {
    Sprite sp{v.x, v.y, 0.35, 0.45, 0.55, {40, 60, 160}, v.face, v.temperature};
    if (v.skin) {
      sp.bgr[0] = 120;
      sp.bgr[1] = 165;
      sp.bgr[2] = 225;
    }
    if (v.motion) sp.x += 0.08 * std::sin(2.0 * M_PI * 0.7 * t + v.id);  // waving
    out.push_back(sp);
  }
  for (const FakeSpec& f : s.fakes) {
    Sprite sp{f.x, f.y, 0.3, 0.4, 0.4, {90, 90, 90}, false, 20.0};
    if (f.type == FakeSpec::HEAT) {
      sp.temperature = f.temperature;
      sp.bgr[0] = 40;
      sp.bgr[1] = 40;
      sp.bgr[2] = 40;
    }
    if (f.type == FakeSpec::FACE) {
      sp.face = true;
      sp.bgr[0] = 120;
      sp.bgr[1] = 165;
      sp.bgr[2] = 225;
      sp.z_center = 1.2;
    }
    if (f.type == FakeSpec::MOTION) {
      sp.x += 0.15 * std::sin(2.0 * M_PI * 0.5 * t);
      sp.bgr[0] = 30;
      sp.bgr[1] = 120;
      sp.bgr[2] = 30;
    }
    out.push_back(sp);
  }
  return out;
}

// Shared projection: for each column the wall distance; sprites drawn back to front where nearer than the wall.
template <typename WallFn, typename SpriteFn>
static void renderColumns(const Simulator& sim, size_t agent, int width, int height, WallFn wall, SpriteFn sprite) {
  const CameraOptions& c = sim.scenario().camera;
  const Pose3D& p = sim.agentTruth(agent).pose;
  const double cx = 0.5 * width, cy = 0.5 * height, f = cx / std::tan(0.5 * c.fov);
  const double cam_x = p.x + 0.15 * std::cos(p.yaw), cam_y = p.y + 0.15 * std::sin(p.yaw);
  std::vector<double> depth(width);
  for (int u = 0; u < width; ++u) {
    const double a = std::atan((cx - (u + 0.5)) / f);
    const double r = sim.map().raycast(cam_x, cam_y, p.yaw + a, c.max_range);
    const double perp = std::max(0.05, r * std::cos(a));
    depth[u] = perp;
    const double hx = cam_x + r * std::cos(p.yaw + a), hy = cam_y + r * std::sin(p.yaw + a);
    const int top = static_cast<int>(cy - f * (c.wall_height - c.height) / perp);
    const int bottom = static_cast<int>(cy + f * c.height / perp);
    for (int v = 0; v < height; ++v)
      wall(u, v, v >= top && v <= bottom && r < c.max_range, v < top, hx, hy, perp, top, bottom);
  }
  std::vector<Sprite> sp = sprites(sim.scenario(), sim.elapsed());
  for (Sprite& s : sp) s.dist = std::hypot(s.x - cam_x, s.y - cam_y);
  std::sort(sp.begin(), sp.end(), [](const Sprite& a, const Sprite& b) { return a.dist > b.dist; });
  for (const Sprite& s : sp) {
    const double dx = s.x - cam_x, dy = s.y - cam_y;
    const double fwd = dx * std::cos(p.yaw) + dy * std::sin(p.yaw), left = -dx * std::sin(p.yaw) + dy * std::cos(p.yaw);
    if (fwd < 0.2 || fwd > c.max_range) continue;
    const double uc = cx - f * left / fwd, vc = cy - f * (s.z_center - c.height) / fwd;
    const double ru = 0.5 * f * s.w / fwd, rv = 0.5 * f * s.h / fwd;
    for (int u = std::max(0, int(uc - ru)); u < std::min(width, int(uc + ru) + 1); ++u) {
      if (depth[u] < fwd) continue;  // behind a wall
      for (int v = std::max(0, int(vc - rv)); v < std::min(height, int(vc + rv) + 1); ++v) {
        const double nu = (u - uc) / ru, nv = (v - vc) / rv;
        if (nu * nu + nv * nv > 1.0) continue;
        sprite(u, v, s, nu, nv);
      }
    }
  }
}

static ImageOut blankImage(const std::string& agent, const char* camera, double stamp, int width, int height,
                           int channels) {
  ImageOut img;
  img.agent = agent;
  img.camera = camera;
  img.stamp = stamp;
  img.width = width;
  img.height = height;
  img.channels = channels;
  img.data.assign(static_cast<size_t>(width) * height * channels, 0);
  return img;
}

ImageOut Simulator::renderColor(size_t agent) const {
  ImageOut img = blankImage(agentSpec(agent).name, "camera_color", time(), scenario_.camera.color_width,
                            scenario_.camera.color_height, 3);
  auto px = [&](int u, int v) { return &img.data[(static_cast<size_t>(v) * img.width + u) * 3]; };
  renderColumns(
      *this, agent, img.width, img.height,
      [&](int u, int v, bool is_wall, bool above, double hx, double hy, double perp, int top, int bottom) {
        uint8_t* q = px(u, v);
        if (is_wall) {
          // Brick texture: rows of 0.25 m, bricks 0.5 m long, every other row offset; darker with distance.
          const double zh = bottom > top ? scenario_.camera.wall_height * double(bottom - v) / (bottom - top) : 0.0;
          const int row = static_cast<int>(zh * 4.0);
          const double along = std::abs(hx + hy) + (row & 1) * 0.25;
          const bool mortar = zh - row * 0.25 < 0.03 || along - 0.5 * std::floor(along * 2.0) < 0.03;
          const double shade = std::max(0.35, 1.0 - perp / 10.0);
          const uint8_t base[3] = {mortar ? uint8_t(170) : uint8_t(60), mortar ? uint8_t(170) : uint8_t(80),
                                   mortar ? uint8_t(170) : uint8_t(150)};
          for (int k = 0; k < 3; ++k) q[k] = static_cast<uint8_t>(base[k] * shade);
        } else if (above) {
          q[0] = q[1] = q[2] = 200;  // ceiling / dust-grey sky
        } else {
          const uint8_t g = static_cast<uint8_t>(60 + 40 * (double(v) / img.height));  // floor, darker far away
          q[0] = g;
          q[1] = static_cast<uint8_t>(g + 10);
          q[2] = static_cast<uint8_t>(g + 20);
        }
      },
      [&](int u, int v, const Sprite& s, double nu, double nv) {
        uint8_t* q = px(u, v);
        for (int k = 0; k < 3; ++k) q[k] = s.bgr[k];
        if (s.face) {
          const bool eye = (std::pow((nu + 0.35) / 0.15, 2) + std::pow((nv + 0.25) / 0.12, 2) < 1.0) ||
                           (std::pow((nu - 0.35) / 0.15, 2) + std::pow((nv + 0.25) / 0.12, 2) < 1.0);
          const bool mouth = std::abs(nu) < 0.35 && std::abs(nv - 0.4) < 0.07;
          if (eye || mouth) {
            q[0] = 30;
            q[1] = 30;
            q[2] = 50;
          }
        }
      });
  return img;
}

ImageOut Simulator::renderThermal(size_t agent) const {
  ImageOut img = blankImage(agentSpec(agent).name, "camera_thermal", time(), scenario_.camera.thermal_width,
                            scenario_.camera.thermal_height, 1);
  renderColumns(
      *this, agent, img.width, img.height,
      [&](int u, int v, bool is_wall, bool above, double, double, double, int, int) {
        img.data[static_cast<size_t>(v) * img.width + u] = thermalValue(is_wall ? 20.0 : above ? 19.0 : 18.0);
      },
      [&](int u, int v, const Sprite& s, double nu, double nv) {
        // Warmest at the centre of the body, cooler at the edges (clothing).
        const double falloff = 1.0 - 0.25 * (nu * nu + nv * nv);
        img.data[static_cast<size_t>(v) * img.width + u] = thermalValue(20.0 + (s.temperature - 20.0) * falloff);
      });
  return img;
}

// Value noise: a hashed lattice, bilinearly interpolated; three octaves give blobs with corners that KLT can track.
static double lattice(int i, int j) {
  uint32_t h = static_cast<uint32_t>(i) * 374761393u + static_cast<uint32_t>(j) * 668265263u;
  h = (h ^ (h >> 13)) * 1274126177u;
  return ((h ^ (h >> 16)) & 0xffff) / 65535.0;
}
// One octave of value noise that keeps the corners of the lattice cell it was last asked about: neighbouring
// pixels mostly fall into the same cell, and the four hashes are then not computed again (the values are the same).
// std::floor without SSE4.1 is a library call; this is the same value for |x| < 2^52.
static inline double fastFloor(double x) {
  const double t = static_cast<double>(static_cast<int64_t>(x));
  return t > x ? t - 1.0 : t;
}
struct NoiseOctave {
  int i = 0, j = 0;
  bool valid = false;
  double a = 0, b = 0, c = 0, d = 0;
  double at(double x, double y) {
    const double fx = fastFloor(x), fy = fastFloor(y);
    const int ci = static_cast<int>(fx), cj = static_cast<int>(fy);
    if (!valid || ci != i || cj != j) {
      i = ci, j = cj, valid = true;
      a = lattice(ci, cj), b = lattice(ci + 1, cj), c = lattice(ci, cj + 1), d = lattice(ci + 1, cj + 1);
    }
    const double u = x - fx, v = y - fy;
    return (a * (1 - u) + b * u) * (1 - v) + (c * (1 - u) + d * u) * v;
  }
};
// Texture of floor and walls, 30..230.
struct Rubble {
  NoiseOctave o1, o2, o3;
  uint8_t at(double x, double y) {
    const double n = 0.45 * o1.at(x / 0.04, y / 0.04) + 0.3 * o2.at(x / 0.15 + 17.0, y / 0.15 - 5.0) +
                     0.25 * o3.at(x / 0.012 - 3.0, y / 0.012 + 11.0);
    return static_cast<uint8_t>(30.0 + 200.0 * std::min(1.0, std::max(0.0, 1.6 * (n - 0.5) + 0.5)));
  }
};

// The side camera's wall distances are cast per azimuth bin of 0.1 degree.
constexpr int kAzimuthBins = 3600;

// The bin k of the horizontal direction (x, y), k * 2 pi / bins <= its azimuth < (k + 1) * 2 pi / bins: the bin whose
// lower edge lies at or before the direction and whose upper edge after it (two cross products; the sign pattern
// holds for no other bin). Searched from the previous pixel's bin outwards, since neighbouring pixels look in
// neighbouring directions; atan2 only where that fails (the first pixel of a row).
static int azimuthBin(double x, double y, int hint) {
  static const std::vector<std::pair<double, double>> edges = [] {
    std::vector<std::pair<double, double>> e(kAzimuthBins + 1);
    for (int k = 0; k <= kAzimuthBins; ++k)
      e[k] = {std::cos(k * 2.0 * M_PI / kAzimuthBins), std::sin(k * 2.0 * M_PI / kAzimuthBins)};
    return e;
  }();
  auto inBin = [&](int k) {
    const auto& lo = edges[k];
    const auto& hi = edges[k + 1];
    return lo.first * y - lo.second * x >= 0.0 && hi.first * y - hi.second * x < 0.0;
  };
  for (int step = 0; step <= 8; ++step) {
    const int up = (hint + step) % kAzimuthBins, down = ((hint - step) % kAzimuthBins + kAzimuthBins) % kAzimuthBins;
    if (inBin(up)) return up;
    if (inBin(down)) return down;
  }
  double a = std::atan2(y, x);
  a -= 2.0 * M_PI * std::floor(a / (2.0 * M_PI));
  return std::min(kAzimuthBins - 1, static_cast<int>(a / (2.0 * M_PI) * kAzimuthBins));
}

ImageOut Simulator::renderSide(size_t agent) const {
  const CameraOptions& c = scenario_.camera;
  ImageOut img = blankImage(agentSpec(agent).name, "camera_side", time(), c.side_width, c.side_height, 1);
  const Pose3D& p = agentTruth(agent).pose;
  const double pc = c.side_pitch;
  const double cx = 0.5 * img.width, cy = 0.5 * img.height, f = cx / std::tan(0.5 * c.side_fov);
  // Body attitude R = Rz(yaw) Ry(pitch) Rx(roll) (pitch > 0 nose down, roll > 0 left side up), so climbing and
  // flipper motion rotate the image as on the real robot. The floor is the plane through the robot's ground point:
  // exact on level ground and on a uniform ramp (where only the transitions rotate the view).
  const double cyw = std::cos(p.yaw), syw = std::sin(p.yaw), cp = std::cos(p.pitch), sp = std::sin(p.pitch),
               cr = std::cos(p.roll), sr = std::sin(p.roll);
  const double R[3][3] = {{cyw * cp, cyw * sp * sr - syw * cr, cyw * sp * cr + syw * sr},
                          {syw * cp, syw * sp * sr + cyw * cr, syw * sp * cr - cyw * sr},
                          {-sp, cp * sr, cp * cr}};
  auto toMap = [&](double bx, double by, double bz, double* out) {
    for (int i = 0; i < 3; ++i) out[i] = R[i][0] * bx + R[i][1] * by + R[i][2] * bz;
  };
  // Camera axes in the body frame: optical axis to the left (+y) and down, image right = forward, image down.
  double fwd[3], right[3], down[3], mount[3];
  toMap(0.0, std::cos(pc), -std::sin(pc), fwd);
  toMap(1.0, 0.0, 0.0, right);
  toMap(0.0, -std::sin(pc), -std::cos(pc), down);
  toMap(0.0, 0.0, c.side_mount_height, mount);
  const double h = std::max(0.05, mount[2]);  // camera height above the floor plane
  const double camx = p.x + mount[0], camy = p.y + mount[1];
  // Wall distances per azimuth bin, cached: the ray casts dominate otherwise.
  std::vector<double> wall_cache(kAzimuthBins, -1.0);
  auto wallRange = [&](int k) {
    if (wall_cache[k] < 0.0)
      wall_cache[k] = map_.raycast(camx, camy, (k + 0.5) * 2.0 * M_PI / kAzimuthBins, c.max_range);
    return wall_cache[k];
  };
  int bin = 0;         // azimuth bin of the previous pixel: the next one lies in it or next to it
  Rubble floor, wall;  // separate caches: floor and wall points lie in different places
  // Ray directions d = (fwd + xc right) + yc down: the bracket per column, the last term per row.
  std::vector<std::array<double, 3>> column(img.width);
  for (int u = 0; u < img.width; ++u) {
    const double xc = (u + 0.5 - cx) / f;
    for (int k = 0; k < 3; ++k) column[u][k] = fwd[k] + xc * right[k];
  }
  for (int v = 0; v < img.height; ++v) {
    const double yc = (v + 0.5 - cy) / f;
    const double row[3] = {yc * down[0], yc * down[1], yc * down[2]};
    for (int u = 0; u < img.width; ++u) {
      const double d[3] = {column[u][0] + row[0], column[u][1] + row[1], column[u][2] + row[2]};
      const double nh = std::sqrt(d[0] * d[0] + d[1] * d[1]);
      const double t_floor = d[2] < 0.0 ? h / -d[2] : 1e9;
      double t_wall = 1e9;
      if (nh > 1e-9) {
        bin = azimuthBin(d[0], d[1], bin);
        t_wall = wallRange(bin) / nh;
      }
      uint8_t g = 200;  // ceiling / sky
      if (t_floor < t_wall) {
        g = floor.at(camx + t_floor * d[0], camy + t_floor * d[1]);
      } else if (t_wall < 1e8) {
        const double z = h + t_wall * d[2];
        const double hx = camx + t_wall * d[0], hy = camy + t_wall * d[1];
        if (z <= c.wall_height) g = static_cast<uint8_t>(0.8 * wall.at(hx + hy + 101.0, z));
      }
      img.data[static_cast<size_t>(v) * img.width + u] = g;
    }
  }
  return img;
}

}  // namespace rescue_sim
