#include "sim/camera_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tandem::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity_mps2 = 9.80665;  // deep-water waves: phase speed sqrt(g * wavelength / 2 pi)

// The detail texture: fractal value noise over a tile of kDetailSize^2
// texels, octaves from kDetailBaseCells lattice cells across the tile (one
// cell is one "feature" of the *_feature_m settings) down to
// 2^-(kDetailOctaves - 1) feature, then equalised to a uniform distribution
// on [0, 1] (so the *_cover settings are shares of the area). It repeats
// every kDetailBaseCells features; the uses sample it at different scales and
// offsets.
constexpr int kDetailSize = 512;
constexpr int kDetailBaseCells = 8;
constexpr int kDetailOctaves = 5;
constexpr double kDetailOctaveGain = 0.55;  // amplitude ratio of successive octaves
constexpr float kDetailTexelsPerFeature = static_cast<float>(kDetailSize) / kDetailBaseCells;

// The wave texture: kWaveComponents sinusoids that tile kWaveSize^2 texels,
// about kWaveCyclesPerTile cycles across it (the dominant wavelength), with
// wavenumbers spread over kWaveBandOctaves octaves around that. Stored as
// the surface slope (x, y), scaled to unit RMS per component.
constexpr int kWaveSize = 256;
constexpr int kWaveCyclesPerTile = 8;
constexpr int kWaveComponents = 40;
constexpr double kWaveBandOctaves = 1.0;

// Independent streams drawn from the one seed.
enum Tag : std::uint64_t {
  kTagDetail = 1,
  kTagWave,
  kTagNoise,
  kTagExposure,
  kTagObstacle,
  kTagUseOffset,
  kTagGaussian,
};
// Uses of the detail texture; each gets its own (seeded) offset into it.
enum Use : int {
  kUseWaterBrightness,
  kUseWaterHue,
  kUseCloud,
  kUseStain,
  kUseSpeckle,
  kUseGrain,
  kUseVegetation,
  kUseGrass,
  kUseCount,
};

constexpr double kGlareNegligible = 1e-3;   // glints weaker than this (relative to the sun) are skipped
constexpr double kShadowBias_m = 1e-6;      // shadow rays start this far off the lit surface
constexpr int kCullMargin_px = 1;           // projected rectangles grow by this, against rounding
constexpr double kEdgeTieTolerance = 1e-9;  // edges within this (relative) of the longest tie; the first wins
constexpr float kFullScale = 255.0f;        // 8-bit output
constexpr float kNeutralTexture = 0.5f;     // the detail texture's mean: no modulation
// Sensor noise: each pixel's hash picks its three channels' values from a
// table of kNoiseTableSize standard normal draws (kNoiseIndexBits bits each).
constexpr int kNoiseIndexBits = 12;
constexpr std::size_t kNoiseTableSize = std::size_t{1} << kNoiseIndexBits;

// --- deterministic hashing (splitmix64) ---------------------------------------

std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
std::uint64_t hash(std::uint64_t a, std::uint64_t b) { return mix64(a ^ mix64(b)); }
std::uint64_t hash(std::uint64_t a, std::uint64_t b, std::uint64_t c) { return hash(hash(a, b), c); }
std::uint64_t hash(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
  return hash(hash(a, b, c), d);
}
// Uniform on [0, 1).
double unit_from(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }
// Approximately standard normal: the sum of four 16-bit uniforms, centred and scaled.
float gaussian_from(std::uint64_t h) {
  constexpr float kInv16 = 1.0f / 65536.0f;
  constexpr float kMean = 2.0f;             // of the sum of 4 uniforms on [0, 1)
  constexpr float kInvStddev = 1.7320508f;  // sqrt(12 / 4)
  float sum = 0.0f;
  for (int i = 0; i < 4; ++i) sum += (static_cast<float>((h >> (16 * i)) & 0xffffu) + 0.5f) * kInv16;
  return (sum - kMean) * kInvStddev;
}

// --- small maths -------------------------------------------------------------

inline float smoothstep(float edge0, float edge1, float x) {
  if (edge1 <= edge0) return x < edge0 ? 0.0f : 1.0f;
  const float t = std::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}
Eigen::Array3f to_array(const ColourRgb& c) {
  return Eigen::Array3f(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]));
}
// The camera-frame unit ray through image point (u, v).
double distance_to_edges(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d ab = polygon[i] - polygon[j];
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - polygon[j]).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (polygon[j] + t * ab - p).norm());
  }
  return best;
}

}  // namespace

// --- textures ----------------------------------------------------------------

namespace detail {

struct RendererTextures {
  std::vector<float> detail;                          // kDetailSize^2, row = y, column = x; uniform on [0, 1]
  std::vector<float> wave;                            // kWaveSize^2 * 2: slope (d/dx, d/dy) of the height, unit RMS
  std::array<Eigen::Vector2f, kUseCount> use_offset;  // in features
  std::vector<float> gaussian;                        // kNoiseTableSize standard normal draws, for the sensor noise

