// The simulator's downward camera: what a pinhole camera on the UAV sees of
// the world (the water plane and the obstacle prisms). One render gives an RGB
// image, a depth map along the optical axis, an exact label mask (0 water,
// 1 obstacle) and, optionally, the right image of a rectified stereo pair.
//
// Geometry is exact. Each pixel's label and depth come from the ray through
// the pixel centre, with exactly the hits of WorldSnapshot::raycast: per frame
// the renderer bins the prisms into image tiles by the bounding box of their
// projected corners, and casts each pixel's ray, with WorldSnapshot::raycast
// itself, against only the prisms of its tile (a prism whose image misses a
// tile cannot be hit by that tile's rays). For geometry the water is the
// plane z = 0; the waves only tilt its shading normals.
//
// Appearance is procedural and deterministic (no global generator, no clock):
// water with a texture fixed in world coordinates, waves that travel in time,
// sun glint, sky reflection, drifting cloud shadows and cast shadows of the
// obstacles; obstacles shaded by face normal against the sun and textured by
// kind; haze, vignetting, per-frame exposure jitter and per-pixel sensor noise
// seeded by (seed, frame index). Same seed and inputs: the same bytes. The
// seed changes the look only; label and depth do not depend on it.
//
// Frames (as in msg::CameraFrame): the world is NED; the camera frame has x
// right, y down, z along the optical axis, and T_world_camera is the camera's
// pose in the world (T_world_camera = T_world_uav * T_uav_camera). Pixel (u, v)
// (column, row) has its centre at image coordinates (u, v), OpenCV's
// convention, so cx = (width - 1) / 2 centres the principal point.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>

#include "shared/core/pinhole.hpp"
#include "sim/world.hpp"

