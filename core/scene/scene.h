// The validated scene: every parameter of docs/MODEL.md with its unit, after defaults are applied.
// One struct per TOML section; docs/scene-reference.md (from scene_keys.cpp) lists every key, default and range.
#pragma once

#include "common/types.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace depostress {

struct SimulationParams {
  double duration = 2.0;              // [s]
  Vec3 gravity{0.0, 0.0, -9.81};      // [m/s^2]
  std::uint64_t seed = 1;             // base seed of realization 0
};

enum class SourceType { RsaCylinder, Nozzle };
enum class RadiusDistribution { Fixed, Uniform, Normal };

struct RadiusSpec {
  RadiusDistribution distribution = RadiusDistribution::Fixed;
  double value = 0.05;  // [m] fixed radius, or mean of the normal distribution
  double min = 0.0;     // [m] uniform range / truncation of the normal
  double max = 0.0;     // [m]
  double std = 0.0;     // [m] standard deviation of the normal distribution
  double largest() const { return distribution == RadiusDistribution::Fixed ? value : max; }
};

struct SourceParams {
  std::string name;
  SourceType type = SourceType::RsaCylinder;
  RadiusSpec radius;
  double density = 2000.0;         // [kg/m^3]
  Vec3 velocity{0.0, 0.0, 0.0};    // [m/s] initial (RSA) velocity
  double temperature = 500.0;      // [K] fixed particle temperature (thermal softening)
  double charge = 0.0;             // [C] (Lorentz force, near-field charge scaling)
  double magnetic_gamma = 0.0;     // [m^3/(H) ~ J/T^2] magnetic susceptibility-like factor
  int identifier = 1;              // c_i = +1 | -1 of the near-field coefficients (47)
  // RSA cylinder (docs/MODEL.md section 10): centres within `cylinder_radius` of the axis and
  // between z_min and z_max (world z).
  int count = 0;
  Vec2 center{0.0, 0.0};           // [m]
  double cylinder_radius = 0.45;   // [m]
  double z_min = 0.1;              // [m]
  double z_max = 6.0;              // [m]
  int max_attempts = 1000000;      // RSA attempts before giving up
  // Continuous nozzle: particles appear at `rate` on a disc of `exit_radius` around `position`
  // and leave along `direction` at `speed`, within a cone of half-angle `spread_deg`.
  Vec3 position{0.0, 0.0, 1.0};    // [m]
  Vec3 direction{0.0, 0.0, -1.0};  // [-] normalized on read
  double exit_radius = 0.1;        // [m]
  double rate = 100.0;             // [1/s]
  double speed = 1.0;              // [m/s]
  double spread_deg = 0.0;         // [deg]
  double start_time = 0.0;         // [s]
  double stop_time = 1e300;        // [s]
  Vec3 path_velocity{0.0, 0.0, 0.0};  // [m/s] nozzle translation (a moving print head)
};

enum class NormalLaw { OverlapPower, Hertz };

struct ThermalParams {
  bool enabled = false;
  double a = 1.0;            // [-] softening exponent a_i of (35)
  double theta_star = 500.0; // [K]
  double kp_lim = 1e6;       // [N/m^2] lower bound K_p,lim
};

struct FrictionParams {
  bool enabled = true;
  double kf = 1e7;    // [N s / m^3 ... ] K_f of (11); force = K_f |v| A dt
  double mu_s = 0.4;  // [-]
  double mu_d = 0.3;  // [-]
};

struct BondingParams {
  bool enabled = false;
  double e_star = 0.02;  // [-] activation strain E*
  double knb = 1e6;      // [N/m^2]
  double pb = 2.0;       // [-]
  double krb = 1e3;      // K_rb of (17)
};

struct ContactParams {
  NormalLaw normal_law = NormalLaw::OverlapPower;
  double kp0 = 1e7;       // [N/m^2] K_p0
  double pp = 2.0;        // [-]
  double c_cd = 1e5;      // contact dissipation c_cd of (10); 0 switches it off
  double particle_youngs = 1e9;   // [Pa] Hertz law only
  double particle_poisson = 0.3;  // [-] Hertz law only
  ThermalParams thermal;
  FrictionParams friction;
  BondingParams bonding;
};

struct VelocitySample {
  double time;   // [s]
  Vec3 velocity; // [m/s]
};

// One layer of substrate.model = "layered" ([[substrate.layers]], top down).
struct SubstrateLayerParams {
  double thickness = 0.0;  // [m]
  double youngs = 0.0;     // [Pa]
  double poisson = 0.3;
  bool frictionless = false;  // interface = "frictionless" at this layer's bottom face (else bonded)
};

struct SubstrateParams {
  double surface_z = 0.0;         // [m] world height of the surface at t = 0
  double kw = 1e9;                // [N/m^2] wall stiffness K_w
  Vec3 velocity{0.0, 0.0, 0.0};   // [m/s] constant surface velocity (ignored if table given)
  std::vector<VelocitySample> velocity_table;  // piecewise-linear in time
  double poisson = 0.3;           // [-] nu for Boussinesq/Cerruti
  double youngs = 70e9;           // [Pa] E (FEM reference, Hertz wall law)
  double thickness = 0.5;         // [m] block thickness H (bottom plane, FEM depth, the layer model)
  // The stress model: "halfspace" (the paper's superposition (23)), "layer" (an elastic layer of
  // `thickness`, `youngs`, `poisson` on a rigid base, substrate/layer_kernels.h; base "bonded"
  // (u = 0) or "smooth") or "layered" (`layers` top down over base "halfspace" (base_youngs,
  // base_poisson), "bonded" or "smooth"; youngs and poisson are then the top layer's).
  // pipeline/frame_stress.h turns these into the substrate model's typed options.
  std::string model = "halfspace";
  std::string base = "bonded";
  std::vector<SubstrateLayerParams> layers;
  double base_youngs = 0.0;   // [Pa] base = "halfspace" of model = "layered"
  double base_poisson = 0.3;
  bool friction = true;           // wall uses the contact friction law
  bool bonding = true;            // wall uses the contact bonding law (if bonding enabled)