  // Bilinear, wrapping; x, y in features.
  float sample(float x_feat, float y_feat, int use) const {
    const float x = (x_feat + use_offset[use].x()) * kDetailTexelsPerFeature;
    const float y = (y_feat + use_offset[use].y()) * kDetailTexelsPerFeature;
    const float fx = std::floor(x), fy = std::floor(y);
    const float wx = x - fx, wy = y - fy;
    constexpr int kMask = kDetailSize - 1;
    const int x0 = static_cast<int>(static_cast<long long>(fx) & kMask);
    const int y0 = static_cast<int>(static_cast<long long>(fy) & kMask);
    const int x1 = (x0 + 1) & kMask, y1 = (y0 + 1) & kMask;
    const float* r0 = detail.data() + y0 * kDetailSize;
    const float* r1 = detail.data() + y1 * kDetailSize;
    const float top = r0[x0] + wx * (r0[x1] - r0[x0]);
    const float bot = r1[x0] + wx * (r1[x1] - r1[x0]);
    return top + wy * (bot - top);
  }
  // Bilinear, wrapping; x, y in texels. Writes the slope (d/dx, d/dy).
  void slope(float x, float y, float& sx, float& sy) const {
    const float fx = std::floor(x), fy = std::floor(y);
    const float wx = x - fx, wy = y - fy;
    constexpr int kMask = kWaveSize - 1;
    const int x0 = static_cast<int>(static_cast<long long>(fx) & kMask);
    const int y0 = static_cast<int>(static_cast<long long>(fy) & kMask);
    const int x1 = (x0 + 1) & kMask, y1 = (y0 + 1) & kMask;
    const float* r0 = wave.data() + 2 * y0 * kWaveSize;
    const float* r1 = wave.data() + 2 * y1 * kWaveSize;
    const float w00 = (1.0f - wx) * (1.0f - wy), w10 = wx * (1.0f - wy), w01 = (1.0f - wx) * wy, w11 = wx * wy;
    sx = w00 * r0[2 * x0] + w10 * r0[2 * x1] + w01 * r1[2 * x0] + w11 * r1[2 * x1];
    sy = w00 * r0[2 * x0 + 1] + w10 * r0[2 * x1 + 1] + w01 * r1[2 * x0 + 1] + w11 * r1[2 * x1 + 1];
  }
};

}  // namespace detail

namespace {

std::vector<float> build_detail_texture(std::uint64_t seed) {
  const std::size_t n = static_cast<std::size_t>(kDetailSize) * kDetailSize;
  std::vector<double> acc(n, 0.0);
  double amplitude = 1.0;
  for (int octave = 0; octave < kDetailOctaves; ++octave) {
    const int cells = kDetailBaseCells << octave;
    const double cells_per_texel = static_cast<double>(cells) / kDetailSize;
    std::vector<double> lattice(static_cast<std::size_t>(cells) * cells);
    for (std::size_t i = 0; i < lattice.size(); ++i)
      lattice[i] = unit_from(hash(seed, kTagDetail, static_cast<std::uint64_t>(octave), i));
    for (int y = 0; y < kDetailSize; ++y) {
      const double cy = y * cells_per_texel;
      const int y0 = static_cast<int>(cy), y1 = (y0 + 1) % cells;
      const double ty = cy - y0, sy = ty * ty * (3.0 - 2.0 * ty);
      for (int x = 0; x < kDetailSize; ++x) {
        const double cx = x * cells_per_texel;
        const int x0 = static_cast<int>(cx), x1 = (x0 + 1) % cells;
        const double tx = cx - x0, sx = tx * tx * (3.0 - 2.0 * tx);
        const double top = lattice[y0 * cells + x0] + sx * (lattice[y0 * cells + x1] - lattice[y0 * cells + x0]);
        const double bot = lattice[y1 * cells + x0] + sx * (lattice[y1 * cells + x1] - lattice[y1 * cells + x0]);
        acc[static_cast<std::size_t>(y) * kDetailSize + x] += amplitude * (top + sy * (bot - top));
      }
    }
    amplitude *= kDetailOctaveGain;
  }
  // Equalise: each texel's value becomes its rank, so the values are uniform on [0, 1].
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&acc](std::uint32_t a, std::uint32_t b) { return acc[a] < acc[b] || (acc[a] == acc[b] && a < b); });
  std::vector<float> texels(n);
  for (std::size_t rank = 0; rank < n; ++rank)
    texels[order[rank]] = static_cast<float>((static_cast<double>(rank) + 0.5) / static_cast<double>(n));
  return texels;
}

std::vector<float> build_wave_texture(std::uint64_t seed, const Appearance& a) {
  struct Component {
    double kx, ky, amplitude, phase;
  };
  std::vector<Component> components;
  for (int m = 0; m < kWaveComponents; ++m) {
    const auto u = [&](std::uint64_t j) { return unit_from(hash(seed, kTagWave, static_cast<std::uint64_t>(m), j)); };
    const double angle = a.wave_direction_rad + a.wave_spread_rad * (2.0 * u(0) - 1.0);
    const double cycles = kWaveCyclesPerTile * std::exp2(kWaveBandOctaves * (u(1) - 0.5));
    const double kx = std::round(cycles * std::cos(angle)), ky = std::round(cycles * std::sin(angle));
    const double k = std::hypot(kx, ky);
    if (k == 0.0) continue;
    components.push_back({kx, ky, 1.0 / k, 2.0 * kPi * u(2)});  // amplitude ~ 1/k: equal slope each
  }
  const std::size_t n = static_cast<std::size_t>(kWaveSize) * kWaveSize;
  std::vector<double> slope(2 * n, 0.0);
  const double w = 2.0 * kPi / kWaveSize;
  for (int y = 0; y < kWaveSize; ++y) {
    for (int x = 0; x < kWaveSize; ++x) {
      double sx = 0.0, sy = 0.0;
      for (const auto& c : components) {
        const double s = std::sin(w * (c.kx * x + c.ky * y) + c.phase);  // height: amplitude * cos(...)
        sx -= c.amplitude * w * c.kx * s;
        sy -= c.amplitude * w * c.ky * s;
      }
      slope[2 * (static_cast<std::size_t>(y) * kWaveSize + x)] = sx;
      slope[2 * (static_cast<std::size_t>(y) * kWaveSize + x) + 1] = sy;
    }
  }
  double sum2 = 0.0;
  for (double s : slope) sum2 += s * s;
  const double rms = std::sqrt(sum2 / static_cast<double>(slope.size()));
  std::vector<float> texels(slope.size(), 0.0f);
  if (rms > 0.0)
    for (std::size_t i = 0; i < slope.size(); ++i) texels[i] = static_cast<float>(slope[i] / rms);
  return texels;
}

