// Column-based rendering of the colour and thermal cameras: walls from 2D ray casting, victims and fake evidence as
// billboards facing the camera (people sitting or lying, with photographed faces, skin, clothing, rubble in front;
// radiators, posters, curtains, blankets, power supplies, wood, cups), then blur and sensor noise. It has what the
// detectors look for: skin colour, real faces, heat, motion between frames, and textured walls to track.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>

#include "rescue_sim/simulator.h"

namespace rescue_sim {
namespace {

uint8_t thermalValue(double celsius) {  // 10..50 deg C -> 0..255
  return static_cast<uint8_t>(std::max(0.0, std::min(255.0, (celsius - 10.0) * 255.0 / 40.0)));
}

// Photographs the victims and fakes are textured with (textures/SOURCE.md), loaded once per directory.
struct Textures {
  std::vector<cv::Mat> faces;  // BGR, square
  cv::Mat coffee;              // BGR
};
const Textures& texturesIn(const std::string& configured) {
  static std::mutex mutex;
  static std::map<std::string, Textures> cache;
  const std::string dir = configured.empty() ? std::string(RESCUE_SIM_TEXTURE_DIR) : configured;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(dir);
  if (it != cache.end()) return it->second;
  Textures t;
  std::vector<cv::String> files;
  cv::glob(dir + "/faces/*.png", files, false);
  std::sort(files.begin(), files.end());
  for (const cv::String& f : files) {
    cv::Mat m = cv::imread(f, cv::IMREAD_COLOR);
    if (!m.empty()) t.faces.push_back(m);
  }
  t.coffee = cv::imread(dir + "/coffee.png", cv::IMREAD_COLOR);
  return cache.emplace(dir, t).first->second;
}

uint32_t hash3(uint32_t a, uint32_t b, uint32_t c) {
  uint32_t h = a * 374761393u + b * 668265263u + c * 2246822519u;
  h = (h ^ (h >> 13)) * 1274126177u;
  return h ^ (h >> 16);
}
double hashUnit(uint32_t a, uint32_t b, uint32_t c) { return (hash3(a, b, c) & 0xffffff) / double(0xffffff); }

// What a sprite shows at one point of its plane: colour, temperature, truth label (LABEL_*).
struct Shade {
  bool hit = false;
  uint8_t bgr[3] = {0, 0, 0};
  double celsius = 20.0;
  uint8_t label = LABEL_BACKGROUND;
};

struct Sprite {
  double x, y;             // m, map
  double z_center, w, h;   // m: centre height above ground, extent across and up (before the roll)
  double angle = 0.0;      // rad, roll in the image plane
  double occlusion = 0.0;  // share of the lower extent behind rubble
  const VictimSpec* victim = nullptr;
  const FakeSpec* fake = nullptr;
  double t = 0.0;  // s, for the motion
  double dist = 0.0;
};

void setColor(Shade* s, int b, int g, int r) {
  s->bgr[0] = static_cast<uint8_t>(std::max(0, std::min(255, b)));
  s->bgr[1] = static_cast<uint8_t>(std::max(0, std::min(255, g)));
  s->bgr[2] = static_cast<uint8_t>(std::max(0, std::min(255, r)));
}

bool inEllipse(double x, double y, double cx, double cy, double ax, double ay) {
  const double u = (x - cx) / ax, v = (y - cy) / ay;
  return u * u + v * v <= 1.0;
}

// Texture lookup: (u, v) in [0, 1]^2, nearest pixel.
void sample(const cv::Mat& tex, double u, double v, Shade* s) {
  const int c = std::max(0, std::min(tex.cols - 1, static_cast<int>(u * tex.cols)));
  const int r = std::max(0, std::min(tex.rows - 1, static_cast<int>(v * tex.rows)));
  const cv::Vec3b p = tex.at<cv::Vec3b>(r, c);
  setColor(s, p[0], p[1], p[2]);
}

// A person sitting (upright) or lying, in the sprite frame (m, x right, y up, origin at the centre): head with a
// photographed face, torso, arms and hands, legs. Skin where the spec says skin is visible; the waving hand moves.
Shade shadeVictim(const VictimSpec& v, const Textures& tex, double x, double y, double t) {
  Shade s;
  const uint32_t id = v.id;
  const int tone = static_cast<int>(hash3(id, 1, 2) % 3);  // skin tones under indoor light
  static const int skin_bgr[3][3] = {{120, 160, 220}, {95, 135, 190}, {70, 100, 150}};
  static const int cloth_bgr[5][3] = {{60, 60, 160}, {140, 90, 40}, {50, 110, 60}, {150, 150, 150}, {40, 40, 40}};
  const int* cloth = cloth_bgr[hash3(id, 3, 4) % 5];
  const int* trousers = cloth_bgr[hash3(id, 5, 6) % 5];
  const double wave = v.motion ? 0.09 * std::sin(2.0 * M_PI * 0.7 * t + id) : 0.0;
  const double body = v.temperature, cloth_t = 20.0 + 0.55 * (v.temperature - 20.0);
  auto skin = [&](double temperature) {
    setColor(&s, skin_bgr[tone][0], skin_bgr[tone][1], skin_bgr[tone][2]);
    s.celsius = temperature;
  };
  auto clothing = [&](const int* c, double fold) {
    const double shade = 0.85 + 0.15 * std::sin(40.0 * x + 13.0 * y + fold);
    setColor(&s, int(c[0] * shade), int(c[1] * shade), int(c[2] * shade));
    s.celsius = cloth_t;
  };
  s.hit = true;
  s.label = LABEL_HUMAN;
  if (inEllipse(x, y, 0.0, 0.42, 0.12, 0.13)) {  // head
    if (v.face && !tex.faces.empty()) {
      sample(tex.faces[id % tex.faces.size()], (x + 0.12) / 0.24, (0.55 - y) / 0.26, &s);
      s.celsius = body;
    } else {
      setColor(&s, 30, 40, 60);  // hair, hood or dust: the face turned away, still warm
      s.celsius = body - 2.0;
    }
  } else if (inEllipse(x, y, 0.27, -0.2 + wave, 0.06, 0.07) || inEllipse(x, y, -0.27, -0.2, 0.06, 0.07)) {
    if (v.skin)
      skin(body - 1.5);  // hands
    else
      clothing(cloth, 1.0);
  } else if (inEllipse(x, y, 0.25, 0.05 + 0.5 * wave, 0.07, 0.25) || inEllipse(x, y, -0.25, 0.05, 0.07, 0.25)) {
    if (v.skin && hash3(id, 7, 8) % 2)
      skin(body - 2.0);  // bare arms
    else
      clothing(cloth, 2.0);
  } else if (inEllipse(x, y, 0.0, 0.22, 0.05, 0.06)) {
    if (v.skin)
      skin(body - 1.0);  // neck
    else
      clothing(cloth, 0.5);
  } else if (inEllipse(x, y, 0.0, 0.02, 0.2, 0.26)) {
    clothing(cloth, 0.0);
  } else if (inEllipse(x, y, 0.1, -0.36, 0.09, 0.2) || inEllipse(x, y, -0.1, -0.36, 0.09, 0.2)) {
    clothing(trousers, 3.0);
    s.celsius = 20.0 + 0.45 * (body - 20.0);
  } else {
    s.hit = false;
  }
  return s;
}

Shade shadeFake(const FakeSpec& f, size_t index, const Textures& tex, double x, double y, double w, double h) {
  Shade s;
  if (std::abs(x) > 0.5 * w || std::abs(y) > 0.5 * h) return s;
  s.hit = true;
  s.label = LABEL_FAKE;
  s.celsius = f.temperature >= 0.0 ? f.temperature : defaultFakeTemperature(f.type);
  const double u = x / w + 0.5, v = 0.5 - y / h;
  switch (f.type) {
    case FakeSpec::HEAT: {  // radiator: white ribs, warmest in the middle
      const bool gap = std::fmod(x + 10.0, 0.06) < 0.012;
      setColor(&s, gap ? 150 : 215, gap ? 150 : 215, gap ? 150 : 220);
      s.celsius = 20.0 + (s.celsius - 20.0) * (gap ? 0.7 : 1.0);
      break;
    }
    case FakeSpec::FACE:  // printed portrait on a white sheet
      if (!tex.faces.empty() && u > 0.1 && u < 0.9 && v > 0.1 && v < 0.75) {
        sample(tex.faces[(index + 1) % tex.faces.size()], (u - 0.1) / 0.8, (v - 0.1) / 0.65, &s);
      } else {
        setColor(&s, 235, 235, 235);
      }
      break;
    case FakeSpec::MOTION: {  // curtain: folds in a colour of its own
      static const int c[3][3] = {{50, 120, 40}, {40, 40, 150}, {150, 60, 60}};
      const int* k = c[index % 3];
      const double fold = 0.7 + 0.3 * std::sin(60.0 * x);
      setColor(&s, int(k[0] * fold), int(k[1] * fold), int(k[2] * fold));
      break;
    }
    case FakeSpec::BLANKET: {  // gold rescue blanket, crumpled
      const double c = 0.75 + 0.25 * std::sin(37.0 * x + 23.0 * y) * std::sin(19.0 * x - 41.0 * y);
      setColor(&s, int(60 * c), int(170 * c), int(215 * c));
      s.celsius -= 3.0 * (1.0 - c);
      break;
    }
    case FakeSpec::POWER_SUPPLY: setColor(&s, 25, 25, 28); break;
    case FakeSpec::WOOD: {  // a plank in skin tones: the colour segmenter's classic false positive
      const double grain = 0.9 + 0.1 * std::sin(90.0 * y + 6.0 * std::sin(7.0 * x));
      setColor(&s, int(110 * grain), int(155 * grain), int(210 * grain));
      break;
    }
    case FakeSpec::CUP:
      if (!tex.coffee.empty())
        sample(tex.coffee, u, v, &s);
      else
        setColor(&s, 40, 70, 110);
      break;
  }
  return s;
}

}  // namespace

static std::vector<Sprite> sprites(const Scenario& s, double t) {
  std::vector<Sprite> out;
  for (const VictimSpec& v : s.victims) {
    Sprite sp;
    sp.x = v.x, sp.y = v.y, sp.w = 0.7, sp.h = 1.1;
    sp.angle = v.angle;
    sp.z_center = std::abs(std::sin(v.angle)) > 0.5 ? 0.3 : 0.55;  // lying on the floor or sitting
    sp.occlusion = v.occlusion;
    sp.victim = &v;
    sp.t = t;
    if (v.motion) sp.x += 0.02 * std::sin(2.0 * M_PI * 0.3 * t + v.id);  // sways a little
    out.push_back(sp);
  }
  for (const FakeSpec& f : s.fakes) {
    Sprite sp;
    sp.x = f.x, sp.y = f.y, sp.angle = f.angle, sp.fake = &f, sp.t = t;
    switch (f.type) {
      case FakeSpec::HEAT: sp.w = 0.8, sp.h = 0.5, sp.z_center = 0.4; break;
      case FakeSpec::FACE: sp.w = 0.32, sp.h = 0.45, sp.z_center = 1.2; break;
      case FakeSpec::MOTION:
        sp.w = 0.6, sp.h = 1.2, sp.z_center = 0.8;
        sp.x += 0.15 * std::sin(2.0 * M_PI * 0.5 * t);
        break;
      case FakeSpec::BLANKET: sp.w = 1.2, sp.h = 0.5, sp.z_center = 0.25; break;
      case FakeSpec::POWER_SUPPLY: sp.w = 0.16, sp.h = 0.07, sp.z_center = 0.05; break;
      case FakeSpec::WOOD: sp.w = 0.9, sp.h = 0.25, sp.z_center = 0.3; break;
      case FakeSpec::CUP: sp.w = 0.12, sp.h = 0.09, sp.z_center = 0.5; break;
    }
    out.push_back(sp);
  }
  return out;
}

// Shared projection: for each column the wall distance; sprites drawn back to front where nearer than the wall.
template <typename WallFn, typename SpriteFn>
static void renderColumns(const Simulator& sim, size_t agent, const Mount& mount, int width, int height, WallFn wall,
                          SpriteFn sprite) {
  const CameraOptions& c = sim.scenario().camera;
  const Pose3D& body = sim.agentTruth(agent).pose;
  // 2.5D: the camera at its mount (x, y, height above the floor, heading; level, as applyDescription ensures).
  Pose3D p = body;
  p.yaw = body.yaw + mount.yaw;
  const double ch = mount.z;
  const double cx = 0.5 * width, cy = 0.5 * height, f = cx / std::tan(0.5 * c.fov);
  const double cam_x = body.x + mount.x * std::cos(body.yaw) - mount.y * std::sin(body.yaw),
               cam_y = body.y + mount.x * std::sin(body.yaw) + mount.y * std::cos(body.yaw);
  std::vector<double> depth(width);
  for (int u = 0; u < width; ++u) {
    const double a = std::atan((cx - (u + 0.5)) / f);
    const double r = sim.map().raycast(cam_x, cam_y, p.yaw + a, c.max_range);
    const double perp = std::max(0.05, r * std::cos(a));
    depth[u] = perp;
    const double hx = cam_x + r * std::cos(p.yaw + a), hy = cam_y + r * std::sin(p.yaw + a);
    const int top = static_cast<int>(cy - f * (c.wall_height - ch) / perp);
    const int bottom = static_cast<int>(cy + f * ch / perp);
    for (int v = 0; v < height; ++v)
      wall(u, v, v >= top && v <= bottom && r < c.max_range, v < top, hx, hy, perp, top, bottom);
  }
  const Textures& tex = texturesIn(c.texture_dir);
  std::vector<Sprite> sp = sprites(sim.scenario(), sim.elapsed());
  for (Sprite& s : sp) s.dist = std::hypot(s.x - cam_x, s.y - cam_y);
  std::sort(sp.begin(), sp.end(), [](const Sprite& a, const Sprite& b) { return a.dist > b.dist; });
  for (const Sprite& s : sp) {
    const double dx = s.x - cam_x, dy = s.y - cam_y;
    const double fwd = dx * std::cos(p.yaw) + dy * std::sin(p.yaw), left = -dx * std::sin(p.yaw) + dy * std::cos(p.yaw);
    if (fwd < 0.2 || fwd > c.max_range) continue;
    const double scale = f / fwd;  // px per m in the sprite's plane
    const double uc = cx - scale * left, vc = cy - scale * (s.z_center - ch);
    const double ca = std::cos(s.angle), sa = std::sin(s.angle);
    const double half_w = 0.5 * (std::abs(ca) * s.w + std::abs(sa) * s.h),
                 half_h = 0.5 * (std::abs(sa) * s.w + std::abs(ca) * s.h);
    const double rubble_top = -half_h + 2.0 * half_h * s.occlusion;  // m, in the plane, from the centre upwards
    const size_t fake_index = s.fake ? static_cast<size_t>(s.fake - sim.scenario().fakes.data()) : 0;
    for (int u = std::max(0, int(uc - scale * half_w)); u < std::min(width, int(uc + scale * half_w) + 1); ++u) {
      if (depth[u] < fwd) continue;  // behind a wall
      for (int v = std::max(0, int(vc - scale * half_h)); v < std::min(height, int(vc + scale * half_h) + 1); ++v) {
        const double lx = (u + 0.5 - uc) / scale, ly = (vc - v - 0.5) / scale;
        Shade sh;
        if (ly < rubble_top && std::abs(lx) <= half_w) {
          // Rubble in front of the victim: grey slabs, room temperature.
          const uint8_t g = static_cast<uint8_t>(90 + 60 * hashUnit(int((lx + 9) * 12), int((ly + 9) * 12), 7));
          sh.hit = true;
          sh.bgr[0] = sh.bgr[1] = sh.bgr[2] = g;
        } else {
          // Into the sprite's frame: undo the roll.
          const double sx = ca * lx + sa * ly, sy = -sa * lx + ca * ly;
          sh = s.victim ? shadeVictim(*s.victim, tex, sx, sy, s.t)
                        : shadeFake(*s.fake, fake_index, tex, sx, sy, s.w, s.h);
        }
        if (sh.hit) sprite(u, v, sh);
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

// Optics and sensor: a Gaussian blur and noise, the same for the same frame (hash of pixel and time).
static void degrade(ImageOut* img, double blur, double noise, uint32_t frame) {
  cv::Mat m(img->height, img->width, img->channels == 3 ? CV_8UC3 : CV_8UC1, img->data.data());
  if (blur > 0.0) cv::GaussianBlur(m, m, cv::Size(0, 0), blur);
  if (noise <= 0.0) return;
  for (size_t k = 0; k < img->data.size(); ++k) {
    // Sum of two uniforms: a triangular distribution with the requested standard deviation (sqrt(6) sigma wide).
    const double n =
        (hashUnit(static_cast<uint32_t>(k), frame, 1) + hashUnit(static_cast<uint32_t>(k), frame, 2) - 1.0) * noise *
        std::sqrt(6.0);
    img->data[k] = static_cast<uint8_t>(std::max(0.0, std::min(255.0, img->data[k] + n)));
  }
}

ImageOut Simulator::renderColor(size_t agent, std::vector<uint8_t>* labels) const {
  ImageOut img = blankImage(agentSpec(agent).name, "camera_color", time(), scenario_.camera.color_width,
                            scenario_.camera.color_height, 3);
  if (labels) labels->assign(static_cast<size_t>(img.width) * img.height, LABEL_BACKGROUND);
  auto px = [&](int u, int v) { return &img.data[(static_cast<size_t>(v) * img.width + u) * 3]; };
  renderColumns(
      *this, agent, agentSpec(agent).camera_color, img.width, img.height,
      [&](int u, int v, bool is_wall, bool above, double hx, double hy, double perp, int top, int bottom) {
        uint8_t* q = px(u, v);
        if (is_wall) {
          // Brick texture: rows of 0.25 m, bricks 0.5 m long, every other row offset; darker with distance.
          const double zh = bottom > top ? scenario_.camera.wall_height * double(bottom - v) / (bottom - top) : 0.0;
          const int row = static_cast<int>(zh * 4.0);
          const double along = std::abs(hx + hy) + (row & 1) * 0.25;
          const bool mortar = zh - row * 0.25 < 0.03 || along - 0.5 * std::floor(along * 2.0) < 0.03;
          const double shade = std::max(0.35, 1.0 - perp / 10.0);
          // Dusty, desaturated brick (BGR): close up a few bricks fall into the skin class, as real brick does.
          const uint8_t base[3] = {mortar ? uint8_t(170) : uint8_t(80), mortar ? uint8_t(170) : uint8_t(90),
                                   mortar ? uint8_t(170) : uint8_t(130)};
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
      [&](int u, int v, const Shade& s) {
        uint8_t* q = px(u, v);
        for (int k = 0; k < 3; ++k) q[k] = s.bgr[k];
        if (labels) (*labels)[static_cast<size_t>(v) * img.width + u] = s.label;
      });
  degrade(&img, scenario_.camera.blur, scenario_.camera.color_noise, static_cast<uint32_t>(elapsed() * 1000.0) * 2u);
  return img;
}

ImageOut Simulator::renderThermal(size_t agent, std::vector<uint8_t>* labels) const {
  ImageOut img = blankImage(agentSpec(agent).name, "camera_thermal", time(), scenario_.camera.thermal_width,
                            scenario_.camera.thermal_height, 1);
  if (labels) labels->assign(static_cast<size_t>(img.width) * img.height, LABEL_BACKGROUND);
  renderColumns(
      *this, agent, agentSpec(agent).camera_thermal, img.width, img.height,
      [&](int u, int v, bool is_wall, bool above, double, double, double, int, int) {
        img.data[static_cast<size_t>(v) * img.width + u] = thermalValue(is_wall ? 20.0 : above ? 19.0 : 18.0);
      },
      [&](int u, int v, const Shade& s) {
        img.data[static_cast<size_t>(v) * img.width + u] = thermalValue(s.celsius);
        if (labels) (*labels)[static_cast<size_t>(v) * img.width + u] = s.label;
      });
  degrade(&img, scenario_.camera.blur * 1.5, scenario_.camera.thermal_noise,
          static_cast<uint32_t>(elapsed() * 1000.0) * 2u + 1u);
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
  const Mount& m = agentSpec(agent).camera_side;
  const double cx = 0.5 * img.width, cy = 0.5 * img.height, f = cx / std::tan(0.5 * c.side_fov);
  // Body attitude R = Rz(yaw) Ry(pitch) Rx(roll) (pitch > 0 nose down, roll > 0 left side up), so climbing and
  // flipper motion rotate the image as on the real robot. The floor is the plane through the robot's ground point:
  // exact on level ground and on a uniform ramp (where only the transitions rotate the view).
  double R[3][3];
  rotationMatrix(p, R);
  auto toMap = [&](double bx, double by, double bz, double* out) {
    for (int i = 0; i < 3; ++i) out[i] = R[i][0] * bx + R[i][1] * by + R[i][2] * bz;
  };
  // Camera axes in the body frame from its mount M = Rz(yaw) Ry(pitch) Rx(roll) (body convention, x along the
  // optical axis): optical axis M x, image right M (-y), image down M (-z). The nominal mount looks left (+y) and
  // down, image right = forward.
  Pose3D mount_attitude;
  mount_attitude.yaw = m.yaw, mount_attitude.pitch = m.pitch, mount_attitude.roll = m.roll;
  double M[3][3];
  rotationMatrix(mount_attitude, M);
  double fwd[3], right[3], down[3], mount[3];
  toMap(M[0][0], M[1][0], M[2][0], fwd);
  toMap(-M[0][1], -M[1][1], -M[2][1], right);
  toMap(-M[0][2], -M[1][2], -M[2][2], down);
  toMap(m.x, m.y, m.z, mount);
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