namespace tandem::sim {

// The pinhole model is shared with the UAV's perception (shared/core/pinhole.hpp).
using core::PinholeIntrinsics;
using core::pixel_ray_world;
using core::project_to_pixel;

using ColourRgb = std::array<double, 3>;  // display colour, 0..1 per channel

// How the obstacle kinds are textured. Every obstacle's base colour is its
// Obstacle::colour_rgb; the textures modulate it.
struct ObstacleStyle {
  double colour_jitter = 0.08;          // per-obstacle relative change of colour_rgb (seeded)
  double texture_strength = 0.3;        // relative albedo variation of the coarse textures
  double fine_texture_strength = 0.12;  // ... and of the fine grain / speckle
  double wet_band_m = 0.35;             // walls: darker wet band above the waterline
  double wet_band_darkening = 0.6;      // albedo factor in that band
  // Block: concrete.
  double concrete_feature_m = 1.5;  // size of the stains
  double concrete_speckle_m = 0.1;  // size of the speckle
  // Pier: wooden planks across the pier's longest edge.
  double plank_width_m = 0.3;
  double plank_gap_fraction = 0.12;    // share of each plank's width that is dark gap
  double plank_gap_darkening = 0.35;   // albedo factor in the gap
  double plank_tint_variation = 0.18;  // plank-to-plank relative albedo change
  double grain_length_m = 1.2;         // wood-grain streaks: length along the plank ...
  double grain_width_m = 0.06;         // ... and width across it
  // Shoreline: vegetation on earth.
  double vegetation_feature_m = 4.0;
  double vegetation_cover = 0.55;              // roughly the share of the top that is vegetation
  double vegetation_edge = 0.08;               // softness of the vegetation's edge (texture units)
  ColourRgb vegetation_tint{0.55, 1.1, 0.45};  // multiplies colour_rgb where vegetation grows
  double grass_feature_m = 0.25;
  double bank_darkening = 0.8;  // albedo factor on the shoreline's banks (walls)
  // Boat.
  double deck_whiteness = 0.5;      // deck = colour_rgb mixed this much toward white
  double gunwale_width_m = 0.25;    // darker rim round the deck
  double gunwale_darkening = 0.55;  // albedo factor on the rim
  double boot_top_m = 0.3;          // hull: dark antifouling band above the waterline
  double boot_top_darkening = 0.35;
  double sheer_stripe_m = 0.15;  // hull: light stripe below the deck edge
  ColourRgb sheer_stripe_rgb{0.9, 0.9, 0.88};
};

struct Appearance {
  // Sun and sky.
  double sun_azimuth_rad = 2.2;             // direction to the sun, from north toward east
  double sun_elevation_rad = 1.15;          // above the horizon; <= 0: no direct sun
  ColourRgb sun_rgb{1.0, 0.96, 0.88};       // direct sun on a surface facing it
  ColourRgb ambient_rgb{0.32, 0.36, 0.42};  // sky light on every surface
  ColourRgb sky_zenith_rgb{0.35, 0.55, 0.85};
  ColourRgb sky_horizon_rgb{0.75, 0.82, 0.9};  // also the colour of the haze
  bool cast_shadows = true;                    // obstacles shadow the water and each other
  // Water.
  ColourRgb water_rgb{0.08, 0.22, 0.26};
  ColourRgb water_alt_rgb{0.14, 0.22, 0.12};  // second colour (silt, algae) mixed in by a world-fixed pattern
  double water_alt_mix = 0.45;                // at most this share of water_alt_rgb
  double water_feature_m = 10.0;              // size of the world-fixed water texture
  double water_texture_strength = 0.25;       // relative brightness variation it makes
  double water_fresnel_f0 = 0.02;             // water's reflectance at normal incidence
  double wave_length_m = 2.5;                 // dominant wavelength
  double wave_slope = 0.12;                   // RMS surface slope
  double wave_direction_rad = 0.5;            // where the waves travel, from north toward east
  double wave_spread_rad = 0.7;               // half-width of the directions around it
  double chop_scale = 0.45;                   // second, shorter wave layer: wavelength ratio ...
  double chop_turn_rad = 0.9;                 // ... its direction relative to the first ...
  double chop_weight = 0.6;                   // ... and its slope relative to the first
  // Sun glint: lobes strength * exp(shininess * (cos - 1)) round the mirror
  // direction of the sun (cos: between the reflected ray and the sun), a
  // sharp one (the glints) and a broad, weak one (the glitter's halo).
  double glare_strength = 2.0;     // peak of the glints, relative to sun_rgb
  double glare_shininess = 300.0;  // larger: smaller, sharper glints
  double glare_halo_strength = 0.12;
  double glare_halo_shininess = 12.0;
  // Light and sensor.
  double brightness = 1.0;                       // exposure multiplier
  double exposure_jitter = 0.03;                 // stddev of the per-frame relative exposure change
  double cloud_shadow_strength = 0.35;           // share of the direct sun a cloud takes away
  double cloud_cover = 0.4;                      // roughly the share of the ground in cloud shadow
  double cloud_edge = 0.08;                      // softness of the cloud shadows' edge (texture units)
  double cloud_feature_m = 60.0;                 // size of the clouds' shadows
  Eigen::Vector2d cloud_velocity_mps{2.0, 1.0};  // drift of the cloud shadows (north, east)
  double haze_distance_m = 2000.0;               // distance at which haze has covered 63 % of a colour
  double vignetting = 0.25;                      // relative darkening at the image corners
  double noise_stddev = 2.5;                     // sensor noise per pixel and channel, 8-bit counts
  ObstacleStyle obstacles;
};

struct CameraRendererConfig {
  PinholeIntrinsics intrinsics;
  double stereo_baseline_m = 0.0;  // > 0: also the right image, camera moved this far along camera x
  double max_range_m = 500.0;      // rays see nothing farther (depth +inf, label water, haze colour)
  int tile_px = 16;                // side of the image tiles the prisms are binned into
  Appearance appearance;
};

constexpr std::uint8_t kLabelWater = 0;
constexpr std::uint8_t kLabelObstacle = 1;

struct RenderedFrame {
  cv::Mat rgb;        // CV_8UC3, R, G, B order
  cv::Mat depth_m;    // CV_32FC1, along the optical axis; +inf where the ray meets nothing in range
  cv::Mat label;      // CV_8UC1: kLabelObstacle where the centre ray hits an obstacle, else kLabelWater
  cv::Mat rgb_right;  // CV_8UC3, right image of the rectified pair; empty unless stereo_baseline_m > 0
};

namespace detail {
struct RendererTextures;
}

class CameraRenderer {
 public:
  // Throws std::invalid_argument on a config it cannot render (sizes, focal
  // lengths, range, tile size not positive; negative baseline).
  CameraRenderer(CameraRendererConfig config, std::uint64_t seed);

  // The camera's view of `snapshot` (the obstacles at t_s: world.at(t_s)).
  // Const and without shared mutable state: threads may render at once.
  // `world` gives each prism's kind and colour (Prism::obstacle indexes
  // world.obstacles; throws std::invalid_argument if one does not); t_s moves
  // the waves and the clouds; frame_index seeds the noise and exposure jitter.
  RenderedFrame render(const World& world, const WorldSnapshot& snapshot, const Eigen::Isometry3d& T_world_camera,
                       double t_s, std::uint64_t frame_index) const;

  const CameraRendererConfig& config() const { return config_; }

 private:
  CameraRendererConfig config_;
  std::uint64_t seed_;
  std::shared_ptr<const detail::RendererTextures> textures_;  // built once from the seed
};

// The renderer casts exactly core::pixel_ray_world's ray for pixel (u, v).

// The right camera of the rectified pair: translated by +baseline_m along the
// left camera's x, same orientation. A point at depth Z has disparity
// u_left - u_right = fx * baseline / Z.
Eigen::Isometry3d stereo_right_pose(const Eigen::Isometry3d& T_world_camera, double baseline_m);

// A camera at `position_ned_m` looking straight down (camera z = world z),
// turned with the UAV's yaw: at yaw 0 the image x (right) points east and the
// image y (down) points south, so north is up in the image, like a map; at
// yaw psi the image's up is the heading psi and its right is starboard. For a
// UAV body frame (x forward, y right, z down) this is
// T_world_uav(position, yaw) * nadir_camera_pose(0, 0).
Eigen::Isometry3d nadir_camera_pose(const Eigen::Vector3d& position_ned_m, double yaw_rad);

}  // namespace tandem::sim