// --- per frame ---------------------------------------------------------------

struct PrismLook {
  const Prism* prism = nullptr;
  ObstacleKind kind = ObstacleKind::kBlock;
  Eigen::Vector2d anchor_m = Eigen::Vector2d::Zero();     // texture frame: start of the longest edge,
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();        // along it,
  Eigen::Vector2d across = Eigen::Vector2d::UnitY();      // and across it (moves with a boat)
  Eigen::Array3f base = Eigen::Array3f::Zero();           // albedo from colour_rgb, jittered
  Eigen::Vector2f offset_feat = Eigen::Vector2f::Zero();  // into the detail texture
  std::uint64_t key = 0;                                  // per-obstacle hash (planks)
};

struct WaveLayer {
  Eigen::Matrix2f rotation = Eigen::Matrix2f::Identity();  // texture coordinates = rotation * p * scale - offset
  float texels_per_m = 0.0f;
  Eigen::Vector2f offset_texels = Eigen::Vector2f::Zero();
  float weight = 0.0f;  // slope scale
};

struct GlareLobe {
  float strength = 0.0f;
  float shininess = 0.0f;
  float cutoff = 2.0f;  // cos above which the lobe is evaluated (below: negligible); > 1: never
};

GlareLobe make_lobe(double strength, double shininess) {
  GlareLobe lobe;
  if (!(strength > 0.0) || !(shininess > 0.0)) return lobe;
  lobe.strength = static_cast<float>(strength);
  lobe.shininess = static_cast<float>(shininess);
  lobe.cutoff = static_cast<float>(1.0 + std::log(std::min(1.0, kGlareNegligible / strength)) / shininess);
  return lobe;
}

struct FrameContext {
  const Appearance* look = nullptr;
  const WorldSnapshot* snapshot = nullptr;
  const detail::RendererTextures* textures = nullptr;
  std::vector<int> prism_of_obstacle;
  std::vector<PrismLook> prisms;
  Eigen::Vector3d sun_dir = -Eigen::Vector3d::UnitZ();  // unit, toward the sun
  std::array<float, 3> sun_dir_f{0.0f, 0.0f, -1.0f};
  bool sun_up = false;
  bool shadows = false;
  double max_height_m = 0.0;
  Eigen::Array3f sun, ambient, zenith, horizon, water, water_alt, stripe, vegetation_tint;
  std::array<WaveLayer, 2> waves;
  Eigen::Vector2f cloud_offset_feat = Eigen::Vector2f::Zero();
  float exposure = 1.0f;
  std::array<GlareLobe, 2> glare;  // the glints, the halo
  std::uint64_t noise_key = 0;
};