  Vec3 velocity_at(double t) const;
  // Height of the surface at time t: z_s(0) + integral of v_z.
  double surface_at(double t) const;
};

struct DampingParams {
  double c_e = 1.0;                     // Stokes-like interstitial damping c_e of (18)
  Vec3 ambient_velocity{0.0, 0.0, 0.0}; // [m/s] v_e
};

// The coefficient forms of (47): alpha_ij = alpha_bar (.)_i (.)_j c_i c_j with (.) = 1, the mass,
// the surface area 4 pi R^2, the volume 4/3 pi R^3 or the charge, c_i = +-1 the source's identifier.
enum class NearFieldScaling { None, Mass, Area, Volume, Charge };

struct NearFieldParams {
  bool enabled = false;
  double alpha1 = 0.0, beta1 = 2.0;  // alpha_bar of the attraction term alpha1 d^-beta1 (toward j)
  double alpha2 = 0.0, beta2 = 1.0;  // alpha_bar of the repulsion term alpha2 d^-beta2 (away from j)
  double cutoff = 0.2;               // [m] centre distance beyond which the law is zero
  NearFieldScaling scaling = NearFieldScaling::None;
};

struct FieldParams {
  Vec3 electric{0.0, 0.0, 0.0};  // [V/m]
  Vec3 magnetic{0.0, 0.0, 0.0};  // [T] uniform part B0 (Lorentz force)
  Mat3 magnetic_gradient = Mat3::Zero();  // [T/m] B(x) = B0 + G x for the magnetic force
  NearFieldParams near_field;
};

struct IntegratorParams {
  double phi = 0.5;
  double dt0 = 2.5e-4;     // [s]
  double dt_lim = 2.5e-4;  // [s]
  double dt_min = 1e-10;   // [s] below this a non-converging step stops the run
  double tol = 5e-4;
  int kd = 10;
  double p = 2.0;          // order exponent p of Phi_K
  double max_travel = 0.5; // [-] largest displacement per step as a fraction of the radius
  long long max_steps = 0; // budget of accepted steps; a run projected beyond it stops (exit 3).
                           // 0: 100 x duration / dt_lim, at least 1e5 (dynamics/stall_guard.h)
};

struct NeighborParams {
  double skin = 0.02;  // [m] Verlet skin of the linked-cell lists
};

struct PlaneSet {
  std::string name;
  double depth = 0.0;  // [m] below the surface
  double x_min = -1, x_max = 1, y_min = -1, y_max = 1;  // [m]
  int nx = 64, ny = 64;
};

struct LineSet {
  std::string name;
  Vec3 start{0, 0, 0};  // [m] (x, y, depth)
  Vec3 end{0, 0, 1};
  int n = 64;
};

struct ProbeSet {
  std::string name;
  std::vector<Vec3> points;  // [m] (x, y, depth)
};

struct VolumeBox {
  bool enabled = false;
  double x_min = -1, x_max = 1, y_min = -1, y_max = 1;  // [m]
  double depth_min = 0.05, depth_max = 0.5;             // [m]
  int nx = 16, ny = 16, nz = 8;                         // midpoint cells
};

enum class KernelKind { Point, Patch };
// Which parts of each contact load enter the superposition (23): the paper's example uses the
// normal loads only (its section 3.3); "all" adds the Cerruti fields of the tangential
// (friction, bond) loads, the extension its conclusions point to.
enum class LoadComponents { Normal, All };

struct OutputParams {
  double frame_interval = 0.02;  // [s]
  bool particles = true;         // write particle state per frame
  KernelKind kernel = KernelKind::Point;
  LoadComponents load_components = LoadComponents::All;
  std::string patch_profile = "uniform";  // uniform | hertz (kernel = patch)
  std::string plane_method = "auto";     // auto | direct | fft
  double fft_correction_radius = 6.0;    // [grid spacings] exact near field within this rho
  // Checkpoints (docs/user-guide.md "Checkpoints and resume"): at the first frame after this much simulated
  // time [s] (0: not by simulated time), or after this much wall time [s] (0: not by wall time;
  // the default keeps runs shorter than ten minutes free of checkpoints).
  double checkpoint_interval = 0.0;
  double checkpoint_wall_interval = 600.0;
  std::vector<PlaneSet> planes;
  std::vector<LineSet> lines;
  std::vector<ProbeSet> probes;
  VolumeBox volume;
};

struct RealizationParams {
  int count = 1;
  std::vector<std::uint64_t> seeds;  // explicit seeds; else seed + k
  std::uint64_t seed_of(int k, std::uint64_t base) const {
    return k < static_cast<int>(seeds.size()) ? seeds[k] : base + static_cast<std::uint64_t>(k);
  }
};

struct Scene {
  std::string file;           // where it was read from
  std::string resolved_toml;  // every key with its resolved value, for the output file
  SimulationParams simulation;
  std::vector<SourceParams> sources;
  ContactParams contact;
  SubstrateParams substrate;
  DampingParams damping;
  FieldParams fields;
  IntegratorParams integrator;
  NeighborParams neighbors;
  OutputParams output;
  RealizationParams realizations;

  double largest_radius() const;
};

}  // namespace depostress