FrameContext make_frame(const CameraRendererConfig& config, const detail::RendererTextures& textures,
                        std::uint64_t seed, const World& world, const WorldSnapshot& snapshot, double t_s,
                        std::uint64_t frame_index) {
  const Appearance& a = config.appearance;
  const ObstacleStyle& style = a.obstacles;
  FrameContext f;
  f.look = &a;
  f.snapshot = &snapshot;
  f.textures = &textures;

  f.sun_dir =
      Eigen::Vector3d(std::cos(a.sun_elevation_rad) * std::cos(a.sun_azimuth_rad),
                      std::cos(a.sun_elevation_rad) * std::sin(a.sun_azimuth_rad), -std::sin(a.sun_elevation_rad));
  for (int i = 0; i < 3; ++i) f.sun_dir_f[i] = static_cast<float>(f.sun_dir[i]);
  f.sun_up = a.sun_elevation_rad > 0.0;
  f.shadows = f.sun_up && a.cast_shadows;
  f.sun = to_array(a.sun_rgb);
  f.ambient = to_array(a.ambient_rgb);
  f.zenith = to_array(a.sky_zenith_rgb);
  f.horizon = to_array(a.sky_horizon_rgb);
  f.water = to_array(a.water_rgb);
  f.water_alt = to_array(a.water_alt_rgb);
  f.stripe = to_array(style.sheer_stripe_rgb);
  f.vegetation_tint = to_array(style.vegetation_tint);

  const auto& prisms = snapshot.prisms();
  f.prism_of_obstacle.assign(world.obstacles.size(), -1);
  f.prisms.resize(prisms.size());
  for (std::size_t i = 0; i < prisms.size(); ++i) {
    const Prism& p = prisms[i];
    if (p.obstacle < 0 || static_cast<std::size_t>(p.obstacle) >= world.obstacles.size())
      throw std::invalid_argument("CameraRenderer::render: prism " + std::to_string(i) + " names obstacle " +
                                  std::to_string(p.obstacle) + ", the world has " +
                                  std::to_string(world.obstacles.size()));
    f.prism_of_obstacle[static_cast<std::size_t>(p.obstacle)] = static_cast<int>(i);
    f.max_height_m = std::max(f.max_height_m, p.height_m);
    const Obstacle& o = world.obstacles[static_cast<std::size_t>(p.obstacle)];
    PrismLook& look = f.prisms[i];
    look.prism = &p;
    look.kind = o.kind;
    look.key = hash(seed, kTagObstacle, static_cast<std::uint64_t>(p.obstacle));
    const float jitter = static_cast<float>(style.colour_jitter * (2.0 * unit_from(hash(look.key, 0)) - 1.0));
    look.base = Eigen::Array3f(static_cast<float>(o.colour_rgb[0]), static_cast<float>(o.colour_rgb[1]),
                               static_cast<float>(o.colour_rgb[2])) /
                kFullScale * (1.0f + jitter);
    look.offset_feat = Eigen::Vector2f(static_cast<float>(unit_from(hash(look.key, 1)) * kDetailBaseCells),
                                       static_cast<float>(unit_from(hash(look.key, 2)) * kDetailBaseCells));
    const auto& v = p.vertices_m;
    double longest = 0.0;
    for (std::size_t e = 0; e < v.size(); ++e) longest = std::max(longest, (v[(e + 1) % v.size()] - v[e]).norm());
    for (std::size_t e = 0; e < v.size() && longest > 0.0; ++e) {
      const Eigen::Vector2d edge = v[(e + 1) % v.size()] - v[e];
      if (edge.norm() >= longest * (1.0 - kEdgeTieTolerance)) {
        look.anchor_m = v[e];
        look.axis = edge.normalized();
        look.across = Eigen::Vector2d(-look.axis.y(), look.axis.x());
        break;
      }
    }
  }

  // Waves: two layers of the wave texture, each scrolled along the waves'
  // direction at its deep-water phase speed (in texture coordinates both
  // move along that direction; the second layer is sampled turned).
  const Eigen::Vector2d wave_dir(std::cos(a.wave_direction_rad), std::sin(a.wave_direction_rad));
  const double layer_length_m[2] = {a.wave_length_m, a.wave_length_m * a.chop_scale};
  const double layer_turn_rad[2] = {0.0, a.chop_turn_rad};
  const double norm = 1.0 / std::sqrt(1.0 + a.chop_weight * a.chop_weight);
  const double layer_weight[2] = {a.wave_slope * norm, a.wave_slope * a.chop_weight * norm};
  for (int k = 0; k < 2; ++k) {
    WaveLayer& layer = f.waves[k];
    if (!(layer_length_m[k] > 0.0)) continue;  // weight 0: flat
    layer.rotation = Eigen::Rotation2Df(static_cast<float>(layer_turn_rad[k])).toRotationMatrix();
    const double texels_per_m = kWaveSize / (kWaveCyclesPerTile * layer_length_m[k]);
    layer.texels_per_m = static_cast<float>(texels_per_m);
    const double speed_mps = std::sqrt(kGravity_mps2 * layer_length_m[k] / (2.0 * kPi));
    const Eigen::Vector2d offset = speed_mps * t_s * texels_per_m * wave_dir;
    layer.offset_texels = Eigen::Vector2f(static_cast<float>(std::fmod(offset.x(), kWaveSize)),
                                          static_cast<float>(std::fmod(offset.y(), kWaveSize)));
    layer.weight = static_cast<float>(layer_weight[k]);
  }
  if (a.cloud_feature_m > 0.0) {
    const Eigen::Vector2d offset = a.cloud_velocity_mps * t_s / a.cloud_feature_m;
    f.cloud_offset_feat = Eigen::Vector2f(static_cast<float>(std::fmod(offset.x(), kDetailBaseCells)),
                                          static_cast<float>(std::fmod(offset.y(), kDetailBaseCells)));
  }

  const float jitter = static_cast<float>(a.exposure_jitter) * gaussian_from(hash(seed, kTagExposure, frame_index));
  f.exposure = static_cast<float>(a.brightness) * std::max(0.0f, 1.0f + jitter);
  f.glare = {make_lobe(a.glare_strength, a.glare_shininess), make_lobe(a.glare_halo_strength, a.glare_halo_shininess)};
  f.noise_key = hash(seed, kTagNoise, frame_index);
  return f;
}

// --- culling: prisms binned into image tiles ------------------------------------

struct TileBins {
  int tile_px = 1;
  int cols = 0;
  int rows = 0;
  std::vector<WorldSnapshot> hits;     // the prisms a tile's pixel rays may hit
  std::vector<WorldSnapshot> shadows;  // the prisms that may shadow what the tile sees
};

enum class Cover { kNone, kRect, kAll };
struct PixelRect {
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;  // inclusive
};

// Which pixel centres the image of the convex hull of `points` may cover.
// All points in front of the camera: the hull's image is the convex hull of
// their projections, inside their bounding rectangle. Some behind: anywhere.
Cover image_cover(const std::vector<Eigen::Vector3d>& points_world, const Eigen::Isometry3d& T_camera_world,
                  const PinholeIntrinsics& k, PixelRect& rect) {
  bool front = false, behind = false;
  double u_min = std::numeric_limits<double>::infinity(), v_min = u_min;
  double u_max = -u_min, v_max = -u_min;
  for (const auto& p : points_world) {
    const Eigen::Vector3d c = T_camera_world * p;
    if (!(c.z() > 0.0)) {
      behind = true;
      continue;
    }
    front = true;
    const double u = k.fx_px * c.x() / c.z() + k.cx_px, v = k.fy_px * c.y() / c.z() + k.cy_px;
    u_min = std::min(u_min, u), u_max = std::max(u_max, u);
    v_min = std::min(v_min, v), v_max = std::max(v_max, v);
  }
  if (!front) return Cover::kNone;
  if (behind) return Cover::kAll;
  // Clamp before converting (points just in front of the camera project far out).
  const auto clamp_u = [&k](double x) { return std::clamp(x, -1.0, static_cast<double>(k.width_px)); };
  const auto clamp_v = [&k](double x) { return std::clamp(x, -1.0, static_cast<double>(k.height_px)); };
  rect.u0 = std::max(0, static_cast<int>(std::floor(clamp_u(u_min))) - kCullMargin_px);
  rect.u1 = std::min(k.width_px - 1, static_cast<int>(std::ceil(clamp_u(u_max))) + kCullMargin_px);
  rect.v0 = std::max(0, static_cast<int>(std::floor(clamp_v(v_min))) - kCullMargin_px);
  rect.v1 = std::min(k.height_px - 1, static_cast<int>(std::ceil(clamp_v(v_max))) + kCullMargin_px);
  return rect.u0 <= rect.u1 && rect.v0 <= rect.v1 ? Cover::kRect : Cover::kNone;
}

void add_to_tiles(Cover cover, const PixelRect& rect, int prism, const TileBins& bins,
                  std::vector<std::vector<int>>& lists) {
  if (cover == Cover::kNone) return;
  int c0 = 0, c1 = bins.cols - 1, r0 = 0, r1 = bins.rows - 1;
  if (cover == Cover::kRect) {
    c0 = rect.u0 / bins.tile_px, c1 = rect.u1 / bins.tile_px;
    r0 = rect.v0 / bins.tile_px, r1 = rect.v1 / bins.tile_px;
  }
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) lists[static_cast<std::size_t>(r * bins.cols + c)].push_back(prism);
}

double distance_to_prism_box(const Prism& p, const Eigen::Vector3d& q) {
  const double dx = std::max({p.bounds.min().x() - q.x(), 0.0, q.x() - p.bounds.max().x()});
  const double dy = std::max({p.bounds.min().y() - q.y(), 0.0, q.y() - p.bounds.max().y()});
  const double dz = std::max({-p.height_m - q.z(), 0.0, q.z()});
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

TileBins bin_prisms(const FrameContext& f, const CameraRendererConfig& config,
                    const Eigen::Isometry3d& T_world_camera) {
  const PinholeIntrinsics& k = config.intrinsics;
  TileBins bins;
  bins.tile_px = config.tile_px;
  bins.cols = (k.width_px + bins.tile_px - 1) / bins.tile_px;
  bins.rows = (k.height_px + bins.tile_px - 1) / bins.tile_px;
  const std::size_t tiles = static_cast<std::size_t>(bins.cols) * bins.rows;
  std::vector<std::vector<int>> hit_lists(tiles), shadow_lists(tiles);
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  const Eigen::Vector3d origin = T_world_camera.translation();
  const auto& prisms = f.snapshot->prisms();
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < prisms.size(); ++i) {
    const Prism& p = prisms[i];
    if (p.vertices_m.empty()) continue;
    points.clear();
    for (const auto& v : p.vertices_m) {
      points.emplace_back(v.x(), v.y(), 0.0);
      points.emplace_back(v.x(), v.y(), -p.height_m);
    }
    PixelRect rect;
    if (distance_to_prism_box(p, origin) <= config.max_range_m)
      add_to_tiles(image_cover(points, T_camera_world, k, rect), rect, static_cast<int>(i), bins, hit_lists);
    if (f.shadows) {
      // Everything the prism shadows lies between it and its shadow on the water.
      const Eigen::Vector2d shift = f.sun_dir.head<2>() / f.sun_dir.z() * p.height_m;
      for (const auto& v : p.vertices_m) points.emplace_back(v.x() + shift.x(), v.y() + shift.y(), 0.0);
      add_to_tiles(image_cover(points, T_camera_world, k, rect), rect, static_cast<int>(i), bins, shadow_lists);
    }
  }
  const auto build = [&prisms](const std::vector<int>& list) {
    std::vector<Prism> subset;
    subset.reserve(list.size());
    for (int i : list) subset.push_back(prisms[static_cast<std::size_t>(i)]);  // in snapshot order
    return WorldSnapshot(std::move(subset));
  };
  bins.hits.resize(tiles);
  bins.shadows.resize(tiles);
  for (std::size_t t = 0; t < tiles; ++t) {
    if (!hit_lists[t].empty()) bins.hits[t] = build(hit_lists[t]);
    if (!shadow_lists[t].empty()) bins.shadows[t] = build(shadow_lists[t]);
  }
  return bins;
}

// --- shading -----------------------------------------------------------------

// Share of the direct sun reaching point p (clouds, cast shadows), not
// counting the cosine; 0 when the sun is down or behind the surface.
float sun_visibility(const FrameContext& f, const Eigen::Vector3d& p, const Eigen::Vector3d& normal, double cos_sun,
                     const WorldSnapshot& casters) {
  if (!f.sun_up || cos_sun <= 0.0) return 0.0f;
  const Appearance& a = *f.look;
  float visibility = 1.0f;
  if (a.cloud_feature_m > 0.0 && a.cloud_shadow_strength > 0.0) {
    const float inv = static_cast<float>(1.0 / a.cloud_feature_m);
    const float n = f.textures->sample(static_cast<float>(p.x()) * inv - f.cloud_offset_feat.x(),
                                       static_cast<float>(p.y()) * inv - f.cloud_offset_feat.y(), kUseCloud);
    const float threshold = static_cast<float>(1.0 - a.cloud_cover), edge = static_cast<float>(a.cloud_edge);
    visibility -= static_cast<float>(a.cloud_shadow_strength) * smoothstep(threshold - edge, threshold + edge, n);
  }
  if (f.shadows && !casters.prisms().empty()) {
    const Eigen::Vector3d origin = p + kShadowBias_m * normal;
    const double reach_m = (origin.z() + f.max_height_m) / -f.sun_dir.z();  // to the highest top
    if (reach_m > 0.0 && casters.raycast_obstacles(origin, f.sun_dir, reach_m)) return 0.0f;
  }
  return visibility;
}

Eigen::Array3f sky(const FrameContext& f, float up) {
  const float w = std::clamp(up, 0.0f, 1.0f);
  return f.horizon + w * (f.zenith - f.horizon);
}

Eigen::Array3f shade_water(const FrameContext& f, const RayHit& hit, const Eigen::Vector3d& dir,
                           const WorldSnapshot& casters) {
  const Appearance& a = *f.look;
  const detail::RendererTextures& tex = *f.textures;
  const float x = static_cast<float>(hit.point_m.x()), y = static_cast<float>(hit.point_m.y());

  // Waves tilt the normal: n = (-slope_x, -slope_y, -1), normalised (NED, up).
  float sx = 0.0f, sy = 0.0f;
  for (const WaveLayer& layer : f.waves) {
    if (layer.weight == 0.0f) continue;
    const Eigen::Matrix2f& r = layer.rotation;
    const float qx = (r(0, 0) * x + r(0, 1) * y) * layer.texels_per_m - layer.offset_texels.x();
    const float qy = (r(1, 0) * x + r(1, 1) * y) * layer.texels_per_m - layer.offset_texels.y();
    float gx = 0.0f, gy = 0.0f;
    tex.slope(qx, qy, gx, gy);
    sx += layer.weight * (r(0, 0) * gx + r(1, 0) * gy);  // back to the world: rotation transposed
    sy += layer.weight * (r(0, 1) * gx + r(1, 1) * gy);
  }
  const float inv_norm = 1.0f / std::sqrt(1.0f + sx * sx + sy * sy);
  const float nx = -sx * inv_norm, ny = -sy * inv_norm, nz = -inv_norm;
  // Body colour: two world-fixed patterns, brightness and hue.
  const float inv_feature = a.water_feature_m > 0.0 ? static_cast<float>(1.0 / a.water_feature_m) : 0.0f;
  const float bright = tex.sample(x * inv_feature, y * inv_feature, kUseWaterBrightness);
  const float hue = tex.sample(x * inv_feature, y * inv_feature, kUseWaterHue);
  const float alt = static_cast<float>(a.water_alt_mix) * hue;
  const Eigen::Array3f body_albedo = (f.water + alt * (f.water_alt - f.water)) *
                                     (1.0f + static_cast<float>(a.water_texture_strength) * (2.0f * bright - 1.0f));
  // Lit through the wave-tilted surface; shadowed and clouded as the mean (flat) one.
  const float visible = sun_visibility(f, hit.point_m, hit.normal, -f.sun_dir.z(), casters);
  const float cos_sun = std::max(0.0f, nx * f.sun_dir_f[0] + ny * f.sun_dir_f[1] + nz * f.sun_dir_f[2]);
  const Eigen::Array3f body = body_albedo * (f.ambient + cos_sun * visible * f.sun);

  const float dx = static_cast<float>(dir.x()), dy = static_cast<float>(dir.y()), dz = static_cast<float>(dir.z());
  const float d_dot_n = dx * nx + dy * ny + dz * nz;
  const float cos_view = std::clamp(-d_dot_n, 0.0f, 1.0f);
  const float f0 = static_cast<float>(a.water_fresnel_f0);
  const float grazing = 1.0f - cos_view, grazing2 = grazing * grazing;
  const float fresnel = f0 + (1.0f - f0) * grazing2 * grazing2 * grazing;
  const float rx = dx - 2.0f * d_dot_n * nx, ry = dy - 2.0f * d_dot_n * ny, rz = dz - 2.0f * d_dot_n * nz;
  Eigen::Array3f colour = (1.0f - fresnel) * body + fresnel * sky(f, -rz);
  const float cos_glint = rx * f.sun_dir_f[0] + ry * f.sun_dir_f[1] + rz * f.sun_dir_f[2];
  if (visible > 0.0f) {
    float glare = 0.0f;
    for (const GlareLobe& lobe : f.glare)
      if (cos_glint > lobe.cutoff) glare += lobe.strength * std::exp(lobe.shininess * (cos_glint - 1.0f));
    colour += glare * visible * f.sun;
  }
  return colour;
}

Eigen::Array3f shade_obstacle(const FrameContext& f, const RayHit& hit, const WorldSnapshot& casters) {
  const ObstacleStyle& s = f.look->obstacles;
  const detail::RendererTextures& tex = *f.textures;
  const PrismLook& look =
      f.prisms[static_cast<std::size_t>(f.prism_of_obstacle[static_cast<std::size_t>(hit.obstacle)])];

  // Texture coordinates: on the top along and across the longest edge; on a
  // wall along the wall and up from the water.
  const Eigen::Vector2d rel = hit.point_m.head<2>() - look.anchor_m;
  double a_m = 0.0, b_m = 0.0;
  if (hit.top) {
    a_m = rel.dot(look.axis);
    b_m = rel.dot(look.across);
  } else {
    a_m = rel.dot(Eigen::Vector2d(-hit.normal.y(), hit.normal.x()));
    b_m = -hit.point_m.z();
  }
  const auto sample = [&](double feature_m, int use) {
    if (!(feature_m > 0.0)) return kNeutralTexture;
    return tex.sample(static_cast<float>(a_m / feature_m) + look.offset_feat.x(),
                      static_cast<float>(b_m / feature_m) + look.offset_feat.y(), use);
  };
  const float coarse = static_cast<float>(s.texture_strength), fine = static_cast<float>(s.fine_texture_strength);

  Eigen::Array3f albedo = look.base;
  switch (look.kind) {
    case ObstacleKind::kBlock: {
      albedo *= 1.0f + coarse * (2.0f * sample(s.concrete_feature_m, kUseStain) - 1.0f) +
                fine * (2.0f * sample(s.concrete_speckle_m, kUseSpeckle) - 1.0f);
      break;
    }
    case ObstacleKind::kPier: {
      // Planks stacked along a (across the pier on the deck, side by side on
      // the walls), the grain running along b.
      const double q = s.plank_width_m > 0.0 ? a_m / s.plank_width_m : 0.0;
      const double plank = std::floor(q);
      const float tint = static_cast<float>(
          1.0 + s.plank_tint_variation *
                    (2.0 * unit_from(hash(look.key, static_cast<std::uint64_t>(static_cast<long long>(plank)))) - 1.0));
      float grain = kNeutralTexture;
      if (s.grain_length_m > 0.0 && s.grain_width_m > 0.0)
        grain = tex.sample(static_cast<float>(b_m / s.grain_length_m) + look.offset_feat.x(),
                           static_cast<float>(a_m / s.grain_width_m) + look.offset_feat.y(), kUseGrain);
      albedo *= tint * (1.0f + coarse * (2.0f * grain - 1.0f));
      if (q - plank < s.plank_gap_fraction) albedo *= static_cast<float>(s.plank_gap_darkening);
      break;
    }
    case ObstacleKind::kShoreline: {
      if (hit.top) {
        const float threshold = static_cast<float>(1.0 - s.vegetation_cover),
                    edge = static_cast<float>(s.vegetation_edge);
        const float vegetation =
            smoothstep(threshold - edge, threshold + edge, sample(s.vegetation_feature_m, kUseVegetation));
        albedo *= 1.0f + vegetation * (f.vegetation_tint - 1.0f);
      } else {
        albedo *= static_cast<float>(s.bank_darkening);
      }
      albedo *= 1.0f + coarse * (2.0f * sample(s.grass_feature_m, kUseGrass) - 1.0f);
      break;
    }
    case ObstacleKind::kBoat: {
      if (hit.top) {
        albedo += static_cast<float>(s.deck_whiteness) * (1.0f - albedo);
        if (distance_to_edges(look.prism->vertices_m, hit.point_m.head<2>()) < s.gunwale_width_m)
          albedo = look.base * static_cast<float>(s.gunwale_darkening);
      } else if (b_m < s.boot_top_m) {
        albedo *= static_cast<float>(s.boot_top_darkening);
      } else if (b_m > look.prism->height_m - s.sheer_stripe_m) {
        albedo = f.stripe;
      }
      albedo *= 1.0f + fine * (2.0f * sample(s.concrete_speckle_m, kUseSpeckle) - 1.0f);
      break;
    }
  }
  if (!hit.top && look.kind != ObstacleKind::kBoat && b_m < s.wet_band_m)
    albedo *= static_cast<float>(s.wet_band_darkening);

  const double cos_sun = hit.normal.dot(f.sun_dir);
  const float visible = sun_visibility(f, hit.point_m, hit.normal, cos_sun, casters);
  return albedo * (f.ambient + static_cast<float>(std::max(0.0, cos_sun)) * visible * f.sun);
}

// --- one view ----------------------------------------------------------------

void render_view(const FrameContext& f, const CameraRendererConfig& config, const Eigen::Isometry3d& T_world_camera,
                 std::uint64_t noise_key, cv::Mat& rgb, cv::Mat* depth_m, cv::Mat* label) {
  const PinholeIntrinsics& k = config.intrinsics;
  const Appearance& a = config.appearance;
  const TileBins bins = bin_prisms(f, config, T_world_camera);
  const Eigen::Matrix3d R = T_world_camera.linear();
  const Eigen::Vector3d origin = T_world_camera.translation();
  const float inv_haze = a.haze_distance_m > 0.0 ? static_cast<float>(1.0 / a.haze_distance_m) : 0.0f;
  const float noise = static_cast<float>(a.noise_stddev);
  const float* gaussian = f.textures->gaussian.data();
  // Vignetting falls off with the squared distance from the principal point,
  // normalised by the farthest corner's.
  double corner2 = 0.0;
  for (double u : {0.0, k.width_px - 1.0})
    for (double v : {0.0, k.height_px - 1.0})
      corner2 = std::max(corner2, (u - k.cx_px) * (u - k.cx_px) + (v - k.cy_px) * (v - k.cy_px));
  const float vignetting = corner2 > 0.0 ? static_cast<float>(a.vignetting / corner2) : 0.0f;

  rgb.create(k.height_px, k.width_px, CV_8UC3);
  if (depth_m) depth_m->create(k.height_px, k.width_px, CV_32FC1);
  if (label) label->create(k.height_px, k.width_px, CV_8UC1);
  for (int v = 0; v < k.height_px; ++v) {
    std::uint8_t* rgb_row = rgb.ptr<std::uint8_t>(v);
    float* depth_row = depth_m ? depth_m->ptr<float>(v) : nullptr;
    std::uint8_t* label_row = label ? label->ptr<std::uint8_t>(v) : nullptr;
    const int tile_row = (v / bins.tile_px) * bins.cols;
    const double dv = v - k.cy_px;
    for (int u = 0; u < k.width_px; ++u) {
      const Eigen::Vector3d ray = core::camera_ray(k, u, v);
      const Eigen::Vector3d dir = R * ray;
      const std::size_t tile = static_cast<std::size_t>(tile_row + u / bins.tile_px);
      const std::optional<RayHit> hit = bins.hits[tile].raycast(origin, dir, config.max_range_m);
      Eigen::Array3f colour;
      float depth = std::numeric_limits<float>::infinity();
      std::uint8_t klass = kLabelWater;
      if (hit) {
        depth = static_cast<float>(hit->distance_m * ray.z());
        if (hit->obstacle >= 0) {
          klass = kLabelObstacle;
          colour = shade_obstacle(f, *hit, bins.shadows[tile]);
        } else {
          colour = shade_water(f, *hit, dir, bins.shadows[tile]);
        }
        const float keep = std::exp(-static_cast<float>(hit->distance_m) * inv_haze);
        colour = keep * colour + (1.0f - keep) * f.horizon;
      } else {
        colour = sky(f, static_cast<float>(-dir.z()));
      }
      if (depth_row) depth_row[u] = depth;
      if (label_row) label_row[u] = klass;

      const double du = u - k.cx_px;
      const float gain = kFullScale * f.exposure * (1.0f - vignetting * static_cast<float>(du * du + dv * dv));
      const std::uint64_t pixel =
          static_cast<std::uint64_t>(v) * static_cast<std::uint64_t>(k.width_px) + static_cast<std::uint64_t>(u);
      const std::uint64_t draw = noise > 0.0f ? mix64(noise_key + pixel) : 0;
      for (int c = 0; c < 3; ++c) {
        float value = colour[c] * gain;
        if (noise > 0.0f) value += noise * gaussian[(draw >> (kNoiseIndexBits * c)) & (kNoiseTableSize - 1)];
        rgb_row[3 * u + c] = static_cast<std::uint8_t>(std::clamp(value, 0.0f, kFullScale) + 0.5f);
      }
    }
  }
}

}  // namespace

// --- public ------------------------------------------------------------------

CameraRenderer::CameraRenderer(CameraRendererConfig config, std::uint64_t seed)
    : config_(std::move(config)), seed_(seed) {
  const PinholeIntrinsics& k = config_.intrinsics;
  if (k.width_px <= 0 || k.height_px <= 0) throw std::invalid_argument("CameraRenderer: image size must be positive");
  if (!(k.fx_px > 0.0) || !(k.fy_px > 0.0) || !std::isfinite(k.fx_px) || !std::isfinite(k.fy_px))
    throw std::invalid_argument("CameraRenderer: focal lengths must be positive and finite");
  if (!std::isfinite(k.cx_px) || !std::isfinite(k.cy_px))
    throw std::invalid_argument("CameraRenderer: principal point must be finite");
  if (!(config_.max_range_m > 0.0)) throw std::invalid_argument("CameraRenderer: max_range_m must be positive");
  if (config_.tile_px <= 0) throw std::invalid_argument("CameraRenderer: tile_px must be positive");
  if (!(config_.stereo_baseline_m >= 0.0) || !std::isfinite(config_.stereo_baseline_m))
    throw std::invalid_argument("CameraRenderer: stereo_baseline_m must be finite and >= 0");
  auto textures = std::make_shared<detail::RendererTextures>();
  textures->detail = build_detail_texture(seed_);
  textures->wave = build_wave_texture(seed_, config_.appearance);
  for (int use = 0; use < kUseCount; ++use) {
    const auto u = static_cast<std::uint64_t>(use);
    textures->use_offset[use] =
        Eigen::Vector2f(static_cast<float>(unit_from(hash(seed_, kTagUseOffset, u, 0)) * kDetailBaseCells),
                        static_cast<float>(unit_from(hash(seed_, kTagUseOffset, u, 1)) * kDetailBaseCells));
  }
  textures->gaussian.resize(kNoiseTableSize);
  for (std::size_t i = 0; i < kNoiseTableSize; ++i) textures->gaussian[i] = gaussian_from(hash(seed_, kTagGaussian, i));
  textures_ = std::move(textures);
}

RenderedFrame CameraRenderer::render(const World& world, const WorldSnapshot& snapshot,
                                     const Eigen::Isometry3d& T_world_camera, double t_s,
                                     std::uint64_t frame_index) const {
  const FrameContext f = make_frame(config_, *textures_, seed_, world, snapshot, t_s, frame_index);
  RenderedFrame out;
  render_view(f, config_, T_world_camera, hash(f.noise_key, 0), out.rgb, &out.depth_m, &out.label);
  if (config_.stereo_baseline_m > 0.0)
    render_view(f, config_, stereo_right_pose(T_world_camera, config_.stereo_baseline_m), hash(f.noise_key, 1),
                out.rgb_right, nullptr, nullptr);
  return out;
}

Eigen::Isometry3d stereo_right_pose(const Eigen::Isometry3d& T_world_camera, double baseline_m) {
  return T_world_camera * Eigen::Translation3d(baseline_m, 0.0, 0.0);
}

Eigen::Isometry3d nadir_camera_pose(const Eigen::Vector3d& position_ned_m, double yaw_rad) {
  // At yaw 0: camera x = east, y = south, z = down (columns of the rotation).
  Eigen::Matrix3d level;
  level << 0.0, -1.0, 0.0,  //
      1.0, 0.0, 0.0,        //
      0.0, 0.0, 1.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * level;
  T.translation() = position_ned_m;
  return T;
}

}  // namespace tandem::sim
